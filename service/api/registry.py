"""The models a worker serves, loaded once at startup: the auto-encoder and, when installed, the generator.

A model that cannot be loaded does not stop the service: it is recorded with the reason, /readyz and
/v1/models say so, and the routes that need it answer 503 with that reason.
"""

from __future__ import annotations

import logging
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..inference.autoencoder import AUTOENCODER, PatternAutoEncoderRuntime
from ..inference.models import ModelUnavailable
from ..pattern import representation as rep
from .errors import ModelNotLoaded
from .schemas import ModelInfo, ModelRef
from .settings import Settings

GENERATOR = "pattern-generator"

log = logging.getLogger("sewingldm.models")


@dataclass
class LoadedModels:
    """What one worker serves, and why any model it would serve is not loaded."""

    autoencoder: PatternAutoEncoderRuntime | None = None
    generator: Any | None = None  # service.inference.pipeline.PatternGenerator
    unavailable: dict[str, str] = field(default_factory=dict)  # model name -> why it is not loaded
    load_seconds: float = 0.0

    @property
    def ready(self) -> bool:
        return self.autoencoder is not None

    def require_generator(self) -> Any:
        """The generator, or `ModelNotLoaded` (503) saying why there is none."""
        if self.generator is None:
            raise ModelNotLoaded(f"generator model not installed: {self.unavailable.get(GENERATOR, 'unknown reason')}")
        return self.generator

    def refs(self) -> list[ModelRef]:
        return [ModelRef(name=info.name, version=info.version) for info in self.describe()]

    def describe(self) -> list[ModelInfo]:
        models = []
        if self.autoencoder is not None:
            entry = self.autoencoder.entry
            models.append(ModelInfo(
                name=self.autoencoder.name, version=self.autoencoder.version,
                sha256={role: item["sha256"] for role, item in entry["files"].items()},
                latent_shape=list(self.autoencoder.latent_shape), conditions=[],
                levels=self.autoencoder.levels, max_edges=self.autoencoder.max_edges,
            ))
        if self.generator is not None:  # its own models, less the auto-encoder already listed
            listed = {info.name for info in models}
            models += [info for info in map(ModelInfo.model_validate, self.generator.describe()) if info.name not in listed]
        return models


def _warm_up(autoencoder: PatternAutoEncoderRuntime) -> None:
    """One call of each session, so that the first request does not pay onnxruntime's first-run cost."""
    features = rep.empty_edge_features(autoencoder.max_edges).reshape(1, -1, rep.NUM_FEATURES)
    autoencoder.encode_features(features)
    autoencoder.decode_outputs(np.zeros((1, *autoencoder.latent_shape)))
    if autoencoder.gradient is not None:
        autoencoder.search_codes(features[0], np.zeros(autoencoder.latent_shape, dtype=np.float32), 0)


def load_models(settings: Settings) -> LoadedModels:
    started = time.perf_counter()
    models = LoadedModels()
    try:
        models.autoencoder = PatternAutoEncoderRuntime(settings.model_dir, threads=settings.threads)
        _warm_up(models.autoencoder)
    except ModelUnavailable as error:
        models.unavailable[AUTOENCODER] = str(error)
    except Exception as error:  # a file onnxruntime cannot load: keep serving health and metrics, say why
        log.exception("the auto-encoder failed to load")
        models.unavailable[AUTOENCODER] = f"failed to load: {error}"
    try:
        from ..inference.pipeline import PatternGenerator  # written in parallel; absent until it lands

        models.generator = PatternGenerator(model_dir=settings.model_dir, threads=settings.threads, autoencoder=models.autoencoder)
    except (ImportError, ModelUnavailable) as error:
        models.unavailable[GENERATOR] = str(error)
    except Exception as error:
        log.exception("the generator failed to load")
        models.unavailable[GENERATOR] = f"failed to load: {error}"
    models.load_seconds = time.perf_counter() - started
    log.info("models loaded", extra={"fields": {
        "loaded": [m.name for m in models.refs()], "unavailable": models.unavailable,
        "seconds": round(models.load_seconds, 3), "threads": settings.threads,
    }})
    return models
