"""Export of a trained sketch reader to ONNX (`service/models/sketch_reader.onnx`) with its manifest entry.

The parity check runs the same drawings through torch and onnxruntime: the logits must agree within 1e-4 and
give the same reading.
"""

from __future__ import annotations

import datetime
from pathlib import Path

import numpy as np
import torch

from model_export.reader.model import ReaderConfig, ReaderEnsemble, SketchReader
from service.conditions.sketch import SKETCH_SIZE
from service.inference.models import MODEL_DIR, sha256_of, set_model_entry
from service.inference.sketch_reader import HEAD_SIZES, READER_HEADS, SKETCH_READER, reading_from_logits

READER_FILE = "sketch_reader.onnx"


def load_reader(path: str | Path) -> tuple[SketchReader, dict]:
    ckpt = torch.load(path, map_location="cpu", weights_only=False)
    cfg = dict(ckpt["model_config"])
    cfg["channels"] = tuple(cfg["channels"])
    model = SketchReader(ReaderConfig(**cfg))
    model.load_state_dict(ckpt["model"])
    return model.eval(), ckpt


def export_onnx(model: torch.nn.Module, path: str | Path) -> None:
    example = torch.rand(2, 1, SKETCH_SIZE, SKETCH_SIZE)
    with torch.no_grad():
        torch.onnx.export(model, (example,), str(path), input_names=["sketch"], output_names=["logits"],
                          dynamic_axes={"sketch": {0: "batch"}, "logits": {0: "batch"}}, opset_version=17, dynamo=False)


def reader_parity(model: torch.nn.Module, path: str | Path, drawings: int = 16, seed: int = 0) -> tuple[float, bool]:
    """(max |torch - onnx| of the logits, whether every reading is the same) on random sparse drawings."""
    import onnxruntime as ort

    sketches = (np.random.default_rng(seed).random((drawings, 1, SKETCH_SIZE, SKETCH_SIZE)) > 0.93).astype(np.float32)
    with torch.no_grad():
        expected = model(torch.from_numpy(sketches)).numpy()
    got = ort.InferenceSession(str(path), providers=["CPUExecutionProvider"]).run(None, {"sketch": sketches})[0]
    same = all(reading_from_logits(a).attributes == reading_from_logits(b).attributes for a, b in zip(expected, got))
    return float(np.abs(expected - got).max()), same


def export_reader(ckpt_paths: list[str | Path], model_dir: str | Path = MODEL_DIR, version: str = "1.0.0", metrics: dict | None = None) -> dict:
    """One checkpoint, or several exported as one ensemble (`ReaderEnsemble`), with its manifest entry."""
    loaded = [load_reader(p) for p in ckpt_paths]
    model = loaded[0][0] if len(loaded) == 1 else ReaderEnsemble([m for m, _ in loaded]).eval()
    ckpt = loaded[0][1]
    path = Path(model_dir) / READER_FILE
    export_onnx(model, path)
    parity, same = reader_parity(model, path)
    if parity > 1e-4 or not same:
        raise RuntimeError(f"the ONNX reader disagrees with torch: max |d logits| {parity:.2e}, same readings {same}")
    entry = {
        "name": SKETCH_READER,
        "version": version,
        "exported": datetime.date.today().isoformat(),
        "files": {"reader": {"path": READER_FILE, "sha256": sha256_of(path)}},
        "conditions": ["sketch"],  # what it reads (/v1/models lists it)
        "heads": {head: [str(c) for c in classes] for head, classes in READER_HEADS.items()},
        "head_sizes": list(HEAD_SIZES),
        "model_config": ckpt["model_config"],
        "parameters": sum(p.numel() for p in model.parameters()),
        "members": len(loaded),
        "training": [{"step": c["step"], "minutes": round(c["elapsed"], 1), "seed": c["train_config"]["seed"],
                      "data_dirs": list(c["train_config"]["data_dirs"]), "batch_size": c["train_config"]["batch_size"],
                      "learning_rate": c["train_config"]["learning_rate"],
                      "validation": c["history"][-1] if c["history"] else {}} for _, c in loaded],
        "parity_max_abs": parity,
        "metrics": metrics or {},
    }
    set_model_entry(SKETCH_READER, entry, model_dir)
    return entry
