"""Edge geometry in GarmentCode's convention, as pure functions over numpy arrays (units: cm).

A relative control point (t, s) of an edge from `start` to `end` sits at
    start + t * (end - start) + s * left_normal,   left_normal = (-dy, dx) of (end - start)
so `s` is a fraction of the edge length. A circular arc is given by its radius (cm) and two flags:
`large_arc` picks the longer of the two arcs through the endpoints, and `right` means the arc bulges to
the right of start -> end (the side of (dy, -dx)).
"""

from __future__ import annotations

import math
from functools import lru_cache

import numpy as np

STRAIGHT, QUADRATIC, CUBIC, CIRCLE = "straight", "quadratic", "cubic", "circle"
CURVE_TYPES = (STRAIGHT, QUADRATIC, CUBIC, CIRCLE)


def left_normal(vector: np.ndarray) -> np.ndarray:
    """(-dy, dx): the edge vector turned 90 degrees counterclockwise, same length."""
    return np.stack([-vector[..., 1], vector[..., 0]], axis=-1)


def relative_to_absolute(start: np.ndarray, end: np.ndarray, relative: np.ndarray) -> np.ndarray:
    """Control points (k, 2) in relative edge coordinates -> absolute 2D points (k, 2)."""
    edge = end - start
    return start + relative[..., :1] * edge + relative[..., 1:2] * left_normal(edge)


def absolute_to_relative(start: np.ndarray, end: np.ndarray, points: np.ndarray) -> np.ndarray:
    """Absolute 2D control points (k, 2) -> relative edge coordinates (k, 2); the inverse of `relative_to_absolute`."""
    edge = end - start
    length_sq = float(edge @ edge)
    offset = points - start
    return np.stack([offset @ edge, offset @ left_normal(edge)], axis=-1) / length_sq


def circle_center(start: np.ndarray, end: np.ndarray, radius, large_arc, right) -> np.ndarray:
    """The centre (..., 2) of the arc of `radius` from start to end; the radius is clamped to half the chord if shorter.

    Broadcasts: start, end (..., 2); radius, large_arc, right (...) or scalars.
    """
    start, end = np.asarray(start, dtype=np.float64), np.asarray(end, dtype=np.float64)
    radius = np.asarray(radius, dtype=np.float64)[..., None]  # (..., 1)
    large_arc, right = np.asarray(large_arc, dtype=bool)[..., None], np.asarray(right, dtype=bool)[..., None]
    chord = end - start  # (..., 2)
    length = np.hypot(chord[..., :1], chord[..., 1:])  # (..., 1)
    bulge_dir = np.where(right, -1.0, 1.0) * left_normal(chord) / length  # (..., 2)
    half = length / 2.0
    height = np.sqrt(np.maximum(radius * radius - half * half, 0.0))  # (..., 1)
    # A small arc has its centre on the side away from the bulge, a large arc on the bulge side.
    return (start + end) / 2.0 + bulge_dir * np.where(large_arc, height, -height)


def circle_arc_angles(start: np.ndarray, end: np.ndarray, radius, large_arc, right):
    """(centre (..., 2), start angle (...), signed sweep (...)) in radians; the sweep is negative when the arc
    runs clockwise. Broadcasts as `circle_center`; scalar inputs give scalar angles."""
    center = circle_center(start, end, radius, large_arc, right)  # (..., 2)
    start, end = np.asarray(start, dtype=np.float64), np.asarray(end, dtype=np.float64)
    a0 = np.arctan2(start[..., 1] - center[..., 1], start[..., 0] - center[..., 0])  # (...)
    a1 = np.arctan2(end[..., 1] - center[..., 1], end[..., 0] - center[..., 0])
    sweep = (a1 - a0) % (2 * np.pi)  # counterclockwise sweep in [0, 2pi)
    # Walking counterclockwise around the centre keeps the centre on the left: the arc then bulges right.
    sweep = np.where(np.asarray(right, dtype=bool), sweep, sweep - 2 * np.pi)
    return center, a0[()], sweep[()]


def circle_from_points(start: np.ndarray, end: np.ndarray, through: np.ndarray):
    """The (radius, large_arc, right) of the arc from start to end through a third point."""
    a = start - through
    b = end - through
    det = 2.0 * (a[0] * b[1] - a[1] * b[0])
    aa, bb = a @ a, b @ b
    center = through + np.array([(b[1] * aa - a[1] * bb) / det, (a[0] * bb - b[0] * aa) / det])
    radius = float(np.hypot(*(start - center)))
    chord = end - start
    side = float(left_normal(chord) @ (through - (start + end) / 2.0))
    right = side < 0
    center_side = float(left_normal(chord) @ (center - (start + end) / 2.0))
    large_arc = (center_side < 0) == right  # the centre lies on the bulge side only for the large arc
    return radius, bool(large_arc), bool(right)


def bernstein(degree: int, t: np.ndarray) -> np.ndarray:
    """The Bernstein polynomials of `degree` at parameters t (m,): (m, degree + 1); exact 0/1 at t = 0 and 1."""
    tt = np.asarray(t, dtype=np.float64)[:, None]  # (m, 1)
    k = np.arange(degree + 1)  # (degree+1,)
    binomials = np.array([math.comb(degree, int(i)) for i in k], dtype=np.float64)
    return binomials * tt**k * (1.0 - tt) ** (degree - k)


