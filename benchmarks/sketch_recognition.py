"""Benchmark: does sketch-only generation recognise the garment in fashion flats drawn by people?

    python benchmarks/sketch_recognition.py [--model-dir DIR] [--seeds 2] [--steps 12] [--guidance 2.5] [--threads T]
                                            [--bare | --reader-only]

For every test flat (`benchmarks/flats.py`) x style x seed: the drawing goes through `preprocess_sketch`, as an
upload does, and the generator gets it as its only condition (no prompt, front view only). The generated
pattern is read back by `pattern_attributes` and scored on four properties: the garment kind (top, skirt,
pants, dress), sleeves or not, a hood or not, a skirt or pants or no bottom. A generation that fails (no
valid pattern in the allowed attempts), returns an invalid pattern or cannot be read counts as wrong on all
four. Prints a table per garment and per style, the per-property and all-four accuracy, the failures, and a
one-line summary; the target is all four right in at least 90% of the drawings, and no failure.

The generator is the service's: the sketch reader turns the drawing into a prompt, and draws that contradict
it are redrawn. `--bare` measures the denoiser on the sketch alone (no reader, no redraws); `--reader-only`
scores the sketch reader's own reading of each drawing, without generating.
"""

from __future__ import annotations

import argparse
import sys
import time
from collections import Counter, defaultdict
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))
sys.path.insert(0, str(Path(__file__).resolve().parent))

from flats import EXPECTED_SCHEMA, FLATS, STYLE_NAMES, draw_flat  # noqa: E402

from service.conditions.attributes import GarmentAttributes, pattern_attributes, recognition_properties  # noqa: E402
from service.conditions.sketch import preprocess_sketch  # noqa: E402
from service.inference.pipeline import (  # noqa: E402
    DEFAULT_GUIDANCE, DEFAULT_STEPS, GenerationFailed, GenerationRequest, PatternGenerator,
)
from service.pattern.validation import validate_specification  # noqa: E402

PROPERTIES = tuple(EXPECTED_SCHEMA)  # kind, sleeves, hood, bottom
TARGET = 0.90  # share of drawings with all four properties right


def checked_properties(attributes: GarmentAttributes) -> dict:
    """The four scored properties of a pattern's attributes, in the flats' `EXPECTED_SCHEMA` terms
    (`attributes.recognition_properties`; a jumpsuit or an unreadable garment matches no flat)."""
    return recognition_properties(attributes)


def recognise(generator: PatternGenerator, name: str, style: str, seed: int, steps: int, guidance: float,
              reader_only: bool = False) -> tuple[dict | None, str]:
    """(the four properties of the pattern generated from one drawing, "ok") or (None, why it failed)."""
    sketch = preprocess_sketch(draw_flat(name, style, seed))  # (128, 128)
    if reader_only:
        return checked_properties(generator.sketch_reader.read(sketch).attributes), "ok"
    request = GenerationRequest(prompt=None, sketch_front=sketch, sketch_back=None, seed=seed, steps=steps, guidance=guidance)
    try:
        spec = generator.generate(request)[0]
    except GenerationFailed:
        return None, "failed"
    if validate_specification(spec):
        return None, "invalid"
    try:
        attributes = pattern_attributes(spec, decoded=True)
    except Exception as error:  # noqa: BLE001 - a pattern the reader cannot read is a result to count, not a crash
        return None, f"unreadable ({type(error).__name__}: {error})"
    return checked_properties(attributes), "ok"


def _percent(right: int, total: int) -> str:
    return f"{100.0 * right / total:5.1f}%" if total else "   - "


def _reading(found: dict | None) -> str:
    """The four properties in a few words, e.g. "top, sleeves, hood" or "dress, skirt"."""
    if found is None:
        return "no pattern"
    words = [str(found["kind"])] + ["sleeves"] * found["sleeves"] + ["hood"] * found["hood"]
    return ", ".join(words + ([str(found["bottom"])] if found["bottom"] is not None else []))


