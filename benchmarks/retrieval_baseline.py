"""Benchmark: what the nearest training design scores against each validation pattern, a yardstick for the generator.

    python benchmarks/retrieval_baseline.py [--data ../shared/data/garmentcodedata] [--start 30] [--stop 268] [--seed S]
        [--designs runs/engine_mean,runs/engine_mean21]

For each validation sample [start:stop] of --data, the evaluation's request is made (`sample_request`: its caption, the clean
drawings of both views, the body). The training designs are then searched, never the validation ones, and one is
scored as if it were the generated pattern (the Table-2 metrics of `ReconstructionScores`):
- prompt, random: a random training design that agrees with every attribute the prompt states (`asked_attributes`)
  — what a perfect sampler of p(pattern | prompt's attributes) would score on average;
- drawing: the training design whose drawings are nearest the request's (mean squared difference of the two views,
  each average-pooled to 32 x 32) — a reader of the drawing that can only recall;
- prompt + drawing: of the designs that agree with the prompt, the one whose drawings are nearest;
- oracle: of the designs with the pattern's own panels and edge counts, the one of least Panel L2 against it (picked
  by the ground truth: how near the training set comes at all, what a generator that only recalls could reach).
The designs searched are the training split of --data and of every --designs folder (the garment engine's, say).
The prompt's picks fall back to all designs where none agrees. These are yardsticks, never served: the product
returns patterns the generator draws.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np
from tqdm import tqdm

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from model_export.data import find_samples, split_samples  # noqa: E402
from model_export.dataset import sample_body, sample_design  # noqa: E402
from model_export.diffusion.evaluate import asked_attributes, sample_request  # noqa: E402
from service.conditions.attributes import attribute_agreement, design_attributes  # noqa: E402
from service.conditions.sketch import SKETCH_VIEWS, clean_drawings  # noqa: E402
from service.inference.pipeline import DEFAULT_GUIDANCE, DEFAULT_STEPS  # noqa: E402
from service.pattern.metrics import ReconstructionScores, format_table2  # noqa: E402

POOLED = 32  # drawings compared at 32 x 32: a stroke a pixel off still overlaps


def drawing_vector(drawings: dict[str, np.ndarray]) -> np.ndarray:
    """Both views (128, 128) -> one vector (2 * 32 * 32,): each view average-pooled 4 x 4."""
    views = [drawings[view].reshape(POOLED, 4, POOLED, 4).mean(axis=(1, 3)) for view in SKETCH_VIEWS]
    return np.concatenate([v.ravel() for v in views]).astype(np.float32)


def edge_layout(spec) -> frozenset:
    """A pattern's panels with their edge counts: the designs whose every panel Panel L2 scores."""
    return frozenset((name, len(panel.edges)) for name, panel in spec.pattern.panels.items())


def alone(truth, pattern) -> ReconstructionScores:
    """The Table-2 scores of one pattern against one ground truth."""
    scores = ReconstructionScores()
    scores.add(truth, pattern, True)
    return scores


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--data", default=str(ROOT.parent / "shared" / "data" / "garmentcodedata"))
    parser.add_argument("--start", type=int, default=30)
    parser.add_argument("--stop", type=int, default=268)
    parser.add_argument("--seed", type=int, default=0, help="the random pick among agreeing designs")
    parser.add_argument("--designs", default="", help="comma-separated GarmentCodeData-layout folders searched as well")
    args = parser.parse_args()
    started = time.time()
    train, validation = split_samples(find_samples(args.data))
    for folder in filter(None, args.designs.split(",")):
        train += split_samples(find_samples(folder))[0]
    queries = validation[args.start:args.stop]
    designs, vectors, patterns = [], [], []
    for sample in tqdm(train, desc="training designs", unit="design", disable=not sys.stderr.isatty()):
        try:
            spec = sample.load_pattern()
            vectors.append(drawing_vector(clean_drawings(spec, sample_body(sample))))
        except ValueError:
            continue
        designs.append(design_attributes(sample_design(sample)))
        patterns.append(spec)
    vectors = np.stack(vectors)  # (N, 2048)
    rng = np.random.default_rng(args.seed)
    scores = {name: ReconstructionScores() for name in ("prompt, random", "drawing", "prompt + drawing", "oracle")}
    no_agreeing, no_same_panels = 0, 0
    layouts = [edge_layout(spec) for spec in patterns]
    for sample in tqdm(queries, desc="validation patterns", unit="pattern", disable=not sys.stderr.isatty()):
        request, attributes = sample_request(sample, ("text", "sketch", "body"), 0, DEFAULT_STEPS, DEFAULT_GUIDANCE)
        truth = sample.load_pattern()
        asked = asked_attributes(request, attributes)
        agreeing = np.array([all(attribute_agreement(design, asked).values()) for design in designs])  # (N,)
        if not agreeing.any():
            no_agreeing += 1
            agreeing[:] = True
        distance = ((vectors - drawing_vector({"front": request.sketch_front, "back": request.sketch_back})) ** 2).mean(1)  # (N,)
        picks = {
            "prompt, random": int(rng.choice(np.flatnonzero(agreeing))),
            "drawing": int(np.argmin(distance)),
            "prompt + drawing": int(np.argmin(np.where(agreeing, distance, np.inf))),
        }
        truth_layout = edge_layout(truth)
        same = [k for k, layout in enumerate(layouts) if layout == truth_layout]
        if same:
            picks["oracle"] = min(same, key=lambda k: alone(truth, patterns[k]).summary()["panel_l2_cm"])
        else:
            no_same_panels += 1
        for name, pick in picks.items():
            scores[name].add(truth, patterns[pick], True, sample.sample_id)
    for name, score in scores.items():
        print(f"training design by {name} (validation [{args.start}:{args.stop}], {len(designs)} designs): "
              f"{format_table2(score.summary())}")
    print(f"summary: {len(queries)} patterns, {len(designs)} training designs, {no_agreeing} with no design agreeing with "
          f"the prompt, {no_same_panels} with none of their panels and edge counts (left out of the oracle), "
          f"{time.time() - started:.0f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
