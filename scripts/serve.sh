#!/usr/bin/env bash
# Set up a virtual environment with the runtime only (no torch) and serve the API.
# HOST, PORT, WORKERS (processes) come from the environment; defaults 127.0.0.1:8000, 1 worker.
set -euo pipefail
cd "$(dirname "$0")/.."
python3 -m venv .venv
.venv/bin/python -m pip install -q --upgrade pip
.venv/bin/python -m pip install -q -e .
exec .venv/bin/uvicorn service.app:app --host "${HOST:-127.0.0.1}" --port "${PORT:-8000}" --workers "${WORKERS:-1}"
