from pathlib import Path

import yaml
from fastapi.testclient import TestClient

from service.app import app

client = TestClient(app)


def test_livez():
    assert client.get("/livez").json() == {"status": "ok"}


def test_validate_reports_problems_with_where_and_what(skirt_document):
    assert client.post("/validate", json=skirt_document).json() == {"valid": True, "problems": []}
    skirt_document["pattern"]["panels"]["skirt_front"]["edges"] = skirt_document["pattern"]["panels"]["skirt_front"]["edges"][:2]
    report = client.post("/validate", json=skirt_document).json()
    assert not report["valid"] and any("at least 3 edges" in p["what"] for p in report["problems"])


def test_openapi_yaml_is_the_schema_the_app_generates():
    committed = yaml.safe_load((Path(__file__).resolve().parents[1] / "openapi.yaml").read_text())
    assert committed == app.openapi()
