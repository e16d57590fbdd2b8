"""Collar pieces: the turtle neck (a band around the neckline), the simple lapel (a turned-back front piece with
a standing or a curved back), the two-panel hood. Each gives the neckline shapes to cut into the bodice and
the interfaces that sew to it."""

from __future__ import annotations

from service.pattern.placement import euler_to_matrix

from .bands import band_panel
from .circle_skirts import ring_sector_panel
from .component import Component
from .edges import Edge, polyline
from .interfaces import Interface
from .panel import PanelDraft
from .sleeves import match_tangents
from .shapes import bezier, neckline


def _circle_necklines(collar: dict) -> tuple[list[Edge], list[Edge]]:
    return (neckline("CircleNeckHalf", collar["fc_depth"], collar["width"], 0, False, 0.5, 0.3),
            neckline("CircleNeckHalf", collar["bc_depth"], collar["width"], 0, False, 0.5, 0.3))


def _length(edges: list[Edge]) -> float:
    return sum(e.length() for e in edges)


def turtle(tag: str, body: dict, design: dict) -> tuple[list[Edge], list[Edge], Component]:
    collar = design["collar"]
    depth = collar["component"]["depth"]
    front_shape, back_shape = _circle_necklines(collar)
    height = body["height"] - body["head_l"] + depth
    front = band_panel(f"{tag}_collar_front", _length(front_shape), depth)
    front.translate_by([-_length(front_shape) / 2, height, 10])
    back = band_panel(f"{tag}_collar_back", _length(back_shape), depth)
    back.translate_by([-_length(back_shape) / 2, height, -10])
    piece = Component([front, back])
    piece.sew(front.interfaces["right"], back.interfaces["right"])
    piece.interfaces = {"front": front.interfaces["left"], "back": back.interfaces["left"],
                        "bottom": Interface.joined(front.interfaces["bottom"], back.interfaces["bottom"])}
    return front_shape, back_shape, piece


def lapel_panel(name: str, length: float, depth: float) -> PanelDraft:
    """The lapel's front piece: a right-angled strip `depth` wide, `length` long, its outer edge curved."""
    top, side = polyline([0, 0], [depth, 0], [depth, -length])
    outer = bezier(side.end, top.start, [[0.7, 0.2]])
    panel = PanelDraft(name, [top, side, outer], label="body")
    panel.interfaces = {"to_collar": panel.interface([top]), "to_bodice": panel.interface([side])}
    return panel


def simple_lapel(tag: str, body: dict, design: dict) -> tuple[list[Edge], list[Edge], Component]:
    collar = design["collar"]
    depth, standing = collar["component"]["depth"], collar["component"]["lapel_standing"]
    front_shape = neckline(collar["f_collar"], collar["fc_depth"], collar["width"], collar["fc_angle"],
                           collar["f_flip_curve"], 0.5, 0.3)
    back_shape = neckline("CircleNeckHalf", collar["bc_depth"], collar["width"], 0, False, 0.5, 0.3)
    height = body["height"] - body["head_l"] + depth * 2
    front = lapel_panel(f"{tag}_collar_front", _length(front_shape), depth)
    front.translate_by([-depth * 2, height, 35])
    if standing:
        back = band_panel(f"{tag}_collar_back", _length(back_shape), depth)
        back.translate_by([-_length(back_shape) / 2, height, -10])
        back.interfaces["right"].set_right_wrong(True)
    else:  # a ring sector that follows the back neckline's arc, turned up around the neck
        radius = back_shape[0].relative_params()[0]
        back = ring_sector_panel(f"{tag}_collar_back", radius, depth, back_shape[0].length() / radius, label="body")
        back.translate_by([-_length(back_shape), height, -10])
        back.rotate_by(euler_to_matrix([90, 0, 0]) @ euler_to_matrix([0, 45, 0]))  # GarmentCode's XYZ (90, 45, 0)
    piece = Component([front, back])
    piece.sew(front.interfaces["to_collar"], back.interfaces["right"])
    back_bottom = back.interfaces["bottom"] if standing else back.interfaces["top"].set_right_wrong(True)
    piece.interfaces = {"back": back.interfaces["left"],
                        "bottom": Interface.joined(front.interfaces["to_bodice"].set_right_wrong(True), back_bottom)}
    return front_shape, back_shape, piece


def hood_panel(name: str, front_depth: float, back_depth: float, front_length: float, back_length: float,
               width: float, inner_length: float, depth: float) -> PanelDraft:
    """One side of a hood: its lower edge sews to half the neckline (back then front), its face opening and
    the seam over the head to the other side."""
    width = width / 2
    length = inner_length + width / 2
    back_in = bezier([-width, -back_depth], [0, 0], [[0.3, -0.2], [0.6, 0.2]])
    back_bottom = match_tangents(back_in, [1, 0], [1, 0], back_length)
    front_in = bezier(back_bottom.end, [width, -front_depth], [[0.3, 0.2], [0.6, -0.2]])
    front_bottom = match_tangents(front_in, [1, 0], [1, 0], front_length)
    face, crown = polyline(front_bottom.end, [width * 1.2, length], [width * 1.2 - depth, length])
    nape = bezier(crown.end, back_bottom.start, [[0.2, -0.5]])
    panel = PanelDraft(name, [back_bottom, front_bottom, face, crown, nape], label="body")
    panel.interfaces = {"to_other_side": panel.interface([crown, nape]),
                        "to_bodice": panel.interface([back_bottom, front_bottom]).reverse()}
    panel.rotate_by(euler_to_matrix([0, -90, 0]))
    panel.translate_by([-width, 0, 0])
    return panel


def hood(tag: str, body: dict, design: dict) -> tuple[list[Edge], list[Edge], Component]:
    collar = design["collar"]
    front_shape, back_shape = _circle_necklines(collar)
    panel = hood_panel(f"{tag}_hood", collar["fc_depth"], collar["bc_depth"], _length(front_shape),
                       _length(back_shape), collar["width"], body["head_l"] * collar["component"]["hood_length"],
                       collar["width"] / 2 * collar["component"]["hood_depth"])
    panel.translate_by([0, body["height"] - body["head_l"] + 10, 0])
    piece = Component([panel])
    piece.interfaces = {"back": panel.interfaces["to_other_side"], "bottom": panel.interfaces["to_bodice"]}
    return front_shape, back_shape, piece


COLLARS = {"Turtle": turtle, "SimpleLapel": simple_lapel, "Hood2Panels": hood}
