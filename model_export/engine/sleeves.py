"""Sleeves: the armhole cut into the bodice and its inverse, the sleeve cap, on a front and a back sleeve panel.

A sleeve's cap must sew into the armhole while the sleeve rests at its angle from the body, so the cap curve
is the armhole's curve turned down by that angle, then bent (its tangents matched to the vertical at the
shoulder and to the rest direction at the underarm, its length kept to the armhole's: GarmentCode's rule,
solved here by the same least-squares fit). The front and back caps are then evened out so that both sleeve
panels share one underarm line, and each panel runs from the cap out to the wrist opening.
"""

from __future__ import annotations

from dataclasses import replace
from functools import lru_cache

import numpy as np
from scipy.optimize import minimize

from service.pattern import curves
from service.pattern.placement import euler_to_matrix

from .bands import CUFFS
from .component import Component
from .edges import Edge, _bezier_crop, line, polyline, with_end, with_start
from .interfaces import Interface
from .panel import PanelDraft
from .shapes import bezier

SLEEVE_Z = 15.0
MIN_SLEEVE_LENGTH_CM = 5.0
STANDING_MARGIN_DEG = 5.0
CAP_CONTROLS = [[0.5, 0.2], [0.8, 0.35]]  # the armhole curve, relative to (shoulder point -> underarm)
CURVATURE_SAMPLES = 50
LENGTH_SAMPLES = 64


def _rotation(angle: float) -> np.ndarray:
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s], [s, c]])


def rotate_edges(edges: list[Edge], angle: float, about=None) -> list[Edge]:
    """Edges turned by `angle` radians about `about` (default: the first edge's start)."""
    pivot = edges[0].start if about is None else np.asarray(about, dtype=np.float64)
    turn = lambda p: (p - pivot) @ _rotation(angle).T + pivot  # noqa: E731
    return [replace(e, start=turn(e.start), end=turn(e.end), controls=turn(e.controls) if len(e.controls) else e.controls)
            for e in edges]


def extend_edges(edges: list[Edge], factor: float) -> list[Edge]:
    """Stretch a chain of edges by `factor` along the line from its first start to its last end (the first start
    stays); vertices keep their distance from that line, curves follow their ends."""
    origin = edges[0].start
    axis = (edges[-1].end - origin) / np.linalg.norm(edges[-1].end - origin)
    stretch = lambda p: p + (factor - 1) * ((p - origin) @ axis) * axis  # noqa: E731
    return [with_start(with_end(e, stretch(e.end)), stretch(e.start)) for e in edges]


_BASIS_LENGTH = curves.bernstein(3, np.linspace(0.0, 1.0, LENGTH_SAMPLES))  # (L, 4): points along the cubic
_t = np.linspace(0.0, 1.0, CURVATURE_SAMPLES)[:, None]
# First and second derivatives of a cubic as matrices over its 4 control points: (C, 4) each.
_BASIS_D1 = 3 * np.hstack([-(1 - _t) ** 2, (1 - _t) ** 2 - 2 * (1 - _t) * _t, 2 * (1 - _t) * _t - _t**2, _t**2])
_BASIS_D2 = 6 * np.hstack([1 - _t, -2 * (1 - _t) + _t, (1 - _t) - 2 * _t, _t])
FD_STEP = 1.4901161193847656e-08  # scipy's forward-difference step (sqrt of float64 eps)
# Looser than scipy's defaults (ftol 2.2e-9, gtol 1e-5): the cap moves by well under a millimetre, the fit runs
# about 3x faster (benchmarks/engine_coverage.py; fidelity in docs/engine.md).
FIT_OPTIONS = {"ftol": 1e-7, "gtol": 1e-4}


def _bend_objectives(shifts: np.ndarray, polygon, target_length, direction, tangent_start, tangent_end) -> np.ndarray:
    """GarmentCode's fit of a cubic to end tangents and a length with least curvature, for k shifts at once:
    shifts (k, 5) = moves of the two controls and of the end along the chord -> the squared misses (k,)."""
    p = np.broadcast_to(polygon, (len(shifts), 4, 2)).copy()  # (k, 4, 2)
    p[:, 1] += shifts[:, 0:2]
    p[:, 2] += shifts[:, 2:4]
    p[:, 3] += shifts[:, 4:5] * direction
    points = _BASIS_LENGTH @ p  # (k, L, 2)
    length = np.sqrt((np.diff(points, axis=1) ** 2).sum(axis=2)).sum(axis=1)  # (k,)
    d0, d1 = p[:, 1] - p[:, 0], p[:, 3] - p[:, 2]  # (k, 2)
    miss0 = d0 / (np.sqrt((d0**2).sum(axis=1, keepdims=True)) + 1e-12) - tangent_start
    miss1 = d1 / (np.sqrt((d1**2).sum(axis=1, keepdims=True)) + 1e-12) - tangent_end
    first, second = _BASIS_D1 @ p, _BASIS_D2 @ p  # (k, C, 2)
    speed2 = (first**2).sum(axis=2)
    cross = np.abs(first[..., 0] * second[..., 1] - first[..., 1] * second[..., 0])
    curvature = cross / np.maximum(speed2, 1e-18) ** 1.5
    return ((length - target_length) ** 2 + (miss0**2).sum(axis=1) + (miss1**2).sum(axis=1)
            + curvature.max(axis=1) ** 2 + 0.001 * shifts[:, 4] ** 2)


