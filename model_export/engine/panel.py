"""A panel under construction: an edge loop in its own 2D frame, its place on the body, its interfaces.

Placement follows GarmentCode's conventions, so that our patterns line up with GarmentCodeData's:
- a pivot move shifts the vertices by the pivot point truncated to whole centimetres (GarmentCode's
  `set_pivot` does the same, which is why real first vertices sit a fraction of a cm off the origin);
- after each placement the loop is turned so that the panel's normal points away from the body's axis
  ("autonorm": the outside of the fabric faces out);
- on assembly the first vertex becomes the pivot and the translation carries its exact 3D position.
Interfaces and inner stitches are lists of indices into `edges`; a loop reversal renumbers them.
"""

from __future__ import annotations

import numpy as np

from service.pattern import curves
from service.pattern.placement import matrix_to_euler

from .edges import Edge

NORMAL_SAMPLES = 8  # points per curve when the loop's orientation is taken from its outline


class PanelDraft:
    def __init__(self, name: str, edges: list[Edge], label: str = "") -> None:
        self.name = name
        self.edges = list(edges)
        self.label = label
        self.translation = np.zeros(3)
        self.rotation = np.eye(3)
        self.interfaces: dict[str, list[int]] = {}
        self.inner_stitches: list[tuple[int, int]] = []

    # --- geometry -------------------------------------------------------------------------------------
    def vertices(self) -> np.ndarray:
        return np.array([e.start for e in self.edges])  # (N, 2)

    def signed_area(self) -> float:
        outline = np.concatenate([e.points(NORMAL_SAMPLES)[:-1] for e in self.edges])
        x, y = outline[:, 0], outline[:, 1]
        return 0.5 * float(np.dot(x, np.roll(y, -1)) - np.dot(y, np.roll(x, -1)))

    def normal(self) -> np.ndarray:
        """World normal of the fabric's face: +z of the panel frame for a counterclockwise loop."""
        return self.rotation @ np.array([0.0, 0.0, 1.0 if self.signed_area() > 0 else -1.0])

    def index(self, edge: Edge) -> int:
        return next(k for k, e in enumerate(self.edges) if e is edge)

    # --- placement ------------------------------------------------------------------------------------
    def shift_pivot(self, point: np.ndarray) -> None:
        """Make `point` (truncated to whole cm) the frame's origin."""
        shift = -np.trunc(np.asarray(point, dtype=np.float64))
        self.edges = [e.moved(shift) for e in self.edges]

    def top_center_pivot(self) -> None:
        """The pivot at the middle of the side of the vertex bounding box that is highest in 3D."""
        vertices = self.vertices()
        hi, lo = vertices.max(axis=0), vertices.min(axis=0)
        mid = (hi + lo) / 2
        candidates = np.array([[mid[0], hi[1]], [mid[0], lo[1]], [hi[0], mid[1]], [lo[0], mid[1]]])
        heights = (self.rotation[:, :2] @ candidates.T)[1]  # world y of each candidate
        self.shift_pivot(candidates[int(np.argmax(heights))])

    def translate_to(self, translation) -> "PanelDraft":
        self.translation = np.asarray(translation, dtype=np.float64)
        self.autonorm()
        return self

    def autonorm(self) -> None:
        if float(self.normal() @ self.translation) < 0:
            self.reverse_loop()

    def reverse_loop(self) -> None:
        n = len(self.edges)
        self.edges = [e.reversed() for e in reversed(self.edges)]
        flip = lambda k: n - 1 - k  # noqa: E731
        self.interfaces = {name: [flip(k) for k in ids] for name, ids in self.interfaces.items()}
        self.inner_stitches = [(flip(a), flip(b)) for a, b in self.inner_stitches]

    # --- output ---------------------------------------------------------------------------------------
    def assembly(self) -> dict:
        """The panel's JSON (GarmentCode specification form), with the first vertex as the pivot."""
        first = self.edges[0].start
        translation = self.translation + self.rotation[:, :2] @ first
        shift = -np.trunc(first)
        n = len(self.edges)
        edges = []
        for k, edge in enumerate(self.edges):
            item: dict = {"endpoints": [k, (k + 1) % n]}
            if edge.curve_type != curves.STRAIGHT:
                item["curvature"] = {"type": edge.curve_type, "params": edge.relative_params()}
            if edge.label:
                item["label"] = edge.label
            edges.append(item)
        panel = {
            "translation": translation.tolist(),
            "rotation": matrix_to_euler(self.rotation).tolist(),
            "vertices": [(e.start + shift).tolist() for e in self.edges],
            "edges": edges,
        }
        if self.label:
            panel["label"] = self.label
        return panel
