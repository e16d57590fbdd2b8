"""Benchmark: the auto-encoder through onnxruntime, one pattern at a time (batch 1), as the service runs it.

    python benchmarks/autoencoder_speed.py [DATA_DIR] [--limit N] [--threads T] [--search-steps S] [--move-steps M]
        [--model-dir DIR]

Prints the median and p90 per pattern of: the encoder session alone, the decoder session alone, one step of the
code search (the decoder's gradient graph), and the whole path (specification -> tensor -> encoder -> codes ->
decoder -> repair -> validated JSON) with the encoder's codes and with S steps of the code search and M moves after it
(as `sewingldm reconstruct` runs by default: 400 steps, then 2 moves a step, at most 400; /encode takes neither
unless asked).
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from service.inference.autoencoder import PatternAutoEncoderRuntime  # noqa: E402
from service.inference.code_search import OFFLINE_SEARCH_STEPS, move_steps_for  # noqa: E402
from service.inference.models import MODEL_DIR  # noqa: E402
from service.pattern.representation import encode_pattern  # noqa: E402
from service.pattern.spec import load_specification, specification_files  # noqa: E402

DEFAULT_DATA = Path(__file__).resolve().parents[2] / "shared" / "data" / "garmentcodedata"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("data", nargs="?", default=str(DEFAULT_DATA))
    parser.add_argument("--limit", type=int, default=200)
    parser.add_argument("--threads", type=int, default=None)
    parser.add_argument("--search-steps", type=int, default=OFFLINE_SEARCH_STEPS)
    parser.add_argument("--move-steps", type=int, default=None, help="default: 2 a search step, at most 400")
    parser.add_argument("--model-dir", default=str(MODEL_DIR), help="a folder with manifest.json (a candidate's)")
    args = parser.parse_args()
    moves = move_steps_for(args.search_steps, args.move_steps)
    runtime = PatternAutoEncoderRuntime(args.model_dir, threads=args.threads)
    specs = [load_specification(p) for p in specification_files(Path(args.data))[: args.limit]]
    encoder_ms, decoder_ms, step_ms, whole_ms, searched_ms = [], [], [], [], []
    for spec in specs:
        features = encode_pattern(spec).edge_features[None]
        t0 = time.perf_counter()
        bounded = runtime.encode_features(features)
        t1 = time.perf_counter()
        runtime.decode_outputs(runtime.quantize(bounded))
        t2 = time.perf_counter()
        runtime.search_codes(features[0], bounded[0], 0)  # one gradient call: the search's step
        t3 = time.perf_counter()
        runtime.reconstruct(spec)
        t4 = time.perf_counter()
        runtime.reconstruct(spec, args.search_steps, 0, moves)
        t5 = time.perf_counter()
        encoder_ms.append((t1 - t0) * 1e3)
        decoder_ms.append((t2 - t1) * 1e3)
        step_ms.append((t3 - t2) * 1e3)
        whole_ms.append((t4 - t3) * 1e3)
        searched_ms.append((t5 - t4) * 1e3)

    def p90(values):
        return float(np.percentile(values, 90))

    searched = f"reconstruct, {args.search_steps} steps, {moves} moves"
    for name, values in (("encoder", encoder_ms), ("decoder", decoder_ms), ("search step", step_ms),
                         ("reconstruct, encoder's codes", whole_ms), (searched, searched_ms)):
        print(f"{name:>32}: median {statistics.median(values):.2f} ms, p90 {p90(values):.2f} ms")
    print(f"summary: {len(specs)} patterns, encoder median {statistics.median(encoder_ms):.2f} ms, decoder median "
          f"{statistics.median(decoder_ms):.2f} ms (targets <= 10 ms each), search step {statistics.median(step_ms):.2f} ms, "
          f"whole reconstruction {statistics.median(whole_ms):.2f} ms, with {args.search_steps} search steps and {moves} moves "
          f"{statistics.median(searched_ms):.0f} ms")


if __name__ == "__main__":
    main()