def match_tangents(edge: Edge, tangent_start, tangent_end, target_length: float) -> Edge:
    """The cubic near `edge` leaving along `tangent_start`, arriving along `tangent_end`, `target_length` long
    (L-BFGS-B from no change, as GarmentCode; the objective and its forward differences in one batch)."""
    polygon = np.vstack([edge.start, edge.controls, edge.end])
    direction = (polygon[3] - polygon[0]) / np.linalg.norm(polygon[3] - polygon[0])
    t0 = np.asarray(tangent_start, dtype=np.float64) / np.linalg.norm(tangent_start)
    t1 = np.asarray(tangent_end, dtype=np.float64) / np.linalg.norm(tangent_end)
    args = (polygon, target_length, direction, t0, t1)
    steps = np.vstack([np.zeros(5), np.eye(5) * FD_STEP])  # (6, 5)

    def value_and_gradient(x):
        values = _bend_objectives(x + steps, *args)
        return values[0], (values[1:] - values[0]) / FD_STEP

    s = minimize(value_and_gradient, np.zeros(5), jac=True, method="L-BFGS-B", options=FIT_OPTIONS).x
    return Edge(polygon[0], polygon[3] + direction * s[4], np.array([polygon[1] + s[0:2], polygon[2] + s[2:4]]))


@lru_cache(maxsize=256)  # the left half of a symmetric top asks for the right's shapes again (edges are immutable)
def armhole_and_cap(inclination: float, width: float, angle: float, mix: float) -> tuple[tuple[Edge, ...], tuple[Edge, ...]]:
    """(the armhole curve cut into the bodice, from the side seam (0, 0) up to the shoulder; the sleeve cap that
    sews into it, for a sleeve resting `angle` radians from the body; `mix` turns the cap's underarm end
    toward straight down (> 0) or sideways (< 0))."""
    top = np.array([inclination, width])
    hole = bezier(top, np.zeros(2), CAP_CONTROLS)
    down = np.array([0.0, -1.0])
    flipped = [CAP_CONTROLS[0], [CAP_CONTROLS[1][0], -CAP_CONTROLS[1][1]]]
    cap = bezier(top, top + down * float(np.hypot(*top)), flipped)
    cap = rotate_edges([cap], -angle)[0]
    rotated = (cap.end - cap.start) / np.linalg.norm(cap.end - cap.start)
    target = (1 - mix) * rotated + (mix * down if mix > 0 else -mix * np.array([-1.0, 0.0]))
    cap = match_tangents(cap, down, target, hole.length())
    return (hole.reversed(),), (cap.reversed(),)


def _reflect_x_axis(edges: list[Edge]) -> list[Edge]:
    return [e.mirrored(np.array([1.0, -1.0])) for e in edges]


def _snap(edges: list[Edge], point) -> list[Edge]:
    return [e.moved(np.asarray(point) - edges[0].start) for e in edges]


def _reverse(edges: list[Edge]) -> list[Edge]:
    return [e.reversed() for e in reversed(edges)]


def even_caps(front: list[Edge], back: list[Edge], tol: float) -> tuple[list[Edge], list[Edge]]:
    """Move part of the (longer) front cap to the back so both caps span the same height on the sleeve, then turn
    each so that its underarm line is vertical (the two sleeve panels then share their side seams)."""
    back_as_sleeve = _snap(_reverse(_reflect_x_axis(back)), front[-1].end)
    slope = back_as_sleeve[-1].end - front[0].start
    middle = (front[0].start + back_as_sleeve[-1].end) / 2
    last = front[-1]
    points = last.points(LENGTH_SAMPLES * 4)
    side = (points - middle) @ slope  # sign change: where the curve crosses the slope's perpendicular bisector
    crossings = np.nonzero(np.diff(np.sign(side)) != 0)[0]
    if len(crossings):
        k = crossings[0]
        t = (k + side[k] / (side[k] - side[k + 1])) / (len(points) - 1)
        if not (abs(t) < tol or abs(t - 1) < tol):
            head, tail = _split_at_parameter(last, t)
            front = front[:-1] + [head]
            moved = _snap(_reverse(_reflect_x_axis([tail])), back[-1].end)
            back = back + [replace(moved[0], start=back[-1].end)]
    angle = np.arctan(-slope[0] / slope[1])
    return rotate_edges(front, -angle), rotate_edges(back, angle)


def _split_at_parameter(edge: Edge, t: float) -> tuple[Edge, Edge]:
    polygon = np.vstack([edge.start, edge.controls, edge.end])
    head, tail = _bezier_crop(polygon, 0.0, t), _bezier_crop(polygon, t, 1.0)
    first = replace(edge, start=head[0], end=head[-1], controls=head[1:-1])
    second = replace(edge, start=first.end, end=tail[-1], controls=tail[1:-1])
    return first, second


