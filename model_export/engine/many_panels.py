"""The many-panel skirt: n identical gores around the body, each a trapezoid whose hem may be an arc."""

from __future__ import annotations

import copy

import numpy as np

from service.pattern.placement import euler_to_matrix

from .component import Component, rise_measurements
from .edges import arc_through, line, polyline
from .interfaces import Interface
from .panel import PanelDraft

MIN_SKIRT_LENGTH_CM = 5.0


def gore_panel(name: str, top_width: float, bottom_width: float, length: float, hem_curve: float) -> PanelDraft:
    """A trapezoid gore; `hem_curve` bows its hem out by that share of the hem's width (0: straight)."""
    flare = (bottom_width - top_width) / 2
    sides = polyline([0, 0], [flare, length], [flare + top_width, length], [flare * 2 + top_width, 0])
    if abs(hem_curve) < 1e-4:
        hem = line(sides[-1].end, sides[0].start)
    else:
        start, end = sides[-1].end, sides[0].start
        middle = (start + end) / 2 + hem_curve * np.array([-(end - start)[1], (end - start)[0]])
        hem = arc_through(start, end, middle)
    panel = PanelDraft(name, [*sides, hem], label="leg")
    panel.interfaces = {"right": panel.interface([sides[0]]), "top": panel.interface([sides[1]]),
                        "left": panel.interface([sides[2]]), "bottom": panel.interface([hem])}
    panel.shift_pivot(sides[0].end)  # the gore's top right corner
    return panel


def rotation_aligning(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """The rotation matrix turning direction a onto direction b about their common normal."""
    a, b = a / np.linalg.norm(a), b / np.linalg.norm(b)
    axis = np.cross(a, b)
    sin, cos = np.linalg.norm(axis), float(np.clip(a @ b, -1, 1))
    if sin < 1e-12:
        return np.eye(3)
    k = axis / sin
    cross = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    angle = np.arccos(cos)
    return np.eye(3) + np.sin(angle) * cross + (1 - np.cos(angle)) * cross @ cross


def skirt_many_panels(body: dict, design: dict, rise: float | None = None) -> Component:
    d = design["flare-skirt"]
    n = d["skirt-many-panels"]["n_panels"]
    rise = d["rise"] if rise is None else rise
    waist, hip_line, _ = rise_measurements(body, rise)
    length = max(hip_line + d["length"] * body["_leg_length"], MIN_SKIRT_LENGTH_CM)
    flare = 1 + d["suns"] * length * 2 * np.pi / waist  # hem width over waist width
    top_width = waist / n
    first = gore_panel("skirt_panel_0", top_width, top_width * flare, length, d["skirt-many-panels"]["panel_curve"])
    # Far enough from the axis that the hems of n gores fit around it.
    radius = first.edge(first.interfaces["bottom"].items[0].key).length() / (2 * np.tan(np.pi / n))
    first.translate_to([-radius, body["_waist_level"], 0])
    first.rotate_by(euler_to_matrix([0, -90, 0]))
    first.rotate_by(rotation_aligning(first.normal(), np.array([-radius, 0, top_width / 2])))
    first.interfaces["top"].reverse(True)
    gores = [first]
    step = euler_to_matrix([0, 360 / n, 0])
    for i in range(1, n):  # each gore the one before, turned about the body's axis
        gore = copy.deepcopy(gores[-1])
        gore.name = f"skirt_panel_{i}"
        gore.rotate_by(step)
        gore.translate_to(step @ gore.translation)
        gores.append(gore)
    skirt = Component(gores, rise=rise)
    for i in range(n):
        skirt.sew(gores[i - 1].interfaces["left"], gores[i].interfaces["right"])
    skirt.interfaces = {"top": Interface.joined(*[g.interfaces["top"] for g in gores])}
    return skirt
