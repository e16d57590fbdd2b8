"""GarmentCodeData-layout folders as training data: samples, a deterministic split by id, tensors.

A sample folder is `<id>/` with `<id>_specification.json`, `<id>_design_params.yaml` and
`<id>_body_measurements.yaml` (the full dataset nests such folders deeper, e.g. under `random_body/`;
every folder holding a specification counts). The split hashes each id, so an id stays on its side
of the split however many samples are added later (e.g. from the garment engine).
"""

from __future__ import annotations

import hashlib
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml

from service.pattern.representation import MAX_EDGES, NUM_FEATURES, NUM_SLOTS, RepresentationError, encode_pattern
from service.pattern.spec import Specification, SpecificationError, load_specification, pattern_id, specification_files


@dataclass(frozen=True)
class Sample:
    """The files of one GarmentCodeData sample."""

    sample_id: str
    specification: Path
    design_params: Path | None
    body_measurements: Path | None

    def load_pattern(self) -> Specification:
        return load_specification(self.specification)

    def load_design(self) -> dict:
        return yaml.safe_load(self.design_params.read_text()) if self.design_params else {}

    def load_body(self) -> dict:
        return yaml.safe_load(self.body_measurements.read_text()) if self.body_measurements else {}


def find_samples(root: str | Path) -> list[Sample]:
    """Every sample under a GarmentCodeData-layout folder, sorted by id."""
    samples = []
    for spec in specification_files(root):
        sample_id = pattern_id(spec)
        design = spec.with_name(f"{sample_id}_design_params.yaml")
        body = spec.with_name(f"{sample_id}_body_measurements.yaml")
        samples.append(Sample(sample_id, spec, design if design.exists() else None, body if body.exists() else None))
    return sorted(samples, key=lambda s: s.sample_id)


def is_validation_id(sample_id: str, validation_fraction: float = 0.1) -> bool:
    """Whether an id belongs to the validation split: a fixed function of the id alone."""
    digest = hashlib.sha256(sample_id.encode("utf-8")).digest()
    return int.from_bytes(digest[:8], "big") / 2**64 < validation_fraction


def split_samples(samples: list[Sample], validation_fraction: float = 0.1) -> tuple[list[Sample], list[Sample]]:
    """(train, validation), deterministic by id."""
    train = [s for s in samples if not is_validation_id(s.sample_id, validation_fraction)]
    validation = [s for s in samples if is_validation_id(s.sample_id, validation_fraction)]
    return train, validation


def ids_hash(samples: list[Sample]) -> str:
    """sha256 of the sorted ids: names a training set in a model manifest."""
    return hashlib.sha256("\n".join(sorted(s.sample_id for s in samples)).encode("utf-8")).hexdigest()


def encode_samples(samples: list[Sample], max_edges: int = MAX_EDGES) -> tuple[np.ndarray, list[str], list[str]]:
    """Edge features (n, 39 * max_edges, 29) float32 of the samples that the representation holds, their ids, and the skipped ids."""
    features, kept, skipped = [], [], []
    for sample in samples:
        try:
            features.append(encode_pattern(sample.load_pattern(), max_edges=max_edges).edge_features.astype(np.float32))
            kept.append(sample.sample_id)
        except (SpecificationError, RepresentationError):
            skipped.append(sample.sample_id)
    shape = (0, NUM_SLOTS * max_edges, NUM_FEATURES)
    return (np.stack(features) if features else np.zeros(shape, dtype=np.float32)), kept, skipped
