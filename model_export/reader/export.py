"""Export of a trained sketch reader to ONNX (`service/models/sketch_reader.onnx`) with its manifest entry.

The parity check runs the same drawings through torch and onnxruntime: the logits must agree within 1e-4 and
give the same reading.
"""

from __future__ import annotations

import datetime
from collections.abc import Callable
from pathlib import Path

import numpy as np
import torch

from model_export.reader.model import ReaderConfig, ReaderEnsemble, SketchReader
from service.conditions.sketch import SKETCH_SIZE
from service.inference.models import MODEL_DIR, sha256_of, set_model_entry
from service.inference.sketch_reader import (
    EMPTY_SLOT_BELOW, HEAD_SIZES, READER_HEADS, SKETCH_READER, SLOT_READER, filled_probabilities, reading_from_logits,
)

READER_FILE = "sketch_reader.onnx"
SLOT_READER_FILE = "slot_reader.onnx"


def load_reader(path: str | Path) -> tuple[SketchReader, dict]:
    ckpt = torch.load(path, map_location="cpu", weights_only=False)
    cfg = dict(ckpt["model_config"])
    cfg["channels"] = tuple(cfg["channels"])
    model = SketchReader(ReaderConfig(**cfg))
    model.load_state_dict(ckpt["model"])
    return model.eval(), ckpt


def input_views(model: torch.nn.Module) -> int:
    """How many views (input channels) a reader or an ensemble of readers reads."""
    return (model.readers[0] if isinstance(model, ReaderEnsemble) else model).cfg.views


def export_onnx(model: torch.nn.Module, path: str | Path) -> None:
    example = torch.rand(2, input_views(model), SKETCH_SIZE, SKETCH_SIZE)  # (B, V, 128, 128)
    with torch.no_grad():
        torch.onnx.export(model, (example,), str(path), input_names=["sketch"], output_names=["logits"],
                          dynamic_axes={"sketch": {0: "batch"}, "logits": {0: "batch"}}, opset_version=17, dynamo=False)


def _same_readings(expected: np.ndarray, got: np.ndarray) -> bool:
    return all(reading_from_logits(a).attributes == reading_from_logits(b).attributes for a, b in zip(expected, got))


def reader_parity(model: Callable[[torch.Tensor], torch.Tensor], path: str | Path, drawings: int = 16, seed: int = 0,
                  same: Callable[[np.ndarray, np.ndarray], bool] = _same_readings, views: int = 1) -> tuple[float, bool]:
    """(max |torch - onnx| of the logits, whether every reading is the same) on random sparse drawings of `views` views."""
    import onnxruntime as ort

    sketches = (np.random.default_rng(seed).random((drawings, views, SKETCH_SIZE, SKETCH_SIZE)) > 0.93).astype(np.float32)
    with torch.no_grad():
        expected = model(torch.from_numpy(sketches)).numpy()
    got = ort.InferenceSession(str(path), providers=["CPUExecutionProvider"]).run(None, {"sketch": sketches})[0]
    return float(np.abs(expected - got).max()), same(expected, got)


def merged_readers(first: "onnx.ModelProto", first_members: int, second: "onnx.ModelProto", second_members: int) -> "onnx.ModelProto":
    """Two exported ensembles (each file's output: its members' mean per-head log-probabilities) as one graph whose
    output is the mean over all their members: each file's output weighted by its number of members. A reader
    whose training checkpoints are gone keeps its members this way (both graphs side by side, one input)."""
    import onnx
    from onnx import TensorProto, helper

    parts = [onnx.compose.add_prefix(first, "a_"), onnx.compose.add_prefix(second, "b_")]
    total = first_members + second_members
    nodes = [helper.make_node("Identity", ["sketch"], [f"{prefix}sketch"]) for prefix in ("a_", "b_")]
    for part in parts:
        nodes += list(part.graph.node)
    weights = [helper.make_tensor(f"{prefix}weight", TensorProto.FLOAT, [], [members / total])
               for prefix, members in (("a_", first_members), ("b_", second_members))]
    nodes += [helper.make_node("Mul", ["a_logits", "a_weight"], ["a_weighted"]),
              helper.make_node("Mul", ["b_logits", "b_weight"], ["b_weighted"]),
              helper.make_node("Add", ["a_weighted", "b_weighted"], ["logits"])]
    graph = helper.make_graph(nodes, "sketch_reader", [second.graph.input[0]], [second.graph.output[0]],
                              initializer=[t for part in parts for t in part.graph.initializer] + weights)
    opset = max(o.version for m in (first, second) for o in m.opset_import if o.domain in ("", "ai.onnx"))
    merged = helper.make_model(graph, opset_imports=[helper.make_opsetid("", opset)], producer_name="sewingldm")
    merged.ir_version = max(first.ir_version, second.ir_version)
    onnx.checker.check_model(merged)
    return merged


