"""The sketch reader's training set: `sewingldm reader build --src DIR --out DIR [--variants K]`.

Every sample of a GarmentCodeData-layout folder is draped on its own body, its arms posed at a random angle
of 30-60 degrees below the horizontal (people draw sleeves anywhere from held out to hanging;
wider, 20-75 degrees, read our flats worse: docs/results.md), long sleeves in a third of their samples at
60-78 degrees (hanging along the body, drawn over it), and drawn from the front K times in random styles, half
of them forced to the fashion-flat look (`sketch.StrokeStyle.look == "flat"`), the closest to what people draw.
One more drawing shows the panels as GarmentCode lays them out flat around the body (`projected_views`): there
trouser legs hang straight side by side and sleeves stand out from the shoulders, as in fashion flats.
Each drawing goes through `preprocess_sketch`, as an upload does. The labels are the reader's heads
(`service.inference.sketch_reader.READER_HEADS`) read from the design parameters by `design_attributes`, and
the panel slots the pattern fills, for the slot reader (`model_export/reader/train.py`, `labels: slots`).

    reader_set.npz   sketches (N, K + 1, 128, 128) uint8 (the last one flat-laid), labels (N, heads) int64 (-1: does not apply),
                     slots (N, 39) bool, validation (N,) bool, ids (N,)
"""

from __future__ import annotations

import dataclasses
import json
import time
from pathlib import Path

import numpy as np
from tqdm import tqdm

from model_export.data import find_samples, is_validation_id
from model_export.dataset import sample_body, sample_design, sample_rng
from service.conditions.attributes import GarmentAttributes, design_attributes
from service.conditions.drape import BodyProxy
from service.conditions.sketch import (
    SKETCH_SIZE, SketchError, draped_views, draw_outlines, preprocess_sketch, projected_views, random_style,
)
from service.inference.sketch_reader import READER_HEADS, reader_labels
from service.pattern.panel_slots import occupied_slots
from service.pattern.spec import SpecificationError

READER_SET = "reader_set.npz"
FLAT_SHARE = 0.5  # of the drawings forced to the fashion-flat look
ARM_POSE_DEG = (30.0, 60.0)  # the arms' angle below the horizontal in a drawing (a body's arm_pose_angle range)
# Long and three-quarter sleeves are also drawn hanging (a hoodie's arms lie along the body in most flats), in a
# share of their samples only: drawn so always, wider poses read short sleeves and tank tops worse (docs/results.md).
HANGING_POSE_DEG, HANGING_SHARE = (60.0, 78.0), 0.35
HANGING_SLEEVES = ("three quarter", "long")
STYLE_TRIES = 5  # a style can be too faint to leave any ink (thin, light, blurred); another is drawn


def reader_drawings(sample, attributes: GarmentAttributes, seed: int, variants: int) -> np.ndarray:
    """K front drawings of one sample (its design's `attributes`) as worn and one of its panels laid flat,
    (K + 1, 128, 128) uint8 (ink 255)."""
    rng = sample_rng(sample.sample_id, seed, "reader")
    hanging = attributes.sleeve_length in HANGING_SLEEVES and rng.random() < HANGING_SHARE
    proxy = BodyProxy(sample_body(sample), arm_pose_deg=float(rng.uniform(*(HANGING_POSE_DEG if hanging else ARM_POSE_DEG))))
    spec = sample.load_pattern()
    views = [draped_views(spec, proxy=proxy)["front"]] * variants + [projected_views(spec)["front"]]
    out = np.zeros((len(views), SKETCH_SIZE, SKETCH_SIZE), dtype=np.uint8)
    for k, front in enumerate(views):
        for attempt in range(STYLE_TRIES):
            style = random_style(rng)
            if rng.random() < FLAT_SHARE and style.look != "flat":
                style = dataclasses.replace(style, look="flat", seam_share=float(rng.uniform(0.1, 0.8)), symmetric=bool(rng.random() < 0.75),
                                            details=bool(rng.random() < 0.6))
            try:
                out[k] = np.round(preprocess_sketch(draw_outlines(front, style, rng)) * 255.0).astype(np.uint8)
                break
            except SketchError:
                if attempt == STYLE_TRIES - 1:
                    raise
    return out


def build_reader_set(src: str | Path, out: str | Path, variants: int = 3, seed: int = 0, limit: int = 0) -> dict:
    """Draw and label every sample under `src`; writes `out/reader_set.npz` and returns a summary."""
    samples = find_samples(src)[: limit or None]
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    sketches, labels, slots, ids, skipped = [], [], [], [], []
    started = time.perf_counter()
    for sample in tqdm(samples, desc="reader set", unit="sample"):
        attributes = design_attributes(sample_design(sample))
        try:
            drawings = reader_drawings(sample, attributes, seed, variants)
        except (SpecificationError, SketchError) as error:
            skipped.append({"id": sample.sample_id, "reason": str(error)})
            continue
        sketches.append(drawings)
        labels.append(reader_labels(dataclasses.asdict(attributes)))
        slots.append(occupied_slots(sample.load_pattern().pattern.panels))
        ids.append(sample.sample_id)
    seconds = time.perf_counter() - started
    validation = np.array([is_validation_id(i) for i in ids])
    np.savez_compressed(out / READER_SET, sketches=np.stack(sketches), labels=np.stack(labels), slots=np.stack(slots), validation=validation, ids=np.array(ids))
    summary = {"source": str(src), "samples": len(ids), "validation": int(validation.sum()), "variants": variants, "seed": seed,
               "heads": list(READER_HEADS), "skipped": skipped, "seconds": round(seconds, 1),
               "drawings_per_second": round(len(ids) * variants / max(seconds, 1e-9), 1)}
    (out / "reader_set.json").write_text(json.dumps(summary, indent=1) + "\n", encoding="utf-8")
    return summary


def load_reader_set(path: str | Path) -> dict[str, np.ndarray]:
    with np.load(Path(path) / READER_SET) as data:
        return {key: data[key] for key in data.files}
