"""Necklines drawn in the shape a prompt asks for.

The denoiser hardly follows neckline words (docs/results.md, sessions 10 and 24: asked for a round neckline, it
draws a V or an arc off the midline), and the auto-encoder blurs what tells two necklines apart: a round
neckline's arc is centred on the body's midline, a scoop's is not; a square neckline drops vertically from the
shoulder, a trapezoid's slants. So the pipeline redraws each asked-for neckline between the endpoints the
generator gave it, in GarmentCode's shapes:

- V: one straight edge from the shoulder to the centre front (VNeckHalf);
- round: one circular arc centred on the midline (CircleNeckHalf);
- scoop: one circular arc of SCOOP_ARC_DEG off the midline (CircleArcNeckHalf);
- curved: one quadratic Bezier whose control point is the corner below the shoulder (Bezier2NeckHalf);
- wavy: one cubic Bezier (CurvyNeckHalf);
- square: a vertical drop from the shoulder, then straight to the centre front (SquareNeckHalf);
- trapezoid: a drop slanted TRAPEZOID_DEG towards the midline, then straight to the centre front (TrapezoidNeckHalf).

A neckline already of the asked shape is left as it is, as is one sewn to a collar or hood (its length must match
the piece sewn to it), one whose new shape would cross the panel's other edges, and one whose new shape would not
read as asked.
"""

from __future__ import annotations

import numpy as np

from ..pattern import curves
from ..pattern.geometry import polygon_area
from ..pattern.placement import euler_to_matrix
from ..pattern.spec import Specification, parse_specification, specification_to_dict
from ..pattern.validation import validate_specification
from .attributes import GarmentAttributes, panel_neckline

TRAPEZOID_DEG = 10.0  # the drop of a trapezoid neckline from the vertical (exact GarmentCode ones: 1-20, median 11)
SCOOP_ARC_DEG = 90.0  # the angle a scoop's arc spans (CircleArcNeckHalf's default)
SCOOP_NARROW_ARC_DEG = 60.0  # where a 90-degree arc would be centred on the midline, and so round
MIN_SCOOP_OFFSET_CM = 2.0  # a scoop's centre this far off the midline at least (a round one's is within 0.5 cm)
WAVY_CONTROLS = ((0.3, 0.3), (0.7, -0.08))  # the cubic's control points in edge coordinates, bulge side positive

ONE_EDGE = ("V", "round", "scoop", "curved", "wavy")
TWO_EDGES = ("square", "trapezoid")
# The torso panels and neckline label each asked-for field shapes (the left back only on a symmetric bodice).
NECKLINE_PANELS = {
    "neckline": (("right_ftorso", "right_collar"),),
    "left_neckline": (("left_ftorso", "left_collar"),),
    "back_neckline": (("right_btorso", "right_collar"), ("left_btorso", "left_collar")),
}


def shape_necklines(spec: Specification, asked: GarmentAttributes) -> tuple[Specification, list[str]]:
    """(the pattern with each neckline `asked` names in that shape, what was changed: 'right_ftorso: V -> round').
    The pattern is returned as given when nothing changed."""
    document = specification_to_dict(spec)
    changes, problems = [], None
    for field, places in NECKLINE_PANELS.items():
        style = getattr(asked, field)
        if style is None:
            continue
        for name, label in places:
            if field == "back_neckline" and name.startswith("left_") and asked.asymmetric:
                continue  # an asymmetric bodice's left half is its own design, and no field names its back
            before = panel_neckline(spec, name, label)
            if before is None or before == style:
                continue
            trial = _reshaped(document, name, label, style)
            if trial is None:
                continue
            shaped = parse_specification(trial)
            if panel_neckline(shaped, name, label) != style:
                continue  # a shape the rules would not read as asked is not kept
            problems = {str(p) for p in validate_specification(spec)} if problems is None else problems
            found = {str(p) for p in validate_specification(shaped)}
            if found - problems:
                continue  # the new neckline crosses the panel's other edges: the drawn one stays
            document, spec, problems = trial, shaped, found
            changes.append(f"{name}: {before} -> {style}")
    return spec, changes


