"""Helpers of the HTTP tests: an app with its models loaded, images made here, a stand-in generator."""

from __future__ import annotations

import io
import time
from contextlib import contextmanager
from dataclasses import replace

from fastapi.testclient import TestClient
from PIL import Image

from conftest import make_skirt_document
from service.api.settings import Settings
from service.app import create_app
from service.pattern.spec import parse_specification


def png_bytes(size: tuple[int, int] = (96, 64), mode: str = "L") -> bytes:
    """A white picture with a black rectangle: a stand-in sketch."""
    image = Image.new(mode, size, 255 if mode == "L" else (255, 255, 255))
    image.paste(0 if mode == "L" else (0, 0, 0), (size[0] // 4, size[1] // 4, 3 * size[0] // 4, 3 * size[1] // 4))
    buffer = io.BytesIO()
    image.save(buffer, format="PNG")
    return buffer.getvalue()


def jpeg_bytes(size: tuple[int, int] = (96, 64)) -> bytes:
    buffer = io.BytesIO()
    Image.open(io.BytesIO(png_bytes(size))).convert("RGB").save(buffer, format="JPEG")
    return buffer.getvalue()


@contextmanager
def serving(settings: Settings | None = None, **changes):
    """A TestClient of a fresh app whose lifespan (model loading) has run."""
    settings = replace(settings or Settings(), **changes)
    with TestClient(create_app(settings)) as client:
        yield client


class StandInGenerator:
    """Answers like PatternGenerator: `num_samples` copies of a small valid skirt; records the requests."""

    def __init__(self, delay_s: float = 0.0, spec=None):
        self.delay_s = delay_s
        self.spec = spec or parse_specification(make_skirt_document())
        self.requests = []

    def generate(self, request):
        self.requests.append(request)
        if self.delay_s:
            time.sleep(self.delay_s)
        return [self.spec] * request.num_samples

    def describe(self):
        return [{"name": "stand-in-generator", "version": "0", "files": {}, "latent_shape": [312, 6], "conditions": ["text"]}]
