"""Benchmark: how precisely the auto-encoder's decoder can give a pattern back, on the code grid and off it.

    python benchmarks/code_precision.py [--data ../shared/data/garmentcodedata] [--start 0] [--stop 60]
        [--model-dir DIR] [--search-steps 50] [--move-steps M] [--free-steps 300] [--rounding-steps 390]

For each validation pattern [start:stop], the Table-2 figures of five decodings:
- encoder: the encoder's codes (`encode_and_decode`, no search);
- search: the code search alone (`--search-steps`);
- search and moves: the search, then `code_search.descend_by_moves` (`--move-steps`, default 2 a search step, as
  `sewingldm evaluate ae` runs them; 0 skips it);
- off the grid: codes optimised freely in [-1, 1] against the decoder's loss (`code_search.CodeDescent`, Adam on the
  codes through the decoder's gradient graph, `--free-steps`), then decoded without rounding: the decoder's own
  precision, which the FSQ grid's codes can approach but, for the decoder's loss, not beat;
- rounded in stages: the search and `code_search.round_in_stages` (`--rounding-steps`; 0 skips it), the codes that
  decode closest kept (`encode_and_decode(spec, search_steps, rounding_steps)`, as `sewingldm reconstruct
  --rounding-steps` runs it).
Prints one line of figures per decoding. Measured; the rounding is `sewingldm reconstruct`'s option, never the default.
(Before session 36 the search row was `sewingldm evaluate ae`'s: 50 steps, no moves.)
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
from service.inference.autoencoder import PatternAutoEncoderRuntime  # noqa: E402
from service.inference.code_search import CodeDescent, move_steps_for  # noqa: E402
from service.inference.models import MODEL_DIR  # noqa: E402
from service.pattern import representation as rep  # noqa: E402
from service.pattern.metrics import ReconstructionScores, format_table2  # noqa: E402
from service.pattern.postprocess import decode_and_validate  # noqa: E402
from service.pattern.standardization import destandardize  # noqa: E402

DECODINGS = ("encoder", "search", "search and moves", "off the grid", "rounded in stages")  # in the order they are printed


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--data", default=str(ROOT.parent / "shared" / "data" / "garmentcodedata"))
    parser.add_argument("--start", type=int, default=0)
    parser.add_argument("--stop", type=int, default=60)
    parser.add_argument("--model-dir", default=str(MODEL_DIR))
    parser.add_argument("--search-steps", type=int, default=50)
    parser.add_argument("--move-steps", type=int, default=None)
    parser.add_argument("--free-steps", type=int, default=300)
    parser.add_argument("--rounding-steps", type=int, default=390)
    args = parser.parse_args()
    autoencoder = PatternAutoEncoderRuntime(args.model_dir)
    moves = move_steps_for(args.search_steps, args.move_steps)
    autoencoder.check_search(max(args.search_steps, 1), args.rounding_steps, moves)
    _, validation = split_samples(find_samples(args.data))
    scores = {name: ReconstructionScores() for name in DECODINGS}
    started = time.time()
    for sample in tqdm(validation[args.start:args.stop], desc="patterns", unit="pattern", disable=not sys.stderr.isatty()):
        spec = sample.load_pattern()
        features = rep.encode_pattern(spec, max_edges=autoencoder.max_edges).edge_features  # (R, 29)
        runs = [("encoder", 0, 0, 0), ("search", args.search_steps, 0, 0)]
        runs += [("search and moves", args.search_steps, 0, moves)] if moves else []
        runs += [("rounded in stages", args.search_steps, args.rounding_steps, 0)] if args.rounding_steps else []
        for name, search_steps, rounding_steps, move_steps in runs:
            _, decoded = autoencoder.encode_and_decode(spec, search_steps, rounding_steps, move_steps)
            scores[name].add(spec, decoded.specification, decoded.valid, sample.sample_id)
        free = CodeDescent(autoencoder.loss_gradient(features), autoencoder.encode_features(features[None])[0])
        free.steps(args.free_steps)
        unrounded = autoencoder.decoder.run(None, {"latent": free.codes.astype(np.float32)[None]})[0]  # (1, R, 29)
        decoded = decode_and_validate(destandardize(unrounded, autoencoder.stats)[0])
        scores["off the grid"].add(spec, decoded.specification, decoded.valid, sample.sample_id)
    patterns = args.stop - args.start
    for name, score in scores.items():
        if score.patterns:
            print(f"{name} ({args.model_dir}, validation [{args.start}:{args.stop}]): {format_table2(score.summary())}")
    print(f"summary: {patterns} patterns, {time.time() - started:.0f} s")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