class _Frame:
    """A panel's plane against the body: world x and y of its 2D points (x = 0 is the midline, y is up)."""

    def __init__(self, panel: dict):
        rotation = euler_to_matrix(panel["rotation"])
        self.axes = rotation[:2, :2]  # (2, 2): rows map a panel point to world x and y
        self.offset = np.asarray(panel["translation"][:2], dtype=np.float64)

    def world(self, point: np.ndarray) -> np.ndarray:
        return self.axes @ point + self.offset  # (2,) world x, y

    def local(self, world_xy: np.ndarray) -> np.ndarray | None:
        """The panel point at a world x and y, or None where the panel's plane is edge-on to the body's front."""
        if abs(np.linalg.det(self.axes)) < 0.5:  # torso panels face the front or back: |det| = 1
            return None
        return np.linalg.solve(self.axes, np.asarray(world_xy, dtype=np.float64) - self.offset)


def _reshaped(document: dict, name: str, label: str, style: str) -> dict | None:
    """A copy of the specification document with one panel's neckline redrawn, or None where it cannot be."""
    pattern = document["pattern"]
    panel = pattern["panels"][name]
    ks = [k for k, edge in enumerate(panel["edges"]) if edge.get("label") == label]
    stitched = {(side["panel"], side["edge"]) for stitch in pattern["stitches"] for side in stitch[:2]}
    if not ks or len(ks) > 2 or any((name, k) in stitched for k in ks):
        return None
    if len(ks) == 2 and (ks[1] != ks[0] + 1 or panel["edges"][ks[0]]["endpoints"][1] != panel["edges"][ks[1]]["endpoints"][0]):
        return None  # two edges that are not one run of the outline (across its first vertex): left as drawn
    frame = _Frame(panel)
    vertices = np.asarray(panel["vertices"], dtype=np.float64)  # (n, 2)
    first, last = panel["edges"][ks[0]]["endpoints"][0], panel["edges"][ks[-1]]["endpoints"][1]
    # The centre front end lies on the midline, the shoulder end off it.
    shoulder, front = (first, last) if abs(frame.world(vertices[first])[0]) > abs(frame.world(vertices[last])[0]) else (last, first)
    S, C = frame.world(vertices[shoulder]), frame.world(vertices[front])  # world (x, y)
    inward = -np.sign(S[0]) if S[0] != 0 else 0.0  # from the shoulder towards the midline
    if inward == 0.0 or S[1] <= C[1]:
        return None  # a neckline must fall from the shoulder to the centre front
    document = {**document, "pattern": {**pattern, "panels": dict(pattern["panels"]), "stitches": [list(s) for s in pattern["stitches"]]}}
    panel = {**panel, "vertices": [list(v) for v in panel["vertices"]], "edges": [dict(e) for e in panel["edges"]]}
    document["pattern"]["panels"][name] = panel
    if style in TWO_EDGES:
        drop = 0.0 if style == "square" else np.tan(np.radians(TRAPEZOID_DEG)) * (S[1] - C[1])
        corner = frame.local(np.array([S[0] + inward * drop, C[1]]))
        if corner is None:
            return None
        if len(ks) == 1:
            _split_edge(document, name, ks[0], corner)
        else:
            panel["vertices"][panel["edges"][ks[0]]["endpoints"][1]] = corner.tolist()
        for k in (ks[0], ks[0] + 1):
            panel["edges"][k].pop("curvature", None)
            panel["edges"][k]["label"] = label
        return document
    if len(ks) == 2:
        _merge_edges(document, name, ks[0])
    edge = panel["edges"][ks[0]]
    vertices = np.asarray(panel["vertices"], dtype=np.float64)
    start, end = vertices[edge["endpoints"][0]], vertices[edge["endpoints"][1]]
    below_shoulder = frame.local(np.array([S[0], C[1]]))  # the square neckline's corner: a curved one's control
    curvature = _one_edge_curvature(frame, start, end, style, _interior_sign(vertices, panel["edges"]), below_shoulder)
    if curvature is False:
        return None
    edge.pop("curvature", None)
    if curvature is not None:
        edge["curvature"] = curvature
    edge["label"] = label
    return document


def _interior_sign(vertices: np.ndarray, edges: list[dict]) -> float:
    """+1 where the panel lies to the left of its edges (a counterclockwise outline), -1 to the right."""
    return 1.0 if polygon_area(vertices[[e["endpoints"][0] for e in edges]]) > 0 else -1.0


