"""Grading: a pattern made for one body, re-sized to another (pure functions over numpy; units cm).

A pattern maker grades a pattern from one size to the next by moving its points by body zone: widths
follow the girth of the body at that height, lengths follow the body's heights. This module does that
with GarmentCode's placement: every point of a panel (vertices, Bezier control points, a point on each
arc) is taken to the world by the panel's rotation and translation, moved there by a map from the source
body to the target body, and brought back into the panel's plane.

- Body and leg panels (`panel_label` "body" / "leg") follow the torso map: a height y goes to the
  target's height by the landmarks floor, crotch, hip, waist, bust and neck level and the top of the
  head (piecewise linear); x and z, around the body's vertical axis, scale by the girth ratio at that
  height (hips below the hip level, then waist, bust and shoulders). Front and back panels of one zone
  scale alike, so the seams between them keep equal lengths. A panel that faces the front or the back
  keeps its depth, as GarmentCode lays such panels out at fixed depths.
- Arm panels (sleeves, cuffs) follow the arm map of their side: along the sleeve's axis (its panel x
  axis, GarmentCode's sleeve frame) lengths scale by arm length; across it, by the torso's girth ratio at
  the shoulder end, tending to the wrist ratio at the wrist. The shoulder end moves with the torso map,
  so a sleeve stays at its armhole.

Grading from a body to itself returns every point exactly (a test). What grading cannot do is change the
design: a pattern drawn for a slim body keeps its ease and proportions on a larger one.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from .curves import CIRCLE, absolute_to_relative, circle_arc_angles, circle_from_points, relative_to_absolute
from .panel_slots import panel_label
from .placement import euler_to_matrix, panel_to_world
from .spec import Specification

# A panel whose normal is within about 30 degrees of the z axis faces the front or the back.
FACING_COS = float(np.cos(np.deg2rad(30.0)))

# Torso landmarks, bottom to top; each is a height above the floor (cm) of a complete measurement set.
LANDMARKS = ("floor", "crotch", "hip", "waist", "bust", "neck", "head")


def landmark_heights(body: Mapping[str, float]) -> np.ndarray:
    """(7,) heights of LANDMARKS (cm), after GarmentCode's body parameters (`_waist_level`, `_leg_length`)."""
    neck = body["height"] - body["head_l"]
    waist = neck - body["waist_line"]
    hip = waist - body["hips_line"]
    return np.array([0.0, hip - body["crotch_hip_diff"], hip, waist, neck - body["vert_bust_line"], neck, body["height"]])


def landmark_girths(body: Mapping[str, float]) -> np.ndarray:
    """(7,) girths (cm) that size widths at each landmark: below the hips the hips (skirts and pants hang from
    them), then waist and bust; from the neck up the shoulder width (necklines, collars and hoods sit on it)."""
    return np.array([body["hips"], body["hips"], body["hips"], body["waist"], body["bust"], body["shoulder_w"], body["shoulder_w"]])


def _interp_extrapolated(y: np.ndarray, xp: np.ndarray, fp: np.ndarray) -> np.ndarray:
    """np.interp continued linearly past both ends by the end segments."""
    out = np.interp(y, xp, fp)
    low, high = y < xp[0], y > xp[-1]
    out[low] = fp[0] + (y[low] - xp[0]) * (fp[1] - fp[0]) / (xp[1] - xp[0])
    out[high] = fp[-1] + (y[high] - xp[-1]) * (fp[-1] - fp[-2]) / (xp[-1] - xp[-2])
    return out


