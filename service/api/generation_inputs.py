"""The inputs of POST /generate, read from either request format and checked before any model runs.

multipart/form-data: text fields and the sketches as files, `body` as a JSON text.
application/json:    the same fields, the sketches base64-encoded.
application/x-www-form-urlencoded: the text fields only (a prompt without sketches), as an HTML form sends them.
Both end as one `GenerationInputs`; every problem is a 422 that names the field.
"""

from __future__ import annotations

import base64
import binascii
import json
import secrets
from dataclasses import dataclass, field
from typing import Annotated, Any

from fastapi import Depends, Request
from fastapi.exceptions import HTTPException, RequestValidationError
from PIL import Image
from pydantic import BaseModel, ValidationError
from starlette.datastructures import UploadFile

from ..conditions.images import decode_upload
from ..inference.pipeline import DEFAULT_GUIDANCE, DEFAULT_STEPS, MAX_SEED
from .dependencies import AdmissionControl, Deadline
from .errors import InputInvalid
from .previews import PreviewOptions, preview_options
from .schemas import GenerateFormRequest, GenerateJSONRequest, GenerationOptions

IMAGE_FIELDS = ("sketch", "sketch_back")
FORM_MEDIA_TYPES = ("multipart/form-data", "application/x-www-form-urlencoded")  # the latter: text fields only
TEXT_FIELDS = tuple(name for name in GenerateFormRequest.model_fields if name not in IMAGE_FIELDS)
MAX_FORM_FIELD_BYTES = 64 * 1024  # a text field of the form (the prompt is at most 1,000 characters)

REQUEST_BODY = {  # the OpenAPI requestBody of /generate (its schemas are added to the components by openapi.py)
    "required": True,
    "content": {
        "multipart/form-data": {
            "schema": {"$ref": "#/components/schemas/GenerateFormRequest"},
            "encoding": {"sketch": {"contentType": "image/png, image/jpeg"},
                         "sketch_back": {"contentType": "image/png, image/jpeg"}},
        },
        "application/json": {"schema": {"$ref": "#/components/schemas/GenerateJSONRequest"}},
        "application/x-www-form-urlencoded": {"schema": {"$ref": "#/components/schemas/GenerateFormRequest"}},
    },
}


@dataclass
class GenerationInputs:
    """A checked /generate request: decoded sketches, measurements in cm, the seed chosen when not given."""

    prompt: str | None
    sketch_front: Image.Image | None
    sketch_back: Image.Image | None
    body: dict[str, float] = field(default_factory=dict)
    seed: int = 0
    steps: int = DEFAULT_STEPS
    guidance: float = DEFAULT_GUIDANCE
    num_samples: int = 1
    grade: bool = True


def _invalid(error: ValidationError) -> RequestValidationError:
    return RequestValidationError([{**e, "loc": ("body", *e["loc"])} for e in error.errors(include_url=False)])


def _validated(model: type[BaseModel], data: Any):
    try:
        return model.model_validate(data)
    except ValidationError as error:
        raise _invalid(error) from None


def _from_base64(value: str, where: str) -> bytes:
    text = "".join(value.split())  # line-wrapped base64 is fine
    if text.startswith("data:"):
        header, comma, text = text.partition(",")
        if not comma or not header.endswith(";base64"):
            raise InputInvalid(where, "a data URL must be base64-encoded: data:image/png;base64,...")
    try:
        return base64.b64decode(text, validate=True)
    except (binascii.Error, ValueError):
        raise InputInvalid(where, "not valid base64") from None


async def _read_json(request: Request) -> tuple[GenerationOptions, dict[str, bytes]]:
    try:
        data = json.loads(await request.body())
    except json.JSONDecodeError as error:
        raise RequestValidationError([{"type": "json_invalid", "loc": ("body", error.pos), "msg": "JSON decode error",
                                       "ctx": {"error": error.msg}}]) from None
    except (ValueError, RecursionError) as error:  # not UTF-8, an integer of thousands of digits, nesting too deep
        raise InputInvalid("body", f"cannot be parsed as JSON: {error}") from None
    parsed: GenerateJSONRequest = _validated(GenerateJSONRequest, data)
    images = {name: _from_base64(getattr(parsed, name), name) for name in IMAGE_FIELDS if getattr(parsed, name)}
    return parsed, images


async def _read_form(request: Request) -> tuple[GenerationOptions, dict[str, bytes]]:
    form = await request.form(max_files=len(IMAGE_FIELDS), max_fields=len(TEXT_FIELDS) + len(IMAGE_FIELDS), max_part_size=MAX_FORM_FIELD_BYTES)
    text: dict[str, Any] = {}
    images: dict[str, bytes] = {}
    for name, value in form.multi_items():
        if name in text or name in images:
            raise InputInvalid(name, "is given more than once")
        if name in IMAGE_FIELDS:
            if isinstance(value, str):
                if value:
                    raise InputInvalid(name, "must be a file upload (PNG or JPEG), not a text field")
                continue
            data = await value.read()
            if data or value.filename:  # a browser sends an empty, unnamed part for a file input left empty
                images[name] = data
        elif isinstance(value, UploadFile):
            raise InputInvalid(name, "must be a text field, not a file")
        elif value != "":  # an HTML form sends empty inputs as empty strings: absent
            text[name] = value
    if "body" in text:
        try:
            text["body"] = json.loads(text["body"])
        except (ValueError, RecursionError) as error:
            raise InputInvalid("body", f"must be a JSON object of measurements: {error}") from None
    return _validated(GenerationOptions, text), images


def _measurements(body: Any) -> dict[str, float]:
    if body is None:
        return {}
    values = body.model_dump(exclude_none=True) if isinstance(body, BaseModel) else dict(body)
    return {name: float(value) for name, value in values.items()}


def _decode_sketches(images: dict[str, bytes]) -> dict[str, Image.Image]:
    return {name: decode_upload(data, name) for name, data in images.items()}


async def generation_inputs(
    request: Request,
    preview: Annotated[PreviewOptions, Depends(preview_options)],
    admission: AdmissionControl,
    deadline: Deadline,
) -> GenerationInputs:
    media_type = request.headers.get("content-type", "").split(";")[0].strip().lower()
    if media_type in FORM_MEDIA_TYPES:
        options, images = await _read_form(request)
    elif media_type == "application/json" or media_type.endswith("+json"):
        options, images = await _read_json(request)
    else:
        raise HTTPException(415, f"send multipart/form-data or application/json, not {media_type or 'no content type'!r}")
    prompt = (options.prompt or "").strip() or None
    if prompt is None and "sketch" not in images:
        raise InputInvalid("prompt", "give a prompt, a front sketch (sketch), or both")
    if preview.format != "json" and options.num_samples > 1:
        raise InputInvalid("num_samples", f"a {preview.format} picture shows one pattern: ask for 1 sample, or format=json")
    sketches = await admission.run(deadline, _decode_sketches, images) if images else {}
    return GenerationInputs(
        prompt=prompt,
        sketch_front=sketches.get("sketch"),
        sketch_back=sketches.get("sketch_back"),
        body=_measurements(options.body),
        seed=options.seed if options.seed is not None else secrets.randbelow(MAX_SEED + 1),
        steps=options.steps,
        guidance=options.guidance,
        num_samples=options.num_samples,
        grade=options.grade,
    )
