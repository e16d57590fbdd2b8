"""Panel edges for the garment engine, as small value objects over numpy points (units: cm).

An edge holds absolute 2D points: its start, its end and, for a Bezier curve, its control points, for a
circular arc the arc's middle point (which, like control points, moves, turns and scales with the edge). Programs
build loops of edges in one panel frame, so moving a panel moves points, never curvature. The JSON form
(relative control points, `service.pattern.curves` convention) is produced only on assembly.

Lengths of curves come from a fine polyline of the one curve sampler (`service.pattern.curves.sample_edge`);
a split by length finds the curve parameter there and crops the Bezier exactly (de Casteljau).
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field, replace

import numpy as np

from service.pattern import curves

END_SNAP = 1e-2  # a V opening this close to an end of its edge (a share of the edge) starts or ends there
LENGTH_SAMPLES = 256  # polyline points per curve for lengths and splits by length (error << 1 mm)
LINEAR_INSIDE = 9  # inner points of a curve where GarmentCode takes bounding boxes of linearized edges

_keys = itertools.count()


def new_key() -> int:
    return next(_keys)


@dataclass(frozen=True, eq=False)  # eq=False: numpy fields; edges are told apart by identity
class Edge:
    """A straight edge (no controls), a quadratic/cubic Bezier (1 or 2 absolute control points), or a circular
    arc (`arc`; its one control is the point halfway along the arc)."""

    start: np.ndarray  # (2,)
    end: np.ndarray  # (2,)
    controls: np.ndarray = field(default_factory=lambda: np.zeros((0, 2)))  # (k, 2), k in {0, 1, 2}
    label: str = ""
    arc: bool = False
    # Which logical edge this is: kept when the edge is moved, reversed or labelled, new for each piece of a
    # split. Interfaces and stitches refer to edges by key, so they survive every change of the loop.
    key: int = field(default_factory=new_key)

    @property
    def curve_type(self) -> str:
        if self.arc:
            return curves.CIRCLE
        return (curves.STRAIGHT, curves.QUADRATIC, curves.CUBIC)[len(self.controls)]

    @property
    def straight(self) -> bool:
        return not len(self.controls)

    def relative_params(self) -> list:
        """The JSON curvature params: [[t, s]] or [[t1, s1], [t2, s2]] relative to start -> end, or for an arc
        [radius, large_arc, right]."""
        if self.arc:
            radius, large_arc, right = curves.circle_from_points(self.start, self.end, self.controls[0])
            return [radius, int(large_arc), int(right)]
        return curves.absolute_to_relative(self.start, self.end, self.controls).tolist()

    def points(self, n: int = LENGTH_SAMPLES) -> np.ndarray:
        """Points along the edge (m, 2), start and end included."""
        params = None if self.straight else self.relative_params()
        return curves.sample_edge(self.start, self.end, self.curve_type, params, n)

    def linearized(self) -> np.ndarray:
        """Start, LINEAR_INSIDE evenly spaced curve points (curves only), end: (m, 2)."""
        if self.straight:
            return np.stack([self.start, self.end])
        return self.points(LINEAR_INSIDE + 1)

    def length(self) -> float:
        if self.straight or self.arc:
            return curves.edge_length(self.start, self.end, self.curve_type, None if self.straight else self.relative_params())
        return float(np.sum(np.hypot(*np.diff(self.points(), axis=0).T)))

    def reversed(self) -> "Edge":
        return replace(self, start=self.end, end=self.start, controls=self.controls[::-1].copy())

    def moved(self, shift: np.ndarray) -> "Edge":
        return replace(self, start=self.start + shift, end=self.end + shift, controls=self.controls + shift)

    def mirrored(self, flip: np.ndarray) -> "Edge":
        """Reflected by the axis scaling `flip` (e.g. (-1, 1)): points, controls and arc middles alike."""
        return replace(self, start=self.start * flip, end=self.end * flip, controls=self.controls * flip)

    def labelled(self, label: str) -> "Edge":
        return replace(self, label=label)


def line(start, end, label: str = "") -> Edge:
    return Edge(np.asarray(start, dtype=np.float64), np.asarray(end, dtype=np.float64), label=label)


def polyline(*points) -> list[Edge]:
    """Straight edges through the points in order (not closed)."""
    return [line(a, b) for a, b in zip(points[:-1], points[1:])]


def quadratic(start, end, control) -> Edge:
    return Edge(np.asarray(start, dtype=np.float64), np.asarray(end, dtype=np.float64),
                np.asarray(control, dtype=np.float64).reshape(1, 2))


def arc_from_radius(start, end, radius: float, large_arc: bool = False, right: bool = True) -> Edge:
    """The circular arc of `radius` from start to end; `right`: it bulges to the right of start -> end."""
    start, end = np.asarray(start, dtype=np.float64), np.asarray(end, dtype=np.float64)
    chord = float(np.hypot(*(end - start)))
    to_center = np.sqrt(max(radius**2 - chord**2 / 4, 0.0))
    sagitta = radius + to_center if large_arc else radius - to_center  # chord middle -> arc middle
    left = curves.left_normal(end - start) / chord
    middle = (start + end) / 2 + (-sagitta if right else sagitta) * left
    return Edge(start, end, middle[None], arc=True)


def arc_through(start, end, point) -> Edge:
    """The circular arc from start to end through `point`."""
    start, end, point = (np.asarray(v, dtype=np.float64) for v in (start, end, point))
    radius, large_arc, right = curves.circle_from_points(start, end, point)
    return arc_from_radius(start, end, radius, large_arc, right)


def arc_point(edge: Edge, fraction: float) -> np.ndarray:
    """The point at `fraction` of an arc's length (its parameter: arcs run at constant speed)."""
    radius, large_arc, right = edge.relative_params()
    center, a0, sweep = curves.circle_arc_angles(edge.start, edge.end, radius, bool(large_arc), bool(right))
    r = float(np.hypot(*(edge.start - center)))
    angle = a0 + sweep * fraction
    return center + r * np.array([np.cos(angle), np.sin(angle)])


