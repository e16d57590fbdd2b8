"""Benchmark: does a generated pattern follow the body it is asked for? (made-to-measure)

    python benchmarks/body_response.py [--bodies 8] [--seeds 3] [--model-dir service/models]

For lower-garment prompts, generates on sampled bodies (every measurement given) and reads the waist girth
the pattern makes: the summed length of its `lower_interface` edges (where GarmentCode's garments hang from
the waist). Prints, per prompt and overall, the slope and correlation of generated waist girth against the
body's waist: of the denoiser's own draws, and, where the installed denoiser is graded to the body
(`body_grading` in its manifest entry), of the patterns the service returns. Reference: the garment engine's
patterns follow with slope 1 for a waistband without ease; a generator that ignores the body has slope 0.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from service.conditions.body import sample_bodies  # noqa: E402
from service.inference.pipeline import GenerationFailed, GenerationRequest, PatternGenerator  # noqa: E402
from service.pattern.geometry import labelled_length  # noqa: E402

PROMPTS = [
    "a knee-length pencil skirt with a straight waistband",
    "long pants with a fitted waistband",
    "a circle skirt with a waistband",
    "a tiered skirt",
]
WAIST_LABEL = "lower_interface"


def waist_girth(spec) -> float:
    return labelled_length(spec, WAIST_LABEL)


def fit(x: list[float], y: list[float]) -> tuple[float, float]:
    x, y = np.asarray(x), np.asarray(y)
    if len(x) < 3 or np.std(y) == 0:
        return 0.0, 0.0
    slope = float(np.polyfit(x, y, 1)[0])
    return slope, float(np.corrcoef(x, y)[0, 1])


def response(generator: PatternGenerator, bodies: list[dict], seeds: int, grade: bool) -> tuple[int, float, float]:
    """(patterns, slope, r) over all prompts, printing each prompt's line."""
    all_x, all_y = [], []
    for prompt in PROMPTS:
        xs, ys = [], []
        for body in bodies:
            for seed in range(seeds):
                try:
                    spec = generator.generate(GenerationRequest(prompt=prompt, body=body, seed=seed, grade=grade))[0]
                except GenerationFailed:  # reported by the service as such; no pattern to measure
                    continue
                girth = waist_girth(spec)
                if girth > 0:  # a pattern without labelled waist edges says nothing here
                    xs.append(body["waist"])
                    ys.append(girth)
        slope, r = fit(xs, ys)
        print(f"  {prompt:55s} {len(ys):3d} patterns, generated waist {np.mean(ys) if ys else 0:.1f} cm, "
              f"slope {slope:+.2f}, r {r:+.2f}")
        all_x += xs
        all_y += ys
    return len(all_y), *fit(all_x, all_y)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--bodies", type=int, default=8)
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--model-dir", default=str(ROOT / "service" / "models"))
    args = parser.parse_args()
    generator = PatternGenerator(args.model_dir, threads=2)
    bodies = sample_bodies(args.bodies, seed=21)
    results = {}
    for grade in ([False, True] if generator.grades_bodies else [False]):
        print("graded to the body (the service's default):" if grade else "the denoiser's own draws (grade=false):")
        results[grade] = response(generator, bodies, args.seeds, grade)
    waists = f"{min(b['waist'] for b in bodies):.0f}-{max(b['waist'] for b in bodies):.0f} cm"
    line = "; ".join(f"{'graded' if grade else 'denoiser'} slope {slope:+.2f}, r {r:+.2f} ({n} patterns)"
                     for grade, (n, slope, r) in results.items())
    print(f"body response on {args.bodies} bodies (waist {waists}), cm of generated waist per cm of body waist: {line} "
          f"(engine reference: slope 1.00)")


if __name__ == "__main__":
    main()
