from pathlib import Path

import pytest
import yaml

from api_support import serving
from service.app import app


@pytest.fixture(scope="module")
def client():
    with serving() as client:
        yield client


def test_livez(client):
    assert client.get("/livez").json() == {"status": "ok"}


def test_validate_reports_problems_with_where_and_what(client, skirt_document):
    assert client.post("/validate", json=skirt_document).json() == {"valid": True, "problems": []}
    skirt_document["pattern"]["panels"]["skirt_front"]["edges"] = skirt_document["pattern"]["panels"]["skirt_front"]["edges"][:2]
    report = client.post("/validate", json=skirt_document).json()
    assert not report["valid"] and any("at least 3 edges" in p["what"] for p in report["problems"])


def test_openapi_yaml_is_the_schema_the_app_generates():
    committed = yaml.safe_load((Path(__file__).resolve().parents[1] / "openapi.yaml").read_text())
    assert committed == app.openapi()


def test_every_operation_declares_its_error_responses():
    document = app.openapi()
    for path, operations in document["paths"].items():
        for method, operation in operations.items():
            codes = set(operation["responses"])
            if method == "post":
                assert {"413", "422", "503", "504"} <= codes, f"{method} {path}: {sorted(codes)}"
            if operation.get("security"):
                assert "401" in codes, f"{method} {path}"
