"""Pants: per leg a front and a back panel (outseam, waist with darts, crotch curve, inseam), a cuff if the
design asks, the left leg the mirror image of the right."""

from __future__ import annotations

import numpy as np

from .bands import CUFFS
from .bottoms import dart_layout, top_darts
from .component import Component, rise_measurements
from .edges import curve_from_tangent, line
from .interfaces import Interface
from .panel import PanelDraft

PANTS_LENGTH_MIN = 0.2  # the lower end of GarmentCode's range of pants.length (a share of the leg)
CROTCH_EASE_CM = 5.0  # ease added to the leg girth when sizing the crotch extension (a pattern-making rule)
CUFF_GAP_CM = 5.0


def pant_panel(name: str, body: dict, design: dict, *, length: float, waist: float, hips: float,
               hips_depth: float, crotch_width: float, dart_position: float, top_match: float,
               hipline_ext: float = 1.0, double_dart: bool = False) -> PanelDraft:
    """One leg's front or back: `waist` and `hips` are its share of the girths, `crotch_width` how far the
    crotch curve reaches past the hip line."""
    flare = body["leg_circ"] * (design["flare"] - 1) / 4
    hips_depth = hips_depth * hipline_ext
    dart_depth = hips_depth * 0.8
    crotch_drop = body["crotch_hip_diff"]
    w_diff = hips - waist
    hw_shift = min(np.tan(np.deg2rad(body["_hip_inclination"])) * hips_depth, w_diff)

    right_bottom = (line([-flare, 0], [0, length]) if abs(design["flare"] - 1) < 1e-4
                    else curve_from_tangent([-flare, 0], [0, length], end_tangent=(0, 1), guess=(0.75, 0)))
    right_top = curve_from_tangent(right_bottom.end, [hw_shift, length + hips_depth], start_tangent=(0, 1))
    top = line(right_top.end, [w_diff + waist, length + hips_depth])
    crotch_top = line(top.end, [hips, length + 0.45 * hips_depth])  # a little above the hip line
    crotch_bottom = curve_from_tangent(crotch_top.end, [hips + crotch_width, length - crotch_drop],
                                       start_tangent=(0, -1), end_tangent=(1, 0))
    # The inseam ends 2 cm inside the crotch point (the same for front and back, so the seams match); legs
    # shorter than the crotch become shorts whose inseam runs a little below it.
    y = min(0.0, length - crotch_drop * 1.5)
    inseam = curve_from_tangent(crotch_bottom.end, [crotch_bottom.end[0] - 2 + flare, y],
                                end_tangent=(flare, y - crotch_bottom.end[1]), guess=(0.3, 0))
    hem = line(inseam.end, right_bottom.start)

    top_pieces, darts = [top], []
    if w_diff > hw_shift:  # the darts of one side of a waistline, counted from the top's end at the centre
        layout = dart_layout(w_diff - hw_shift, dart_position, double_dart)
        top_pieces, darts = top_darts(top, layout[: len(layout) // 2], top.length(), dart_depth)
    loop = [right_bottom, right_top, *top_pieces, crotch_top, crotch_bottom, inseam, hem]
    panel = PanelDraft(name, loop, label="leg")
    panel.interfaces = {
        "outside": panel.interface([right_bottom, right_top], [1.0, hipline_ext]),
        "crotch": panel.interface([crotch_top, crotch_bottom]),
        "inside": panel.interface([inseam]),
        "bottom": panel.interface([hem]),
        "top": panel.interface([e for e in top_pieces if not any(e is leg for d in darts for leg in d)],
                               waist / top_match),
    }
    panel.inner_stitches = [(a.key, b.key) for a, b in darts]
    panel.shift_pivot(crotch_bottom.end)
    panel.translation = np.array([-0.5, -hips_depth - crotch_drop + 5, 0])
    return panel


def pants_half(tag: str, body: dict, design: dict, rise: float | None = None) -> Component:
    d = design["pants"]
    rise = d["rise"] if rise is None else rise
    waist, hips_depth, waist_back = rise_measurements(body, rise)
    min_extension = body["leg_circ"] - body["hips"] / 2 + CROTCH_EASE_CM
    front_hip = (body["hips"] - body["hip_back_width"]) / 2
    crotch_extension = min_extension * d["width"]
    front_extension = front_hip / 4  # a pattern-making rule
    length, cuff_len = d["length"], d["cuff"]["cuff_len"]
    if d["cuff"]["type"]:
        if length - cuff_len < PANTS_LENGTH_MIN:  # the cuff cannot be longer than the leg
            cuff_len = length - PANTS_LENGTH_MIN
        length -= cuff_len
    length *= body["_leg_length"]
    cuff_len *= body["_leg_length"]
    front = pant_panel(
        f"pant_f_{tag}", body, d, length=length, waist=(waist - waist_back) / 2,
        hips=(body["hips"] - body["hip_back_width"]) / 2, hips_depth=hips_depth, crotch_width=front_extension,
        dart_position=body["bust_points"] / 2, top_match=(body["waist"] - body["waist_back_width"]) / 2,
    ).translate_by([0, body["_waist_level"] - 5, 25])
    back = pant_panel(
        f"pant_b_{tag}", body, d, length=length, waist=waist_back / 2, hips=body["hip_back_width"] / 2,
        hips_depth=hips_depth, hipline_ext=1.1, crotch_width=crotch_extension - front_extension,
        dart_position=body["bum_points"] / 2, top_match=body["waist_back_width"] / 2, double_dart=True,
    ).translate_by([0, body["_waist_level"] - 5, -20])
    half = Component([front, back], rise=rise)
    half.sew(front.interfaces["outside"], back.interfaces["outside"])
    half.sew(front.interfaces["inside"], back.interfaces["inside"])
    if d["cuff"]["type"]:
        hem = Interface.joined(front.interfaces["bottom"], back.interfaces["bottom"])
        cuff_design = {**d["cuff"], "cuff_len": cuff_len,
                       "b_width": sum(e.length() for e in hem.edges()) / d["cuff"]["top_ruffle"]}
        cuff = CUFFS[d["cuff"]["type"]](f"pant_{tag}", cuff_design)
        cuff.place_by_interface(cuff.interfaces["top"], hem, gap=CUFF_GAP_CM, align_left=True)
        half.panels += cuff.panels
        half.seams += cuff.seams
        half.sew(hem, cuff.interfaces["top"])
    half.interfaces = {"crotch_f": front.interfaces["crotch"], "crotch_b": back.interfaces["crotch"],
                       "top_f": front.interfaces["top"], "top_b": back.interfaces["top"]}
    return half


def pants(body: dict, design: dict, rise: float | None = None) -> Component:
    right = pants_half("r", body, design, rise)
    left = pants_half("l", body, design, rise).mirror()
    both = Component(right.panels + left.panels, seams=right.seams + left.seams, rise=right.rise)
    both.sew(right.interfaces["crotch_f"], left.interfaces["crotch_f"])
    both.sew(right.interfaces["crotch_b"], left.interfaces["crotch_b"])
    both.interfaces = {"top": Interface.joined(  # around the body from the front right
        right.interfaces["top_f"].flip_edges(), left.interfaces["top_f"].reverse(True),
        left.interfaces["top_b"].flip_edges(), right.interfaces["top_b"].reverse(True))}
    return both
