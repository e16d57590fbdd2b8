"""Patterns and the auto-encoder: validate a pattern, encode it to its latent, decode a latent to a pattern."""

from __future__ import annotations

from typing import Annotated, Any

import numpy as np
from fastapi import APIRouter, Body, Depends, Query
from fastapi.responses import Response

from ...inference.autoencoder import LatentShapeError, PatternAutoEncoderRuntime
from ...inference.code_search import MAX_MOVE_STEPS, MAX_SEARCH_STEPS
from ...inference.models import ModelUnavailable
from ...pattern.panel_slots import PanelNameError
from ...pattern.representation import RepresentationError
from ...pattern.spec import Specification
from ...pattern.validation import Problem, validate_document, validate_specification
from ..dependencies import AdmissionControl, Autoencoder, Deadline, require_api_key
from ..errors import ModelNotLoaded, PatternInvalid, error_responses
from ..previews import PREVIEW_CONTENT, PreviewOptions, pattern_content, pattern_response, preview_options
from ..schemas import DecodeRequest, EncodeResponse, ModelRef, ProblemOut, ValidationReport

router = APIRouter(tags=["patterns"], dependencies=[Depends(require_api_key)])

SPECIFICATION_BODY = Body(description="A GarmentCode specification: what a *_specification.json file holds")


@router.post("/validate", response_model=ValidationReport, responses=error_responses(401, 413, 422, 503, 504))
async def validate(specification: Annotated[dict[str, Any], SPECIFICATION_BODY],
                   admission: AdmissionControl, deadline: Deadline) -> ValidationReport:
    """Check a pattern: every problem with where it is and what is wrong."""
    _, problems = await admission.run(deadline, validate_document, specification)
    return ValidationReport(valid=not problems, problems=[ProblemOut(where=p.where, what=p.what) for p in problems])


SEARCH_STEPS_QUERY = Query(
    ge=0, le=MAX_SEARCH_STEPS,
    description="Steps of the code search that improves the encoder's codes against the decoder, about 4 ms each on "
                "2 cores; the searched codes are returned only where they decode closer to the pattern. 0: the "
                "encoder's codes alone, within a few ms. On the validation split (auto-encoder 1.6.1), 50 steps bring "
                "Panel L2 from 1.20 to 0.76 cm.")
MOVE_STEPS_QUERY = Query(
    ge=0, le=MAX_MOVE_STEPS,
    description="Moves of one code value by one level after the search, tried in the order the decoder's gradient "
                "ranks them and kept where they lower its loss, about 4 ms each; returned only where they decode "
                "closer. On the validation split, 50 steps and 100 moves: Panel L2 0.69 cm; 200 steps and 400 moves: "
                "0.59 cm.")


@router.post("/encode", response_model=EncodeResponse, responses=error_responses(401, 413, 422, 503, 504))
async def encode(specification: Annotated[Specification, SPECIFICATION_BODY], autoencoder: Autoencoder,
                 admission: AdmissionControl, deadline: Deadline,
                 search_steps: Annotated[int, SEARCH_STEPS_QUERY] = 0,
                 move_steps: Annotated[int, MOVE_STEPS_QUERY] = 0) -> Response:
    """A valid pattern -> its latent codes under the auto-encoder (an invalid one: 422 with its problems)."""
    latent = await admission.run(deadline, encode_specification, autoencoder, specification, search_steps,
                                 move_steps)  # (T, d)
    response = EncodeResponse(latent=latent.tolist(), shape=latent.shape, search_steps=search_steps,
                              move_steps=move_steps, model=ModelRef(name=autoencoder.name, version=autoencoder.version))
    # Serialized here, once: returned as a model, FastAPI would validate its 1,872 floats again first.
    return Response(response.model_dump_json(), media_type="application/json")


@router.post(
    "/decode",
    response_model=Specification,
    responses={200: {"description": "The decoded pattern: specification JSON, or its picture (format=svg|png)",
                     "content": PREVIEW_CONTENT},
               **error_responses(401, 413, 422, 503, 504)},
)
async def decode(body: DecodeRequest, preview: Annotated[PreviewOptions, Depends(preview_options)],
                 autoencoder: Autoencoder, admission: AdmissionControl, deadline: Deadline) -> Response:
    """A latent -> a repaired, valid pattern in one piece; one still invalid after repair is never returned (422, its problems)."""
    content = await admission.run(deadline, decode_latent, autoencoder, body.latent, preview)
    return pattern_response(content, preview)


def encode_specification(autoencoder: PatternAutoEncoderRuntime, spec: Specification, search_steps: int = 0,
                         move_steps: int = 0) -> np.ndarray:
    try:
        autoencoder.check_search(search_steps, move_steps=move_steps)  # the query's bounds keep them at 0 or more
    except ModelUnavailable as error:
        raise ModelNotLoaded(f"{error} (search_steps=0 and move_steps=0 encode without it)") from None
    problems = validate_specification(spec)
    if problems:
        raise PatternInvalid("the pattern is invalid", problems)
    try:
        return autoencoder.encode_latent(spec, search_steps, move_steps)  # (T, d)
    except (RepresentationError, PanelNameError) as error:  # valid, but outside what the representation holds
        raise PatternInvalid("the pattern is valid but the auto-encoder cannot represent it",
                             [Problem("pattern.panels", str(error))]) from None


def decode_latent(autoencoder: PatternAutoEncoderRuntime, latent: list[list[float]], preview: PreviewOptions):
    tokens, dims = autoencoder.latent_shape
    lengths = sorted({len(row) for row in latent})
    if len(latent) != tokens or lengths != [dims]:
        raise LatentShapeError(f"latent must have shape [{tokens}, {dims}], not {len(latent)} rows of {lengths or [0]} values")
    decoded = autoencoder.decode_latent(latent)
    if not decoded.valid:
        raise PatternInvalid("the decoded pattern is not valid even after repair, so no pattern is returned",
                             decoded.problems)
    return pattern_content([decoded.specification], preview)