def curve_from_tangent(start, end, *, start_tangent=None, end_tangent=None, guess=(0.5, 0.0)) -> Edge:
    """A quadratic Bezier from start to end leaving start along `start_tangent` or arriving along `end_tangent`.

    With both tangents the control point is where the tangent lines meet. One tangent leaves a ray of valid
    control points; we take the point on it as far from the pinned end as
    the relative `guess` (t, s) is -- where an angle-only fit started at the guess ends up -- so the curve is
    as close to the designer's guess as the tangent allows.
    """
    start, end = np.asarray(start, dtype=np.float64), np.asarray(end, dtype=np.float64)
    guess_point = curves.relative_to_absolute(start, end, np.asarray(guess, dtype=np.float64).reshape(1, 2))[0]
    if start_tangent is not None and end_tangent is not None:  # both: where the two tangent lines meet
        t0 = np.asarray(start_tangent, dtype=np.float64)
        t1 = np.asarray(end_tangent, dtype=np.float64)
        a, _ = np.linalg.solve(np.stack([t0, t1], axis=1), end - start)  # start + a t0 = end - b t1
        return quadratic(start, end, start + a * t0)
    if end_tangent is not None:
        direction = np.asarray(end_tangent, dtype=np.float64) / np.linalg.norm(end_tangent)
        control = end - np.linalg.norm(guess_point - end) * direction
    elif start_tangent is not None:
        direction = np.asarray(start_tangent, dtype=np.float64) / np.linalg.norm(start_tangent)
        control = start + np.linalg.norm(guess_point - start) * direction
    else:
        raise ValueError("curve_from_tangent needs a start or an end tangent")
    return quadratic(start, end, control)


def _bezier_crop(polygon: np.ndarray, t0: float, t1: float) -> np.ndarray:
    """The control polygon (k, 2) of the Bezier restricted to parameters [t0, t1] (de Casteljau, twice)."""

    def split(poly: np.ndarray, t: float) -> tuple[np.ndarray, np.ndarray]:
        left, right, points = [poly[0]], [poly[-1]], poly
        while len(points) > 1:
            points = (1 - t) * points[:-1] + t * points[1:]
            left.append(points[0])
            right.append(points[-1])
        return np.array(left), np.array(right[::-1])

    _, tail = split(polygon, t0)
    if t1 >= 1.0:
        return tail
    head, _ = split(tail, (t1 - t0) / (1 - t0))
    return head


def split_by_length(edge: Edge, fractions) -> list[Edge]:
    """The edge cut into consecutive pieces whose lengths are the given fractions (summing to 1) of its length."""
    cumulative = np.cumsum(np.asarray(fractions, dtype=np.float64))[:-1]
    if edge.arc:
        return sub_arcs(edge, [0.0, *cumulative.tolist(), 1.0])
    if edge.straight:
        cuts = [edge.start + f * (edge.end - edge.start) for f in cumulative]
        points = [edge.start, *cuts, edge.end]
        return [replace(edge, start=a, end=b, key=new_key()) for a, b in zip(points[:-1], points[1:])]
    table, along, _ = _bezier_table(edge)
    bounds = [0.0, *np.interp(cumulative * along[-1], along, table).tolist(), 1.0]
    pieces = [replace(_sub_edge(edge, t0, t1), key=new_key()) for t0, t1 in zip(bounds[:-1], bounds[1:])]
    # The pieces share their cut points exactly, and the outer ends stay the edge's own.
    pieces[0] = replace(pieces[0], start=edge.start)
    pieces[-1] = replace(pieces[-1], end=edge.end)
    for k in range(1, len(pieces)):
        pieces[k] = replace(pieces[k], start=pieces[k - 1].end)
    return pieces


