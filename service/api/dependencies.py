"""Dependencies the routes share: settings, the loaded models, admission control, the deadline, the API key."""

from __future__ import annotations

import asyncio
import hmac
from typing import Annotated

from fastapi import Depends, Request, Security
from fastapi.exceptions import HTTPException
from fastapi.security import APIKeyHeader

from ..inference.autoencoder import PatternAutoEncoderRuntime
from .admission import Admission
from .errors import ModelNotLoaded
from .registry import LoadedModels
from .settings import Settings


# The dependencies are `async` although they never wait: FastAPI runs a plain `def` dependency in its thread
# pool, and a request of /encode had a dozen such hops (about 10 ms of its p50, benchmarks/service_bench.py).


async def get_settings(request: Request) -> Settings:
    return request.app.state.settings


async def get_models(request: Request) -> LoadedModels:
    models = getattr(request.app.state, "models", None)
    if models is None:
        raise ModelNotLoaded("models are not loaded: the application's startup (lifespan) has not run")
    return models


async def get_admission(request: Request) -> Admission:
    admission = getattr(request.app.state, "admission", None)
    if admission is None:
        raise ModelNotLoaded("the service is not started: the application's startup (lifespan) has not run")
    return admission


async def get_autoencoder(models: Annotated[LoadedModels, Depends(get_models)]) -> PatternAutoEncoderRuntime:
    if models.autoencoder is None:
        raise ModelNotLoaded(f"auto-encoder model not loaded: {models.unavailable.get('pattern-autoencoder', 'unknown reason')}")
    return models.autoencoder


async def request_deadline(settings: Annotated[Settings, Depends(get_settings)]) -> float:
    """When this request must be answered, in the event loop's clock (one value per request: dependencies are cached)."""
    return asyncio.get_running_loop().time() + settings.request_timeout_s


_api_key_header = APIKeyHeader(name="X-API-Key", auto_error=False,
                               description="needed only when the service is started with API_KEY set")


async def require_api_key(settings: Annotated[Settings, Depends(get_settings)],
                    key: Annotated[str | None, Security(_api_key_header)] = None) -> None:
    if settings.api_key is None:
        return
    if key is None or not hmac.compare_digest(key.encode(), settings.api_key.encode()):
        raise HTTPException(401, "a valid X-API-Key header is required", headers={"WWW-Authenticate": "ApiKey"})


Autoencoder = Annotated[PatternAutoEncoderRuntime, Depends(get_autoencoder)]
AdmissionControl = Annotated[Admission, Depends(get_admission)]
Deadline = Annotated[float, Depends(request_deadline)]
Models = Annotated[LoadedModels, Depends(get_models)]
