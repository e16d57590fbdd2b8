"""Benchmark: are generated garments one piece? (every GarmentCodeData garment is; `geometry.garment_pieces`)

    python benchmarks/garment_pieces.py [--data ../shared/data/garmentcodedata] [--limit 100] [--model-dir DIR]

For the first `--limit` validation samples, prompts their caption (as `evaluate generate --conditions text,body`)
and counts, of the denoiser's first draws (decoded and repaired, before the pipeline's checks): those that are not
valid; those whose loose panels decoding sewed back to the garment; those still decoded in more than one piece
(panels sewn to nothing, or groups sewn only among themselves: they would fall off the body in simulation), whose
smaller pieces decoding dropped, and how many panels those held. Then the same requests through
`PatternGenerator.generate`, as served: every pattern it returns must be one piece.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from model_export.data import find_samples, split_samples  # noqa: E402
from model_export.diffusion.evaluate import sample_request  # noqa: E402
from service.inference.models import MODEL_DIR  # noqa: E402
from service.inference.pipeline import DEFAULT_GUIDANCE, DEFAULT_STEPS, GenerationFailed, PatternGenerator  # noqa: E402
from service.pattern.geometry import garment_pieces  # noqa: E402


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--data", default=str(ROOT.parent / "shared" / "data" / "garmentcodedata"))
    parser.add_argument("--limit", type=int, default=100)
    parser.add_argument("--conditions", default="text,body")
    parser.add_argument("--model-dir", default=str(MODEL_DIR))
    args = parser.parse_args()
    _, validation = split_samples(find_samples(args.data))
    samples = validation[: args.limit]
    conditions = tuple(args.conditions.split(","))
    generator = PatternGenerator(args.model_dir, threads=2)
    invalid = apart = rejoined = 0
    loose_panels: list[int] = []
    served_apart = failed = 0
    start = time.perf_counter()
    for sample in samples:
        request, _ = sample_request(sample, conditions, seed=0, steps=DEFAULT_STEPS, guidance=DEFAULT_GUIDANCE)
        draw = generator.first_draws(request)[0]
        if not draw.valid:
            invalid += 1
        elif draw.apart:  # decoding made it one piece: these are the panels it dropped
            apart += 1
            loose_panels.append(len(draw.apart))
        elif draw.rejoined:  # decoding sewed its loose panels back
            rejoined += 1
        try:
            served = generator.generate(request)[0]
        except GenerationFailed:
            failed += 1
            continue
        served_apart += len(garment_pieces(served)) > 1
    n = len(samples)
    print(f"{generator.denoiser.entry['version']} ({args.conditions}), {n} validation prompts: first draws "
          f"{invalid} invalid, {rejoined} ({100 * rejoined / n:.0f}%) sewn back whole, {apart} ({100 * apart / n:.0f}%) still "
          f"in pieces ({np.mean(loose_panels) if loose_panels else 0:.1f} panels apart on average, dropped); served: "
          f"{served_apart} in pieces, {failed} failed; {time.perf_counter() - start:.0f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