def sub_arcs(edge: Edge, bounds: list[float]) -> list[Edge]:
    """The arc between consecutive fractions of its length (0 and 1 are its own ends): arcs of the same circle."""
    points = [edge.start if f <= 0 else edge.end if f >= 1 else arc_point(edge, f) for f in bounds]
    middles = [arc_point(edge, (a + b) / 2) for a, b in zip(bounds[:-1], bounds[1:])]
    return [replace(edge, start=a, end=b, controls=m[None], key=new_key())
            for a, b, m in zip(points[:-1], points[1:], middles)]


def right_normal(edge: Edge) -> np.ndarray:
    """Unit vector to the right of start -> end, (dy, -dx) / length."""
    d = edge.end - edge.start
    return np.array([d[1], -d[0]]) / np.hypot(*d)


def insert_v(edge: Edge, center: float, width: float, depth: float, right: bool = True) -> tuple[list[Edge], list[Edge]]:
    """A V (dart, slit or cut) into a straight edge or an arc at distance `center` along it: its opening is a
    chord `width` wide, its tip `depth` from the chord's middle to the right (or left) of the edge's direction.
    Returns (the edge's pieces in order, the two legs of the V).

    A V that opens within END_SNAP of an end of the edge (a share of the edge, as GarmentCode's tolerance)
    starts or ends exactly there, leaving no sliver; the V keeps its shape, turned to the snapped opening."""
    length = edge.length()
    if edge.straight:
        u = (edge.end - edge.start) / length
        first, second = edge.start + (center - width / 2) * u, edge.start + (center + width / 2) * u
        bounds = ((center - width / 2) / length, (center + width / 2) / length)
    elif edge.arc:
        radius = edge.relative_params()[0]
        half = np.arcsin(min(width / (2 * radius), 1.0)) * radius / length  # half the opening, as a share of the arc
        bounds = (center / length - half, center / length + half)
        first, second = arc_point(edge, bounds[0]), arc_point(edge, bounds[1])
    else:  # a Bezier: the opening's ends as far along the curve on either side of the centre, chord = width
        params, along, points = _bezier_table(edge)
        lo, hi = 0.0, length
        for _ in range(40):  # bisection on the half-length h: the chord grows with h on a gentle curve
            h = (lo + hi) / 2
            a, b = (np.array([np.interp(center + sign * h, along, points[:, i]) for i in (0, 1)]) for sign in (-1, 1))
            lo, hi = (h, hi) if np.hypot(*(b - a)) < width else (lo, h)
        bounds = tuple(float(np.interp(center + sign * h, along, params)) for sign in (-1, 1))
        first, second = (bezier_point(edge, t) for t in bounds)
    at_start, at_end = bounds[0] <= END_SNAP, bounds[1] >= 1 - END_SNAP
    first = edge.start if at_start else first
    second = edge.end if at_end else second
    direction = line(first, second)
    tip = first + width / 2 * (second - first) / direction.length() + (depth if right else -depth) * right_normal(direction)
    legs = [line(first, tip), line(tip, second)]
    pieces = []
    if not at_start:
        pieces.append(replace(_sub_edge(edge, 0.0, bounds[0]), end=first, key=new_key()))
    pieces += legs
    if not at_end:
        pieces.append(replace(_sub_edge(edge, bounds[1], 1.0), start=second, key=new_key()))
    return pieces, legs


def _sub_edge(edge: Edge, t0: float, t1: float) -> Edge:
    """The edge between two of its parameters (a share of the length for lines and arcs)."""
    if edge.arc:
        return sub_arcs(edge, [t0, t1])[0]
    if edge.straight:
        return replace(edge, start=edge.start + t0 * (edge.end - edge.start), end=edge.start + t1 * (edge.end - edge.start))
    crop = _bezier_crop(np.vstack([edge.start, edge.controls, edge.end]), t0, t1)
    return replace(edge, start=crop[0], end=crop[-1], controls=crop[1:-1])


def _bezier_table(edge: Edge) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(parameters, arc length at each, points (m, 2)) along a Bezier edge, LENGTH_SAMPLES fine."""
    points = edge.points()
    along = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(points, axis=0).T))])
    return np.linspace(0.0, 1.0, len(points)), along, points


def bezier_point(edge: Edge, t: float) -> np.ndarray:
    return curves.bezier_points(np.vstack([edge.start, edge.controls, edge.end]), np.array([t]))[0]


def with_end(edge: Edge, end) -> Edge:
    """The edge with its end moved and its curvature kept relative to the new chord (as GarmentCode keeps it)."""
    end = np.asarray(end, dtype=np.float64)
    if edge.straight:
        return replace(edge, end=end)
    relative = curves.absolute_to_relative(edge.start, edge.end, edge.controls)
    return replace(edge, end=end, controls=curves.relative_to_absolute(edge.start, end, relative))


def with_start(edge: Edge, start) -> Edge:
    return with_end(edge.reversed(), start).reversed()
