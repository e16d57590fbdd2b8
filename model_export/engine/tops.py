"""Upper garments: the straight shirt (front and back half-panels per side, sized to the bust), its armholes and
necklines cut into the panels' corners.

Built so far: `Shirt` and `FittedShirt` without sleeves and without a collar piece (any of the seven
necklines, any of the three armhole shapes), strapless (fitted), with an asymmetric left half, with or without
a waistband and a lower garment. Sleeves and collar pieces (turtle neck, lapel, hood) are reported as
unsupported until their programs exist.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from .component import Component, ImpossibleDesign, UnsupportedDesign, lerp
from .edges import Edge, curve_from_tangent, insert_v, polyline, split_by_length
from .shapes import armhole, neckline
from .interfaces import Interface
from .panel import PanelDraft
from . import collars, sleeves

FRONT_TORSO_Z, BACK_TORSO_Z = 30.0, -25.0


# ------------------------------------------------------------------------------------------------------
# Torso panels
# ------------------------------------------------------------------------------------------------------


def side_slope(panel: PanelDraft) -> float:
    """dx/dy of the top piece of a bodice panel's side seam, taken upward."""
    side = panel.interfaces["outside"].edges()[-1]
    dx, dy = side.end - side.start
    return float(dx / dy)  # the same for either direction of the edge


class TorsoHalf(PanelDraft):
    """Half of a straight top's front or back: a quadrilateral from the centre line out to the side seam,
    the shoulder sloping down by the body's shoulder inclination."""

    def __init__(self, name: str, body: dict, shirt: dict, front: bool) -> None:
        width_ease, flare = shirt["width"] * body["bust"], shirt["flare"]
        share = ((body["bust"] - body["back_width"]) / 2 if front else body["back_width"] / 2) / body["bust"]
        self.width = share * width_ease
        bottom_width = share * flare * width_ease
        slope = np.tan(np.deg2rad(body["_shoulder_incl"]))
        shoulder_drop = slope * self.width
        length = shirt["length"] * body["waist_line"]
        if front:  # the front is shorter by what its wider shoulder rises, so that the side seams match
            length -= slope * (share - (0.5 - share)) * body["bust"]
        bottom, side, shoulder, inside = polyline([0, 0], [-bottom_width, 0], [-self.width, length],
                                                  [0, length + shoulder_drop], [0, 0])
        super().__init__(name, [bottom, side, shoulder, inside], label="body")
        waist_share = (body["waist"] - body["waist_back_width"]) / 2 if front else body["waist_back_width"] / 2
        self.interfaces = {
            "outside": self.interface([side]),
            "inside": self.interface([inside]),
            "shoulder": self.interface([shoulder]),
            "bottom": self.interface([bottom], bottom.length() / waist_share),
            "shoulder_corner": self.interface([side, shoulder]),  # where the armhole is cut
            "collar_corner": self.interface([shoulder, inside]),  # where the neckline is cut
        }
        self.translate_by([0, body["height"] - body["head_l"] - length - shoulder_drop, 0])

    def width_at(self, level: float) -> float:
        """The panel's width `level` cm below its top (its side seam's slope times the level)."""
        return side_slope(self) * level + self.width


