"""Benchmark: the geometric drape and the sketches drawn on it, per CPU second of one process.

    python benchmarks/drape_speed.py [DATA_DIR] [--limit N]

Prints garments per CPU second (this process's CPU time, so the per-core rate even on a busy machine) for the
drape alone (`drape_pattern`) and for a training drawing (drape, front and back, each drawn in a random style
and preprocessed to the model's 128 x 128 input), over the first N real samples. Target: >= 50 garments/s per
core for the drape.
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

from service.conditions.drape import BodyProxy, drape_pattern  # noqa: E402
from service.conditions.sketch import draped_views, draw_outlines, preprocess_sketch, random_style  # noqa: E402
from service.pattern.spec import load_specification, specification_files  # noqa: E402

DEFAULT_DATA = ROOT.parent / "shared" / "data" / "garmentcodedata"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("data", nargs="?", default=str(DEFAULT_DATA))
    parser.add_argument("--limit", type=int, default=500)
    args = parser.parse_args()
    specs = [load_specification(p) for p in specification_files(Path(args.data))[: args.limit]]
    if not specs:
        raise SystemExit(f"no *_specification.json under {args.data}")
    proxy = BodyProxy()
    start = time.process_time()
    panels = sum(len(drape_pattern(spec, proxy=proxy)) for spec in tqdm(specs, desc="drape", unit="garment"))
    drape_rate = len(specs) / (time.process_time() - start)
    rng = np.random.default_rng(0)
    start = time.process_time()
    for spec in tqdm(specs, desc="drape + 2 drawings", unit="garment"):
        views = draped_views(spec, proxy=proxy)
        for view in ("front", "back"):
            preprocess_sketch(draw_outlines(views[view], random_style(rng), rng))
    sketch_rate = len(specs) / (time.process_time() - start)
    print(f"{len(specs)} garments, {panels} panels: drape {drape_rate:.0f} garments per CPU s (target >= 50); "
          f"drape + front and back drawings {sketch_rate:.0f} garments per CPU s")


if __name__ == "__main__":
    main()
