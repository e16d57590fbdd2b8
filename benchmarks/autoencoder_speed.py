"""Benchmark: the auto-encoder through onnxruntime, one pattern at a time (batch 1), as the service runs it.

    python benchmarks/autoencoder_speed.py [DATA_DIR] [--limit N] [--threads T]

Prints the median and p90 per pattern of: the encoder session alone, the decoder session alone, and the
whole path (specification -> tensor -> encoder -> codes -> decoder -> repair -> validated JSON).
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
from service.pattern.representation import encode_pattern  # noqa: E402
from service.pattern.spec import load_specification, specification_files  # noqa: E402

DEFAULT_DATA = Path(__file__).resolve().parents[2] / "shared" / "data" / "garmentcodedata"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("data", nargs="?", default=str(DEFAULT_DATA))
    parser.add_argument("--limit", type=int, default=200)
    parser.add_argument("--threads", type=int, default=None)
    args = parser.parse_args()
    runtime = PatternAutoEncoderRuntime(threads=args.threads)
    specs = [load_specification(p) for p in specification_files(Path(args.data))[: args.limit]]
    encoder_ms, decoder_ms, whole_ms = [], [], []
    for spec in specs:
        features = encode_pattern(spec).edge_features[None]
        t0 = time.perf_counter()
        bounded = runtime.encode_features(features)
        t1 = time.perf_counter()
        runtime.decode_outputs(runtime.quantize(bounded))
        t2 = time.perf_counter()
        runtime.reconstruct(spec)
        t3 = time.perf_counter()
        encoder_ms.append((t1 - t0) * 1e3)
        decoder_ms.append((t2 - t1) * 1e3)
        whole_ms.append((t3 - t2) * 1e3)

    def p90(values):
        return float(np.percentile(values, 90))

    for name, values in (("encoder", encoder_ms), ("decoder", decoder_ms), ("reconstruct", whole_ms)):
        print(f"{name:>12}: median {statistics.median(values):.2f} ms, p90 {p90(values):.2f} ms")
    print(f"summary: {len(specs)} patterns, encoder median {statistics.median(encoder_ms):.2f} ms, decoder median "
          f"{statistics.median(decoder_ms):.2f} ms (targets <= 10 ms each), whole reconstruction {statistics.median(whole_ms):.2f} ms")


if __name__ == "__main__":
    main()