class FittedFrontHalf(PanelDraft):
    """Half of a fitted bodice's front: sized to the bust, a side dart below the arm and a waist dart below the
    bust point take it in to the waist; the top is narrowed to the shoulder."""

    def __init__(self, name: str, body: dict) -> None:
        bust_point = body["bust_points"] / 2
        share = (body["bust"] - body["back_width"]) / 2 / body["bust"]
        self.width = share * body["bust"]
        waist = (body["waist"] - body["waist_back_width"]) / 2
        slope = np.tan(np.deg2rad(body["_shoulder_incl"]))
        shoulder_drop = slope * self.width
        bottom_dart_width = (self.width - waist) * 2 / 3
        max_len = body["waist_over_bust_line"] - slope * (self.width - body["shoulder_w"] / 2)
        # The side is as long as the back's (the side dart takes up the difference).
        front_back = (share - (0.5 - share)) * body["bust"]
        side_len = body["waist_line"] - slope * (body["back_width"] / 2 - body["shoulder_w"] / 2) - slope * front_back
        bottom, side, shoulder, inside = polyline([0, 0], [-self.width, 0], [-self.width, max_len],
                                                  [0, max_len + shoulder_drop], [0, 0])
        bust_line = body["waist_line"] - body["_bust_line"]
        side_dart = max_len - side_len
        sides, side_legs = insert_v(side, bust_line + side_dart / 2, side_dart, 0.75 * (self.width - bust_point))
        bottoms, bottom_legs = insert_v(bottom, bust_point + bottom_dart_width / 2, bottom_dart_width, 0.9 * bust_line)
        super().__init__(name, [*bottoms, *sides, shoulder, inside], label="body")
        self.shoulder_w = body["shoulder_w"]
        upper_side, lower_side = sides[-1], sides[0]
        # Narrow the top to the shoulder, keeping the shoulder's slope; narrow the bottom to the waist.
        narrow = self.width - body["shoulder_w"] / 2
        self.move_joint(upper_side.key, upper_side.end + np.array([narrow, slope * narrow]))
        self.move_joint(bottoms[-1].key, [-(waist + bottom_dart_width), bottoms[-1].end[1]])
        side_pieces = [self.edge(lower_side.key), self.edge(upper_side.key)]
        self.interfaces = {
            "outside": self.interface(side_pieces),
            "inside": self.interface([inside]),
            "shoulder": self.interface([shoulder]),
            "bottom": self.interface([bottoms[0], bottoms[-1]]),
            "shoulder_corner": self.interface([side_pieces[-1], shoulder]),
            "collar_corner": self.interface([shoulder, inside]),
        }
        self.inner_stitches = [(side_legs[0].key, side_legs[1].key), (bottom_legs[0].key, bottom_legs[1].key)]
        self.translate_by([0, body["height"] - body["head_l"] - max_len - shoulder_drop, 0])

    def width_at(self, level: float) -> float:
        return side_slope(self) * level + self.shoulder_w / 2


class FittedBackHalf(PanelDraft):
    """Half of a fitted bodice's back: a straight side, a slightly curved waist line with two darts."""

    def __init__(self, name: str, body: dict) -> None:
        self.width = body["back_width"] / 2
        waist = body["waist_back_width"] / 2
        waist_width = max(self.width, waist)
        slope = np.tan(np.deg2rad(body["_shoulder_incl"]))
        shoulder_drop = slope * self.width
        length = body["waist_line"] - slope * (self.width - body["shoulder_w"] / 2)  # measured from the shoulder
        bottom = curve_from_tangent([0, shoulder_drop / 4], [-waist_width, 0], start_tangent=(-1, 0))
        lower, upper, shoulder, inside = polyline(bottom.end, [-self.width, body["waist_line"] - body["_bust_line"]],
                                                  [-self.width, length], [0, length + shoulder_drop], bottom.start)
        bottoms, darts = [bottom], []
        side_adjustment = 0.0
        if waist < self.width:  # two darts take in what the straight side does not
            difference = waist_width - waist
            side_adjustment = 0.0 if difference < 4 else difference / 6  # a small difference stays in the darts
            dart_width = (difference - side_adjustment) / 2
            depth = length - body["_bust_line"]
            position = body["bum_points"] / 2
            gap = position * 0.5
            bottoms, outer = insert_v(bottom, position + gap / 2 + dart_width * 1.5, dart_width, 0.9 * depth)
            inner_pieces, inner = insert_v(bottoms[0], position - gap / 2 + dart_width / 2, dart_width, depth)
            bottoms = inner_pieces + bottoms[1:]
            darts = [inner, outer]
        super().__init__(name, [*bottoms, lower, upper, shoulder, inside], label="body")
        if side_adjustment:
            self.move_joint(bottoms[-1].key, bottoms[-1].end + np.array([side_adjustment, 0.0]))
        legs = {leg.key for dart in darts for leg in dart}
        self.interfaces = {
            "outside": self.interface([lower, upper]),
            "inside": self.interface([inside]),
            "shoulder": self.interface([shoulder]),
            "bottom": self.interface([self.edge(e.key) for e in bottoms if e.key not in legs]),
            "shoulder_corner": self.interface([upper, shoulder]),
            "collar_corner": self.interface([shoulder, inside]),
        }
        self.inner_stitches = [(a.key, b.key) for a, b in darts]
        self.translate_by([0, body["height"] - body["head_l"] - length - shoulder_drop, 0])

    def width_at(self, level: float) -> float:
        return self.width


