"""The godet skirt: a pencil or two-panel skirt whose hem is cut by V notches with a triangle of fabric sewn
into each (the godets), which makes the hem flare."""

from __future__ import annotations

import math

import numpy as np

from .bottoms import pencil_skirt, skirt2
from .component import Component
from .edges import insert_v, polyline
from .panel import PanelDraft

GODET_OFFSET_CM = 5.0  # godets are laid out this much further from the body than their skirt panel
MIN_CUT_WIDTH_CM = 1.0


def godet_panel(name: str, width: float, depth: float) -> PanelDraft:
    """A triangle `width` wide at its base and `depth` tall; its two slanted sides are sewn into a notch."""
    loop = polyline([0, 0], [width / 2, depth], [width, 0], [0, 0])
    panel = PanelDraft(name, loop, label="leg")
    panel.interfaces = {"sides": panel.interface(loop[:2])}
    panel.top_center_pivot()
    panel.center_x()
    return panel


def godet_skirt(body: dict, design: dict, rise: float | None = None) -> Component:
    d = design["godet-skirt"]
    base = {"PencilSkirt": pencil_skirt, "Skirt2": skirt2}[d["base"]](body, design, rise=rise, slits=False)
    hem = base.interfaces["bottom"]
    godets = []
    for item in list(hem.items):
        godets += _godets_into(base, item.panel, item.key, d["insert_w"], d["insert_depth"],
                               int(d["num_inserts"] / len(hem)), d["cuts_distance"])
    base.panels += godets
    return base


def _godets_into(skirt: Component, panel: PanelDraft, hem_key: int, width: float, depth: float, count: int,
                 gap: float) -> list[PanelDraft]:
    """Cut `count` notches into the hem edge of `panel`, `gap` cm apart, and sew a godet into each."""
    hem = panel.edge(hem_key)
    hem_length = hem.length()
    lo, hi = panel.bbox_3d()  # before the notches: they do not change it
    z = panel.translation[2] + np.sign(panel.translation[2]) * GODET_OFFSET_CM
    cut_width = (hem_length - gap * count) / count
    if cut_width < MIN_CUT_WIDTH_CM:  # too many godets for the gaps: narrower gaps
        cut_width = MIN_CUT_WIDTH_CM
        gap = (hem_length - cut_width * count) / count
    side = math.sqrt((width / 2) ** 2 + depth**2)  # a godet's slanted side, the length of a notch's side
    if side > cut_width / 2:
        cut_depth = math.sqrt(side**2 - (cut_width / 2) ** 2)
    else:  # a notch wider than the godet's sides allow: shallow, as wide as they reach
        cut_depth = 1.0
        cut_width = 2 * math.sqrt(side**2 - cut_depth**2)

    first = godet_panel(f"ins_{panel.name}_0", width, depth)
    first.translate_by([(lo[0] + hi[0]) / 2 - count * width / 2 + width / 2, lo[1] + depth, z])
    godets = [first]
    for i in range(1, count):  # side by side along the hem
        copy = godet_panel(f"ins_{panel.name}_{i}", width, depth)
        copy.translation = first.translation.copy()
        copy.translate_by([width * i, 0, 0])
        godets.append(copy)

    right = z < 0  # notches go into the panel: to the right of the back's hem, the left of the front's
    rest = hem
    for i in range(count):
        offset = cut_width / 2 + (gap / 2 if i == 0 else gap)
        pieces, legs = insert_v(rest, offset, cut_width, cut_depth, right=right)
        k = panel.index(rest.key)
        panel.edges[k:k + 1] = pieces
        rest = pieces[-1]
        notch = panel.interface(legs)
        if right:
            notch.reverse()
        skirt.sew(godets[count - 1 - i if right else i].interfaces["sides"], notch)
    return godets
