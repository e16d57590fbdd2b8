"""Shapes cut into a bodice's corners: the seven necklines (from the centre line at (0, 0), down and out) and
the three armholes (from the side seam at (0, 0), up and in)."""

from __future__ import annotations

import numpy as np

from service.pattern import curves

from .component import UnsupportedDesign
from .edges import Edge, arc_from_radius, arc_through, line, polyline, split_by_length


def bezier(start, end, relative) -> Edge:
    start, end = np.asarray(start, dtype=np.float64), np.asarray(end, dtype=np.float64)
    controls = curves.relative_to_absolute(start, end, np.asarray(relative, dtype=np.float64).reshape(-1, 2))
    return Edge(start, end, controls)


def _arc_by_angle(start, end, angle: float, right: bool) -> Edge:
    """The arc from start to end spanning `angle` radians (> pi: the long way round)."""
    chord = float(np.hypot(*(np.asarray(end, dtype=np.float64) - np.asarray(start, dtype=np.float64))))
    short = 2 * np.pi - angle if angle > np.pi else angle  # the angle of the shorter arc on the same circle
    return arc_from_radius(start, end, chord / (2 * np.sin(short / 2)), large_arc=angle > np.pi, right=right)


def neckline(kind: str, depth: float, width: float, angle: float, flip: bool, x: float, y: float) -> list[Edge]:
    """Half a neckline of `width` (the whole opening) and `depth`, from the centre top (0, 0)."""
    corner = [width / 2, -depth]
    if kind == "VNeckHalf":
        return [line([0, 0], corner)]
    if kind == "SquareNeckHalf":
        return polyline([0, 0], [0, -depth], corner)
    if kind == "TrapezoidNeckHalf":
        if abs(angle - 180) < 1 or abs(angle) < 1:
            return [line([0, 0], corner)]
        bottom_x = -depth * np.cos(np.deg2rad(angle)) / np.sin(np.deg2rad(angle))
        return [line([0, 0], corner)] if bottom_x > width / 2 else polyline([0, 0], [bottom_x, -depth], corner)
    if kind == "CurvyNeckHalf":
        sign = -1 if flip else 1
        return [bezier([0, 0], corner, [[0.4, sign * 0.3], [0.8, -sign * 0.3]])]
    if kind == "CircleArcNeckHalf":
        return [_arc_by_angle([0, 0], corner, np.deg2rad(angle), right=not flip)]
    if kind == "CircleNeckHalf":  # half of the arc through both top corners and the bottom of the opening
        return [split_by_length(arc_through([0, 0], [width, 0], corner), [0.5, 0.5])[0]]
    if kind == "Bezier2NeckHalf":
        return [bezier([0, 0], corner, [[x, (1 if flip else -1) * y]])]
    raise UnsupportedDesign(f"neckline {kind!r} has no program yet")


def armhole(kind: str, inclination: float, width: float, smoothing: float) -> list[Edge]:
    """The armhole cut-out from the side seam (0, 0) up and in to the shoulder (`inclination`, `width`)."""
    if kind == "ArmholeSquare":
        return polyline([0, 0], [inclination, 0], [inclination, width])
    if kind == "ArmholeAngle":
        return polyline([0, 0], [inclination * (1 - smoothing), smoothing * width], [inclination, width])
    if kind == "ArmholeCurve":
        return [bezier([inclination, width], [0, 0], [[0.5, 0.2], [0.8, 0.35]]).reversed()]
    raise UnsupportedDesign(f"armhole {kind!r} has no program yet")
