"""Health, readiness, metrics, the model list, request ids, logs, CORS, the API key and the demo page."""

import io
import json
import logging
import re

import pytest

from api_support import serving
from conftest import installed_version
from service.api.logs import JsonFormatter


@pytest.fixture(scope="module")
def client():
    with serving() as client:
        yield client


def test_livez_answers_ok(client):
    assert client.get("/livez").json() == {"status": "ok"}


def test_readyz_lists_the_loaded_auto_encoder(client):
    response = client.get("/readyz")
    assert response.status_code == 200
    body = response.json()
    assert body["status"] == "ready"
    assert {"name": "pattern-autoencoder", "version": installed_version("pattern-autoencoder")} in body["models"]


def test_readyz_is_503_when_the_auto_encoder_is_not_installed(tmp_path):
    with serving(model_dir=tmp_path) as client:
        response = client.get("/readyz")
        assert response.status_code == 503
        assert response.json()["status"] == "not ready"
        assert "pattern-autoencoder" in response.json()["unavailable"]
        # the model routes say why, and health still answers
        encode = client.post("/encode", json={"pattern": {"panels": {}}})
        assert encode.status_code == 503 and "auto-encoder model not loaded" in encode.json()["detail"]
        assert client.get("/livez").status_code == 200


def test_models_lists_name_version_sha256_latent_shape_and_conditions(client):
    models = {m["name"]: m for m in client.get("/v1/models").json()["models"]}
    autoencoder = models["pattern-autoencoder"]
    assert autoencoder["version"] == installed_version("pattern-autoencoder")
    assert autoencoder["latent_shape"] == [312, 6]
    assert set(autoencoder["sha256"]) == {"encoder", "encoder_float", "decoder", "decoder_float", "decoder_gradient", "statistics"}
    assert all(re.fullmatch(r"[0-9a-f]{64}", digest) for digest in autoencoder["sha256"].values())
    assert autoencoder["conditions"] == []


def test_metrics_count_requests_by_endpoint_and_status_in_prometheus_format(client):
    client.get("/livez")
    client.post("/decode", json={"latent": [[0.0]]})
    response = client.get("/metrics")
    assert response.headers["content-type"].startswith("text/plain; version=0.0.4")
    text = response.text
    assert re.search(r'^sewingldm_http_requests_total\{endpoint="/livez",method="GET",status="200"\} [1-9]', text, re.M)
    assert re.search(r'^sewingldm_http_requests_total\{endpoint="/decode",method="POST",status="422"\} [1-9]', text, re.M)
    assert re.search(r'^sewingldm_http_request_duration_seconds_bucket\{endpoint="/decode",le="\+Inf"\} [1-9]', text, re.M)
    assert re.search(r"^sewingldm_http_requests_in_flight 1$", text, re.M)  # the scrape itself
    assert re.search(r"^sewingldm_queue_length 0$", text, re.M)
    for line in text.splitlines():  # every sample line is `name{labels} value`
        assert line.startswith("#") or re.fullmatch(r'[a-z_]+(\{[^}]*\})? [0-9.e+-]+', line), line


def test_a_request_id_is_echoed_or_made(client):
    assert client.get("/livez", headers={"X-Request-ID": "abc-123"}).headers["x-request-id"] == "abc-123"
    made = client.get("/livez").headers["x-request-id"]
    assert re.fullmatch(r"[0-9a-f]{32}", made)
    assert client.get("/livez", headers={"X-Request-ID": "bad id\twith spaces"}).headers["x-request-id"] != "bad id\twith spaces"


def test_each_request_is_logged_as_json_with_its_request_id(client):
    stream = io.StringIO()
    handler = logging.StreamHandler(stream)
    handler.setFormatter(JsonFormatter())
    logging.getLogger("sewingldm").addHandler(handler)
    try:
        client.get("/livez", headers={"X-Request-ID": "log-me-1"})
    finally:
        logging.getLogger("sewingldm").removeHandler(handler)
    entries = [json.loads(line) for line in stream.getvalue().splitlines()]
    entry = next(e for e in entries if e.get("request_id") == "log-me-1")
    assert entry["message"] == "request" and entry["status"] == 200 and entry["endpoint"] == "/livez"
    assert entry["level"] == "INFO" and "duration_ms" in entry and "time" in entry


def test_api_key_is_required_only_when_configured(skirt_document):
    with serving(api_key="s3cret") as client:
        assert client.post("/validate", json=skirt_document).status_code == 401
        assert client.post("/validate", json=skirt_document, headers={"X-API-Key": "wrong"}).status_code == 401
        assert client.post("/validate", json=skirt_document, headers={"X-API-Key": "s3cret"}).status_code == 200
        assert client.get("/v1/models").status_code == 401
        assert client.get("/livez").status_code == 200 and client.get("/readyz").status_code == 200
        assert client.get("/metrics").status_code == 200
        body = client.post("/encode", json=skirt_document).json()
        assert body == {"detail": "a valid X-API-Key header is required"}


def test_cors_allows_the_configured_origins_only():
    with serving(cors_origins=("https://shop.example",)) as client:
        allowed = client.options("/generate", headers={"Origin": "https://shop.example", "Access-Control-Request-Method": "POST"})
        assert allowed.headers["access-control-allow-origin"] == "https://shop.example"
        other = client.get("/livez", headers={"Origin": "https://elsewhere.example"})
        assert "access-control-allow-origin" not in other.headers


def test_demo_page_is_self_contained_and_posts_to_generate_svg(client):
    response = client.get("/")
    assert response.status_code == 200 and response.headers["content-type"].startswith("text/html")
    page = response.text
    assert "generate?" in page and '"svg"' in page
    assert not re.search(r"""(src|href)\s*=\s*["']?(https?:)?//""", page), "no external scripts or styles"
    for field in ('name="prompt"', 'name="sketch"', 'name="sketch_back"', 'id="measurements"'):
        assert field in page


def test_unknown_paths_and_methods_have_the_error_shape(client):
    assert client.get("/nowhere").json() == {"detail": "Not Found"}
    response = client.get("/encode")
    assert response.status_code == 405 and response.json() == {"detail": "Method Not Allowed"}
