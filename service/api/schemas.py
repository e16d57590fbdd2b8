"""The request and response bodies of the API, as pydantic models (they make the OpenAPI document)."""

from __future__ import annotations

from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, model_validator

from ..inference.pipeline import (
    DEFAULT_GUIDANCE,
    DEFAULT_STEPS,
    MAX_GUIDANCE,
    MAX_PROMPT_CHARS,
    MAX_SAMPLES,
    MAX_SEED,
    MAX_STEPS,
    MIN_GUIDANCE,
    MIN_STEPS,
    SKETCH_LED_SKETCH_GUIDANCE,
)
from ..pattern.spec import Specification
from .settings import MAX_BODY_BYTES


def body_measurements_model() -> type[BaseModel] | None:
    """`service.conditions.body.BodyMeasurementsIn` when installed (imported lazily: it is developed apart)."""
    try:
        from ..conditions.body import BodyMeasurementsIn
    except ImportError:
        return None
    return BodyMeasurementsIn


# Until service.conditions.body is installed, `body` is any JSON object of finite numbers (names and ranges unchecked).
BodyMeasurements = body_measurements_model() or dict[str, Annotated[float, Field(allow_inf_nan=False)]]


# ---------------------------------------------------------------- errors


class ProblemOut(BaseModel):
    """One thing wrong with a request: where (a dotted path into it) and what."""

    where: str
    what: str


class ErrorResponse(BaseModel):
    """Every 4xx and 5xx body: what went wrong, and for 422 the problems one by one."""

    detail: str
    problems: list[ProblemOut] | None = None


# ---------------------------------------------------------------- health and models


class Health(BaseModel):
    status: str


class ModelRef(BaseModel):
    """Which model produced a result."""

    name: str
    version: str


class Readiness(BaseModel):
    """Whether the service can serve: the models loaded, and why any other is not."""

    status: Literal["ready", "not ready"]
    models: list[ModelRef]
    unavailable: dict[str, str] = Field(description="model name -> why it is not loaded")


class ModelInfo(BaseModel):
    """A loaded model: what it is, the files it was loaded from and what it is conditioned on."""

    model_config = ConfigDict(extra="allow")

    name: str
    version: str
    sha256: dict[str, str] = Field(default_factory=dict, description="file role -> sha256 of the file")
    latent_shape: list[int] | None = Field(None, description="(tokens, dims) of the pattern latent")
    conditions: list[str] = Field(default_factory=list, description="inputs the model is conditioned on")

    @model_validator(mode="before")
    @classmethod
    def _files_as_sha256(cls, data: Any) -> Any:
        """The generator's describe() names the role -> sha256 map `files`."""
        if isinstance(data, dict) and "sha256" not in data and isinstance(data.get("files"), dict):
            data = {**{k: v for k, v in data.items() if k != "files"}, "sha256": data["files"]}
        return data


class ModelList(BaseModel):
    models: list[ModelInfo]


class ValidationReport(BaseModel):
    valid: bool
    problems: list[ProblemOut]


# ---------------------------------------------------------------- the auto-encoder


class EncodeResponse(BaseModel):
    """A pattern's latent codes: `shape[0]` tokens of `shape[1]` values, each on the FSQ grid in [-1, 1]."""

    latent: list[list[float]]
    shape: tuple[int, int]
    search_steps: int = Field(description="the steps of the code search asked for (0: the encoder's codes)")
    move_steps: int = Field(0, description="the moves of single code values asked for after the search")
    model: ModelRef


class DecodeRequest(BaseModel):
    """A latent of the auto-encoder's shape (`latent_shape` of GET /v1/models), finite values."""

    model_config = ConfigDict(extra="forbid")

    latent: list[list[float]] = Field(description="tokens x dims; values are rounded to the code grid and clipped to [-1, 1]")


# ---------------------------------------------------------------- generation


class GenerationOptions(BaseModel):
    """The inputs of /generate besides the sketches, in either request format."""

    model_config = ConfigDict(extra="forbid")

    prompt: str | None = Field(None, max_length=MAX_PROMPT_CHARS, description="what to make, in English")
    body: BodyMeasurements | None = Field(None, description="body measurements in cm (angles in degrees), any subset")
    seed: int | None = Field(None, ge=0, le=MAX_SEED, description="random seed; chosen and returned in X-Seed when absent")
    steps: int = Field(DEFAULT_STEPS, ge=MIN_STEPS, le=MAX_STEPS, description="diffusion sampling steps")
    guidance: float = Field(DEFAULT_GUIDANCE, ge=MIN_GUIDANCE, le=MAX_GUIDANCE, allow_inf_nan=False,
                            description="classifier-free guidance scale; with a sketch and no prompt, the guidance "
                                        f"toward the sketch is {SKETCH_LED_SKETCH_GUIDANCE:.3g} times this")
    num_samples: int = Field(1, ge=1, le=MAX_SAMPLES, description="patterns to generate")
    grade: bool = Field(True, description="re-size each pattern to `body` by grading, as a pattern maker grades a size, "
                                          "where the installed generator draws for the mean body; false: its own draw")


# A base64 image stays under the body limit; the decoded file is checked by service.conditions.images.
_BASE64_MAX_CHARS = MAX_BODY_BYTES


class GenerateJSONRequest(GenerationOptions):
    """/generate as application/json: the sketches base64-encoded (a `data:image/...;base64,` prefix is allowed)."""

    sketch: str | None = Field(None, max_length=_BASE64_MAX_CHARS, description="PNG or JPEG, front view, base64")
    sketch_back: str | None = Field(None, max_length=_BASE64_MAX_CHARS, description="PNG or JPEG, back view, base64")


class GenerateFormRequest(GenerationOptions):
    """/generate as multipart/form-data: the sketches as files, `body` as a JSON text."""

    sketch: bytes | None = Field(None, description="PNG or JPEG file, front view")
    sketch_back: bytes | None = Field(None, description="PNG or JPEG file, back view")
    body: str | None = Field(None, description='a JSON object of body measurements in cm, e.g. {"height": 170, "waist": 70}')


class GeneratedSamples(BaseModel):
    """More than one generated pattern (num_samples > 1), in sample order."""

    samples: list[Specification]
