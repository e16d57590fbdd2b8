"""Lower garments: the fitted (pencil) skirt and the two-panel skirt, fitted to a body.

Each program reads GarmentCode's design parameters (`design` is the tree of chosen values, `design[group][name]`)
and a complete body (the 26 measurements plus GarmentCode's derived `_` values, in cm and degrees), and returns
its panels with named interfaces and the stitches between them. The construction rules follow what GarmentCode
builds for the same parameters (so that the engine reproduces GarmentCodeData), written for this engine.

A panel's local frame: x to the wearer's left when seen from the front, y up, the hem near y = 0.
"""

from __future__ import annotations

import numpy as np

from .component import Component, UnsupportedDesign, front_back, rise_measurements
from .edges import Edge, curve_from_tangent, insert_v, line, split_by_length
from .interfaces import Interface
from .panel import PanelDraft

FRONT_Z, BACK_Z = 25.0, -20.0  # cm in front of / behind the body axis where skirt panels are laid out
SLIT_WIDTH_CM = 2.0  # opening of a front or back slit at the hem
MIN_SKIRT_LENGTH_CM = 5.0


# ------------------------------------------------------------------------------------------------------
# Pencil skirt
# ------------------------------------------------------------------------------------------------------


def fitted_skirt_panel(name: str, body: dict, design: dict, *, waist: float, hips: float, hips_depth: float,
                       length: float, hipline_ext: float = 1.0, dart_position: float, dart_frac: float,
                       double_dart: bool = False, top_match: float, slit: float = 0.0, left_slit: float = 0.0,
                       right_slit: float = 0.0) -> PanelDraft:
    """One half-girth panel of a pencil skirt: `waist` and `hips` are the panel's share of the girths (cm).

    The sides curve in from the hem to the hip line and on to the waist; what the side seams do not take in
    of hips - waist goes into darts at the top. `top_match`: the body's length that the top is sewn to
    (the top gathers by its length over it).
    """
    flare = design["flare"]
    low_width = body["hips"] * (flare - 1) / 4 + hips  # half the hem width of this panel
    adj_hips_depth = hips_depth * hipline_ext
    dart_depth = max(hips_depth * dart_frac - (hips_depth - adj_hips_depth), 0.0)
    w_diff = hips - waist
    hw_shift = min(np.tan(np.deg2rad(body["_hip_inclination"])) * adj_hips_depth, w_diff)  # side seam slant
    angle_shift = np.tan(np.deg2rad(design["low_angle"])) * low_width
    top_y = length + adj_hips_depth
    straight = abs(flare - 1) < 1e-3

    hem_right, hem_left = np.array([hips - low_width, angle_shift]), np.array([hips + low_width, -angle_shift])
    right_bottom = (line(hem_right, [0, length]) if straight
                    else curve_from_tangent(hem_right, [0, length], end_tangent=(0, 1), guess=(0.75, 0)))
    right_top = curve_from_tangent(right_bottom.end, [hw_shift, top_y], start_tangent=(0, 1))
    top = line(right_top.end, [hips * 2 - hw_shift, top_y])
    left_top = curve_from_tangent(top.end, [hips * 2, length], end_tangent=(0, -1))
    left_bottom = (line(left_top.end, hem_left) if straight
                   else curve_from_tangent(left_top.end, hem_left, start_tangent=(0, -1), guess=(0.25, 0)))
    bottom = line(left_bottom.end, right_bottom.start)

    right_pieces = split_by_length(right_bottom, [right_slit, 1 - right_slit]) if right_slit else [right_bottom]
    left_pieces = split_by_length(left_bottom, [1 - left_slit, left_slit]) if left_slit else [left_bottom]
    if slit:
        bottom_pieces, _ = insert_v(bottom, bottom.length() / 2, SLIT_WIDTH_CM, slit * length)
        bottom_interface = [bottom_pieces[0], bottom_pieces[-1]]
    else:
        bottom_pieces = bottom_interface = [bottom]

    top_pieces, darts = [top], []
    if w_diff > hw_shift:  # darts from the middle of the top
        layout = dart_layout(w_diff - hw_shift, dart_position, double_dart)
        top_pieces, darts = top_darts(top, layout, top.length() / 2, dart_depth)

    loop = [*right_pieces, right_top, *top_pieces, left_top, *left_pieces, *bottom_pieces]
    panel = PanelDraft(name, loop, label="leg")
    top_interface = [e for e in top_pieces if not any(e is leg for dart in darts for leg in dart)]
    top_length = sum(e.length() for e in top_interface)
    right_ruffle = [1.0] * len(right_pieces[-1:]) + [hipline_ext]  # the back's extended hip line eases in
    panel.interfaces = {
        "right": panel.interface([right_pieces[-1], right_top], right_ruffle),
        "left": panel.interface([left_top, left_pieces[0]], right_ruffle[::-1]),
        "top": panel.interface(top_interface, top_length / top_match),
        "bottom": panel.interface(bottom_interface),
    }
    # The seam runs down the right side and up the left one: their ends away from the hem run against it.
    panel.interfaces["left"].items[0].flipped = True
    panel.interfaces["right"].items[-1].flipped = True
    panel.inner_stitches = [(a.key, b.key) for a, b in darts]
    panel.top_center_pivot()
    return panel


