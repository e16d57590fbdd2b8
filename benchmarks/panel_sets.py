"""Benchmark: what knowing a drawing's panel set is worth to the generator, and how much of it a slot reader gives.

    python benchmarks/panel_sets.py [--data ../shared/data/garmentcodedata] [--start 30] [--stop 268]
        [--conditions text,sketch,body] [--model-dir DIR] [--readings none,prompt,reader,prompt+reader,truth-empty,truth] [--seed S]

For the validation samples [start:stop], generates from each sample's own conditions through `PatternGenerator`
(as `sewingldm evaluate generate` does, one seed) with the slot reading replaced by:
- none: no slot reading (every slot is the denoiser's to fill or leave);
- prompt: the slots the prompt's words fix (`attribute_slots`), no slot reader;
- reader: the slot reader installed in --model-dir (`sketch-slot-reader`);
- prompt+reader: both, as the pipeline joins them (`PatternGenerator.sure_slots`);
- truth-empty: the ground truth's empty slots held empty (a perfect reading of what the drawing leaves out);
- truth: that, and a draw that leaves one of the ground truth's slots empty redrawn (a perfect reading).
The truth readings are upper bounds, never served. The empty slot's latent is the installed auto-encoder's, or where its
entry has none it is computed from 400 training patterns (`empty_slot_latent`). Prints one line of Table-2 figures
per reading.
"""

from __future__ import annotations

import argparse
import hashlib
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from model_export.data import find_samples, split_samples  # noqa: E402
from model_export.diffusion.evaluate import evaluate_generation, format_generation_metrics, sample_request  # noqa: E402
from service.inference.models import MODEL_DIR  # noqa: E402
from service.inference.pipeline import DEFAULT_GUIDANCE, DEFAULT_STEPS, PatternGenerator  # noqa: E402
from service.pattern.panel_slots import occupied_slots  # noqa: E402

READINGS = ("none", "prompt", "reader", "prompt+reader", "truth-empty", "truth")


class TruthReading:
    """The slot reader's interface answered from the ground truth: the drawn sample's own filled slots."""

    def __init__(self, samples, redraw_missing: bool):
        self.redraw_missing = redraw_missing
        self.filled_of = {}  # the sketch's bytes -> the sample's filled slots (39,)
        for sample in samples:
            request, _ = sample_request(sample, ("sketch",), 0, DEFAULT_STEPS, DEFAULT_GUIDANCE)  # the drawing the evaluation makes
            self.filled_of[self.key(request.sketch_front)] = occupied_slots(sample.load_pattern().pattern.panels)

    @staticmethod
    def key(sketch: np.ndarray) -> str:
        return hashlib.sha1(np.ascontiguousarray(sketch).tobytes()).hexdigest()

    def sure_slots(self, front: np.ndarray, back: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        filled = self.filled_of[self.key(front)]
        return ~filled, filled if self.redraw_missing else np.zeros_like(filled)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--data", default=str(ROOT.parent / "shared" / "data" / "garmentcodedata"))
    parser.add_argument("--start", type=int, default=30)
    parser.add_argument("--stop", type=int, default=268)
    parser.add_argument("--conditions", default="text,sketch,body")
    parser.add_argument("--model-dir", default=str(MODEL_DIR))
    parser.add_argument("--readings", default=",".join(READINGS))
    parser.add_argument("--seed", type=int, default=0, help="the sampling seed of every request (the evaluation's is 0)")
    args = parser.parse_args()
    readings = [r.strip() for r in args.readings.split(",") if r.strip()]
    unknown = [r for r in readings if r not in READINGS]
    conditions = tuple(c.strip() for c in args.conditions.split(",") if c.strip())
    if unknown or "sketch" not in conditions:
        print(f"--readings takes a subset of {','.join(READINGS)} (not {unknown}), and --conditions must hold sketch")
        return 2
    train, validation = split_samples(find_samples(args.data))
    samples = validation[args.start:args.stop]
    generator = PatternGenerator(args.model_dir)
    installed = generator.slot_reader
    if generator.empty_latent is None:
        from model_export.ae.export import empty_slot_latent

        generator.empty_latent, _ = empty_slot_latent(generator.autoencoder, train[:400])
    for reading in readings:
        if "reader" in reading and installed is None:
            print(f"{reading}: no slot reader is installed in {args.model_dir}")
            continue
        generator.prompt_slots = reading.startswith("prompt")
        if reading in ("none", "prompt"):
            generator.slot_reader = None
        elif "reader" in reading:
            generator.slot_reader = installed
        else:
            generator.slot_reader = TruthReading(samples, redraw_missing=reading == "truth")
        started = time.perf_counter()
        result = evaluate_generation(generator, samples, conditions, DEFAULT_STEPS, DEFAULT_GUIDANCE, diversity_seeds=1, seed=args.seed)
        print(f"{reading} ({','.join(conditions)}; validation [{args.start}:{args.stop}], seed {args.seed}, {time.perf_counter() - started:.0f} s): "
              + format_generation_metrics(result["metrics"], result["attributes"]))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