@lru_cache(maxsize=64)
def _even_bernstein(degree: int, n: int) -> np.ndarray:
    """`bernstein` at n + 1 evenly spaced parameters, cached read-only: every outline uses the same few."""
    basis = bernstein(degree, np.linspace(0.0, 1.0, n + 1))
    basis.setflags(write=False)
    return basis


def bezier_points(control: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Points of the Bezier curve with control polygon (k, 2) at parameters t (m,) -> (m, 2)."""
    return bernstein(control.shape[0] - 1, t) @ control


def sample_edges(starts: np.ndarray, ends: np.ndarray, curve_types, params, n: int = 16) -> list[np.ndarray]:
    """Points along each of E edges from start to end inclusive: (2, 2) straight, (n + 1, 2) curved.

    starts, ends: (E, 2) cm; curve_types: E names; params: E curvature parameters as in the JSON (see
    `sample_edge`). Beziers of one degree are evaluated together (one Bernstein matrix product), which is
    what makes outlines of whole panels cheap.
    """
    starts = np.asarray(starts, dtype=np.float64).reshape(-1, 2)
    ends = np.asarray(ends, dtype=np.float64).reshape(-1, 2)
    chords = np.stack([starts, ends], axis=1)  # (E, 2, 2): a straight edge's points
    points: list[np.ndarray] = list(chords)
    by_degree: dict[int, list[int]] = {}
    circles: list[int] = []
    for k, curve_type in enumerate(curve_types):
        if curve_type == STRAIGHT:
            continue
        elif curve_type in (QUADRATIC, CUBIC):
            by_degree.setdefault(2 if curve_type == QUADRATIC else 3, []).append(k)
        elif curve_type == CIRCLE:
            circles.append(k)
        else:
            raise ValueError(f"unknown curvature type {curve_type!r}")
    for degree, rows in by_degree.items():
        s, e = starts[rows], ends[rows]  # (q, 2)
        relative = np.asarray([params[k] for k in rows], dtype=np.float64).reshape(len(rows), degree - 1, 2)
        controls = relative_to_absolute(s[:, None], e[:, None], relative)  # (q, degree-1, 2)
        polygon = np.concatenate([s[:, None], controls, e[:, None]], axis=1)  # (q, degree+1, 2)
        curve = np.einsum("mk,qkd->qmd", _even_bernstein(degree, n), polygon)  # (q, n+1, 2)
        for k, row_points in zip(rows, curve):
            points[k] = row_points
    if circles:
        arcs = _circle_points(starts[circles], ends[circles], [params[k] for k in circles], n)  # (c, n+1, 2)
        for k, row_points in zip(circles, arcs):
            points[k] = row_points
    return points


def _circle_points(starts: np.ndarray, ends: np.ndarray, params, n: int) -> np.ndarray:
    """Points (c, n + 1, 2) along c arcs from starts (c, 2) to ends (c, 2); params: c [radius, large_arc, right]."""
    flat = np.asarray([[float(p[0]), float(p[1]), float(p[2])] for p in params]).reshape(-1, 3)  # (c, 3)
    center, a0, sweep = circle_arc_angles(starts, ends, flat[:, 0], flat[:, 1] != 0, flat[:, 2] != 0)  # (c, 2), (c,), (c,)
    r = np.hypot(*(starts - center).T)[:, None, None]  # (c, 1, 1)
    angles = a0[:, None] + sweep[:, None] * np.linspace(0.0, 1.0, n + 1)  # (c, n+1)
    points = center[:, None] + r * np.stack([np.cos(angles), np.sin(angles)], axis=-1)  # (c, n+1, 2)
    points[:, 0], points[:, -1] = starts, ends  # the clamped radius must not move the endpoints
    return points


def sample_edge(start, end, curve_type: str, params, n: int = 16) -> np.ndarray:
    """Points along an edge from start to end inclusive: (2, 2) for a straight edge, (n + 1, 2) for a curve.

    `params` is the curvature as in the JSON: [[t, s]] quadratic, [[t1, s1], [t2, s2]] cubic, [radius, large_arc, right] circle.
    """
    return sample_edges(np.asarray(start)[None], np.asarray(end)[None], [curve_type], [params], n)[0]


def edge_length(start, end, curve_type: str, params, n: int = 64) -> float:
    """Length of an edge in cm: exact for lines and arcs, a fine polyline for Beziers."""
    start = np.asarray(start, dtype=np.float64)
    end = np.asarray(end, dtype=np.float64)
    if curve_type == STRAIGHT:
        return float(np.hypot(*(end - start)))
    if curve_type == CIRCLE:
        _, _, sweep = circle_arc_angles(start, end, float(params[0]), bool(params[1]), bool(params[2]))
        chord = float(np.hypot(*(end - start)))
        radius = max(float(params[0]), chord / 2.0)
        return float(abs(sweep) * radius)
    points = sample_edge(start, end, curve_type, params, n)
    return float(np.sum(np.hypot(*np.diff(points, axis=0).T)))
