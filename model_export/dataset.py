"""The conditioned training set: `sewingldm dataset build --src DIR --out DIR`.

For every sample of a GarmentCodeData-layout folder it writes, deterministically for a seed:

    tensors.npz     edge_features (N, 39*37, 29) float32     the pattern tensor (Foundation representation)
    sketches.npz    sketches (N, 2, V, 128, 128) uint8       front/back drawings of the draped garment, V styles
                                                             each (variant 0 clean line art)
    body.npz        body (N, 26) float32, measurements (N, 26) float32   normalized and raw (cm, degrees)
    captions.jsonl  one line per sample: {"id", "captions": [...], "attributes": {...}}
    index.json      ids, validation flags, source, seed, counts, the ids hash and the build's timing

Everything but the text encoder runs here (the text features are computed by the diffusion training, with the
committed ONNX text encoder, and cached beside these files). Per-sample randomness is seeded by the id, so a
sample's conditions do not depend on which other samples are in the folder.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import time
from pathlib import Path

import numpy as np
from tqdm import tqdm

from model_export.data import Sample, find_samples, ids_hash, is_validation_id
from service.conditions.attributes import design_attributes
from service.conditions.body import MEASUREMENT_ORDER, complete_measurements, normalize_body
from service.conditions.captions import caption_variants
from service.conditions.sketch import SKETCH_SIZE, SKETCH_VIEWS, StrokeStyle, draped_views, draw_outlines, preprocess_sketch, random_style
from service.pattern.representation import MAX_EDGES, RepresentationError, encode_pattern
from service.pattern.spec import SpecificationError

CAPTIONS_PER_SAMPLE = 8
SKETCH_VARIANTS = 2  # variant 0: clean line art; the others: random styles


def sample_rng(sample_id: str, seed: int, purpose: str) -> np.random.Generator:
    """A generator fixed by (seed, id, purpose): the sample's conditions never depend on the rest of the set."""
    digest = hashlib.sha256(f"{seed}:{purpose}:{sample_id}".encode("utf-8")).digest()
    return np.random.default_rng(int.from_bytes(digest[:8], "little"))


def sample_body(sample: Sample) -> dict[str, float]:
    """The sample's 26 measurements: its body file where present (GarmentCodeData nests them under `body`)."""
    raw = sample.load_body()
    values = raw.get("body", raw) if isinstance(raw, dict) else {}
    given = {name: float(values[name]) for name in MEASUREMENT_ORDER if name in values}
    return complete_measurements(given)


def sample_design(sample: Sample) -> dict:
    raw = sample.load_design()
    return raw.get("design", raw) if isinstance(raw, dict) else {}


def build_sample(sample: Sample, seed: int, variants: int = SKETCH_VARIANTS, captions: int = CAPTIONS_PER_SAMPLE) -> dict:
    """All conditions of one sample (raises SpecificationError / RepresentationError for unusable patterns)."""
    spec = sample.load_pattern()
    edge_features = encode_pattern(spec, max_edges=MAX_EDGES).edge_features.astype(np.float32)  # (1443, 29)
    attributes = design_attributes(sample_design(sample))
    texts = caption_variants(attributes, int(sample_rng(sample.sample_id, seed, "captions").integers(2**31)), captions)
    rng = sample_rng(sample.sample_id, seed, "sketches")
    body = sample_body(sample)
    views = draped_views(spec, body)  # the garment as worn on the sample's own body
    sketches = np.zeros((len(SKETCH_VIEWS), variants, SKETCH_SIZE, SKETCH_SIZE), dtype=np.uint8)
    for v, view in enumerate(SKETCH_VIEWS):
        for k in range(variants):
            style = StrokeStyle(width_px=float(rng.uniform(1.5, 3.0))) if k == 0 else random_style(rng)
            image = draw_outlines(views[view], style, rng)
            sketches[v, k] = np.round(preprocess_sketch(image) * 255.0).astype(np.uint8)
    return {
        "edge_features": edge_features,
        "sketches": sketches,
        "measurements": np.array([body[name] for name in MEASUREMENT_ORDER], dtype=np.float32),
        "body": normalize_body(body).astype(np.float32),
        "captions": texts,
        "attributes": dataclasses.asdict(attributes),
    }


def build_dataset(src: str | Path, out: str | Path, seed: int = 0, limit: int = 0, variants: int = SKETCH_VARIANTS) -> dict:
    """Build the conditioned set of every sample under `src` into `out`; returns the index (with timing)."""
    samples = find_samples(src)
    if limit:
        samples = samples[:limit]
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    rows, kept, skipped = [], [], []
    start, cpu_start = time.perf_counter(), time.process_time()
    for sample in tqdm(samples, desc="dataset build", unit="sample"):
        try:
            rows.append(build_sample(sample, seed, variants))
            kept.append(sample)
        except (SpecificationError, RepresentationError) as error:
            skipped.append({"id": sample.sample_id, "reason": str(error)})
    seconds = time.perf_counter() - start
    cpu_seconds = time.process_time() - cpu_start  # this process's CPU time: the per-core rate even on a busy machine
    np.savez_compressed(out / "tensors.npz", edge_features=np.stack([r["edge_features"] for r in rows]))
    np.savez_compressed(out / "sketches.npz", sketches=np.stack([r["sketches"] for r in rows]))
    np.savez_compressed(out / "body.npz", body=np.stack([r["body"] for r in rows]), measurements=np.stack([r["measurements"] for r in rows]))
    with open(out / "captions.jsonl", "w", encoding="utf-8") as handle:
        for sample, row in zip(kept, rows):
            handle.write(json.dumps({"id": sample.sample_id, "captions": row["captions"], "attributes": row["attributes"]}) + "\n")
    index = {
        "source": str(src),
        "seed": seed,
        "ids": [s.sample_id for s in kept],
        "validation": [is_validation_id(s.sample_id) for s in kept],
        "ids_hash": ids_hash(kept),
        "skipped": skipped,
        "sketch_variants": variants,
        "captions_per_sample": CAPTIONS_PER_SAMPLE,
        "measurement_order": list(MEASUREMENT_ORDER),
        "seconds": round(seconds, 2),
        "samples_per_second": round(len(rows) / max(seconds, 1e-9), 1),
        "cpu_seconds": round(cpu_seconds, 2),
        "samples_per_cpu_second": round(len(rows) / max(cpu_seconds, 1e-9), 1),
    }
    (out / "index.json").write_text(json.dumps(index, indent=1) + "\n", encoding="utf-8")
    return index


def load_dataset(path: str | Path) -> dict:
    """The arrays and index of a built set (as written by `build_dataset`)."""
    path = Path(path)
    index = json.loads((path / "index.json").read_text(encoding="utf-8"))
    captions = [json.loads(line) for line in (path / "captions.jsonl").read_text(encoding="utf-8").splitlines() if line]
    with np.load(path / "body.npz") as body:
        return {
            "index": index,
            "edge_features": np.load(path / "tensors.npz")["edge_features"],
            "sketches": np.load(path / "sketches.npz")["sketches"],
            "body": body["body"],
            "measurements": body["measurements"],
            "captions": [c["captions"] for c in captions],
            "attributes": [c["attributes"] for c in captions],
        }
