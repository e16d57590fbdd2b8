"""Benchmark: how close does grading come to a pattern made for the body? (made-to-measure without the model)

    python benchmarks/body_grading.py [--designs 40] [--bodies 3] [--seed 5] [--real DIR --limit N]

Draws designs from GarmentCode's design space and makes each with the garment engine on the mean body and on
sampled bodies. The mean-body pattern graded to a body (`service.pattern.grading`) is scored against the engine's
own pattern for that body with the Table-2 metrics (Panel L2, Transl L2: cm), beside the ungraded mean-body
pattern as the baseline. Also printed: the waist girth response (slope of the `lower_interface` length against
the body's waist; the engine's is 1), seam length differences, and how many graded patterns stay valid.
With `--real DIR`: also grades the first N real patterns under DIR (GarmentCodeData, all on the mean body) to
sampled bodies and counts those that stay valid. Needs the shared design space (`../shared/data/garmentcode/design_params/default.yaml`).
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np
from tqdm import tqdm

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from model_export.data import load_yaml  # noqa: E402
from model_export.engine.component import ImpossibleDesign, UnsupportedDesign  # noqa: E402
from model_export.engine.garment import build_pattern  # noqa: E402
from model_export.engine.sample import DEFAULT_SPACE, sample_design  # noqa: E402
from service.conditions.body import complete_measurements, sample_bodies  # noqa: E402
from service.pattern.geometry import labelled_length, seam_length_differences  # noqa: E402
from service.pattern.grading import grade_pattern  # noqa: E402
from service.pattern.metrics import ReconstructionScores  # noqa: E402
from service.pattern.spec import parse_specification  # noqa: E402
from service.pattern.validation import validate_specification  # noqa: E402


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--designs", type=int, default=40)
    parser.add_argument("--bodies", type=int, default=3, help="sampled bodies per design")
    parser.add_argument("--seed", type=int, default=5)
    parser.add_argument("--real", help="a GarmentCodeData folder: also grade its patterns to sampled bodies")
    parser.add_argument("--limit", type=int, default=500, help="with --real: how many of its patterns")
    args = parser.parse_args()
    space, rng = load_yaml(DEFAULT_SPACE), np.random.default_rng(args.seed)
    mean = complete_measurements({})
    bodies = iter(sample_bodies(args.designs * args.bodies * 4, seed=args.seed + 1))
    graded_scores, ungraded_scores = ReconstructionScores(), ReconstructionScores()
    waists, seams = {"body": [], "engine": [], "graded": [], "mean": []}, {"engine": [], "graded": [], "mean": []}
    invalid, pairs, seconds, designs = 0, 0, 0.0, 0
    with tqdm(total=args.designs, desc="designs") as progress:
        while designs < args.designs:
            design = sample_design(space, rng)
            try:
                source = parse_specification(build_pattern(design, mean))
            except (UnsupportedDesign, ImpossibleDesign):
                continue
            made = []
            for _ in range(args.bodies):
                body = complete_measurements(next(bodies))
                try:
                    made.append((body, parse_specification(build_pattern(design, body))))
                except (UnsupportedDesign, ImpossibleDesign):
                    continue
            if not made:
                continue
            designs += 1
            progress.update(1)
            for body, reference in made:
                if len(reference.pattern.panels) != len(source.pattern.panels):
                    continue  # the body changed the garment's structure (e.g. a length rule): not a grading case
                started = time.perf_counter()
                graded = grade_pattern(source, mean, body)
                seconds += time.perf_counter() - started
                valid = not validate_specification(graded)
                invalid += int(not valid)
                pairs += 1
                graded_scores.add(reference, graded, valid)
                ungraded_scores.add(reference, source, True)
                girth = labelled_length(reference, "lower_interface")
                if girth > 0:
                    waists["body"].append(body["waist"])
                    waists["engine"].append(girth)
                    waists["graded"].append(labelled_length(graded, "lower_interface"))
                    waists["mean"].append(labelled_length(source, "lower_interface"))
                for key, spec in (("engine", reference), ("graded", graded), ("mean", source)):
                    seams[key].append(seam_length_differences(spec).mean() if spec.pattern.stitches else 0.0)
    g, u = graded_scores.summary(), ungraded_scores.summary()
    print(f"{'':28s} {'mean-body pattern':>18s} {'graded':>10s}")
    for key, label in (("panel_l2_cm", "Panel L2 (cm)"), ("translation_l2_cm", "Transl L2 (cm)"),
                       ("edge_acc", "Edge Acc"), ("failure_rate", "failure rate")):
        print(f"{label:28s} {u[key]:18.3f} {g[key]:10.3f}")
    x = np.asarray(waists["body"])
    slope = {k: float(np.polyfit(x, np.asarray(waists[k]), 1)[0]) if len(x) > 2 else float("nan")
             for k in ("engine", "graded", "mean")}
    gap = np.abs(np.asarray(waists["graded"]) - np.asarray(waists["engine"])) if len(x) else np.zeros(1)
    print(f"waist girth vs body waist ({len(x)} bottoms): slope engine {slope['engine']:.2f}, graded {slope['graded']:.2f}, "
          f"ungraded {slope['mean']:.2f}; |graded - engine| mean {gap.mean():.2f} cm, max {gap.max():.2f} cm")
    print(f"seam length difference, mean over stitches (cm): engine {np.mean(seams['engine']):.3f}, "
          f"graded {np.mean(seams['graded']):.3f}, mean-body pattern {np.mean(seams['mean']):.3f}")
    print(f"body grading: {pairs} patterns from {designs} designs, Panel L2 {u['panel_l2_cm']:.2f} -> {g['panel_l2_cm']:.2f} cm, "
          f"Transl L2 {u['translation_l2_cm']:.2f} -> {g['translation_l2_cm']:.2f} cm, {invalid} invalid after grading, "
          f"{1000 * seconds / max(pairs, 1):.1f} ms per pattern")
    if args.real:
        grade_real(args.real, args.limit, args.seed + 2)


def grade_real(folder: str, limit: int, seed: int) -> None:
    """Grade real mean-body patterns to sampled bodies; print how many stay valid."""
    files = sorted(Path(folder).glob("*/*_specification.json"))[:limit]
    mean, bodies = complete_measurements({}), sample_bodies(len(files), seed=seed)
    invalid, waist_ratio = [], []
    for path, body in zip(tqdm(files, desc="real patterns"), bodies):
        spec = parse_specification(json.loads(path.read_text()))
        graded = grade_pattern(spec, mean, complete_measurements(body))
        if validate_specification(graded):
            invalid.append(path.parent.name)
        before = labelled_length(spec, "lower_interface")
        if before > 0:
            waist_ratio.append(labelled_length(graded, "lower_interface") / before / (body["waist"] / mean["waist"]))
    print(f"real patterns graded: {len(files)} to sampled bodies, {len(files) - len(invalid)} valid, {len(invalid)} invalid "
          f"{invalid[:5]}; waist girth ratio / body waist ratio: median {np.median(waist_ratio):.3f}, "
          f"5-95% {np.percentile(waist_ratio, 5):.3f}-{np.percentile(waist_ratio, 95):.3f} ({len(waist_ratio)} with a waist)")


if __name__ == "__main__":
    main()