def cut_corner(panel: PanelDraft, corner: Interface, shape: list[Edge]) -> Interface:
    """Cut `shape` into the corner of two chained straight edges of `panel`: the shape is moved (not turned) so
    that its ends lie on the two edges, and replaces the corner between them. Returns the new edges' interface;
    every interface of the panel that held a corner edge now holds what is left of it."""
    first, second = corner.edges()
    if np.allclose(first.start, second.end):  # chained the other way round: put the corner vertex in the middle
        first, second = second, first
    if shape[0].start[1] > shape[-1].end[1]:  # the shape from its lower end to its upper end
        shape = [e.reversed() for e in reversed(shape)]
    opening = shape[-1].end - shape[0].start
    low, high, swapped = (first, second, False) if first.start[1] <= second.end[1] else (second, first, True)
    # low(s) + opening = high(t): two linear equations in (s, t) for straight edges.
    d_low, d_high = low.end - low.start, high.end - high.start
    s, t = np.linalg.solve(np.stack([d_low, -d_high], axis=1), high.start - low.start - opening)
    if not (-1e-6 <= s <= 1 + 1e-6 and -1e-6 <= t <= 1 + 1e-6):
        raise ImpossibleDesign(f"the cut does not fit into the corner of {panel.name}")
    shift = low.start + s * d_low - shape[0].start
    placed = [e.moved(shift) for e in shape]
    at_first, at_second = (t, s) if swapped else (s, t)
    if swapped:
        placed = [e.reversed() for e in reversed(placed)]
    head = split_by_length(first, [at_first, 1 - at_first])[0]
    tail = split_by_length(second, [at_second, 1 - at_second])[1]
    head = replace(head, end=placed[0].start)
    tail = replace(tail, start=placed[-1].end)
    k = panel.index(first.key)
    assert panel.edges[(k + 1) % len(panel.edges)].key == second.key, "corner edges must follow each other"
    new = [head, *placed, tail]
    if k + 1 < len(panel.edges):
        panel.edges[k:k + 2] = new
    else:  # the corner wraps around the loop's start
        panel.edges[k:] = new[:-1]
        panel.edges[0] = new[-1]
    for interface in panel.interfaces.values():
        for item in interface.items:
            if item.panel is panel and item.key == first.key:
                item.key = head.key
            elif item.panel is panel and item.key == second.key:
                item.key = tail.key
    return panel.interface(placed)


# ------------------------------------------------------------------------------------------------------
# The shirt
# ------------------------------------------------------------------------------------------------------


