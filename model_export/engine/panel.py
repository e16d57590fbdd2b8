"""A panel under construction: an edge loop in its own 2D frame, its place on the body, its interfaces.

Placement follows GarmentCode's conventions, so that our patterns line up with GarmentCodeData's:
- a pivot move shifts the vertices by the pivot point truncated to whole centimetres (GarmentCode's
  `set_pivot` does the same, which is why real first vertices sit a fraction of a cm off the origin);
- after each placement the loop is turned so that the panel's normal points away from the body's axis
  ("autonorm": the outside of the fabric faces out);
- on assembly the first vertex becomes the pivot and the translation carries its exact 3D position.
Interfaces and inner stitches refer to edges by key (`Edge.key`), so they survive moves, reversals and splits.
"""

from __future__ import annotations

import numpy as np

from service.pattern import curves
from service.pattern.geometry import polygon_area

from .edges import Edge, split_by_length, with_end, with_start
from .interfaces import Interface

NORMAL_SAMPLES = 8  # points per curve when the loop's orientation is taken from its outline


def intrinsic_xyz_degrees(matrix: np.ndarray) -> np.ndarray:
    """(a, b, c) with matrix = Rx(a) Ry(b) Rz(c), in degrees: the Euler angles GarmentCode writes (scipy's
    intrinsic 'XYZ'). For a turn about one axis they equal `service.pattern.placement`'s angles."""
    m = matrix
    b = np.arcsin(np.clip(m[0, 2], -1.0, 1.0))
    if abs(m[0, 2]) < 1 - 1e-12:
        a, c = np.arctan2(-m[1, 2], m[2, 2]), np.arctan2(-m[0, 1], m[0, 0])
    else:  # gimbal lock: put it all in a
        a, c = np.arctan2(m[2, 1], m[1, 1]), 0.0
    return np.rad2deg(np.array([a, b, c])) + 0.0  # + 0.0: no negative zeros in the JSON


class PanelDraft:
    def __init__(self, name: str, edges: list[Edge], label: str = "") -> None:
        self.name = name
        self.edges = list(edges)
        self.label = label
        self.translation = np.zeros(3)
        self.rotation = np.eye(3)
        self.interfaces: dict[str, Interface] = {}
        self.inner_stitches: list[tuple[int, int]] = []  # (edge key, edge key): darts sewn shut

    # --- geometry -------------------------------------------------------------------------------------
    def vertices(self) -> np.ndarray:
        return np.array([e.start for e in self.edges])  # (N, 2)

    def signed_area(self) -> float:
        return polygon_area(np.concatenate([e.points(NORMAL_SAMPLES)[:-1] for e in self.edges]))

    def normal(self) -> np.ndarray:
        """World normal of the fabric's face: +z of the panel frame for a counterclockwise loop."""
        return self.rotation @ np.array([0.0, 0.0, 1.0 if self.signed_area() > 0 else -1.0])

    def index(self, key: int) -> int:
        return next(k for k, e in enumerate(self.edges) if e.key == key)

    def edge(self, key: int) -> Edge:
        return self.edges[self.index(key)]

    def interface(self, edges: list[Edge], ruffle: float | list[float] = 1.0) -> Interface:
        return Interface.of(self, edges, ruffle)

    def split_edge(self, key: int, fractions) -> list[Edge]:
        """Replace an edge of the loop by its pieces (by length, in the edge's direction)."""
        k = self.index(key)
        pieces = split_by_length(self.edges[k], fractions)
        self.edges[k:k + 1] = pieces
        return pieces

    def move_joint(self, key: int, point) -> None:
        """Move the vertex where edge `key` ends (and the next edge starts), curvature kept relative."""
        k = self.index(key)
        following = (k + 1) % len(self.edges)
        self.edges[k] = with_end(self.edges[k], point)
        self.edges[following] = with_start(self.edges[following], point)

    def move_vertex(self, key: int, at_end: bool, point) -> None:
        """Move the start or end vertex of edge `key`, with the neighbouring edge that shares it."""
        if at_end:
            self.move_joint(key, point)
        else:
            self.move_joint(self.edges[self.index(key) - 1].key, point)

    def relabel(self, key: int, label: str) -> None:
        k = self.index(key)
        self.edges[k] = self.edges[k].labelled(label)

    def to_world(self, points_2d: np.ndarray) -> np.ndarray:
        return points_2d @ self.rotation[:, :2].T + self.translation  # (m, 3)

    def height(self) -> float:
        """The height of the panel's own (2D) bounding box, curves included."""
        points = np.concatenate([e.linearized() for e in self.edges])
        return float(points[:, 1].max() - points[:, 1].min())

    def bbox_3d(self) -> tuple[np.ndarray, np.ndarray]:
        points = self.to_world(np.concatenate([e.linearized() for e in self.edges]))
        return points.min(axis=0), points.max(axis=0)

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

    def translate_by(self, delta) -> "PanelDraft":
        return self.translate_to(self.translation + np.asarray(delta, dtype=np.float64))

    def rotate_by(self, rotation: np.ndarray) -> "PanelDraft":
        """Turn the panel about its pivot (the frame's origin) by a world rotation matrix."""
        self.rotation = rotation @ self.rotation
        self.autonorm()
        return self

    def mirror(self) -> "PanelDraft":
        """The panel's mirror image across the body's sagittal plane (x -> -x)."""
        flip = np.array([-1.0, 1.0])
        self.edges = [e.mirrored(flip) for e in self.edges]
        self.translation = self.translation * np.array([-1.0, 1.0, 1.0])
        reflect = np.diag([-1.0, 1.0, 1.0])
        self.rotation = reflect @ self.rotation @ reflect  # Euler (rx, ry, rz) -> (rx, -ry, -rz)
        self.autonorm()
        return self

    def center_x(self) -> "PanelDraft":
        """Put the panel's centre on the body's axis: the mean of each edge's start and 3 inner points."""
        quarters = np.array([0.0, 0.25, 0.5, 0.75])[:, None]
        points = np.concatenate([e.points(4)[:-1] if not e.straight else e.start + quarters * (e.end - e.start)
                                 for e in self.edges])
        self.translation = self.translation.copy()
        self.translation[0] -= self.to_world(points.mean(axis=0)[None])[0, 0]
        return self

    def autonorm(self) -> None:
        if float(self.normal() @ self.translation) < 0:
            self.reverse_loop()

    def reverse_loop(self) -> None:
        self.edges = [e.reversed() for e in reversed(self.edges)]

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
            "rotation": intrinsic_xyz_degrees(self.rotation).tolist(),
            "vertices": [(e.start + shift).tolist() for e in self.edges],
            "edges": edges,
        }
        if self.label:
            panel["label"] = self.label
        return panel
