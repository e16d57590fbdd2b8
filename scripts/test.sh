#!/usr/bin/env bash
# Set up a virtual environment with the project and its test tools, then run the whole test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
python3 -m venv .venv
.venv/bin/python -m pip install -q --upgrade pip
.venv/bin/python -m pip install -q -e '.[dev]'
# pygarment's wheel lacks its own package files and declares dependencies that do not install; the
# `oracle` extra brings what it really needs and tests/pygarment_oracle.py registers the package name.
.venv/bin/python -m pip install -q --no-deps 'pygarment==2.0.2'
exec .venv/bin/python -m pytest -q "$@"
