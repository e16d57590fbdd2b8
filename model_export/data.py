"""GarmentCodeData-layout folders as training data: samples, a deterministic split by id, tensors.

A sample folder is `<id>/` with `<id>_specification.json`, `<id>_design_params.yaml` and
`<id>_body_measurements.yaml` (the full dataset nests such folders deeper, e.g. under `random_body/`;
every folder holding a specification counts). The split hashes each id, so an id stays on its side
of the split however many samples are added later (e.g. from the garment engine).
"""

from __future__ import annotations

import hashlib
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import yaml

from service.pattern.representation import MAX_EDGES, NUM_FEATURES, NUM_SLOTS, RepresentationError, encode_pattern
from service.pattern.spec import Specification, SpecificationError, load_specification, pattern_id, specification_files


# libyaml's C parser where present: a design file takes ~165 ms with the pure-Python one, ~10 ms with it.
_YAML_LOADER = getattr(yaml, "CSafeLoader", yaml.SafeLoader)


def load_yaml(path: Path) -> dict:
    """A YAML file as plain data (safe loading)."""
    return yaml.load(Path(path).read_text(encoding="utf-8"), Loader=_YAML_LOADER) or {}


def config_from_file(cls, path: str | Path):
    """A training-config dataclass from a YAML file of its field values; an unknown key is an error."""
    values = load_yaml(Path(path))
    unknown = set(values) - set(cls.__dataclass_fields__)
    if unknown:
        raise ValueError(f"unknown config keys: {sorted(unknown)}")
    return cls(**values)


_SCALARS = {"null": None, "~": None, "": None, "true": True, "false": False}


def _scalar(text: str):
    text = text.strip()
    if text in _SCALARS:
        return _SCALARS[text]
    if len(text) >= 2 and text[0] == text[-1] and text[0] in "'\"":
        return text[1:-1]
    try:
        return int(text)
    except ValueError:
        pass
    try:
        return float(text)
    except ValueError:
        return text


def read_design_values(path: Path) -> dict:
    """A GarmentCode design-parameter file as its tree of chosen values: {"design": {"meta": {"upper": {"v": ...}}}}.

    Only the `v:` of each parameter is kept (its range, type and probability are the space, not the design).
    A design file holds ~900 lines of which ~120 are values; reading just those is ~20x faster than YAML
    parsing (which dominated the dataset build). A file in any other shape falls back to the YAML parser.
    """
    root: dict = {}
    stack: list[tuple[int, dict]] = [(-1, root)]
    for line in Path(path).read_text(encoding="utf-8").splitlines():
        stripped = line.lstrip(" ")
        if not stripped or stripped.startswith(("#", "- ")) or stripped == "-":
            continue
        indent = len(line) - len(stripped)
        key, sep, value = stripped.partition(":")
        if not sep:
            return load_yaml(path)
        while stack[-1][0] >= indent:
            stack.pop()
        parent = stack[-1][1]
        if key == "v":
            if not value.strip() or value.strip()[0] in "[{|>&*!":
                return load_yaml(path)  # a block or flow value: let the real parser read it
            parent["v"] = _scalar(value)
        elif not value.strip() and key != "range":  # a range is a block list of the space, not a parameter
            child: dict = {}
            parent[key] = child
            stack.append((indent, child))
    return root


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
        return read_design_values(self.design_params) if self.design_params else {}

    def load_body(self) -> dict:
        return load_yaml(self.body_measurements) if self.body_measurements else {}


def find_samples(root: str | Path) -> list[Sample]:
    """Every sample under a GarmentCodeData-layout folder, sorted by id."""
    samples = []
    for spec in specification_files(root):
        sample_id = pattern_id(spec)
        design = spec.with_name(f"{sample_id}_design_params.yaml")
        body = spec.with_name(f"{sample_id}_body_measurements.yaml")
        samples.append(Sample(sample_id, spec, design if design.exists() else None, body if body.exists() else None))
    return sorted(samples, key=lambda s: s.sample_id)


# The garment engine's `<design id>_b<k>` (that design on sampled body k) and `<design id>_<variant>_b<k>` (an
# edit of it, `engine.variants`, its name in lower case): both are the design's.
BODY_VARIANT = re.compile(r"(?:_[a-z][a-z_]*)?_b\d+$")


def is_validation_id(sample_id: str, validation_fraction: float = 0.1) -> bool:
    """Whether an id belongs to the validation split: a fixed function of the id alone. A design re-made on
    other bodies (`<id>_b<k>`), or edited (`<id>_hooded_top_b<k>`), stays on its design's side, so no validation design is trained on."""
    digest = hashlib.sha256(BODY_VARIANT.sub("", sample_id).encode("utf-8")).digest()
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
