"""Panel geometry over the typed specification: edge polylines, outlines and areas (cm)."""

from __future__ import annotations

import numpy as np

from . import curves
from .spec import Panel

CURVE_SAMPLES = 12  # points per curved edge for outlines


def edge_polylines(panel: Panel, samples: int = CURVE_SAMPLES) -> list[np.ndarray]:
    """Each edge of the panel as points from its start to its end inclusive: (2, 2) straight, (samples + 1, 2) curved."""
    vertices = np.asarray(panel.vertices, dtype=np.float64)
    polylines = []
    for edge in panel.edges:
        c = edge.curvature
        polylines.append(curves.sample_edge(vertices[edge.endpoints[0]], vertices[edge.endpoints[1]],
                                            c.type if c else curves.STRAIGHT, c.params if c else None, samples))
    return polylines


def outline(panel: Panel, samples: int = CURVE_SAMPLES) -> np.ndarray:
    """The panel's closed outline (M, 2), curves sampled, without repeating the first point."""
    pieces = [points[:-1] for points in edge_polylines(panel, samples)]
    return np.concatenate(pieces) if pieces else np.zeros((0, 2))


def polygon_area(points: np.ndarray) -> float:
    """Signed area (cm^2) of a closed polygon (M, 2); positive when counterclockwise."""
    x, y = points[:, 0], points[:, 1]
    return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))