def dart_layout(width: float, position: float, double: bool) -> list[tuple[float, float, float]]:
    """(centre offset, width, depth factor) of the darts of a waistline, symmetric about its middle: a pair of
    darts `position` from the middle, or with `double` two pairs of half-width darts around those points."""
    if double:
        gap = position * 0.5  # between the centres of the two darts on a side
        return [(-(position + gap / 2 + width / 2) - width / 4, width / 2, 0.9),
                (-(position - gap / 2) - width / 4, width / 2, 1.0),
                (position - gap / 2 + width / 4, width / 2, 1.0),
                (position + gap / 2 + width / 2 + width / 4, width / 2, 0.9)]
    return [(-position - width / 2, width, 1.0), (position + width / 2, width, 1.0)]


def top_darts(top: Edge, darts: list[tuple[float, float, float]], origin: float, depth: float):
    """The top edge cut by darts at `origin` + offset along it: (the pieces in order, [(leg, leg)] per dart)."""
    length = top.length()
    pieces, legs_of = [top], []
    for offset, width, depth_factor in darts:
        last = pieces[-1]
        consumed = length - last.length()  # how far along the top the remaining piece starts
        cut, legs = insert_v(last, origin + offset - consumed, width, depth * depth_factor)
        pieces = pieces[:-1] + cut
        legs_of.append((legs[0], legs[1]))
    return pieces, legs_of


def skirt_names(tag: str) -> tuple[str, str]:
    return (f"skirt_front_{tag}", f"skirt_back_{tag}") if tag else ("skirt_front", "skirt_back")