def _one_edge_curvature(frame: _Frame, start: np.ndarray, end: np.ndarray, style: str, interior: float,
                        below_shoulder: np.ndarray | None):
    """The curvature dict of a one-edge neckline from start to end (panel points), None for a straight one, or
    False where the shape cannot be drawn. A curved neckline bulges into the panel: it opens the neck wider than
    the V between the same points. `below_shoulder`: the panel point below the shoulder end at the centre front's
    height (None where the panel is edge-on), a curved neckline's control point."""
    if style == "V":
        return None
    chord = end - start
    length = float(np.hypot(*chord))
    if length < 1e-6:
        return False
    bulge_right = interior < 0  # the arc's bulge on the panel's side of the chord
    if style == "round":
        center = _midline_center(frame, start, end)
        if center is None:
            return False
        radius = float(np.hypot(*(center - start)))
        side = float(curves.left_normal(chord) @ (center - (start + end) / 2.0))
        right = side > 0  # a small arc bulges away from its centre
        if right != bulge_right:
            return False  # the midline's circle would cut into the neck, not open it
        return {"type": "circle", "params": [radius, 0, int(right)]}
    if style == "scoop":
        for angle in (SCOOP_ARC_DEG, SCOOP_NARROW_ARC_DEG):
            radius = length / (2.0 * np.sin(np.radians(angle) / 2.0))
            center = curves.circle_center(start, end, radius, False, bulge_right)
            if abs(frame.world(center)[0]) >= MIN_SCOOP_OFFSET_CM:
                return {"type": "circle", "params": [float(radius), 0, int(bulge_right)]}
        return False
    if style == "curved":
        if below_shoulder is None:
            return False
        control = curves.absolute_to_relative(start, end, below_shoulder[None])[0]
        if np.sign(control[1]) != interior:
            return False
        return {"type": "quadratic", "params": [control.tolist()]}
    if style == "wavy":
        return {"type": "cubic", "params": [[x, interior * y] for x, y in WAVY_CONTROLS]}
    raise ValueError(f"not a one-edge neckline: {style!r}")


def _midline_center(frame: _Frame, start: np.ndarray, end: np.ndarray) -> np.ndarray | None:
    """The panel point on the body's midline (world x = 0) as far from start as from end, or None."""
    # On the chord's perpendicular bisector: mid + s n; on the midline: a . (mid + s n) + offset_x = 0.
    mid, normal = (start + end) / 2.0, curves.left_normal(end - start)
    ax = frame.axes[0]
    rate = float(ax @ normal)
    if abs(rate) < 1e-9:
        return None
    s = -(float(ax @ mid) + frame.offset[0]) / rate
    return mid + s * normal


def _split_edge(document: dict, name: str, k: int, point: np.ndarray) -> None:
    """Edge k of a panel becomes two through a new vertex at `point`; stitches on its later edges follow them."""
    panel = document["pattern"]["panels"][name]
    panel["vertices"].append(point.tolist())
    new = len(panel["vertices"]) - 1
    a, b = panel["edges"][k]["endpoints"]
    panel["edges"][k] = {**panel["edges"][k], "endpoints": [a, new]}
    panel["edges"].insert(k + 1, {**panel["edges"][k], "endpoints": [new, b]})
    _shift_stitches(document, name, k, +1)


def _merge_edges(document: dict, name: str, k: int) -> None:
    """Edges k and k + 1 of a panel become one straight edge; their shared vertex goes."""
    panel = document["pattern"]["panels"][name]
    a, shared = panel["edges"][k]["endpoints"]
    b = panel["edges"][k + 1]["endpoints"][1]
    panel["edges"][k] = {key: v for key, v in panel["edges"][k].items() if key != "curvature"} | {"endpoints": [a, b]}
    del panel["edges"][k + 1]
    del panel["vertices"][shared]
    for edge in panel["edges"]:
        edge["endpoints"] = [v - (v > shared) for v in edge["endpoints"]]
    _shift_stitches(document, name, k, -1)


def _shift_stitches(document: dict, name: str, k: int, by: int) -> None:
    """Stitch sides on a panel's edges after k move by `by` (an edge was inserted or removed after k)."""
    stitches = []
    for stitch in document["pattern"]["stitches"]:
        sides = [dict(side) | ({"edge": side["edge"] + by} if side["panel"] == name and side["edge"] > k else {})
                 for side in stitch[:2]]
        stitches.append(sides + list(stitch[2:]))
    document["pattern"]["stitches"] = stitches
