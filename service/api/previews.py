"""How a route returns patterns: specification JSON (the default) or a rendered picture of one pattern."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Annotated, Literal

from fastapi import Query
from fastapi.responses import Response

from ..pattern.render import render_png, render_svg
from ..pattern.spec import Specification, specification_json

Format = Literal["json", "svg", "png"]
View = Literal["flat", "front", "back"]

PATTERN_MEDIA_TYPES = {"json": "application/json", "svg": "image/svg+xml", "png": "image/png"}

PREVIEW_CONTENT = {
    "image/svg+xml": {"schema": {"type": "string"}},
    "image/png": {"schema": {"type": "string", "format": "binary"}},
}


@dataclass(frozen=True)
class PreviewOptions:
    format: Format
    view: View


async def preview_options(
    format: Annotated[Format, Query(description="json: the specification; svg or png: a picture of the pattern")] = "json",
    view: Annotated[View, Query(description="picture only: panels laid out flat, or placed on the body from the front or back")] = "flat",
) -> PreviewOptions:
    return PreviewOptions(format, view)


def render(spec: Specification, preview: PreviewOptions) -> bytes:
    """The picture of a pattern (CPU work: run it in a model slot)."""
    if preview.format == "svg":
        return render_svg(spec, preview.view).encode("utf-8")
    return render_png(spec, preview.view)


def pattern_response(content: bytes, preview: PreviewOptions, headers: dict[str, str] | None = None) -> Response:
    return Response(content, media_type=PATTERN_MEDIA_TYPES[preview.format], headers=headers)


def pattern_content(specs: list[Specification], preview: PreviewOptions) -> bytes:
    """One pattern's JSON or picture, or {"samples": [...]} for several (pictures are of one pattern only)."""
    if preview.format != "json":
        return render(specs[0], preview)
    if len(specs) == 1:
        return specification_json(specs[0])
    return b'{"samples":[' + b",".join(specification_json(spec) for spec in specs) + b"]}"