class BodyGrading:
    """The world maps from a source body to a target body (both complete GarmentCode measurement sets)."""

    def __init__(self, source: Mapping[str, float], target: Mapping[str, float]):
        self.heights, self.target_heights = landmark_heights(source), landmark_heights(target)  # (7,)
        self.girth_ratios = landmark_girths(target) / landmark_girths(source)  # (7,)
        self.waist = float(self.heights[LANDMARKS.index("waist")])
        self.arm_ratio = target["arm_length"] / source["arm_length"]
        self.wrist_ratio = target["wrist"] / source["wrist"]
        self.arm_length = source["arm_length"]
        self.identity = all(float(source[k]) == float(target[k]) for k in source)

    def girth_ratio(self, y: np.ndarray) -> np.ndarray:
        """(k,) heights on the source body (cm) -> width ratio there (clamped past the ends)."""
        return np.interp(y, self.heights, self.girth_ratios)

    def torso(self, points: np.ndarray, lower: bool = False, shift: float = 0.0) -> np.ndarray:
        """(k, 3) world points around the source body -> around the target body.

        GarmentCode sizes a bodice from the bust down to the waist and a skirt or pants from the waist down,
        wherever their panels are laid out: `lower` (skirts, pants, waistbands) takes no ratio from above the
        waist and continues its heights past the waist by the hip segment; a bodice takes no ratio from below
        the waist. `shift` (cm) moves the points up before the map and back after it: a lower garment laid
        out below the waist is graded as worn, its waist edge at the waist."""
        y = points[:, 1] + shift
        if lower:
            ratio = self.girth_ratio(np.minimum(y, self.waist))
            top = LANDMARKS.index("waist") + 1
            height = _interp_extrapolated(y, self.heights[:top], self.target_heights[:top])
        else:
            ratio = self.girth_ratio(np.maximum(y, self.waist))
            height = _interp_extrapolated(y, self.heights, self.target_heights)
        return np.stack([points[:, 0] * ratio, height - shift, points[:, 2] * ratio], axis=-1)

    def arm(self, points: np.ndarray, shoulder: np.ndarray, axis: np.ndarray) -> np.ndarray:
        """(k, 3) world points of one arm's panels -> graded; `shoulder` (3,) the sleeve's shoulder end on its
        axis, `axis` (3,) the unit direction from the shoulder to the wrist."""
        offset = points - shoulder  # (k, 3)
        along = offset @ axis  # (k,)
        radial = offset - along[:, None] * axis  # (k, 3)
        top_ratio = float(self.girth_ratio(np.array([max(shoulder[1], self.waist)]))[0])
        across = np.interp(along, [0.0, self.arm_length], [top_ratio, self.wrist_ratio])  # (k,)
        moved_shoulder = self.torso(shoulder[None])[0]
        return moved_shoulder + (self.arm_ratio * along)[:, None] * axis + across[:, None] * radial


# ---------------------------------------------------------------------------------------------------------
# Panels: points out to the world and back
# ---------------------------------------------------------------------------------------------------------


def _arc_midpoint(start: np.ndarray, end: np.ndarray, params) -> np.ndarray:
    center, a0, sweep = circle_arc_angles(start, end, params[0], params[1], params[2])
    radius = float(np.hypot(*(start - center)))
    angle = a0 + 0.5 * sweep
    return center + radius * np.array([np.cos(angle), np.sin(angle)])


def panel_points(panel) -> tuple[np.ndarray, list[tuple[int, str, int]]]:
    """(all 2D points of the panel (k, 2): its vertices, then each curved edge's control or arc-midpoint points,
    [(edge index, curve type, first row of its points)])."""
    vertices = np.asarray(panel.vertices, dtype=np.float64)
    rows, curves = [vertices], []
    start_row = len(vertices)
    for index, edge in enumerate(panel.edges):
        c = edge.curvature
        if c is None:
            continue
        start, end = vertices[edge.endpoints[0]], vertices[edge.endpoints[1]]
        extra = (_arc_midpoint(start, end, c.params)[None] if c.type == CIRCLE
                 else relative_to_absolute(start, end, np.asarray(c.params, dtype=np.float64)))
        curves.append((index, c.type, start_row))
        rows.append(extra)
        start_row += len(extra)
    return np.concatenate(rows), curves


def rebuilt_panel(panel, points: np.ndarray, curves, translation: np.ndarray) -> dict:
    """The panel's JSON with its points replaced by `points` (same rows as `panel_points`)."""
    count = len(panel.vertices)
    vertices = points[:count]
    document = panel.model_dump(mode="json", exclude_none=True)
    document["translation"] = [float(v) for v in translation]
    document["vertices"] = [[float(x), float(y)] for x, y in vertices]
    for index, curve_type, row in curves:
        edge = panel.edges[index]
        start, end = vertices[edge.endpoints[0]], vertices[edge.endpoints[1]]
        original = edge.curvature.params
        with np.errstate(divide="ignore", invalid="ignore"):
            if curve_type == CIRCLE:
                radius, large_arc, right = circle_from_points(start, end, points[row])
                params = [radius, int(large_arc), int(right)]
                if not np.isfinite(radius):  # the moved arc came out straight: keep its shape, scaled with its chord
                    old_chord = np.subtract(*np.asarray(panel.vertices, dtype=np.float64)[list(edge.endpoints)])
                    scale = float(np.hypot(*(end - start)) / max(np.hypot(*old_chord), 1e-9))
                    params = [float(original[0]) * scale, int(original[1]), int(original[2])]
            else:
                k = 1 if curve_type == "quadratic" else 2
                params = absolute_to_relative(start, end, points[row:row + k]).tolist()
                if not np.all(np.isfinite(params)):  # a zero-length edge: relative control points are kept as they were
                    params = [list(p) for p in original]
        document["edges"][index]["curvature"]["params"] = params
    return document


