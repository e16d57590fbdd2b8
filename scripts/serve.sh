#!/usr/bin/env bash
# Set up a virtual environment with the runtime only (no torch) and serve the API (`sewingldm serve`).
# HOST, PORT, WORKERS, MAX_CONCURRENCY, ORT_THREADS, QUEUE_SIZE, REQUEST_TIMEOUT_S, API_KEY, CORS_ORIGINS and
# LOG_LEVEL come from the environment (README.md, "Serving"); defaults: 127.0.0.1:8000, 1 worker.
set -euo pipefail
cd "$(dirname "$0")/.."
python3 -m venv .venv
.venv/bin/python -m pip install -q --upgrade pip
.venv/bin/python -m pip install -q -e .
exec .venv/bin/sewingldm serve
