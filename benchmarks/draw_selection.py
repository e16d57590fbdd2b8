"""Benchmark: several first draws of each request, and which of them a rule would keep.

    python benchmarks/draw_selection.py [--data ../shared/data/garmentcodedata] [--start 30] [--stop 268]
        [--draws 8] [--keep 2,4,8] [--seed S] [--model-dir DIR]

For each validation sample [start:stop], the evaluation's text + sketch + body request (`sample_request`) is sampled
`--draws` times on its first attempt (the installed pipeline's slot holds and guidance; draw 0 is the pipeline's own
first draw, draw c > 0 starts from the noise stream (seed, 0, 0, c)). Each draw is decoded, graded to the body, and
scored against the ground truth. Then, over the first K draws of each request (each K of --keep), one is kept by:
- first: draw 0 (the pipeline's first draw before any redraw);
- misses: the fewest misses the pipeline counts (`draw_misses`);
- misses, then sketch: of those, the one whose clean drawings (`clean_drawings`, both views) are nearest the request's
  (the mean symmetric chamfer distance of their ink, in pixels of the 128 x 128 input);
- misses, then vote, then sketch: of the fewest misses, those whose panel set the most draws share, then the nearest;
- oracle: the best by the ground truth (`ReconstructionScores.rank`: counts before Panel L2), an upper bound.
Prints one line of Table-2 figures per rule and K. Measured, never served: K draws cost K times the sampler.
"""

from __future__ import annotations

import argparse
import sys
import time
from collections import Counter
from pathlib import Path

import numpy as np
from scipy.ndimage import distance_transform_edt
from tqdm import tqdm

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from model_export.data import find_samples, split_samples  # noqa: E402
from model_export.diffusion.evaluate import sample_request  # noqa: E402
from service.conditions.attributes import BodyLengths  # noqa: E402
from service.conditions.body import complete_measurements  # noqa: E402
from service.conditions.sketch import SKETCH_VIEWS, clean_drawings  # noqa: E402
from service.inference.models import MODEL_DIR  # noqa: E402
from service.inference.pipeline import DEFAULT_GUIDANCE, DEFAULT_STEPS, PatternGenerator, draw_misses, initial_noise  # noqa: E402
from service.pattern.metrics import ReconstructionScores  # noqa: E402
from service.pattern.panel_slots import occupied_slots  # noqa: E402

INK = 0.3  # a pixel is ink above this (the drawings are ink 1 on a 0 background)


def chamfer(drawn: np.ndarray, asked: np.ndarray) -> float:
    """The mean symmetric distance (px) between the ink of two drawings (128, 128): each ink pixel to the other's nearest."""
    a, b = drawn > INK, asked > INK
    if not a.any() or not b.any():
        return float("inf")
    return 0.5 * float(distance_transform_edt(~b)[a].mean() + distance_transform_edt(~a)[b].mean())


def draw_noise(seed: int, draws: int, shape: tuple[int, int]) -> np.ndarray:
    """x_T of each draw (draws, 39, S): the pipeline's first-attempt stream, then streams (seed, 0, 0, c)."""
    extra = [np.random.default_rng([seed, 0, 0, c]).standard_normal(shape).astype(np.float32) for c in range(1, draws)]
    return np.stack([initial_noise(seed, 0, 0, shape)] + extra)


def scored_draws(generator: PatternGenerator, sample, draws: int, seed: int) -> list[dict]:
    """Each first draw of one sample's request: its scores, misses, panel set and sketch distance; None where it is invalid."""
    request, _ = sample_request(sample, ("text", "sketch", "body"), seed, DEFAULT_STEPS, DEFAULT_GUIDANCE)
    truth = sample.load_pattern()
    prompt, stated = generator.resolve_prompt(request)
    body = complete_measurements(request.body)
    lengths = BodyLengths.from_measurements(body)
    sure = generator.sure_slots(request)
    latents = generator.sample_latents(generator.condition_feeds(request, prompt), request, [0] * draws, [0] * draws,
                                       request.guidance, None if sure is None else sure[0],
                                       noise=draw_noise(seed, draws, generator.denoiser.token_shape))
    kept = []
    for latent in latents:
        drawn = generator._valid_pattern(latent, body if request.body else None)
        if drawn is None:
            kept.append(None)
            continue
        spec, came_apart = drawn
        misses, _ = draw_misses(stated, spec, lengths, came_apart, None if sure is None else sure[1], named_parts=True,
                                makeable=True)
        scores = ReconstructionScores()
        scores.add(truth, spec, True)
        drawings = clean_drawings(spec, body)
        distance = np.mean([chamfer(drawings[view], getattr(request, f"sketch_{view}")) for view in SKETCH_VIEWS])
        kept.append(dict(scores=scores, distance=float(distance), panels=occupied_slots(spec.pattern.panels).tobytes(),
                         misses=misses))
    return kept


def by_vote(draws: list[dict]) -> dict:
    fewest = min(d["misses"] for d in draws)
    votes = Counter(d["panels"] for d in draws)
    return min(draws, key=lambda d: (d["misses"] > fewest, -votes[d["panels"]], d["distance"]))


RULES = {
    "first": lambda draws: draws[0],
    "misses": lambda draws: min(draws, key=lambda d: d["misses"]),
    "misses, then sketch": lambda draws: min(draws, key=lambda d: (d["misses"], d["distance"])),
    "misses, then vote, then sketch": by_vote,
    "oracle": lambda draws: max(draws, key=lambda d: d["scores"].rank()),
}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--data", default=str(ROOT.parent / "shared" / "data" / "garmentcodedata"))
    parser.add_argument("--start", type=int, default=30)
    parser.add_argument("--stop", type=int, default=268)
    parser.add_argument("--draws", type=int, default=8)
    parser.add_argument("--keep", default="2,4,8", help="the numbers of draws K the rules choose among")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--model-dir", default=str(MODEL_DIR))
    args = parser.parse_args()
    keeps = [int(k) for k in args.keep.split(",")]
    if args.draws < 1 or any(not 1 <= k <= args.draws for k in keeps):
        print(f"--keep takes numbers in 1..--draws ({args.draws}), not {args.keep}")
        return 2
    started = time.time()
    _, validation = split_samples(find_samples(args.data))
    generator = PatternGenerator(args.model_dir)
    per_sample = [scored_draws(generator, sample, args.draws, args.seed)
                  for sample in tqdm(validation[args.start:args.stop], desc="requests", unit="request", disable=not sys.stderr.isatty())]
    for keep in keeps:
        for name, rule in RULES.items():
            total = ReconstructionScores()
            for draws in per_sample:
                valid = [d for d in draws[:keep] if d is not None]
                if valid:
                    total.merge(rule(valid)["scores"])
            m = total.summary()
            print(f"{keep} draws, {name}: Panel Acc {100 * m['panel_acc']:.2f}%, Edge Acc {100 * m['edge_acc']:.2f}%, "
                  f"Panel L2 {m['panel_l2_cm']:.3f} cm (median {m['panel_l2_median_cm']:.3f}), Stitch Acc {100 * m['stitch_acc']:.2f}%")
    print(f"summary: {len(per_sample)} requests of validation [{args.start}:{args.stop}], {args.draws} draws each, "
          f"{sum(d is not None for draws in per_sample for d in draws)} valid, seed {args.seed}, {time.time() - started:.0f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
