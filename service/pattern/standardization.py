"""Standardization of the continuous edge features, with statistics computed from training data.

Each continuous column is standardized only over the edges where it means something (a quadratic
control over quadratic edges, a stitch tag over stitched edges, ...); everywhere else, padding
included, the standardized value is 0. Binary columns stay -1 / +1. The statistics travel with the
models as JSON.
"""

from __future__ import annotations

import json
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from . import curves
from . import representation as rep



def active_columns(edge_features: np.ndarray) -> np.ndarray:
    """(..., 29) features -> (..., 29) bool: where each continuous column is in use (binary columns: False)."""
    f = edge_features
    exists = f[..., rep.EDGE_MASK] > 0
    types = rep.edge_type_masks(f)
    active = np.zeros(f.shape, dtype=bool)
    active[..., 0:2] = exists[..., None]
    active[..., 2:4] = (exists & types[curves.QUADRATIC])[..., None]
    active[..., 4:8] = (exists & types[curves.CUBIC])[..., None]
    active[..., 8] = exists & types[curves.CIRCLE]
    active[..., 11:14] = (exists & (f[..., rep.STITCH_MASK] > 0))[..., None]
    active[..., 14:21] = exists[..., None]
    return active


@dataclass(frozen=True)
class FeatureStatistics:
    """Per-column mean and standard deviation (29,) of the continuous features; binary columns hold 0 and 1."""

    mean: np.ndarray
    std: np.ndarray
    num_patterns: int

    def to_json(self) -> dict:
        return {"mean": self.mean.tolist(), "std": self.std.tolist(), "num_patterns": self.num_patterns,
                "continuous_columns": rep.CONTINUOUS_COLUMNS.tolist()}

    @classmethod
    def from_json(cls, data: dict) -> "FeatureStatistics":
        return cls(np.asarray(data["mean"], dtype=np.float64), np.asarray(data["std"], dtype=np.float64), int(data["num_patterns"]))

    def save(self, path: str | Path) -> None:
        Path(path).write_text(json.dumps(self.to_json(), indent=2) + "\n", encoding="utf-8")

    @classmethod
    def load(cls, path: str | Path) -> "FeatureStatistics":
        return cls.from_json(json.loads(Path(path).read_text(encoding="utf-8")))


def compute_statistics(edge_features: list[np.ndarray] | np.ndarray, min_std: float = 0.05) -> FeatureStatistics:
    """Statistics over a set of patterns (each (rows, 29)), counting only active entries.

    The floor `min_std` keeps a column that is (almost) constant in training, such as a quaternion
    component of panels that are never turned, from blowing up on a pattern where it varies.
    """
    stacked = np.concatenate([np.asarray(f).reshape(-1, rep.NUM_FEATURES) for f in edge_features])  # (R, 29)
    active = active_columns(stacked)
    counts = np.maximum(active.sum(axis=0), 1)
    mean = np.where(active, stacked, 0.0).sum(axis=0) / counts
    var = np.where(active, (stacked - mean) ** 2, 0.0).sum(axis=0) / counts
    std = np.maximum(np.sqrt(var), min_std)
    mean[rep.BINARY_COLUMNS], std[rep.BINARY_COLUMNS] = 0.0, 1.0
    return FeatureStatistics(mean, std, len(edge_features))


def _map_edge_rows(features: np.ndarray, continuous) -> np.ndarray:
    """(..., 29) -> (..., 29) float64: the binary columns as they are, the active continuous entries mapped by
    `continuous` (rows (n, 29) -> (n, 29)), inactive ones 0. Only the rows of existing edges have active entries,
    and a decoder's output is mostly padding (a pattern fills a few of the 39 slots), so those alone are mapped."""
    out = np.zeros(features.shape)
    out[..., rep.BINARY_COLUMNS] = features[..., rep.BINARY_COLUMNS]
    edges = features[..., rep.EDGE_MASK] > 0  # (...,)
    rows = features[edges]  # (n, 29)
    values = np.where(active_columns(rows), continuous(rows), 0.0)  # (n, 29)
    values[:, rep.BINARY_COLUMNS] = rows[:, rep.BINARY_COLUMNS]
    out[edges] = values
    return out


def standardize(edge_features: np.ndarray, stats: FeatureStatistics) -> np.ndarray:
    """(..., 29) raw features -> standardized features (inactive continuous entries 0)."""
    return _map_edge_rows(edge_features, lambda rows: (rows - stats.mean) / stats.std)


def destandardize(standardized: np.ndarray, stats: FeatureStatistics) -> np.ndarray:
    """The inverse of `standardize` on active entries; inactive continuous entries come back 0."""
    return _map_edge_rows(standardized, lambda rows: rows * stats.std + stats.mean)
