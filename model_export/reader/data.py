"""The sketch reader's training set: `sewingldm reader build --src DIR --out DIR [--variants K]`.

Every sample of a GarmentCodeData-layout folder is draped on its own body, its arms posed at a random angle
of 30-60 degrees below the horizontal (people draw sleeves anywhere from held out to hanging;
wider, 20-75 degrees, read our flats worse: docs/results.md), long sleeves in a third of their samples at
60-78 degrees (hanging along the body, drawn over it), and drawn from the front K times in random styles, half
of them forced to the fashion-flat look (`sketch.StrokeStyle.look == "flat"`), the closest to what people draw.
One more drawing shows the panels as GarmentCode lays them out flat around the body (`projected_views`): there
trouser legs hang straight side by side and sleeves stand out from the shoulders, as in fashion flats.
With `--clean C`, C more drawings as worn are clean line art: every panel outline drawn, as CAD tools and the
evaluation draw (a random style hides seams in most flats, and a gore that is not drawn cannot be counted: the slot
reader needs drawings that show them). With `--back`, each drawing is also made of the garment's back in the same
style (the same hand draws both views, as the API takes them): the slot reader reads both, since a skirt's gores and
a garment's back panels are half hidden from the front. Each drawing goes through `preprocess_sketch`, as an upload
does. The labels are the reader's heads
(`service.inference.sketch_reader.READER_HEADS`) read from the design parameters by `design_attributes`, and
the panel slots the pattern fills, for the slot reader (`model_export/reader/train.py`, `labels: slots`).

    reader_set.npz   sketches (N, K + C + 1, 128, 128) uint8 (K random styles, C clean, the last one flat-laid),
                     labels (N, heads) int64 (-1: does not apply), slots (N, 39) bool, validation (N,) bool, ids (N,);
                     with --back also back_sketches (N, K + C + 1, 128, 128), drawing for drawing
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
    SKETCH_SIZE, SketchError, StrokeStyle, draped_views, draw_outlines, preprocess_sketch, projected_views, random_style,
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
CLEAN_WIDTH_PX = (1.5, 3.0)  # the stroke of clean line art


def clean_style(rng: np.random.Generator) -> StrokeStyle:
    """Clean line art: every outline in one even stroke, slightly moved and scaled as a scan or an export would be."""
    return StrokeStyle(width_px=float(rng.uniform(*CLEAN_WIDTH_PX)), rotation_deg=float(rng.normal(0.0, 1.0)),
                       scale=(float(rng.uniform(0.95, 1.05)),) * 2, shift_px=(float(rng.normal(0.0, 2.0)), float(rng.normal(0.0, 2.0))))


def _drawing(view, rng: np.random.Generator) -> tuple[StrokeStyle, np.ndarray]:
    """One view drawn in a random style (forced to the fashion-flat look half the time): (the style, (128, 128) uint8)."""
    for attempt in range(STYLE_TRIES):
        style = random_style(rng)
        if rng.random() < FLAT_SHARE and style.look != "flat":
            style = dataclasses.replace(style, look="flat", seam_share=float(rng.uniform(0.1, 0.8)), symmetric=bool(rng.random() < 0.75),
                                        details=bool(rng.random() < 0.6))
        try:
            return style, _ink(draw_outlines(view, style, rng))
        except SketchError:
            if attempt == STYLE_TRIES - 1:
                raise
    raise AssertionError("unreachable")


def _ink(drawing: np.ndarray) -> np.ndarray:
    return np.round(preprocess_sketch(drawing) * 255.0).astype(np.uint8)


def reader_drawings(sample, attributes: GarmentAttributes, seed: int, variants: int, back: bool = False,
                    clean: int = 0) -> tuple[np.ndarray, np.ndarray | None]:
    """K front drawings of one sample (its design's `attributes`) as worn in random styles, C = `clean` as worn in
    clean line art, and one of its panels laid flat, (K + C + 1, 128, 128) uint8 (ink 255); with `back`, the same
    drawings of its back (each in its front's style; a style too faint for the back's few outlines is drawn anew),
    else None."""
    rng = sample_rng(sample.sample_id, seed, "reader")
    hanging = attributes.sleeve_length in HANGING_SLEEVES and rng.random() < HANGING_SHARE
    proxy = BodyProxy(sample_body(sample), arm_pose_deg=float(rng.uniform(*(HANGING_POSE_DEG if hanging else ARM_POSE_DEG))))
    spec = sample.load_pattern()
    draped, flat = draped_views(spec, proxy=proxy), projected_views(spec)
    views = [draped] * (variants + clean) + [flat]
    fronts = np.zeros((len(views), SKETCH_SIZE, SKETCH_SIZE), dtype=np.uint8)
    backs = np.zeros_like(fronts) if back else None
    for k, view in enumerate(views):
        if variants <= k < variants + clean:
            style = clean_style(rng)
            fronts[k] = _ink(draw_outlines(view["front"], style, rng))
        else:
            style, fronts[k] = _drawing(view["front"], rng)
        if back:
            try:
                backs[k] = _ink(draw_outlines(view["back"], style, rng))
            except SketchError:
                backs[k] = _drawing(view["back"], rng)[1]
    return fronts, backs


def build_reader_set(src: str | Path, out: str | Path, variants: int = 3, seed: int = 0, limit: int = 0, back: bool = False,
                     clean: int = 0) -> dict:
    """Draw and label every sample under `src` (with `back`, its back too); writes `out/reader_set.npz` and returns a summary."""
    samples = find_samples(src)[: limit or None]
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    sketches, back_sketches, labels, slots, ids, skipped = [], [], [], [], [], []
    started = time.perf_counter()
    for sample in tqdm(samples, desc="reader set", unit="sample"):
        attributes = design_attributes(sample_design(sample))
        try:
            drawings, back_drawings = reader_drawings(sample, attributes, seed, variants, back, clean)
        except (SpecificationError, SketchError) as error:
            skipped.append({"id": sample.sample_id, "reason": str(error)})
            continue
        sketches.append(drawings)
        back_sketches.append(back_drawings)
        labels.append(reader_labels(dataclasses.asdict(attributes)))
        slots.append(occupied_slots(sample.load_pattern().pattern.panels))
        ids.append(sample.sample_id)
    seconds = time.perf_counter() - started
    validation = np.array([is_validation_id(i) for i in ids])
    arrays = {"sketches": np.stack(sketches), "labels": np.stack(labels), "slots": np.stack(slots), "validation": validation, "ids": np.array(ids)}
    if back:
        arrays["back_sketches"] = np.stack(back_sketches)
    np.savez_compressed(out / READER_SET, **arrays)
    summary = {"source": str(src), "samples": len(ids), "validation": int(validation.sum()), "variants": variants, "clean": clean, "seed": seed, "back": back,
               "heads": list(READER_HEADS), "skipped": skipped, "seconds": round(seconds, 1),
               "drawings_per_second": round(len(ids) * (variants + clean + 1) * (2 if back else 1) / max(seconds, 1e-9), 1)}
    (out / "reader_set.json").write_text(json.dumps(summary, indent=1) + "\n", encoding="utf-8")
    return summary


def load_reader_set(path: str | Path) -> dict[str, np.ndarray]:
    with np.load(Path(path) / READER_SET) as data:
        return {key: data[key] for key in data.files}
