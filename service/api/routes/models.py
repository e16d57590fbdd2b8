"""GET /v1/models: what this worker serves."""

from __future__ import annotations

from fastapi import APIRouter, Depends

from ..dependencies import Models, require_api_key
from ..errors import error_responses
from ..schemas import ModelList

router = APIRouter(tags=["models"], dependencies=[Depends(require_api_key)])


@router.get("/v1/models", response_model=ModelList, responses=error_responses(401, 503))
async def list_models(models: Models) -> ModelList:
    """The loaded models: name, version, sha256 of each file, latent shape and the conditions each takes."""
    return ModelList(models=models.describe())