def _table(title: str, rows: dict[str, list[dict]]) -> None:
    """One row per group: the share right of each property and of all four, the failures, the commonest reading."""
    print(f"\n{title:<16} {'n':>3}  " + "  ".join(f"{p:>7}" for p in PROPERTIES) + f"  {'all four':>8}  failed  most often read as")
    for group, cases in rows.items():
        right = [sum(c["right"][p] for c in cases) for p in PROPERTIES]
        all_four = sum(all(c["right"].values()) for c in cases)
        failed = sum(c["status"] != "ok" for c in cases)
        reading, count = Counter(_reading(c["found"]) for c in cases).most_common(1)[0]
        print(f"{group:<16} {len(cases):>3}  " + "  ".join(f"{_percent(r, len(cases)):>7}" for r in right)
              + f"  {_percent(all_four, len(cases)):>8}  {failed:>6}  {reading} ({count}/{len(cases)})")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--model-dir", type=Path, default=None, help="the models (default: service/models)")
    parser.add_argument("--seeds", type=int, default=2, help="drawings per flat and style (each also the generation seed)")
    parser.add_argument("--steps", type=int, default=DEFAULT_STEPS)
    parser.add_argument("--guidance", type=float, default=DEFAULT_GUIDANCE)
    parser.add_argument("--threads", type=int, default=None, help="onnxruntime threads (ORT_THREADS overrides)")
    mode = parser.add_mutually_exclusive_group()
    mode.add_argument("--bare", action="store_true", help="the denoiser on the sketch alone: no sketch reader, no redraws")
    mode.add_argument("--reader-only", action="store_true", help="score the sketch reader's reading, without generating")
    args = parser.parse_args()
    generator = PatternGenerator(args.model_dir, threads=args.threads, read_sketches=not args.bare, check_attributes=not args.bare,
                                 prompt_slots=not args.bare, draw_as_asked=not args.bare)
    if args.reader_only and generator.sketch_reader is None:
        raise SystemExit("--reader-only: no sketch reader is installed")
    cases = []
    started = time.perf_counter()
    for name, expected in FLATS:
        for style in STYLE_NAMES:
            for seed in range(args.seeds):
                found, status = recognise(generator, name, style, seed, args.steps, args.guidance, args.reader_only)
                right = {p: found is not None and found[p] == expected[p] for p in PROPERTIES}
                cases.append({"name": name, "style": style, "seed": seed, "found": found, "status": status, "right": right})
                if status != "ok":
                    print(f"  {name} / {style} / seed {seed}: {status}")
    seconds = time.perf_counter() - started
    by_garment, by_style = defaultdict(list), defaultdict(list)
    for case in cases:
        by_garment[case["name"]].append(case)
        by_style[case["style"]].append(case)
    _table("garment", by_garment)
    _table("style", by_style)
    _table("overall", {"all drawings": cases})
    n = len(cases)
    all_four = sum(all(c["right"].values()) for c in cases)
    statuses = defaultdict(int)
    for case in cases:
        statuses[case["status"].split(" ")[0]] += 1
    per_property = ", ".join(f"{p} {_percent(sum(c['right'][p] for c in cases), n).strip()}" for p in PROPERTIES)
    verdict = "PASS" if all_four >= TARGET * n and statuses["ok"] == n else "FAIL"
    what = "the sketch reader alone" if args.reader_only else ("the bare denoiser" if args.bare else "the service's pipeline")
    print(f"\nsummary ({what}): {verdict} all four right in {_percent(all_four, n).strip()} of {n} drawings ({len(FLATS)} flats x "
          f"{len(STYLE_NAMES)} styles x {args.seeds} seeds; target {TARGET:.0%}); {per_property}; "
          f"failed {statuses['failed']}, invalid {statuses['invalid']}, unreadable {statuses['unreadable']}; "
          f"{seconds / max(n, 1):.2f} s per drawing")


if __name__ == "__main__":
    main()
