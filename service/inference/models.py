"""The committed models: `service/models/manifest.json` and checked loading of the files it names."""

from __future__ import annotations

import hashlib
import json
import os
from pathlib import Path

MODEL_DIR = Path(__file__).resolve().parents[1] / "models"
MANIFEST = "manifest.json"


class ModelUnavailable(RuntimeError):
    """A model that is not installed, or whose files do not match the manifest."""


def sha256_of(path: str | Path) -> str:
    digest = hashlib.sha256()
    with open(path, "rb") as handle:
        for block in iter(lambda: handle.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def read_manifest(model_dir: str | Path = MODEL_DIR) -> dict:
    path = Path(model_dir) / MANIFEST
    if not path.exists():
        return {"models": {}}
    return json.loads(path.read_text(encoding="utf-8"))


def write_manifest(manifest: dict, model_dir: str | Path = MODEL_DIR) -> None:
    Path(model_dir, MANIFEST).write_text(json.dumps(manifest, indent=2, sort_keys=True) + "\n", encoding="utf-8")


def set_model_entry(name: str, entry: dict, model_dir: str | Path = MODEL_DIR) -> None:
    """Install (or replace) one model's entry in the manifest, keeping the others."""
    manifest = read_manifest(model_dir)
    manifest.setdefault("models", {})[name] = entry
    write_manifest(manifest, model_dir)


def model_entry(name: str, model_dir: str | Path = MODEL_DIR) -> dict:
    """The manifest entry of a model, with every file checked against its sha256."""
    entry = read_manifest(model_dir)["models"].get(name)
    if entry is None:
        raise ModelUnavailable(f"model {name!r} is not installed in {model_dir}")
    for role, item in entry["files"].items():
        path = Path(model_dir) / item["path"]
        if not path.exists():
            raise ModelUnavailable(f"model {name!r}: {role} file {path} is missing")
        if sha256_of(path) != item["sha256"]:
            raise ModelUnavailable(f"model {name!r}: {role} file {path} does not match its sha256 in the manifest")
    return entry


def session_options(threads: int | None = None):
    """onnxruntime options: never more intra-op threads than cores (ORT_THREADS overrides)."""
    import onnxruntime as ort

    options = ort.SessionOptions()
    cores = os.cpu_count() or 1
    options.intra_op_num_threads = max(1, min(int(os.environ.get("ORT_THREADS", threads or cores)), cores))
    options.inter_op_num_threads = 1
    options.graph_optimization_level = ort.GraphOptimizationLevel.ORT_ENABLE_ALL
    # Idle intra-op threads would spin on the shared cores between calls and slow every other request.
    options.add_session_config_entry("session.intra_op.allow_spinning", "0")
    return options
