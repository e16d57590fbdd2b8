"""Benchmark and coverage report of the garment engine: speed, rejections, and what a sampled set holds beside
the real GarmentCodeData sample.

    python benchmarks/engine_coverage.py [--n 2000] [--seed 0] [--real ../shared/data/garmentcodedata]

Samples `--n` valid garments from random designs on sampled bodies (one process), timing the building by the
process's CPU time; then prints, for the sampled set and the real one, garment types, panels, edge types,
labels and stitches (markdown tables, for docs/engine.md).
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from model_export.data import read_design_values  # noqa: E402
from model_export.engine.sample import DEFAULT_SPACE, design_kind, sample_garments  # noqa: E402


def coverage(folder: Path) -> dict:
    kinds, panels, edge_types, labels, stitches, right_wrong, garments = Counter(), [], Counter(), Counter(), [], 0, 0
    for sample in sorted(p for p in folder.iterdir() if p.is_dir()):
        kind = design_kind(read_design_values(sample / f"{sample.name}_design_params.yaml"))
        spec = json.loads((sample / f"{sample.name}_specification.json").read_text())["pattern"]
        garments += 1
        parts = kind.split(" + ")
        uppers = [p for p in parts if p.endswith("Shirt")]
        bands = [p for p in parts if p.endswith("WB")]
        lowers = [p for p in parts if p not in uppers and p not in bands]
        for found, none in ((uppers, "no upper"), (bands, "no waistband"), (lowers, "no lower")):
            kinds[found[0] if found else none] += 1
        panels.append(len(spec["panels"]))
        for panel in spec["panels"].values():
            for edge in panel["edges"]:
                edge_types[edge.get("curvature", {}).get("type", "straight")] += 1
                if edge.get("label"):
                    labels[edge["label"]] += 1
        stitches.append(len(spec["stitches"]))
        right_wrong += sum(len(s) > 2 for s in spec["stitches"])
    total_edges = sum(edge_types.values())
    return {"garments": garments, "kinds": {k: v / garments for k, v in kinds.most_common()},
            "panels": (sum(panels) / garments, min(panels), max(panels)),
            "edge_types": {k: v / total_edges for k, v in edge_types.most_common()},
            "labels_per_garment": {k: v / garments for k, v in labels.most_common()},
            "stitches_per_garment": sum(stitches) / garments, "right_wrong": right_wrong}


def table(name: str, sampled: dict, real: dict, key: str) -> None:
    print(f"\n| {name} | sampled | real |\n|---|---|---|")
    for k in sorted(set(sampled[key]) | set(real[key]), key=lambda k: -real[key].get(k, 0)):
        print(f"| {k} | {sampled[key].get(k, 0):.1%} | {real[key].get(k, 0):.1%} |")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=2000)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--real", default=str(ROOT.parent / "shared" / "data" / "garmentcodedata"))
    parser.add_argument("--space", default=str(DEFAULT_SPACE))
    args = parser.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        cpu, wall = time.process_time(), time.perf_counter()
        report = sample_garments(args.n, args.seed, Path(tmp), Path(args.space))
        cpu, wall = time.process_time() - cpu, time.perf_counter() - wall
        print(report.summary())
        print(f"speed: {report.written / cpu:.1f} valid garments per CPU second, files included "
              f"({report.written / report.seconds:.1f} counting only pattern building; {wall:.0f} s wall); "
              f"100k garments: {100_000 / (report.written / cpu) / 3600:.2f} h on one core")
        sampled = coverage(Path(tmp))
    real = coverage(Path(args.real))
    print(f"\nsampled: {sampled['garments']} garments, panels {sampled['panels'][0]:.1f} (min {sampled['panels'][1]}, "
          f"max {sampled['panels'][2]}), stitches {sampled['stitches_per_garment']:.1f}, right_wrong stitches {sampled['right_wrong']}")
    print(f"real ({real['garments']} GarmentCodeData samples): panels {real['panels'][0]:.1f} (min {real['panels'][1]}, "
          f"max {real['panels'][2]}), stitches {real['stitches_per_garment']:.1f}, right_wrong stitches {real['right_wrong']}")
    table("upper / waistband / lower (share of garments)", sampled, real, "kinds")
    table("edge type", sampled, real, "edge_types")
    print("\n| label (per garment) | sampled | real |\n|---|---|---|")
    for k in sorted(set(sampled["labels_per_garment"]) | set(real["labels_per_garment"])):
        print(f"| {k} | {sampled['labels_per_garment'].get(k, 0):.2f} | {real['labels_per_garment'].get(k, 0):.2f} |")


if __name__ == "__main__":
    main()