def bodice_half(name: str, body: dict, design: dict, fitted: bool) -> Component:
    sleeve, collar, shirt = design["sleeve"], design["collar"], design["shirt"]
    strapless = shirt["strapless"] and fitted  # GarmentCode makes strapless tops fitted only; they have no sleeves
    style = collar["component"]["style"]
    if style and style not in collars.COLLARS and not strapless:
        raise UnsupportedDesign(f"collar {style!r} has no program yet")
    if fitted:
        front, back = FittedFrontHalf(f"{name}_ftorso", body), FittedBackHalf(f"{name}_btorso", body)
    else:
        front, back = TorsoHalf(f"{name}_ftorso", body, shirt, front=True), TorsoHalf(f"{name}_btorso", body, shirt, front=False)
    front.translate_by([0, 0, FRONT_TORSO_Z])
    back.translate_by([0, 0, BACK_TORSO_Z])

    # Armhole depth: a share above the body's, at most the side seam less 1 cm.
    side_length = front.interfaces["shoulder_corner"].edges()[0].length()
    depth_base = body["_armscye_depth"]
    connecting = min(depth_base * (1 + sleeve["connecting_width"]), side_length - 1)
    # Neckline width from the neck's to just inside the sleeve balance; depth from the bust line, limited by
    # the centre line, and deepened by what the shoulder slope takes away at the neckline's corner.
    max_width = body["_base_sleeve_balance"] - 2
    if collar["width"] >= 0:
        width = lerp(body["neck_w"], max_width, collar["width"])
    else:
        width = lerp(0, body["neck_w"], 1 + collar["width"])
    slope = np.tan(np.deg2rad(body["_shoulder_incl"]))
    depths = {}
    for panel, key, prefix in ((front, "fc_depth", "f"), (back, "bc_depth", "b")):
        limit = panel.interfaces["collar_corner"].edges()[1].length() - slope * panel.width_at(0) - 1
        depths[f"{prefix}_strapless"] = min(collar[key] * body["_bust_line"], limit)
        depths[key] = depths[f"{prefix}_strapless"] + slope * (panel.width_at(0) - width / 2)

    balance = body["_base_sleeve_balance"] / 2
    half = Component([front, back])
    if strapless:
        _strapless(front, back, body, connecting, depths["f_strapless"], depths["b_strapless"])
    elif sleeve["sleeveless"]:
        for panel in (front, back):
            shape = armhole(sleeve["armhole_shape"], panel.width_at(connecting) - balance, connecting,
                            sleeve["smoothing_coeff"])
            cut_corner(panel, panel.interfaces["shoulder_corner"], shape).label(f"{name}_armhole")
    else:
        front_hole, back_hole, arm = sleeves.sleeve(name, body, design, front.width_at(connecting),
                                                    back.width_at(connecting), connecting)
        front_cut = cut_corner(front, front.interfaces["shoulder_corner"], front_hole)
        back_cut = cut_corner(back, back.interfaces["shoulder_corner"], back_hole)
        armhole_seam = Interface.joined(front_cut.reverse(True), back_cut.reverse())
        half.sew(arm.interfaces["in"], armhole_seam)
        # GarmentCode's placement heuristic for arm poses of 30-60 degrees: the cap slightly into the armhole.
        arm.place_by_interface(arm.interfaces["in"], armhole_seam, gap=-1 - body["arm_pose_angle"] / 10, align_top=True)
        half.panels += arm.panels
        half.seams += arm.seams
        for cut in (front_cut, back_cut):
            cut.label(f"{name}_armhole")
    front_in, back_in = front.interfaces["inside"], back.interfaces["inside"]
    if not strapless:
        if style:
            # The collar pieces read the neckline's width and depths in cm, as evaluated above.
            sized = {**collar, "width": width, "fc_depth": depths["fc_depth"], "bc_depth": depths["bc_depth"]}
            front_shape, back_shape, piece = collars.COLLARS[style](name, body, {**design, "collar": sized})
        else:
            front_shape, back_shape = (
                neckline(collar[f"{p}_collar"], depths[f"{p}c_depth"], width, collar[f"{p}c_angle"],
                         collar[f"{p}_flip_curve"], collar[f"{p}_bezier_x"], collar[f"{p}_bezier_y"]) for p in "fb")
            piece = None
        front_cut = cut_corner(front, front.interfaces["collar_corner"], front_shape)
        back_cut = cut_corner(back, back.interfaces["collar_corner"], back_shape)
        if piece is not None:
            half.sew(Interface.joined(front_cut, back_cut), piece.interfaces["bottom"])
            half.panels += piece.panels
            half.seams += piece.seams
            if "front" in piece.interfaces:
                front_in = Interface.joined(front.interfaces["inside"], piece.interfaces["front"])
            if "back" in piece.interfaces:
                back_in = Interface.joined(back.interfaces["inside"], piece.interfaces["back"])
        for cut in (front_cut, back_cut):
            cut.label(f"{name}_collar")
        half.sew(front.interfaces["shoulder"], back.interfaces["shoulder"])
    half.sew(front.interfaces["outside"], back.interfaces["outside"])
    half.interfaces = {"f_bottom": front.interfaces["bottom"], "b_bottom": back.interfaces["bottom"],
                       "front_in": front_in, "back_in": back_in}
    return half


