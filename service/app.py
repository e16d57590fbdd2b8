"""The HTTP application: `uvicorn service.app:app` (or `sewingldm serve`, which sets workers and threads).

The app is assembled here; the parts live in `service.api`: request and response models (schemas), shared
dependencies, error handlers, admission control, metrics, logs and the routes. Models are loaded once per
worker at startup (the lifespan) into `app.state`; routes reach them through dependencies.

    request -> RequestContextMiddleware (request id, metrics, access log) -> route
            -> Admission (bounded slots and queue, deadline) -> model call in a thread -> JSON or picture
"""

from __future__ import annotations

import gc
from contextlib import asynccontextmanager

from fastapi import FastAPI
from fastapi.middleware.cors import CORSMiddleware

from .api.admission import Admission
from .api.errors import install_error_handlers
from .api.logs import configure_logging
from .api.metrics import Metrics
from .api.middleware import DeclaredBodySizeMiddleware, RequestContextMiddleware
from .api.openapi import include_body_schemas
from .api.registry import load_models
from .api.routes import demo, generate, health, models, patterns
from .api.schemas import GenerateFormRequest, GenerateJSONRequest
from .api.settings import MAX_BODY_BYTES, Settings

DESCRIPTION = """Sewing patterns (GarmentCode specification JSON) from text, sketches and body measurements.

Errors have one shape, `{"detail": ..., "problems": [{"where": ..., "what": ...}]}` (problems only where
there are some). When the service is started with `API_KEY`, the pattern, generation and model endpoints
need the header `X-API-Key`. Request bodies are limited to 10 MB."""

TAGS = [
    {"name": "generation", "description": "Patterns from a prompt, sketches and body measurements"},
    {"name": "patterns", "description": "Validation and the pattern auto-encoder (pattern <-> latent)"},
    {"name": "models", "description": "The loaded models"},
    {"name": "health", "description": "Liveness, readiness and Prometheus metrics"},
    {"name": "demo", "description": "A demo page"},
]


def create_app(settings: Settings | None = None) -> FastAPI:
    """The application of one worker process, configured by `settings` (default: from the environment)."""
    settings = settings or Settings.from_env()
    configure_logging(settings.log_level)

    @asynccontextmanager
    async def lifespan(app: FastAPI):
        app.state.models = load_models(settings)
        # What the models and imports allocated lives as long as the worker: out of the garbage collector's
        # scans, so that a full collection (tens of ms with them, now and then) does not land in a request.
        gc.collect()
        gc.freeze()
        app.state.admission = Admission(settings.max_concurrency, settings.queue_size, settings.retry_after_s)
        try:
            yield
        finally:
            app.state.admission.close()

    app = FastAPI(
        title="SewingLDM-serve",
        version="0.1.0",
        description=DESCRIPTION,
        openapi_tags=TAGS,
        lifespan=lifespan,
        separate_input_output_schemas=False,
    )
    app.state.settings = settings
    app.state.metrics = Metrics()
    install_error_handlers(app)
    for module in (generate, patterns, models, health, demo):
        # Limited per route, inside DeclaredBodySizeMiddleware, so that every 413 is the JSON ErrorResponse.
        app.include_router(module.router, max_body_size=MAX_BODY_BYTES)
    if settings.cors_origins:
        app.add_middleware(
            CORSMiddleware,
            allow_origins=list(settings.cors_origins),
            allow_methods=["GET", "POST"],
            allow_headers=["Content-Type", "X-API-Key", "X-Request-ID"],
            expose_headers=["X-Seed", "X-Request-ID", "Retry-After"],
        )
    app.add_middleware(DeclaredBodySizeMiddleware)
    app.add_middleware(RequestContextMiddleware, metrics=app.state.metrics)  # added last: outermost
    include_body_schemas(app, [GenerateFormRequest, GenerateJSONRequest])
    return app


app = create_app()
