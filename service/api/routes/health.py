"""Liveness, readiness and metrics: for orchestrators and monitoring, never behind the API key."""

from __future__ import annotations

from fastapi import APIRouter, Request
from fastapi.responses import JSONResponse, PlainTextResponse

from ..metrics import CONTENT_TYPE
from ..schemas import Health, Readiness

router = APIRouter(tags=["health"])


@router.get("/livez", response_model=Health)
async def livez() -> Health:
    """The process is up."""
    return Health(status="ok")


@router.get("/readyz", response_model=Readiness, responses={503: {"model": Readiness, "description": "The auto-encoder is not loaded"}})
async def readyz(request: Request):
    """Ready once the auto-encoder is loaded: the models loaded, and why any other is not."""
    models = getattr(request.app.state, "models", None)
    if models is None or not models.ready:
        unavailable = models.unavailable if models is not None else {"all": "the application's startup has not run"}
        body = Readiness(status="not ready", models=models.refs() if models else [], unavailable=unavailable)
        return JSONResponse(body.model_dump(), status_code=503)
    return Readiness(status="ready", models=models.refs(), unavailable=models.unavailable)


class PrometheusResponse(PlainTextResponse):
    media_type = CONTENT_TYPE


@router.get("/metrics", response_class=PrometheusResponse)
async def metrics(request: Request) -> PrometheusResponse:
    """Prometheus metrics of this worker process (each of WORKERS processes has its own)."""
    state = request.app.state
    admission = getattr(state, "admission", None)
    gauges = {
        "queue_length": ("Requests waiting for a model slot.", admission.waiting if admission else 0),
        "model_calls_running": ("Model calls holding a slot.", admission.running if admission else 0),
    }
    return PrometheusResponse(state.metrics.render(gauges))