class SleevePanel(PanelDraft):
    """Half a sleeve: the cap (from `cap`), the underarm seam, the wrist opening and the top seam."""

    def __init__(self, name: str, body: dict, sleeve: dict, cap: list[Edge], length_shift: float = 0.0) -> None:
        shoulder_angle = np.deg2rad(body["_shoulder_incl"])
        rest_angle = max(np.deg2rad(sleeve["sleeve_angle"]), shoulder_angle)
        standing = sleeve["standing_shoulder"]
        end_width = max(sleeve["end_width"] * abs(cap[0].start[1] - cap[-1].end[1]), body["wrist"] / 2)
        if abs(sleeve["connect_ruffle"] - 1) >= 1e-4:
            cap = extend_edges(cap, sleeve["connect_ruffle"])
        opening_length = abs(cap[0].start[0] - cap[-1].end[0])
        arm_width = abs(cap[0].start[1] - cap[-1].end[1])
        length = max(sleeve["length"] * (body["arm_length"] - opening_length) + length_shift, MIN_SLEEVE_LENGTH_CM)
        wrist, underarm = polyline([0, 0], [0, -end_width], [length, -arm_width])
        cap = _snap(cap, underarm.end)
        top = line(cap[-1].end, wrist.start)
        loop = [wrist, underarm, *cap, top]
        tops = [top]
        if standing and rest_angle > shoulder_angle + np.deg2rad(STANDING_MARGIN_DEG):
            # A short shelf at the shoulder makes the shoulder look square.
            shelf_len = sleeve["standing_shoulder_len"]
            corner = top.start + shelf_len * np.array([-np.cos(rest_angle - shoulder_angle), np.sin(rest_angle - shoulder_angle)])
            shelf = line(top.start, corner)
            top = replace(top, start=corner)
            loop = [wrist, underarm, *cap, shelf, top]
            tops = [shelf, top]
        super().__init__(name, loop, label="arm")
        self.interfaces = {
            "in": self.interface(cap, sleeve["connect_ruffle"]),
            "out": self.interface([wrist], sleeve["cuff"]["top_ruffle"]),
            "top": self.interface(tops),
            "bottom": self.interface([underarm]),
        }
        self.shift_pivot(loop[-1].start)
        self.translate_to([-body["shoulder_w"] / 2, body["height"] - body["head_l"], 0])


def sleeve(tag: str, body: dict, design: dict, front_width: float, back_width: float, connecting: float):
    """(the armhole shapes to cut into the front and back bodice, the sleeve component or None if sleeveless)."""
    s = design["sleeve"]
    balance = body["_base_sleeve_balance"] / 2
    rest_angle = max(np.deg2rad(s["sleeve_angle"]), np.deg2rad(body["_shoulder_incl"]))
    front_hole, front_cap = map(list, armhole_and_cap(front_width - balance, connecting, rest_angle, s["opening_dir_mix"]))
    back_hole, back_cap = map(list, armhole_and_cap(back_width - balance, connecting, rest_angle, s["opening_dir_mix"]))
    if abs(front_width - back_width) > 1e-9:
        front_cap, back_cap = even_caps(front_cap, back_cap, tol=0.2 / sum(e.length() for e in front_cap))
    cuff_len = 0.0
    if s["cuff"]["type"]:
        cuff_len = min(s["cuff"]["cuff_len"] * body["arm_length"], 0.7 * s["length"] * body["arm_length"])
    front = SleevePanel(f"{tag}_sleeve_f", body, s, front_cap, -cuff_len).translate_by([0, 0, SLEEVE_Z])
    back = SleevePanel(f"{tag}_sleeve_b", body, s, back_cap, -cuff_len).translate_by([0, 0, -SLEEVE_Z])
    arm = Component([front, back])
    arm.sew(front.interfaces["top"], back.interfaces["top"])
    arm.sew(front.interfaces["bottom"], back.interfaces["bottom"])
    arm.interfaces = {"in": Interface.joined(front.interfaces["in"], back.interfaces["in"].reverse(True)),
                      "out": Interface.joined(front.interfaces["out"], back.interfaces["out"])}
    if s["cuff"]["type"]:
        girth = max(sum(e.length() for e in arm.interfaces["out"].edges()) / s["cuff"]["top_ruffle"], body["wrist"])
        cuff = CUFFS[s["cuff"]["type"]](f"sl_{tag}", {**s["cuff"], "b_width": girth, "cuff_len": cuff_len})
        cuff.rotate_by(euler_to_matrix([0, 0, -90]))
        cuff.place_by_interface(cuff.interfaces["top"], arm.interfaces["out"], gap=2, align_top=True)
        arm.panels += cuff.panels
        arm.seams += cuff.seams
        arm.sew(cuff.interfaces["top"], arm.interfaces["out"])
        arm.interfaces["out"] = cuff.interfaces["bottom"]
        for panel in cuff.panels:
            panel.label = "arm"
    arm.rotate_by(euler_to_matrix([0, 0, body["arm_pose_angle"]]))
    return front_hole, back_hole, arm
