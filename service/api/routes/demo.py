"""GET /: a small self-contained demo page (no external scripts) that posts to /generate?format=svg."""

from __future__ import annotations

from importlib.resources import files

from fastapi import APIRouter
from fastapi.responses import HTMLResponse

router = APIRouter(tags=["demo"])

DEMO_PAGE = files("service.api").joinpath("demo.html").read_text(encoding="utf-8")


@router.get("/", response_class=HTMLResponse)
async def demo() -> HTMLResponse:
    """The demo page: prompt, sketch upload and body measurements in, the generated pattern's SVG (or the errors) out."""
    return HTMLResponse(DEMO_PAGE)