def export_reader(ckpt_paths: list[str | Path], model_dir: str | Path = MODEL_DIR, version: str = "1.0.0", metrics: dict | None = None,
                  keep_installed: bool = False) -> dict:
    """One checkpoint, or several exported as one ensemble (`ReaderEnsemble`), with its manifest entry.

    keep_installed: the members of the reader already in `model_dir` join the new ones (`merged_readers`); the
    parity check then compares with torch's new members and onnxruntime's installed file, averaged alike."""
    import onnx
    import onnxruntime as ort

    from service.inference.models import read_manifest

    loaded = [load_reader(p) for p in ckpt_paths]
    # Merged with kept members, even one new reader is exported as an ensemble: its output is then log-probabilities.
    model = loaded[0][0] if len(loaded) == 1 and not keep_installed else ReaderEnsemble([m for m, _ in loaded]).eval()
    ckpt = loaded[0][1]
    path = Path(model_dir) / READER_FILE
    kept_entry, kept, kept_members = None, None, 0
    if keep_installed:
        kept_entry = read_manifest(model_dir)["models"].get(SKETCH_READER)
        if kept_entry is None or not path.exists():
            raise FileNotFoundError(f"keep_installed: no installed sketch reader in {model_dir}")
        if kept_entry["members"] < 2:  # a single reader's file holds raw logits, not log-probabilities
            raise ValueError("keep_installed: the installed reader must be an ensemble (two members or more)")
        if sha256_of(path) != kept_entry["files"]["reader"]["sha256"]:
            raise RuntimeError(f"keep_installed: {path} is not the file its manifest entry names")
        kept, kept_members = onnx.load(str(path)), kept_entry["members"]
        installed = ort.InferenceSession(str(path), providers=["CPUExecutionProvider"])
    export_onnx(model, path)
    members = kept_members + len(loaded)
    if kept is not None:
        onnx.save(merged_readers(kept, kept_members, onnx.load(str(path)), len(loaded)), str(path))

        def reference(x: torch.Tensor) -> torch.Tensor:  # what the merged file must compute
            old = torch.from_numpy(installed.run(None, {"sketch": x.numpy()})[0])
            return (kept_members * old + len(loaded) * model(x)) / members

        parity, same = reader_parity(reference, path)
    else:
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
        "parameters": sum(p.numel() for p in model.parameters()) + (kept_entry["parameters"] if kept_entry else 0),
        "members": members,
        "training": (kept_entry["training"] if kept_entry else []) + [
            {"step": c["step"], "minutes": round(c["elapsed"], 1), "seed": c["train_config"]["seed"],
             "data_dirs": list(c["train_config"]["data_dirs"]), "batch_size": c["train_config"]["batch_size"],
             "learning_rate": c["train_config"]["learning_rate"], "version": version,
             "validation": c["history"][-1] if c["history"] else {}} for _, c in loaded],
        "parity_max_abs": parity,
        "metrics": metrics or {},
    }
    set_model_entry(SKETCH_READER, entry, model_dir)
    return entry


def _same_empty_slots(expected: np.ndarray, got: np.ndarray) -> bool:
    return bool(np.array_equal(filled_probabilities(expected) < EMPTY_SLOT_BELOW, filled_probabilities(got) < EMPTY_SLOT_BELOW))


def export_slot_reader(ckpt_path: str | Path, model_dir: str | Path = MODEL_DIR, version: str = "1.0.0") -> dict:
    """The slot reader (a reader checkpoint trained with `labels: slots`) as ONNX, with its manifest entry. It reads
    panel slots, which no latent space names: the latent an empty slot is held at is the auto-encoder's
    (`sewingldm export empty-slot`)."""
    from service.pattern.panel_slots import NUM_SLOTS

    model, ckpt = load_reader(ckpt_path)
    if model.cfg.outputs != NUM_SLOTS or ckpt["train_config"].get("labels") != "slots":
        raise ValueError(f"{ckpt_path} is not a slot reader (trained with labels: slots)")
    path = Path(model_dir) / SLOT_READER_FILE
    export_onnx(model, path)
    parity, same = reader_parity(model, path, same=_same_empty_slots, views=input_views(model))
    if parity > 1e-4 or not same:
        raise RuntimeError(f"the ONNX slot reader disagrees with torch: max |d logits| {parity:.2e}, same empty slots {same}")
    last = ckpt["history"][-1] if ckpt["history"] else {}
    entry = {
        "name": SLOT_READER,
        "version": version,
        "exported": datetime.date.today().isoformat(),
        "files": {"reader": {"path": SLOT_READER_FILE, "sha256": sha256_of(path)}},
        "conditions": ["sketch"],
        "empty_below": EMPTY_SLOT_BELOW,
        "model_config": ckpt["model_config"],
        "parameters": sum(p.numel() for p in model.parameters()),
        "training": {"step": ckpt["step"], "minutes": round(ckpt["elapsed"], 1), "seed": ckpt["train_config"]["seed"],
                     "data_dirs": list(ckpt["train_config"]["data_dirs"]), "batch_size": ckpt["train_config"]["batch_size"],
                     "learning_rate": ckpt["train_config"]["learning_rate"], "validation": last},
        "parity_max_abs": parity,
    }
    set_model_entry(SLOT_READER, entry, model_dir)
    return entry