def pencil_skirt(body: dict, design: dict, rise: float | None = None, *, length: float | None = None,
                 slits: bool = True, tag: str = "", top_ruffles: bool = True) -> Component:
    """`slits`: False leaves out every slit (a godet skirt puts its inserts into the hem instead); `length`:
    from the waist, instead of the design's share of the leg; `tag` names a tier of a tiered skirt."""
    d = design["pencil-skirt"]
    if d.get("style_side_cut"):
        raise UnsupportedDesign("pencil-skirt.style_side_cut (decorative side cut-outs) has no program yet")
    rise = d["rise"] if rise is None else rise
    waist, hips_depth, back_waist = rise_measurements(body, rise)
    length = d["length"] * body["_leg_length"] if length is None else length - hips_depth
    front_name, back_name = skirt_names(tag)
    slit = (lambda name: d[name]) if slits else (lambda name: 0.0)  # noqa: E731
    side_slits = {"left_slit": slit("left_slit"), "right_slit": slit("right_slit")}
    front = fitted_skirt_panel(
        front_name, body, d, waist=(waist - back_waist) / 2, hips=(body["hips"] - body["hip_back_width"]) / 2,
        hips_depth=hips_depth, length=length, dart_position=body["bust_points"] / 2, dart_frac=0.8,
        top_match=body["waist"] - body["waist_back_width"], slit=slit("front_slit"), **side_slits,
    ).translate_to([0, body["_waist_level"], FRONT_Z])
    back = fitted_skirt_panel(
        back_name, body, d, waist=back_waist / 2, hips=body["hip_back_width"] / 2, hips_depth=hips_depth,
        length=length, hipline_ext=1.05, dart_position=body["bum_points"] / 2, dart_frac=0.85, double_dart=True,
        top_match=body["waist_back_width"], slit=slit("back_slit"), **side_slits,
    ).translate_to([0, body["_waist_level"], BACK_Z])
    # Around the waist: the front left to right, then the back right to left.
    top = Interface.joined(front.interfaces["top"].flip_edges(), back.interfaces["top"].reverse(True))
    return front_back(front, back, rise, top)


# ------------------------------------------------------------------------------------------------------
# Two-panel skirt
# ------------------------------------------------------------------------------------------------------


def skirt_panel(name: str, *, waist_length: float, length: float, ruffles: float, flare: float,
                bottom_cut: float, top_match: float | None = None) -> PanelDraft:
    """A trapezoid: `waist_length` gathered by `ruffles` at the top, `flare` cm wider each side at the hem;
    `bottom_cut` (a fraction of the side) leaves the lowest part of each side seam open. `top_match`: the
    length the top is sewn to, when it is not the waist length itself."""
    top_width = waist_length * ruffles
    low_width = top_width + 2 * flare
    right = [line([0, 0], [flare, length])]
    if bottom_cut > 0:  # a negative cut (a skirt shorter than its hip depth) leaves the seam closed
        right = split_by_length(right[0], [bottom_cut / length, 1 - bottom_cut / length])
    waist = line(right[-1].end, [flare + top_width, length])
    left = [line(waist.end, [low_width, 0])]
    if bottom_cut > 0:
        left = split_by_length(left[0], [1 - bottom_cut / length, bottom_cut / length])
    bottom = line(left[-1].end, right[0].start)
    panel = PanelDraft(name, [*right, waist, *left, bottom], label="leg")
    panel.interfaces = {
        "right": panel.interface([right[-1]]),
        "top": panel.interface([waist], waist.length() / top_match if top_match else ruffles).reverse(True),
        "left": panel.interface([left[0]]),
        "bottom": panel.interface([bottom]),
    }
    panel.top_center_pivot()
    return panel


def skirt2(body: dict, design: dict, rise: float | None = None, *, length: float | None = None,
           slits: bool = True, tag: str = "", top_ruffles: bool = True) -> Component:
    d = design["skirt"]
    rise = d["rise"] if rise is None else rise
    waist, hip_line, back_waist = rise_measurements(body, rise)
    length = max(hip_line + d["length"] * body["_leg_length"] if length is None else length, MIN_SKIRT_LENGTH_CM)
    shared = {"length": length, "ruffles": d["ruffle"] if top_ruffles else 1.0, "flare": d["flare"],
              "bottom_cut": d["bottom_cut"] * d["length"] if slits else 0.0}
    front_name, back_name = skirt_names(tag)
    front = skirt_panel(front_name, waist_length=waist - back_waist, top_match=body["waist"] - body["waist_back_width"],
                        **shared).translate_to([0, body["_waist_level"], FRONT_Z])
    back = skirt_panel(back_name, waist_length=back_waist, top_match=body["waist_back_width"],
                       **shared).translate_to([0, body["_waist_level"], BACK_Z])
    return front_back(front, back, rise)