def _arm_frames(spec: Specification) -> dict[int, tuple[np.ndarray, np.ndarray]]:
    """{side (+1 left, -1 right): (shoulder end (3,), axis (3,))} of each side that has sleeve panels.

    The axis is the sleeve panels' x axis in the world (GarmentCode builds a sleeve along its panel x axis),
    turned to point away from the body; the shoulder end is where the sleeves' points begin along it,
    on the line through their centroid."""
    frames = {}
    for side in (1, -1):
        points, axes = [], []
        for name, panel in spec.pattern.panels.items():
            if panel_label(name) != "arm" or "sleeve" not in name:
                continue
            rotation = euler_to_matrix(panel.rotation)
            world = panel_to_world(np.asarray(panel.vertices, dtype=np.float64), rotation, panel.translation)
            if np.sign(world[:, 0].mean()) != side:
                continue
            points.append(world)
            axes.append(rotation[:, 0])
        if not points:
            continue
        axis = np.mean([a if a[0] * side > 0 else -a for a in axes], axis=0)
        axis /= np.linalg.norm(axis)
        world = np.concatenate(points)
        centroid = world.mean(axis=0)
        shoulder = centroid + ((world @ axis).min() - centroid @ axis) * axis
        frames[side] = (shoulder, axis)
    return frames


def is_lower_panel(name: str) -> bool:
    """Skirts, pants and waistbands: the panels GarmentCode sizes from the waist down."""
    return panel_label(name) == "leg" or name.startswith("wb_")


def _lower_shift(spec: Specification, waist: float) -> float:
    """How far (cm) the lower garment is laid out below where it is worn.

    A skirt or pants sewn to a bodice (a dress, a jumpsuit) is laid out below the bodice's hem: its waist
    edge (`lower_interface`) is graded as if at the body's waist. A lower garment on its own is laid out at
    its worn height (its rise may sit below the waist): 0."""
    panels = spec.pattern.panels
    waist_edges = {(name, k) for name, panel in panels.items() if is_lower_panel(name)
                   for k, edge in enumerate(panel.edges) if edge.label == "lower_interface"}
    under_bodice = any(((a.panel, a.edge) in waist_edges and not is_lower_panel(b.panel)) or
                       ((b.panel, b.edge) in waist_edges and not is_lower_panel(a.panel))
                       for a, b, *_ in spec.pattern.stitches)
    if not under_bodice:
        return 0.0
    heights = []
    for name, k in waist_edges:
        panel = panels[name]
        ends = np.asarray(panel.vertices, dtype=np.float64)[list(panel.edges[k].endpoints)]  # (2, 2)
        heights += list(panel_to_world(ends, euler_to_matrix(panel.rotation), panel.translation)[:, 1])
    return waist - float(np.mean(heights))


def grade_pattern(spec: Specification, source: Mapping[str, float], target: Mapping[str, float]) -> Specification:
    """The pattern `spec`, made for the body `source`, graded to the body `target` (complete measurements).

    Panels keep their names, edges, stitches, rotations and curve types; vertices, curvature parameters and
    translations move. Validate the result: grading is smooth and small for adult bodies, but is not a repair.
    """
    grading = BodyGrading(source, target)
    if grading.identity:
        return spec.model_copy(deep=True)
    arms = _arm_frames(spec)
    shift = _lower_shift(spec, grading.waist)
    # Everything but the panels as it was; each panel is rebuilt from its own dump in `rebuilt_panel`.
    document = spec.model_dump(mode="json", exclude_none=True, exclude={"pattern": {"panels"}})
    document["pattern"]["panels"] = {}
    for name, panel in spec.pattern.panels.items():
        rotation = euler_to_matrix(panel.rotation)  # (3, 3)
        translation = np.asarray(panel.translation, dtype=np.float64)
        points, curves = panel_points(panel)  # (k, 2)
        world = np.concatenate([panel_to_world(points, rotation, translation), translation[None]])  # (k + 1, 3)
        side = int(np.sign(world[:-1, 0].mean())) or 1
        if panel_label(name) == "arm" and side in arms:
            moved = grading.arm(world, *arms[side])
        elif is_lower_panel(name):
            moved = grading.torso(world, lower=True, shift=shift)
        else:
            moved = grading.torso(world)
        new_translation = moved[-1]
        if abs(rotation[2, 2]) > FACING_COS:
            # GarmentCode lays front and back panels out at fixed depths in front of and behind any body.
            new_translation[2] = translation[2]
        local = (moved[:-1] - new_translation) @ rotation  # (k, 3): back into the panel frame
        document["pattern"]["panels"][name] = rebuilt_panel(panel, local[:, :2], curves, new_translation)
    return Specification.model_validate(document)
