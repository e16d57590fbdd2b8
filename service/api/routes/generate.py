"""POST /generate: conditions -> the generation pipeline -> sewing patterns (JSON or a picture)."""

from __future__ import annotations

from typing import Annotated, Any

from fastapi import APIRouter, Depends
from fastapi.responses import Response

from ...inference.pipeline import GenerationRequest
from ...pattern.spec import Specification
from ...pattern.validation import Problem, validate_specification
from ..dependencies import AdmissionControl, Deadline, Models, require_api_key
from ..errors import ModelNotLoaded, PatternInvalid, error_responses
from ..generation_inputs import REQUEST_BODY, GenerationInputs, generation_inputs
from ..previews import PREVIEW_CONTENT, PreviewOptions, pattern_content, pattern_response, preview_options
from ..schemas import GeneratedSamples

router = APIRouter(tags=["generation"], dependencies=[Depends(require_api_key)])


@router.post(
    "/generate",
    response_model=Specification | GeneratedSamples,
    responses={200: {"description": "One pattern's specification JSON, {\"samples\": [...]} for several, "
                                    "or a picture of the pattern (format=svg|png)",
                     "content": PREVIEW_CONTENT,
                     "headers": {"X-Seed": {"description": "the seed used: the same seed and inputs give the same bytes",
                                            "schema": {"type": "integer"}}}},
               **error_responses(401, 413, 415, 422, 503, 504)},
    openapi_extra={"requestBody": REQUEST_BODY},
)
async def generate(preview: Annotated[PreviewOptions, Depends(preview_options)],
                   inputs: Annotated[GenerationInputs, Depends(generation_inputs)],
                   models: Models, admission: AdmissionControl, deadline: Deadline) -> Response:
    """Sewing patterns from a prompt and/or a sketch (front, optionally back) and body measurements.

    Send multipart/form-data (sketches as files, `body` as JSON text) or application/json (sketches in
    base64). Every input is checked before the generator runs.

    The returned pattern is the garment asked for: the parts the prompt names or rules out ("sleeveless", "a hood",
    "banded cuffs", "a pencil skirt") are there or absent, a draw with another kind of waistband or skirt than it
    names ("a straight waistband", "a godet skirt") is redrawn, and the necklines and lengths it names (V, round,
    scoop, curved, wavy, square or trapezoid necklines; skirt, trouser, sleeve, shirt and waistband lengths) are drawn
    so, on the wearer's body. Without a prompt, the lengths are those the sketch reader reads off the drawing.
    """
    generator = models.require_generator()
    content = await admission.run(deadline, generate_content, generator, inputs, preview)
    return pattern_response(content, preview, headers={"X-Seed": str(inputs.seed)})


def _preprocessed_sketches(inputs: GenerationInputs):
    if inputs.sketch_front is None and inputs.sketch_back is None:
        return None, None
    try:
        from ...conditions.sketch import preprocess_sketch  # part of the generator, written in parallel
    except ImportError as error:
        raise ModelNotLoaded(f"generator model not installed: sketch preprocessing is missing ({error})") from None
    return tuple(preprocess_sketch(image) if image is not None else None for image in (inputs.sketch_front, inputs.sketch_back))


def generate_patterns(generator: Any, inputs: GenerationInputs) -> list[Specification]:
    """The pipeline's patterns, each validated: a broken pattern is never returned."""
    sketch_front, sketch_back = _preprocessed_sketches(inputs)
    request = GenerationRequest(prompt=inputs.prompt, sketch_front=sketch_front, sketch_back=sketch_back, body=inputs.body,
                                seed=inputs.seed, steps=inputs.steps, guidance=inputs.guidance, num_samples=inputs.num_samples,
                                grade=inputs.grade)
    specs = generator.generate(request)
    prefix = (lambda i: f"samples.{i}.") if len(specs) > 1 else (lambda i: "")
    problems = [Problem(prefix(i) + p.where, p.what) for i, spec in enumerate(specs) for p in validate_specification(spec)]
    if problems:
        raise PatternInvalid("a generated pattern is not valid even after repair, so no pattern is returned", problems)
    return specs


def generate_content(generator: Any, inputs: GenerationInputs, preview: PreviewOptions):
    return pattern_content(generate_patterns(generator, inputs), preview)
