"""Circle skirts: sectors of a ring (a waist arc, two straight sides, a hem arc), and the front/back asymmetric
circle skirt whose front is shorter than its back. The ring sector also makes the fitted waistband."""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from .bottoms import skirt_names
from .component import Component, front_back, rise_measurements
from .edges import arc_from_radius, arc_through, insert_v, line
from .panel import PanelDraft

CIRCLE_FRONT_Z, CIRCLE_BACK_Z = 15.0, -15.0
MIN_SKIRT_LENGTH_CM = 5.0


def _ring_panel(name: str, top, side, hem, label: str, top_match: float | None, bottom_match: float | None) -> PanelDraft:
    loop = [top, side, hem, line(hem.end, top.start)]
    panel = PanelDraft(name, loop, label=label)
    panel.interfaces = {
        "top": panel.interface([top], top.length() / top_match if top_match else 1.0).reverse(True),
        "bottom": panel.interface([hem], hem.length() / bottom_match if bottom_match else 1.0),
        "left": panel.interface([side]),
        "right": panel.interface([loop[3]]),
    }
    return panel


def ring_sector_panel(name: str, top_radius: float, length: float, angle: float, label: str = "leg",
                      top_match: float | None = None, bottom_match: float | None = None) -> PanelDraft:
    """The sector of `angle` radians of a ring from `top_radius` to `top_radius + length`, waist arc on top."""
    half = angle / 2
    top_half, hem_half = top_radius * np.sin(half), (top_radius + length) * np.sin(half)
    drop = length * np.cos(half)
    large = half > np.pi / 2
    top = arc_from_radius([-top_half, 0], [top_half, 0], top_radius, large_arc=large)
    side = line(top.end, [hem_half, -drop])
    hem = arc_from_radius(side.end, [-hem_half, -drop], top_radius + length, large_arc=large, right=False)
    return _ring_panel(name, top, side, hem, label, top_match, bottom_match)


def sector_from_suns(name: str, length: float, top_width: float, suns: float, **kwargs) -> PanelDraft:
    """A sector whose waist arc is `top_width` long and which covers `suns` of a full circle."""
    angle = suns * 2 * np.pi
    return ring_sector_panel(name, top_width / angle, length, angle, **kwargs)


def sector_from_widths(name: str, length: float, top_width: float, bottom_width: float, **kwargs) -> PanelDraft:
    """A sector `length` deep whose arcs are `top_width` and `bottom_width` long."""
    angle = (bottom_width - top_width) / length
    return ring_sector_panel(name, top_width / angle, length, angle, **kwargs)


def asymmetric_half_panel(name: str, top_radius: float, length_middle: float, length_side: float,
                          top_match: float | None = None) -> PanelDraft:
    """Half a ring whose hem is a circle shifted off the waist's centre: `length_middle` deep at the centre
    front or back, `length_side` at the sides."""
    top = arc_from_radius([-top_radius, 0], [top_radius, 0], top_radius, large_arc=False)
    side = line(top.end, [top_radius + length_side, 0])
    hem = arc_through(side.end, [-(top_radius + length_side), 0], [0, -(top_radius + length_middle)])
    return _ring_panel(name, top, side, hem, "leg", top_match, None)


def circle_skirt(body: dict, design: dict, rise: float | None = None, *, asymmetric: bool = False,
                 length: float | None = None, slits: bool = True, tag: str = "", top_ruffles: bool = True) -> Component:
    d = design["flare-skirt"]
    rise = d["rise"] if rise is None else rise
    waist, hips_depth, _ = rise_measurements(body, rise)
    length = max(hips_depth + d["length"] * body["_leg_length"] if length is None else length, MIN_SKIRT_LENGTH_CM)
    front_name, back_name = skirt_names(tag)
    front_match, back_match = body["waist"] - body["waist_back_width"], body["waist_back_width"]
    if not asymmetric:
        front = sector_from_suns(front_name, length, waist / 2, d["suns"] / 2, top_match=front_match)
        back = sector_from_suns(back_name, length, waist / 2, d["suns"] / 2, top_match=back_match)
    else:  # only a full circle (1 sun): the hem circle moves back, the front gets shorter
        radius = waist / 2 / np.pi
        front_length = d["asymm"]["front_length"] * length
        total = radius * 2 + length + front_length  # the hem circle's diameter
        offset = total / 2 - front_length - radius  # its centre behind the waist's
        side_length = np.sqrt((total / 2) ** 2 - offset**2) - radius
        front = asymmetric_half_panel(front_name, radius, front_length, side_length, top_match=front_match)
        back = asymmetric_half_panel(back_name, radius, length, side_length, top_match=back_match)
    front.translate_by([0, body["_waist_level"], CIRCLE_FRONT_Z])
    back.translate_by([0, body["_waist_level"], CIRCLE_BACK_Z])
    if d["cut"]["add"] and slits:
        _add_cut(front if d["cut"]["place"] > 0 else back, d["cut"], length)
    skirt = front_back(front, back, rise)
    skirt.length = front.interfaces["right"].edges()[0].length()  # down the side seam, not the arc's sag
    return skirt


def _add_cut(panel: PanelDraft, cut: dict, skirt_length: float) -> None:
    """A V cut up from the hem, `place` (a signed share of the hem) along it."""
    width, depth = cut["width"] * skirt_length, cut["depth"] * skirt_length
    hem_item = panel.interfaces["bottom"].items[0]
    hem = hem_item.edge
    hem_length = hem.length()
    offset = min(max(abs(cut["place"] * hem_length), width / 2), hem_length - width / 2)
    right = hem.start[0] > hem.end[0]  # the cut goes into the panel, whichever way the hem runs
    pieces, legs = insert_v(hem, offset, width, depth, right=right)
    k = panel.index(hem.key)
    panel.edges[k:k + 1] = pieces
    kept = [p for p in pieces if not any(p is leg for leg in legs)]  # what is left of the hem is still sewn
    panel.interfaces["bottom"].items[0:1] = [replace(hem_item, key=p.key) for p in kept]


def skirt_circle(body: dict, design: dict, rise: float | None = None, **options) -> Component:
    return circle_skirt(body, design, rise, **options)


def asymmetric_skirt_circle(body: dict, design: dict, rise: float | None = None, **options) -> Component:
    return circle_skirt(body, design, rise, asymmetric=True, **options)
