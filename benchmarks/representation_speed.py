"""Benchmark: encode + decode of one pattern (specification -> tensor -> specification), median over real samples.

    python benchmarks/representation_speed.py [DATA_DIR] [--limit N]

Prints the median and 90th percentile per pattern of encode, decode and both, and a summary line.
Parsing the JSON file is not counted: the service parses once at its boundary.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from service.pattern.representation import decode_pattern, encode_pattern  # noqa: E402
from service.pattern.spec import load_specification, specification_files  # noqa: E402

DEFAULT_DATA = Path(__file__).resolve().parents[2] / "shared" / "data" / "garmentcodedata"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("data", nargs="?", default=str(DEFAULT_DATA))
    parser.add_argument("--limit", type=int, default=500)
    parser.add_argument("--repeats", type=int, default=3)
    args = parser.parse_args()
    specs = [load_specification(p) for p in specification_files(Path(args.data))[: args.limit]]
    if not specs:
        sys.exit(f"no *_specification.json under {args.data}")
    encode_times, decode_times = [], []
    for spec in specs:
        best_encode = best_decode = float("inf")
        for _ in range(args.repeats):
            t0 = time.perf_counter()
            tensor = encode_pattern(spec)
            t1 = time.perf_counter()
            decode_pattern(tensor)
            t2 = time.perf_counter()
            best_encode, best_decode = min(best_encode, t1 - t0), min(best_decode, t2 - t1)
        encode_times.append(best_encode * 1e3)
        decode_times.append(best_decode * 1e3)
    both = [a + b for a, b in zip(encode_times, decode_times)]

    def p90(values):
        return statistics.quantiles(values, n=10)[-1]

    for name, values in (("encode", encode_times), ("decode", decode_times), ("encode+decode", both)):
        print(f"{name:>14}: median {statistics.median(values):.3f} ms, p90 {p90(values):.3f} ms")
    print(f"summary: {len(specs)} patterns, encode+decode median {statistics.median(both):.3f} ms per pattern (target <= 2 ms)")


if __name__ == "__main__":
    main()
