"""Panel geometry over the typed specification: edge polylines, outlines and areas (cm)."""

from __future__ import annotations

import numpy as np

from . import curves
from .spec import Panel

CURVE_SAMPLES = 12  # points per curved edge for outlines


def edge_polylines(panel: Panel, samples: int = CURVE_SAMPLES) -> list[np.ndarray]:
    """Each edge of the panel as points from its start to its end inclusive: (2, 2) straight, (samples + 1, 2) curved."""
    if not panel.edges:
        return []
    vertices = np.asarray(panel.vertices, dtype=np.float64)
    endpoints = np.asarray([edge.endpoints for edge in panel.edges])  # (E, 2) vertex indices
    kinds = [edge.curvature.type if edge.curvature else curves.STRAIGHT for edge in panel.edges]
    params = [edge.curvature.params if edge.curvature else None for edge in panel.edges]
    return curves.sample_edges(vertices[endpoints[:, 0]], vertices[endpoints[:, 1]], kinds, params, samples)


def outline(panel: Panel, samples: int = CURVE_SAMPLES) -> np.ndarray:
    """The panel's closed outline (M, 2), curves sampled, without repeating the first point."""
    pieces = [points[:-1] for points in edge_polylines(panel, samples)]
    return np.concatenate(pieces) if pieces else np.zeros((0, 2))


def polygon_area(points: np.ndarray) -> float:
    """Signed area (cm^2) of a closed polygon (M, 2); positive when counterclockwise."""
    x, y = points[:, 0], points[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))