def _strapless(front: PanelDraft, back: PanelDraft, body: dict, out_depth: float, front_depth: float,
               back_depth: float) -> None:
    """Lower the top of both panels: `out_depth` at the side (the armhole's depth, less what the shoulder slope
    already takes at the back), the given depths at the centre; the front's side loses as much length as the
    back's so that the side seams still match. The new top edges are labelled `strapless_top`."""
    slope = np.tan(np.deg2rad(body["_shoulder_incl"]))
    out_depth -= slope * (back.width_at(0) - body["_base_sleeve_balance"] / 2)
    _lower_top(back, out_depth, back_depth)
    length = lambda panel: sum(e.length() for e in panel.interfaces["outside"].edges())  # noqa: E731
    _lower_top(front, out_depth, front_depth, remove=length(front) - length(back))
    for panel in (front, back):
        panel.interfaces["shoulder"].label("strapless_top")


def _lower_top(panel: PanelDraft, out_level: float, in_level: float, remove: float | None = None) -> None:
    top = panel.interfaces["shoulder"].edges()[0]
    lowest = min(top.start[1], top.end[1])
    inner_at_end = top.end[1] > top.start[1]  # the centre-line end is the higher one
    inner, outer = (top.end, top.start) if inner_at_end else (top.start, top.end)
    side = panel.interfaces["outside"].edges()[-1]
    bottom = side.end if np.allclose(side.start, outer) else side.start
    if remove is not None:  # lower by as much side length as `remove`
        sin = abs(outer[1] - bottom[1]) / side.length()
        out_level += (remove - out_level / sin) * sin
    cotan = abs(outer[0] - bottom[0]) / abs(outer[1] - bottom[1])
    new_inner = np.array([inner[0], lowest - in_level])
    new_outer = np.array([outer[0] - out_level * cotan, lowest - out_level])
    panel.move_vertex(top.key, at_end=inner_at_end, point=new_inner)
    panel.move_vertex(top.key, at_end=not inner_at_end, point=new_outer)


def asymmetric_left(design: dict) -> tuple[dict, dict]:
    """(the right half's design, the left half's) of an asymmetric top: the left takes its own shirt, collar and
    sleeve values but the right's length and neckline depths, and neither side has a collar piece."""
    right = {**design, "collar": {**design["collar"], "component": {**design["collar"]["component"], "style": None}}}
    left = {**design, **design["left"]}
    left["shirt"] = {**design["left"]["shirt"], "length": design["shirt"]["length"]}
    left["collar"] = {**design["left"]["collar"], "fc_depth": design["collar"]["fc_depth"],
                      "bc_depth": design["collar"]["bc_depth"], "component": {"style": None}}
    return right, left


def shirt(body: dict, design: dict, fitted: bool = False) -> Component:
    right_design, left_design = asymmetric_left(design) if design["left"]["enable_asym"] else (design, design)
    right = bodice_half("right", body, right_design, fitted)
    left = bodice_half("left", body, left_design, fitted).mirror()
    top = Component(right.panels + left.panels, seams=right.seams + left.seams, length=right.panels[1].height())
    top.sew(right.interfaces["front_in"], left.interfaces["front_in"])
    top.sew(right.interfaces["back_in"], left.interfaces["back_in"])
    top.interfaces = {"bottom": Interface.joined(right.interfaces["f_bottom"].reverse(), left.interfaces["f_bottom"],
                                                 left.interfaces["b_bottom"].reverse(), right.interfaces["b_bottom"])}
    return top


UPPERS = {"Shirt": shirt, "FittedShirt": lambda body, design: shirt(body, design, fitted=True)}
