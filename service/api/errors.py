"""Errors of the API and the handlers that shape every one of them as an `ErrorResponse`.

Routes raise what went wrong (an invalid pattern, a busy service, a missing model); the status code and
the body are decided here, once. `error_responses` declares the same shapes in the OpenAPI document.
"""

from __future__ import annotations

import logging
from collections.abc import Iterable
from typing import Any

from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from fastapi.responses import JSONResponse
from starlette.exceptions import HTTPException as StarletteHTTPException

from ..conditions.images import ImageDecodeError
from ..inference.autoencoder import LatentShapeError
from ..inference.pipeline import GenerationInputError
from .schemas import ErrorResponse, ProblemOut
from .settings import MAX_BODY_BYTES

log = logging.getLogger("sewingldm.api")

BODY_TOO_LARGE = f"the request body is larger than {MAX_BODY_BYTES // (1024 * 1024)} MB"


class PatternInvalid(Exception):
    """A pattern that cannot be sewn (given, decoded or generated), with the problems validation found."""

    def __init__(self, detail: str, problems: Iterable[Any]):
        super().__init__(detail)
        self.detail = detail
        self.problems = [ProblemOut(where=p.where, what=p.what) for p in problems]


class InputInvalid(Exception):
    """A request input the models cannot take (a sketch that is not an image, no prompt and no sketch, ...)."""

    def __init__(self, where: str, what: str):
        super().__init__(f"{where}: {what}")
        self.problems = [ProblemOut(where=where, what=what)]


class ModelNotLoaded(Exception):
    """A model this request needs is not loaded (not installed, or it failed to load): 503."""


class ServiceBusy(Exception):
    """Every model slot is busy and the queue is full: 503 with Retry-After."""

    def __init__(self, retry_after_s: int):
        super().__init__("the service is busy: every model slot is in use and the queue is full; retry later")
        self.retry_after_s = retry_after_s


class RequestTimeout(Exception):
    """A request that did not finish within the request timeout: 504."""


def error_body(status_code: int, detail: str, problems: list[ProblemOut] | None = None,
               headers: dict[str, str] | None = None) -> JSONResponse:
    content = ErrorResponse(detail=detail, problems=problems).model_dump(exclude_none=True)
    return JSONResponse(content, status_code=status_code, headers=headers)


def _where(loc: tuple) -> str:
    """A dotted path into the request: the body's fields without a leading 'body', others as 'query.format'."""
    parts = [str(part) for part in loc]
    if parts and parts[0] == "body":
        parts = parts[1:]
    return ".".join(parts) or "body"


def validation_problems(errors: Iterable[dict]) -> list[ProblemOut]:
    problems = []
    for error in errors:
        loc, what = tuple(error.get("loc", ())), error.get("msg", "invalid")
        if error.get("type") == "json_invalid":  # loc is ("body", character position)
            what = f"not valid JSON at character {loc[-1]}: {error.get('ctx', {}).get('error', what)}"
            loc = ("body",)
        problems.append(ProblemOut(where=_where(loc), what=what))
    return problems


_DESCRIPTIONS = {
    401: "A missing or wrong X-API-Key (only when the service is started with API_KEY)",
    413: "The request body is larger than 10 MB",
    415: "The body is not multipart/form-data, application/json or application/x-www-form-urlencoded",
    422: "The request is invalid: each problem with where it is and what is wrong",
    503: "A model this request needs is not loaded, or the service is busy (then with Retry-After)",
    504: "The request did not finish within the request timeout",
}


def error_responses(*codes: int) -> dict[int | str, dict[str, Any]]:
    """OpenAPI declarations of the error responses a route can give."""
    responses: dict[int | str, dict[str, Any]] = {}
    for code in codes:
        responses[code] = {"model": ErrorResponse, "description": _DESCRIPTIONS[code]}
        if code == 503:
            responses[code]["headers"] = {
                "Retry-After": {"description": "seconds to wait, when the service is busy", "schema": {"type": "integer"}}
            }
    return responses


def install_error_handlers(app: FastAPI) -> None:
    """Shape every error as an `ErrorResponse`."""

    @app.exception_handler(RequestValidationError)
    async def request_invalid(request: Request, error: RequestValidationError) -> JSONResponse:
        return error_body(422, "the request is invalid", validation_problems(error.errors()))

    @app.exception_handler(PatternInvalid)
    async def pattern_invalid(request: Request, error: PatternInvalid) -> JSONResponse:
        return error_body(422, error.detail, error.problems)

    @app.exception_handler(InputInvalid)
    async def input_invalid(request: Request, error: InputInvalid) -> JSONResponse:
        return error_body(422, "the request is invalid", error.problems)

    @app.exception_handler(ImageDecodeError)
    async def image_invalid(request: Request, error: ImageDecodeError) -> JSONResponse:
        return error_body(422, "the request is invalid", [ProblemOut(where=error.field, what=error.message)])

    @app.exception_handler(GenerationInputError)
    async def generation_input_invalid(request: Request, error: GenerationInputError) -> JSONResponse:
        return error_body(422, "the generator cannot take this request", [ProblemOut(where=error.field, what=error.message)])

    from ..inference import pipeline

    failed = getattr(pipeline, "GenerationFailed", None)  # the generator found no valid pattern for this seed
    if failed is not None:
        @app.exception_handler(failed)
        async def generation_failed(request: Request, error: Exception) -> JSONResponse:
            return error_body(422, "no valid pattern was generated, so none is returned",
                              [ProblemOut(where="seed", what=str(error))])

    @app.exception_handler(LatentShapeError)
    async def latent_invalid(request: Request, error: LatentShapeError) -> JSONResponse:
        return error_body(422, "the request is invalid", [ProblemOut(where="latent", what=str(error))])

    @app.exception_handler(ModelNotLoaded)
    async def model_not_loaded(request: Request, error: ModelNotLoaded) -> JSONResponse:
        return error_body(503, str(error))

    @app.exception_handler(ServiceBusy)
    async def service_busy(request: Request, error: ServiceBusy) -> JSONResponse:
        return error_body(503, str(error), headers={"Retry-After": str(error.retry_after_s)})

    @app.exception_handler(RequestTimeout)
    async def request_timeout(request: Request, error: RequestTimeout) -> JSONResponse:
        return error_body(504, str(error))

    @app.exception_handler(StarletteHTTPException)
    async def http_error(request: Request, error: StarletteHTTPException) -> JSONResponse:
        if error.status_code == 400:  # a body that cannot be read at all (Starlette's and FastAPI's 400): one 422 for all
            return error_body(422, "the request is invalid", [ProblemOut(where="body", what=f"cannot be parsed: {error.detail}")])
        detail = BODY_TOO_LARGE if error.status_code == 413 else str(error.detail)  # Starlette's says "Content Too Large"
        return error_body(error.status_code, detail, headers=getattr(error, "headers", None))

    @app.exception_handler(Exception)
    async def unexpected(request: Request, error: Exception) -> JSONResponse:
        log.exception("unhandled error", extra={"fields": {"path": request.url.path}})
        return error_body(500, "internal error; the request id in X-Request-ID finds it in the logs")
