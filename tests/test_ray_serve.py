"""The Ray Serve deployment (service/ray_serve.py) serves the same API; skipped where Ray is not installed."""

import json
import os
import socket
import time

import httpx
import pytest

pytest.importorskip("ray.serve", reason="the optional extra `ray` (ray[serve]) is not installed")

import ray  # noqa: E402
from ray import serve  # noqa: E402

from api_support import png_bytes  # noqa: E402
from conftest import installed_version, make_skirt_document, shared_specification_files  # noqa: E402


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="module")
def base_url():
    from service.ray_serve import build

    port = free_port()
    # Serve's proxy must answer a readiness check within 5 s, three times running, or Serve kills it: on two cores
    # that another job holds, it does not (session 11, while a training run held both). The local cluster's
    # processes inherit this environment.
    os.environ.setdefault("RAY_SERVE_PROXY_READY_CHECK_TIMEOUT_S", "30")
    ray.init(num_cpus=2, include_dashboard=False, _node_ip_address="127.0.0.1", log_to_driver=False,
             runtime_env={"env_vars": {"PYTHONWARNINGS": "ignore"}})
    try:
        serve.start(http_options={"host": "127.0.0.1", "port": port})
        serve.run(build({"replicas": "1", "cpus_per_replica": "1"}), route_prefix="/")
        url = f"http://127.0.0.1:{port}"
        deadline = time.monotonic() + 60
        while httpx.get(f"{url}/readyz").status_code != 200:
            assert time.monotonic() < deadline, "the replica did not become ready"
            time.sleep(0.5)
        yield url
    finally:
        serve.shutdown()
        ray.shutdown()


def test_the_deployment_serves_on_loopback(base_url):
    assert httpx.get(f"{base_url}/livez").json() == {"status": "ok"}
    ready = httpx.get(f"{base_url}/readyz").json()
    assert {"name": "pattern-autoencoder", "version": installed_version("pattern-autoencoder")} in ready["models"]
    if "pattern-generator" not in ready["unavailable"]:
        response = httpx.post(f"{base_url}/generate", data={"prompt": "a knee-length skirt", "seed": "1", "steps": "4"},
                              files={"sketch": ("s.png", png_bytes(), "image/png")}, timeout=120)
        assert response.status_code == 200 and response.headers["x-seed"] == "1"
    else:
        documents = [make_skirt_document()] + [json.loads(p.read_text()) for p in shared_specification_files()[:10]]
        for document in documents:  # the first pattern that the auto-encoder reconstructs validly
            encoded = httpx.post(f"{base_url}/encode", json=document, timeout=30)
            assert encoded.status_code == 200 and encoded.json()["shape"] == [312, 6]
            decoded = httpx.post(f"{base_url}/decode", json={"latent": encoded.json()["latent"]}, timeout=30)
            assert decoded.status_code in (200, 422) and "x-request-id" in decoded.headers
            if decoded.status_code == 200:
                report = httpx.post(f"{base_url}/validate", json=decoded.json(), timeout=30).json()
                assert report == {"valid": True, "problems": []}
                break
            assert decoded.json()["problems"]  # not valid after repair: said so, never returned
        else:
            pytest.fail("no pattern decoded validly through the deployment")
    metrics = httpx.get(f"{base_url}/metrics").text
    assert 'sewingldm_http_requests_total{endpoint="/readyz",method="GET",status="200"}' in metrics
    errors = httpx.post(f"{base_url}/decode", content=json.dumps({"latent": [[0.0]]}), headers={"content-type": "application/json"})
    assert errors.status_code == 422
