"""Benchmark: the HTTP service as a client sees it, one server process started here (`sewingldm serve`).

    python benchmarks/service_bench.py [DATA_DIR] [--requests N] [--seconds S] [--env KEY=VALUE ...]

Prints a machine reference (a fixed CPU workload), the cold start (process start to the first 200 of /readyz),
per-endpoint latency p50 / p95 of sequential requests over one keep-alive connection, throughput and latency at
1, 4 and 16 concurrent clients for /encode and /decode (and /generate when its model is installed), and the
server's resident memory (RSS) after warm-up and after the load. Request bodies are serialized once beforehand,
as load generators such as wrk or k6 send them, so that the client's JSON encoder is not counted as the
service's time. The client runs on the same machine and shares its cores.
"""

from __future__ import annotations

import argparse
import asyncio
import json
import os
import socket
import statistics
import subprocess
import sys
import time
from pathlib import Path

import httpx
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from service.pattern.spec import specification_files  # noqa: E402

DEFAULT_DATA = ROOT.parent / "shared" / "data" / "garmentcodedata"
CONCURRENCY = (1, 4, 16)


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def rss_mb(pid: int) -> float:
    """Resident memory of a process and its children (uvicorn workers), from /proc (Linux)."""
    pids = [pid]
    children = Path(f"/proc/{pid}/task/{pid}/children")
    if children.exists():
        pids += [int(c) for c in children.read_text().split()]
    total_kb = 0
    for p in pids:
        for line in Path(f"/proc/{p}/status").read_text().splitlines():
            if line.startswith("VmRSS:"):
                total_kb += int(line.split()[1])
    return total_kb / 1024


def start_server(port: int, env: dict[str, str]) -> tuple[subprocess.Popen, float]:
    """The server process and its cold start in seconds (spawn -> /readyz 200)."""
    started = time.perf_counter()
    process = subprocess.Popen(
        [sys.executable, "-m", "service.cli", "serve"], cwd=ROOT,
        env={**os.environ, "HOST": "127.0.0.1", "PORT": str(port), **env},
        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
    )
    url = f"http://127.0.0.1:{port}/readyz"
    while True:
        if process.poll() is not None:
            raise SystemExit(f"the server exited with {process.returncode}")
        try:
            if httpx.get(url, timeout=1).status_code == 200:
                return process, time.perf_counter() - started
        except httpx.TransportError:
            pass
        time.sleep(0.01)


def percentiles(ms: list[float]) -> str:
    return f"p50 {statistics.median(ms):7.2f} ms   p95 {float(np.percentile(ms, 95)):7.2f} ms"


def machine_reference_ms() -> float:
    """Milliseconds of a fixed CPU workload (a Python loop and small numpy operations, like the service's
    pattern code), best of 5: this shared machine's speed drifts by half within an hour, and this figure
    says how fast it was while the benchmark ran."""
    rng = np.random.default_rng(0)
    a, b = rng.normal(size=(1443, 29)), rng.normal(size=(29, 29))
    best = float("inf")
    for _ in range(5):
        t0 = time.perf_counter()
        total = 0
        for i in range(200_000):
            total += i * i
        for _ in range(200):
            np.where(a > 0, a @ b, 0.0).sum(axis=0)
        best = min(best, time.perf_counter() - t0)
    return best * 1e3


def json_body(value) -> dict:
    """Request arguments with a JSON body serialized once, here, instead of on every request."""
    return {"content": json.dumps(value).encode(), "headers": {"content-type": "application/json"}}


def sequential(client: httpx.Client, requests: list[tuple[str, str, dict]], n: int) -> list[float]:
    times = []
    for i in range(n):
        method, path, kwargs = requests[i % len(requests)]
        t0 = time.perf_counter()
        response = client.request(method, path, **kwargs)
        times.append((time.perf_counter() - t0) * 1e3)
        assert response.status_code == 200, (path, response.status_code, response.text[:200])
    return times


