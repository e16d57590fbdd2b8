"""Property-based tests of the whole API against the committed openapi.yaml (schemathesis, in-process over ASGI).

Schemathesis generates requests from the document, valid and invalid ones, and sends them to the app; every
response must be one the document declares, of the declared media type and schema, and none a server error.
A hook puts real PNG images in the sketch fields, so that /generate is also reached past image decoding,
and a stand-in generator answers for /generate: this run is about the HTTP contract, not the model.
"""

import base64
import dataclasses
from pathlib import Path

import pytest

schemathesis = pytest.importorskip("schemathesis")
from hypothesis import HealthCheck, settings  # noqa: E402  (schemathesis brings hypothesis)
from schemathesis.checks import not_a_server_error  # noqa: E402
from schemathesis.specs.openapi.checks import (  # noqa: E402
    content_type_conformance,
    response_schema_conformance,
    status_code_conformance,
)

from fastapi import Request  # noqa: E402

from api_support import StandInGenerator, png_bytes  # noqa: E402
from service.api.dependencies import get_models  # noqa: E402
from service.app import create_app  # noqa: E402

OPENAPI = Path(__file__).resolve().parents[1] / "openapi.yaml"
EXAMPLES_PER_OPERATION = 30  # bounded: the whole run stays well under a minute on two cores

STAND_IN = StandInGenerator()


async def models_with_a_stand_in_generator(request: Request):
    return dataclasses.replace(await get_models(request), generator=STAND_IN)


app = create_app()
app.dependency_overrides[get_models] = models_with_a_stand_in_generator

schema = schemathesis.openapi.from_path(OPENAPI)
schema.app = app
schema.config.generation.update(modes=["positive", "negative"], max_examples=EXAMPLES_PER_OPERATION, deterministic=True)

SKETCH = png_bytes((64, 48))


@schema.hook
def map_case(context, case):
    """Real PNG files (multipart) or base64 PNGs (JSON) where the document has sketch fields."""
    if case.operation.path == "/generate" and isinstance(case.body, dict):
        for name in ("sketch", "sketch_back"):
            if name in case.body and case.media_type == "multipart/form-data":
                case.body[name] = SKETCH
            elif name in case.body and case.media_type == "application/json":
                case.body[name] = base64.b64encode(SKETCH).decode()
    return case


@schema.parametrize()
@settings(deadline=None, suppress_health_check=list(HealthCheck), print_blob=True)
def test_no_request_gets_a_server_error_or_an_undeclared_response(case):
    case.call_and_validate(checks=[not_a_server_error, status_code_conformance, content_type_conformance,
                                   response_schema_conformance])
