"""Benchmark: does a generated pattern follow the body it is asked for? (made-to-measure)

    python benchmarks/body_response.py [--bodies 8] [--seeds 3] [--model-dir service/models]

For lower-garment prompts, generates on sampled bodies (every measurement given) and reads the waist girth
the pattern makes: the summed length of its `lower_interface` edges (where GarmentCode's garments hang from
the waist). Prints, per prompt and overall, the slope and correlation of generated waist girth against the
body's waist. Reference: the garment engine's patterns follow with slope 1 for a waistband without ease;
a generator that ignores the body has slope 0.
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
from service.pattern.curves import edge_length  # noqa: E402

PROMPTS = [
    "a knee-length pencil skirt with a straight waistband",
    "long pants with a fitted waistband",
    "a circle skirt with a waistband",
    "a tiered skirt",
]
WAIST_LABEL = "lower_interface"


def waist_girth(spec) -> float:
    total = 0.0
    for panel in spec.pattern.panels.values():
        v = np.asarray(panel.vertices, dtype=np.float64)
        for e in panel.edges:
            if e.label == WAIST_LABEL:
                c = e.curvature
                total += edge_length(v[e.endpoints[0]], v[e.endpoints[1]], c.type if c else "straight", c.params if c else None)
    return total


def fit(x: list[float], y: list[float]) -> tuple[float, float]:
    x, y = np.asarray(x), np.asarray(y)
    if len(x) < 3 or np.std(y) == 0:
        return 0.0, 0.0
    slope = float(np.polyfit(x, y, 1)[0])
    return slope, float(np.corrcoef(x, y)[0, 1])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--bodies", type=int, default=8)
    parser.add_argument("--seeds", type=int, default=3)
    parser.add_argument("--model-dir", default=str(ROOT / "service" / "models"))
    args = parser.parse_args()
    generator = PatternGenerator(args.model_dir, threads=2)
    bodies = sample_bodies(args.bodies, seed=21)
    all_x, all_y = [], []
    for prompt in PROMPTS:
        xs, ys = [], []
        for body in bodies:
            for seed in range(args.seeds):
                try:
                    spec = generator.generate(GenerationRequest(prompt=prompt, body=body, seed=seed))[0]
                except GenerationFailed:  # reported by the service as such; no pattern to measure
                    continue
                girth = waist_girth(spec)
                if girth > 0:  # a pattern without labelled waist edges says nothing here
                    xs.append(body["waist"])
                    ys.append(girth)
        slope, r = fit(xs, ys)
        print(f"{prompt:55s} {len(ys):3d} patterns, generated waist {np.mean(ys) if ys else 0:.1f} cm, "
              f"slope {slope:+.2f}, r {r:+.2f}")
        all_x += xs
        all_y += ys
    slope, r = fit(all_x, all_y)
    print(f"body response: {len(all_y)} patterns on {args.bodies} bodies (waist {min(b['waist'] for b in bodies):.0f}-"
          f"{max(b['waist'] for b in bodies):.0f} cm): slope {slope:+.2f} cm per cm of body waist, r {r:+.2f} "
          f"(engine reference: slope 1.00)")


if __name__ == "__main__":
    main()