async def concurrent(base_url: str, requests: list[tuple[str, str, dict]], clients: int, seconds: float):
    """(requests per second, latencies in ms, non-200 count) of `clients` clients sending back to back for `seconds`."""
    times: list[float] = []
    failures = 0
    limits = httpx.Limits(max_connections=clients, max_keepalive_connections=clients)
    async with httpx.AsyncClient(base_url=base_url, limits=limits, timeout=60) as client:
        stop = time.perf_counter() + seconds

        async def one_client(k: int) -> None:
            nonlocal failures
            i = k
            while time.perf_counter() < stop:
                method, path, kwargs = requests[i % len(requests)]
                i += clients
                t0 = time.perf_counter()
                response = await client.request(method, path, **kwargs)
                times.append((time.perf_counter() - t0) * 1e3)
                failures += response.status_code != 200

        started = time.perf_counter()
        await asyncio.gather(*(one_client(k) for k in range(clients)))
        elapsed = time.perf_counter() - started
    return len(times) / elapsed, times, failures


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("data", nargs="?", default=str(DEFAULT_DATA))
    parser.add_argument("--patterns", type=int, default=20, help="real patterns to send (those that decode validly)")
    parser.add_argument("--requests", type=int, default=300, help="sequential requests per endpoint")
    parser.add_argument("--seconds", type=float, default=5.0, help="duration of each concurrency level")
    parser.add_argument("--env", action="append", default=[], help="server environment, e.g. MAX_CONCURRENCY=2")
    args = parser.parse_args()
    env = dict(item.split("=", 1) for item in args.env)

    port = free_port()
    server, cold_start_s = start_server(port, env)
    base_url = f"http://127.0.0.1:{port}"
    try:
        with httpx.Client(base_url=base_url, timeout=60) as client:
            ready = client.get("/readyz").json()
            documents, latents = [], []
            for path in specification_files(Path(args.data))[: args.patterns * 3]:
                document = json.loads(path.read_text())
                encoded = client.post("/encode", json=document)
                if encoded.status_code != 200:
                    continue
                latent = encoded.json()["latent"]
                if client.post("/decode", json={"latent": latent}).status_code == 200:
                    documents.append(document)
                    latents.append(latent)
                if len(documents) == args.patterns:
                    break
            if not documents:
                raise SystemExit(f"no pattern under {args.data} encodes and decodes validly")
            rss_warm = rss_mb(server.pid)

            endpoints = {
                "GET /livez": [("GET", "/livez", {})],
                "GET /readyz": [("GET", "/readyz", {})],
                "POST /validate": [("POST", "/validate", json_body(d)) for d in documents],
                "POST /encode": [("POST", "/encode", json_body(d)) for d in documents],
                "POST /decode": [("POST", "/decode", json_body({"latent": z})) for z in latents],
                "POST /decode?format=svg": [("POST", "/decode?format=svg", json_body({"latent": z})) for z in latents],
                "POST /decode?format=png": [("POST", "/decode?format=png", json_body({"latent": z})) for z in latents],
            }
            generator = "pattern-generator" not in ready["unavailable"]
            if generator:
                endpoints["POST /generate"] = [("POST", "/generate", json_body({"prompt": "a knee-length A-line skirt", "seed": s}))
                                               for s in range(8)]
            print(f"server: {' '.join(args.env) or 'default settings'}; models {[m['name'] for m in ready['models']]}; "
                  f"{len(documents)} real patterns; {os.cpu_count()} cores shared by server and client")
            print(f"machine reference (fixed CPU workload, best of 5): {machine_reference_ms():.1f} ms")
            print(f"cold start (process start -> /readyz 200): {cold_start_s:.2f} s")
            print(f"RSS after warm-up: {rss_warm:.0f} MB")
            print(f"\nsequential, one connection, {args.requests} requests each:")
            for name, requests in endpoints.items():
                n = args.requests if "generate" not in name else min(args.requests, 20)
                sequential(client, requests, min(20, n))  # warm-up
                print(f"  {name:<24} {percentiles(sequential(client, requests, n))}")

        print(f"\nconcurrent clients, {args.seconds:.0f} s each:")
        loaded = ["POST /encode", "POST /decode"] + (["POST /generate"] if generator else [])
        for name in loaded:
            for clients in CONCURRENCY:
                rate, times, failures = asyncio.run(concurrent(base_url, endpoints[name], clients, args.seconds))
                extra = f"   {failures} not 200 (503 busy / 504)" if failures else ""
                print(f"  {name:<14} x{clients:<3} {rate:7.1f} req/s   {percentiles(times)}{extra}")
        print(f"\nRSS after the load: {rss_mb(server.pid):.0f} MB")
    finally:
        server.terminate()
        server.wait(timeout=20)


if __name__ == "__main__":
    main()
