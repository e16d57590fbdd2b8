"""Benchmark: slot readers side by side on the same validation drawings.

    python benchmarks/slot_readers.py --sets runs/slots3_shared,runs/slots3_engine_a,... CKPT [CKPT ...]

Each reader set's validation designs (every drawing of each, front and back) are read by each checkpoint, as the
training's validation reads them (`slot_metrics`), and again with the back left blank (a request with a front drawing
alone). A run validates on its own data's split, so two readers trained on different sets are only comparable here.
Prints one line per checkpoint and reader set, and one over all of them.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np
import torch

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from model_export.reader.export import input_views, load_reader  # noqa: E402
from model_export.reader.train import every_variant, front_only, model_logits, reader_arrays, slot_metrics  # noqa: E402

SHOWN = ("set_exact", "count_right", "sure_empty_share", "sure_empty_precision", "sure_empty_all_right")


def validation_drawings(path: str) -> tuple[np.ndarray, np.ndarray]:
    """(drawings (M K, 2, 128, 128) uint8: front and back of every variant of the set's validation designs,
    filled slots (M K, 39) bool)."""
    sketches, _, slots, validation = reader_arrays((path,), views=2, with_slots=True)  # as the training reads them
    return every_variant(np.nonzero(validation)[0], sketches, slots)


def figures(logits: np.ndarray, slots: np.ndarray, front_logits: np.ndarray) -> str:
    metrics = slot_metrics(logits, slots)
    shown = ", ".join(f"{name} {100 * metrics[name]:.2f}%" for name in SHOWN)
    return f"{shown}, front only set_exact {100 * slot_metrics(front_logits, slots)['set_exact']:.2f}%"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sets", required=True, help="comma-separated reader sets (built with --back)")
    parser.add_argument("ckpts", nargs="+", help="slot reader checkpoints (runs/slot_reader*/ckpt.pt)")
    parser.add_argument("--threads", type=int, default=2)
    args = parser.parse_args()
    torch.set_num_threads(args.threads)
    sets = {path: validation_drawings(path) for path in args.sets.split(",")}
    for ckpt in args.ckpts:
        model, _ = load_reader(ckpt)
        if input_views(model) != 2:
            raise SystemExit(f"{ckpt}: a one-view reader; this compares two-view slot readers")
        read = {}
        for path, (drawings, slots) in sets.items():
            read[path] = (model_logits(model, drawings), slots, model_logits(model, front_only(drawings)))
            print(f"{ckpt} on {path} ({len(slots)} drawings): {figures(*read[path])}")
        joined = [np.concatenate(parts) for parts in zip(*read.values())]
        print(f"{ckpt} on all {len(joined[1])} drawings: {figures(*joined)}")


if __name__ == "__main__":
    main()
