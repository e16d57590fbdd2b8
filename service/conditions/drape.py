"""A fast geometric drape: the placed flat panels of a pattern mapped onto a body proxy, as the garment is worn.

Not a cloth simulation; a believable silhouette with its seams, for sketches (issue: drawings that look like
what people draw). Three parts:

- `BodyProxy`: the body from its 26 measurements as tubes of elliptic sections: the torso (neck, shoulders,
  bust, underbust, waist, hips, crotch, then the hull of both legs down to the ankles), each leg, each arm at
  `arm_pose_angle`, and the head. Heights come from the length measurements; the depth-to-width ratio and
  front/back offset of each section were read off GarmentCode's mean body mesh (mean_all.obj).
- Fabric coordinates of a panel: its lateral position `u` around the tube and its depth `s` down it. A plain
  panel takes them from its placement. A *fan* (a panel hanging from a circular arc, as in circle skirts)
  is unrolled first: depth is the distance below the arc, lateral position the arc length at the point's own
  radius, so its whole hem hangs at one height instead of rising at the sides as the flat fan does. Fans and
  bottom panels then hang from what their top is stitched to (GarmentCode lays tiers out with gaps).
- The wrap: panels side by side around a tube form a layer (bodice, waistband, bottom, sleeves, ...). At each
  depth the layer's fabric circumference is the sum of its panels' widths, and a lateral position becomes an
  angle at the radius that fabric wraps at (the body's, or the fabric's own where it is wider), so panels
  that wrap the body follow it and the side seams of front and back meet. Where the fabric is wider than the
  body it hangs under gravity as a cone: the silhouette takes a share of the extra radius (`HANG_SHARE`), the
  rest falls into folds (a wave of the radius, in phase around the tube, so folds run across seams), and the
  cone's slant shortens the drop.

`drape_pattern` returns each panel's draped outline (M, 3) in the order of its flat outline, and fold lines.
About 220 garments per CPU second (benchmarks/drape_speed.py).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from ..pattern import curves
from ..pattern.geometry import outline_of_polylines, panels_edge_polylines, polygon_area
from ..pattern.panel_slots import panel_label
from ..pattern.placement import euler_to_matrix, panel_to_world
from ..pattern.spec import Panel, Specification
from .body import complete_measurements

DRAPE_SAMPLES = 10  # points per curved edge
EASE = 1.02  # a panel never lies closer to the body than this share of its radius ...
EASE_CM = 0.4  # ... plus this much
HANG_SHARE = 0.55  # of a hanging panel's extra radius that shows in the silhouette; the rest is folds
FOLDS_PER_TURN = {"torso": 16, "leg": 8, "arm": 7, "head": 0}
TUBE_EASE = {"head": 1.35}  # a standing collar on the head tube stands off it (hoods: HOOD_EASE)
HOOD_BELOW_NECK_CM, HOOD_ABOVE_CROWN_CM = 2.0, 3.0  # a hood worn up reaches from the neckline to over the crown
HOOD_EASE = 1.5  # a hood worn up stands off the head more than a collar: about 25 cm wide on the mean body
HOOD_FACE_DEG = 40.0  # the face opening at its widest: the hood's front edge this far round the head from the front
MAX_FOLD_DEPTH = 0.18  # fold amplitude, as a share of the radius
PANTS_BLEND_CM = 6.0  # pants turn from the torso tube to the leg tube over this height around the crotch

# Sections of the mean body mesh: (depth / width, centre z in cm), torso and legs.
TORSO_SHAPE = {"neck": (0.8, -1.9), "shoulder": (0.42, -2.8), "bust": (0.75, 0.35), "underbust": (0.76, 0.5),
               "waist": (0.77, 2.0), "hips": (0.67, -1.6), "crotch": (0.55, -0.6), "thigh": (0.5, 0.0),
               "knee": (0.4, -2.0), "ankle": (0.38, -4.5)}


@dataclass(frozen=True)
class Tube:
    """A body part as a tube: an axis from `origin` along `axis` (unit, pointing away from the support), a
    front direction `front` and a side direction `side` (both unit, perpendicular to the axis), and elliptic
    sections at depths `depths` (K,) along it: half-widths (along `side`), half-depths (along `front`), and
    centre offsets (along `front`)."""

    kind: str
    origin: np.ndarray  # (3,)
    axis: np.ndarray  # (3,)
    front: np.ndarray  # (3,)
    side: np.ndarray  # (3,)
    depths: np.ndarray  # (K,) increasing
    half_widths: np.ndarray  # (K,)
    half_depths: np.ndarray  # (K,)
    centre_offsets: np.ndarray  # (K,)

    def radius(self, s: np.ndarray) -> np.ndarray:
        """Mean radius (perimeter / 2 pi) of the sections at depths s."""
        a, b = np.interp(s, self.depths, self.half_widths), np.interp(s, self.depths, self.half_depths)
        return np.sqrt((a * a + b * b) / 2.0)

    def ratio(self, s: np.ndarray) -> np.ndarray:
        return np.interp(s, self.depths, self.half_depths) / np.interp(s, self.depths, self.half_widths)

    def coordinates(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """World points (M, 3) -> depth s (M,), and the offset from the axis along front and side (M,), (M,)."""
        rel = points - self.origin  # (M, 3)
        s = rel @ self.axis
        front = rel @ self.front - np.interp(s, self.depths, self.centre_offsets)
        return s, front, rel @ self.side

    def point(self, s: np.ndarray, angle: np.ndarray, radius: np.ndarray, ratio: np.ndarray) -> np.ndarray:
        """World points (M, 3) at depth s, angle (0 = front, + toward `side`), mean radius and depth/width ratio."""
        half_width = radius * np.sqrt(2.0 / (1.0 + ratio * ratio))
        front = ratio * half_width * np.cos(angle) + np.interp(s, self.depths, self.centre_offsets)
        return (self.origin + s[:, None] * self.axis + front[:, None] * self.front
                + (half_width * np.sin(angle))[:, None] * self.side)


def _ellipse_half_width(circumference: float, ratio: float) -> float:
    """Half-width a of the ellipse with half-depth ratio * a and this perimeter (Ramanujan's first approximation)."""
    unit = np.pi * (3.0 * (1.0 + ratio) - np.sqrt((3.0 + ratio) * (1.0 + 3.0 * ratio)))  # the perimeter at a = 1
    return circumference / unit


class BodyProxy:
    """The tubes of one body, from its measurements (any subset; the rest completed as `complete_measurements`)."""

    def __init__(self, measurements: Mapping[str, float] | None = None, arm_pose_deg: float | None = None):
        """arm_pose_deg: the arms' angle below the horizontal, if not the body's `arm_pose_angle` (a drawing may
        show the arms anywhere from held out to hanging, beyond the range of a body measurement)."""
        m = complete_measurements(dict(measurements or {}))
        self.measurements = m
        neck = m["height"] - m["head_l"]
        shoulder = neck - (m["shoulder_w"] / 2 - m["neck_w"] / 2) * np.tan(np.deg2rad(m["shoulder_incl"]))
        bust = neck - m["vert_bust_line"]
        waist = neck - m["waist_line"]
        hips = waist - m["hips_line"]
        crotch = hips - m["crotch_hip_diff"]
        self.heights = {"neck": neck, "shoulder": shoulder, "bust": bust, "waist": waist, "hips": hips, "crotch": crotch}
        hip_a = _ellipse_half_width(m["hips"], TORSO_SHAPE["hips"][0])
        # (name, height, half-width) from the head down; the legs' hull below the crotch follows the mesh.
        sections = [
            ("neck", neck + 3.0, m["neck_w"] / 2 * 0.75),
            ("shoulder", shoulder, m["shoulder_w"] / 2 + 2.0),
            ("bust", bust, _ellipse_half_width(m["bust"], TORSO_SHAPE["bust"][0])),
            ("underbust", bust - 0.3 * (bust - waist), _ellipse_half_width(m["underbust"], TORSO_SHAPE["underbust"][0])),
            ("waist", waist, _ellipse_half_width(m["waist"], TORSO_SHAPE["waist"][0])),
            ("hips", hips, hip_a),
            ("crotch", crotch, 1.0 * hip_a),
            ("thigh", crotch - 8.0, 0.96 * hip_a),
            ("knee", 0.62 * crotch, 0.84 * hip_a),
            ("ankle", 0.12 * crotch, 0.70 * hip_a),
        ]
        top = sections[0][1]
        depths = np.array([top - y for _, y, _ in sections])
        widths = np.array([a for _, _, a in sections])
        ratios = np.array([TORSO_SHAPE[name][0] for name, _, _ in sections])
        up, front_z, side_x = np.array([0.0, 1.0, 0.0]), np.array([0.0, 0.0, 1.0]), np.array([1.0, 0.0, 0.0])
        self.torso = Tube("torso", np.array([0.0, top, 0.0]), -up, front_z, side_x, depths, widths, widths * ratios,
                          np.array([TORSO_SHAPE[name][1] for name, _, _ in sections]))
        # Legs: from the crotch down; the axis sits half a hip half-width off the middle.
        thigh_r = m["leg_circ"] / (2 * np.pi)
        leg_depths = np.array([0.0, 8.0, crotch - 0.62 * crotch, crotch - 0.12 * crotch, crotch])
        leg_r = thigh_r * np.array([1.0, 1.0, 0.62, 0.42, 0.42])
        self.legs = {
            sign: Tube("leg", np.array([sign * 0.51 * hip_a, crotch, 0.0]), -up, front_z, sign * side_x, leg_depths,
                       leg_r * 0.97, leg_r * 1.03, np.array([0.0, 0.0, -2.0, -4.5, -4.5]))
            for sign in (-1.0, 1.0)
        }
        # Arms: from the shoulder joint, down and out at the arm pose angle; the side direction points up-out.
        pose = np.deg2rad(m["arm_pose_angle"] if arm_pose_deg is None else arm_pose_deg)
        upper_r = max(m["wrist"] / (2 * np.pi) * 1.75, 3.0)
        arm_depths = np.array([0.0, 0.5 * m["arm_length"], m["arm_length"], m["arm_length"] + 18.0])
        arm_r = np.array([upper_r * 1.15, upper_r, m["wrist"] / (2 * np.pi), m["wrist"] / (2 * np.pi)])
        self.arms = {}
        for sign in (-1.0, 1.0):
            axis = np.array([sign * np.cos(pose), -np.sin(pose), 0.0])
            side = np.array([sign * np.sin(pose), np.cos(pose), 0.0])
            origin = np.array([sign * (m["shoulder_w"] / 2 - 1.0), shoulder - 4.0, -1.5])
            self.arms[sign] = Tube("arm", origin, axis, front_z, side, arm_depths, arm_r, arm_r * 0.95, np.zeros(4))
        # The head: a dome over the crown, widest at the temples, narrowing to the neck; it starts a little above
        # the crown, where a hood worn up closes over it.
        above = HOOD_ABOVE_CROWN_CM + 1.0
        head_depths = above + np.array([-above, 0.0, 0.12 * m["head_l"], 0.35 * m["head_l"], m["head_l"] + 4.0])
        self.head = Tube("head", np.array([0.0, m["height"] + above, 0.0]), -up, front_z, side_x, head_depths,
                         np.array([0.5, 4.5, 7.0, 8.0, 6.5]), np.array([0.6, 5.5, 8.5, 10.0, 7.0]),
                         np.array([-1.0, -1.0, -1.0, -1.0, -2.0]))

    def tube_for(self, name: str, world: np.ndarray) -> Tube:
        """The tube a placed panel (world outline (M, 3)) hangs on: by its name where that says, else by where it is."""
        centre = world.mean(axis=0)
        sign = 1.0 if centre[0] >= 0 else -1.0
        if panel_label(name) == "arm":  # sleeves and their cuffs
            return self.arms[sign]
        if "hood" in name or ("collar" in name and centre[1] > self.heights["neck"] - 2.0):
            return self.head
        if name.startswith("pant_") and "cuff" in name:
            return self.legs[sign]
        return self.torso


@dataclass(frozen=True)
class DrapedPanel:
    """One panel as worn: its outline (M, 3) in the order of its flat outline, and fold lines (each (K, 3)).

    `surface`: for a panel that wraps past the side of its tube (a hood half runs from the face opening round to
    the centre back), closed outlines (K, 3) of its surface cut at the silhouette, its part toward the front and
    its part toward the back; a drawing fills and strokes these instead of the outline, whose projection would
    miss the silhouette. Empty for other panels."""

    name: str
    outline: np.ndarray
    folds: list[np.ndarray]
    surface: tuple[np.ndarray, ...] = ()


def _fan(panel: Panel, points: np.ndarray) -> tuple[np.ndarray, float, list[int]] | None:
    """(centre (2,), radius, its edges) of the circular arc a fan-shaped panel hangs from, in panel coordinates,
    if it is one: its smallest arc whose centre lies at or above the whole panel, with every point outside it."""
    vertices = np.asarray(panel.vertices, dtype=np.float64)
    arcs = []
    for k, edge in enumerate(panel.edges):
        c = edge.curvature
        if c is None or c.type != curves.CIRCLE:
            continue
        start, end = vertices[edge.endpoints[0]], vertices[edge.endpoints[1]]
        centre = curves.circle_center(start, end, float(c.params[0]), bool(c.params[1]), bool(c.params[2]))
        arcs.append((k, centre, float(np.hypot(*(start - centre)))))
    best = None
    for k, centre, radius in arcs:
        if radius < 3.0 or centre[1] < points[:, 1].max() - 1.0:
            continue
        if np.hypot(*(points - centre).T).min() < radius - 1.0:
            continue
        if best is None or radius < best[1]:
            best = (centre, radius)
    if best is None:
        return None
    centre, radius = best
    support = [k for k, c, r in arcs if abs(r - radius) < 0.5 and np.hypot(*(c - centre)) < 0.5]
    return centre, radius, support


def _unrolled_fan(points: np.ndarray, centre: np.ndarray, radius: float, flat_top: float) -> np.ndarray:
    """Panel points (M, 2) of a fan -> the same fabric unrolled: straight down by the distance below the arc,
    sideways by the arc length (at the point's own radius) from below the centre, so that every depth keeps its
    width. The arc sits at `flat_top`, the top of the flat panel, where GarmentCode aligns it to what it is sewn
    to (`_hang_from_partners` moves it to where its partner is)."""
    rel = points - centre
    rho = np.hypot(rel[:, 0], rel[:, 1])
    theta = np.arctan2(rel[:, 0], -rel[:, 1])  # 0 straight below the centre
    return np.stack([centre[0] + rho * theta, flat_top - (rho - radius)], axis=1)


def _crossings(u: np.ndarray, s: np.ndarray, levels: np.ndarray) -> np.ndarray:
    """Where the closed polygon (u, s) (M,) crosses each horizontal line s = level (L,): u (L, M), NaN where a
    segment does not cross it."""
    a_u, a_s, b_u, b_s = u, s, np.roll(u, -1), np.roll(s, -1)
    ys = levels[:, None]  # (L, 1)
    crosses = (a_s <= ys) != (b_s <= ys)  # (L, M)
    ds = np.where(b_s != a_s, b_s - a_s, 1.0)
    return np.where(crosses, a_u + (ys - a_s) * (b_u - a_u) / ds, np.nan)


def _level_widths(u: np.ndarray, s: np.ndarray, levels: np.ndarray) -> np.ndarray:
    """Width (L,) inside the closed polygon (u, s) (M,) on each level s = const (0 where it does not reach)."""
    x = np.sort(_crossings(u, s, levels), axis=1)  # (L, M) crossings first, NaN last
    m = x.shape[1] // 2 * 2
    return np.nansum(x[:, 1:m:2] - x[:, 0:m:2], axis=1)  # inside between crossings 0-1, 2-3, ...


LEVEL_STEP_CM = 2.0  # the depth grid on which each layer's width around its tube is summed


@dataclass
class _Placed:
    """A panel on its tube before the wrap: lateral position u and depth s of its outline points."""

    name: str
    tube: Tube
    layer: tuple[str, int]
    s: np.ndarray  # (M,)
    u: np.ndarray  # (M,)
    facing: float  # the panel's angle around the tube


def _layer(name: str) -> str:
    """Panels that lie side by side around a tube (their widths add up to its circumference) share a layer.

    Cuffs share the layer of their sleeve or trouser leg (they lie below it, so no width is counted twice):
    one layer has one drop profile, so a cuff stays on the hem it is sewn to."""
    if panel_label(name) == "arm":
        return "sleeve"
    for key in ("wb_", "hood", "collar", "torso", "pant"):
        if key in name:
            return key
    return "bottom"


def _placed(name: str, tube: Tube, world: np.ndarray, normal: np.ndarray) -> _Placed:
    s, front, side = tube.coordinates(world)
    facing = float(np.arctan2(normal @ tube.side, normal @ tube.front))
    u = side * np.cos(facing) - front * np.sin(facing)  # along the panel, from the tube's axis, cm
    return _Placed(name, tube, (_layer(name), id(tube)), s, u, facing)


@dataclass
class _LayerProfile:
    """One layer on one tube, on a depth grid: the radius the fabric wraps at, its silhouette, drop and folds."""

    levels: np.ndarray  # (L,)
    wrap: np.ndarray  # (L,) radius that sets the angle of a lateral position
    silhouette: np.ndarray  # (L,) mean radius of the worn surface
    drop: np.ndarray  # (L,) depth along the tube after the cone's slant
    fold_depth: np.ndarray  # (L,) share of the radius
    ratio: np.ndarray  # (L,) depth / width of the sections


def _profile(tube: Tube, members: list[_Placed]) -> _LayerProfile:
    lo = min(float(p.s.min()) for p in members)
    hi = max(float(p.s.max()) for p in members)
    # Just inside the extremes: a level through a horizontal top or hem edge would see no width there.
    levels = np.linspace(lo + 0.01, hi - 0.01, max(2, int(np.ceil((hi - lo) / LEVEL_STEP_CM)) + 1))
    width = sum(_level_widths(p.u, p.s, levels) for p in members)  # (L,) around the whole tube
    body = tube.radius(levels) * EASE * TUBE_EASE.get(tube.kind, 1.0) + EASE_CM
    fabric = width / (2.0 * np.pi)
    wrap = np.maximum(body, fabric)
    silhouette = body + HANG_SHARE * (wrap - body)
    step = np.diff(levels)
    slope = np.diff(silhouette) / step
    drop = np.concatenate([[levels[0]], levels[0] + np.cumsum(np.sqrt(np.clip(1.0 - slope**2, 0.25, 1.0)) * step)])
    fold_depth = np.minimum(MAX_FOLD_DEPTH, 0.35 * (wrap - silhouette) / silhouette)
    ratio_body = tube.ratio(levels)
    roundness = np.clip(silhouette / body - 1.0, 0.0, 1.0)  # hanging fabric is rounder than the body under it
    return _LayerProfile(levels, wrap, silhouette, drop, fold_depth, ratio_body + (1.0 - ratio_body) * roundness)


def _wrapped(p: _Placed, profile: _LayerProfile, s: np.ndarray, u: np.ndarray) -> np.ndarray:
    """Points of a placed panel at depths s and lateral positions u -> world points (M, 3) as worn."""
    at = lambda values: np.interp(s, profile.levels, values)  # noqa: E731
    angle = p.facing + u / at(profile.wrap)
    radius = at(profile.silhouette) * (1.0 + at(profile.fold_depth) * np.cos(FOLDS_PER_TURN[p.tube.kind] * angle))
    return p.tube.point(at(profile.drop), angle, radius, at(profile.ratio))


def _fold_lines(p: _Placed, profile: _LayerProfile) -> list[np.ndarray]:
    """Lines down the troughs between folds, from a third of the way into the folded depth to the hem."""
    per_turn = FOLDS_PER_TURN[p.tube.kind]
    inside = (profile.levels >= p.s.min()) & (profile.levels <= p.s.max())
    deep = profile.levels[inside & (profile.fold_depth > 0.03)]
    if not per_turn or len(deep) < 2:
        return []
    depths = np.linspace(deep[0] + 0.35 * (deep[-1] - deep[0]), deep[-1], 8)
    wrap = np.interp(depths, profile.levels, profile.wrap)  # (8,)
    troughs = (2 * np.arange(per_turn) + 1) * np.pi / per_turn  # (F,) the radius is smallest between two folds
    u = np.angle(np.exp(1j * (troughs[:, None] - p.facing))) * wrap  # (F, 8) the lateral position of each angle
    inside = _inside(p.u, p.s, u.ravel(), np.tile(depths, per_turn)).reshape(per_turn, -1).all(axis=1)  # (F,)
    return [_wrapped(p, profile, depths, line) for line in u[inside]]


def _inside(outline_u: np.ndarray, outline_s: np.ndarray, u: np.ndarray, s: np.ndarray) -> np.ndarray:
    """Whether each point (u, s) (N,) lies inside the closed polygon (outline_u, outline_s) (M,), even-odd rule."""
    right_of_point = _crossings(outline_u, outline_s, s) > u[:, None]  # (N, M); NaN (no crossing) compares False
    return (right_of_point.sum(axis=1) % 2).astype(bool)


def drape_pattern(spec: Specification, body: Mapping[str, float] | None = None, proxy: BodyProxy | None = None,
                  samples: int = DRAPE_SAMPLES, folds: bool = True) -> list[DrapedPanel]:
    """Each panel of a placed pattern as worn on the body (see the module doc)."""
    proxy = proxy or BodyProxy(body)
    names = list(spec.pattern.panels)
    panels = [spec.pattern.panels[name] for name in names]
    worlds, normals, fans, edge_points = {}, {}, {}, {}
    for name, panel, polylines in zip(names, panels, panels_edge_polylines(panels, samples)):
        flat = outline_of_polylines(polylines)  # (M, 2)
        if len(flat) < 3:
            continue
        rotation = euler_to_matrix(panel.rotation)
        fan = _fan(panel, flat)
        unroll = (lambda q, fan=fan: _unrolled_fan(q, *fan[:2], flat_top=float(flat[:, 1].max()))) if fan else (lambda q: q)
        edge_points[name] = [panel_to_world(unroll(line), rotation, panel.translation) for line in polylines]
        worlds[name] = outline_of_polylines(edge_points[name])  # (M, 3)
        # The panel's outside: GarmentCode mirrors back panels instead of turning them, so the outline's winding
        # (counterclockwise: +z of the panel) says which way the panel faces.
        normals[name] = rotation[:, 2] * (1.0 if polygon_area(flat) >= 0 else -1.0)
        if fan:
            fans[name] = fan[2]
    _hang_from_partners(spec, worlds, edge_points, fans)
    placed: list[tuple[_Placed, _Placed | None, np.ndarray]] = []  # (on its tube, on its leg for pants, world y)
    hoods = []
    for name, world in worlds.items():
        tube = proxy.tube_for(name, world)
        if tube is proxy.head and "hood" in name:  # worn up, as a shell round the head (not wrapped as a tube)
            hoods.append(_hood_worn_up(name, world, proxy))
            continue
        if tube is proxy.head:  # a standing collar ends over the crown
            world = _collar_under_crown(world, proxy)
        normal = normals[name]
        leg = None
        on_tube = _placed(name, tube, world, normal)
        if name.startswith("pant_") and tube is proxy.torso:  # pants: on the torso above the crotch, on a leg below
            leg = _placed(name, proxy.legs[1.0 if world[:, 0].mean() >= 0 else -1.0], world, normal)
            on_tube = _waist_at_centre_seam(on_tube)
        placed.append((on_tube, leg, world[:, 1]))
    layers: dict[tuple[str, int], list[_Placed]] = {}
    for p, leg, _ in placed:
        layers.setdefault(p.layer, []).append(p)
        if leg is not None:
            layers.setdefault(leg.layer, []).append(leg)
    profiles = {key: _profile(members[0].tube, members) for key, members in layers.items()}
    out = []
    crotch = proxy.heights["crotch"]
    for p, leg, height in placed:
        draped = _wrapped(p, profiles[p.layer], p.s, p.u)
        if leg is not None:
            on_leg = _wrapped(leg, profiles[leg.layer], leg.s, leg.u)
            weight = np.clip((crotch + PANTS_BLEND_CM / 2 - height) / PANTS_BLEND_CM, 0.0, 1.0)[:, None]  # 1: leg
            draped = draped * (1.0 - weight) + on_leg * weight
        folded = leg if leg is not None else p  # a trouser leg's folds are those of its leg part
        lines = _fold_lines(folded, profiles[folded.layer]) if folds else []
        out.append(DrapedPanel(p.name, draped, lines))
    return out + hoods


def _waist_at_centre_seam(p: _Placed) -> _Placed:
    """A trouser panel on the torso moved around it so that its waist's inner corner lies on the centre line.

    GarmentCode lays the front and back trouser panels out flat beside each other with their crotch points at
    the middle, so their waist corners stand apart by the crotch extensions; worn, the centre seams meet at the
    waist and the crotch extension passes between the legs."""
    top = p.u[p.s <= p.s.min() + 1.0]  # (k,) the waist edge's lateral positions
    inner = float(top[np.argmin(np.abs(top))])
    return dataclasses.replace(p, u=p.u - inner)


def _is_bottom(name: str) -> bool:
    """Skirts, tiers, godets, trouser legs and their cuffs: panels that hang from what they are sewn to."""
    return name.startswith(("skirt", "ins_skirt", "pant_"))


def _hang_from_partners(spec: Specification, worlds: dict, edge_points: dict, fans: dict[str, list[int]]) -> None:
    """Move each fan and each bottom panel (skirts, tiers, pants) up or down so that its top meets what it is
    stitched to above it: GarmentCode lays a tiered skirt's tiers out with gaps, and a fan's arc is sewn on at
    its flat top. Highest first, so that a tier's partner has moved before it; in place.

    A panel's top edges: those of its fan arc, or for other bottom panels those in the upper quarter of the panel
    stitched to another panel whose centre is higher."""
    tops: dict[str, list[int]] = {}  # a panel's top edges
    partners: dict[str, list[tuple[str, int]]] = {}  # the (panel, edge) they are stitched to
    for stitch in spec.pattern.stitches:
        a, b = stitch[0], stitch[1]
        for this, other in ((a, b), (b, a)):
            name = this.panel
            if name not in worlds or other.panel == name or other.panel not in worlds or this.edge >= len(edge_points[name]):
                continue
            if name in fans:
                top = this.edge in fans[name]
            elif _is_bottom(name):
                y = worlds[name][:, 1]
                edge_y = float(edge_points[name][this.edge][:, 1].mean())
                top = edge_y > y.max() - 0.25 * (y.max() - y.min()) and worlds[other.panel][:, 1].mean() > y.mean()
            else:
                top = False
            if top and other.edge < len(edge_points[other.panel]):
                tops.setdefault(name, []).append(this.edge)
                partners.setdefault(name, []).append((other.panel, other.edge))
    for name in sorted(tops, key=lambda n: -float(worlds[n][:, 1].max())):
        seams = np.concatenate([edge_points[p][e] for p, e in partners[name]])
        # A fan's arc is one height once worn: the fan's top; other top edges: their mean height.
        own_y = float(worlds[name][:, 1].max()) if name in fans else float(
            np.concatenate([edge_points[name][e] for e in tops[name]])[:, 1].mean())
        # Never through the floor: a tier longer than the room below its seam (GarmentCode lets levels overlap
        # flat) stops at the floor.
        shift = np.array([0.0, max(float(seams[:, 1].mean()) - own_y, -float(worlds[name][:, 1].min())), 0.0])
        worlds[name] = worlds[name] + shift
        edge_points[name] = [line + shift for line in edge_points[name]]


def _collar_under_crown(world: np.ndarray, proxy: BodyProxy) -> np.ndarray:
    """A standing collar's points (M, 3) on the head tube, scaled vertically where it rises over the crown, down to
    just over it (GarmentCode lays tall collars out flat above the shoulders)."""
    top_to = proxy.measurements["height"] + HOOD_ABOVE_CROWN_CM
    bottom, top = float(world[:, 1].min()), float(world[:, 1].max())
    if top <= top_to:
        return world
    out = world.copy()
    out[:, 1] = bottom + (world[:, 1] - bottom) * (top_to - bottom) / max(top - bottom, 1e-6)
    return out


def _hood_worn_up(name: str, world: np.ndarray, proxy: BodyProxy, grid: int = 16) -> DrapedPanel:
    """A hood half (placed outline (M, 3)) worn up: a shell round the head from just below the neckline to just
    over the crown, at the head's radius with the hood's ease (`HOOD_EASE`).

    GarmentCode places each half beside the head, its front edge (the face opening) forward and its back edge (the
    centre back seam) behind. Worn, a point's height share t along the panel becomes its height on the shell and
    its share w from the front edge to the back edge an angle round the head, from the face opening's edge to the
    centre back (pi). The face opening is widest half-way up (`HOOD_FACE_DEG`) and closes at the neckline, where
    the two front edges meet, and over the crown. Wrapped as a tube instead, the fabric's own width would set the
    radius and the half would narrow to a peak over the head: people draw a hood as a rounded dome framing the
    face, about as wide as the head."""
    head = proxy.head
    bottom = proxy.heights["neck"] - HOOD_BELOW_NECK_CM
    top = proxy.measurements["height"] + HOOD_ABOVE_CROWN_CM
    sign = 1.0 if world[:, 0].mean() >= 0 else -1.0

    def face_angle(t: np.ndarray) -> np.ndarray:
        return np.deg2rad(HOOD_FACE_DEG) * np.sqrt(np.sin(np.pi * np.clip(t, 0.0, 1.0)))

    def on_shell(t: np.ndarray, angle: np.ndarray) -> np.ndarray:  # (K,), (K,) -> (K, 3)
        s = head.origin[1] - (bottom + t * (top - bottom))  # the head's axis points down
        radius = head.radius(s) * HOOD_EASE + EASE_CM
        return head.point(s, sign * angle, radius, head.ratio(s))

    y, z = world[:, 1], world[:, 2]
    t = (y - y.min()) / max(float(np.ptp(y)), 1e-6)  # (M,) 0 at the neckline, 1 over the crown
    w = (z.max() - z) / max(float(np.ptp(z)), 1e-6)  # (M,) 0 at the face opening, 1 at the centre back
    face = face_angle(t)
    outline = on_shell(t, face + w * (np.pi - face))  # (M, 3)
    heights = np.linspace(0.0, 1.0, grid)  # (K,)
    side = on_shell(heights, np.full(grid, np.pi / 2))  # (K, 3) the silhouette seen from the front or the back
    front_part = np.concatenate([on_shell(heights, face_angle(heights)), side[::-1]])  # (2K, 3)
    back_part = np.concatenate([side, on_shell(heights, np.full(grid, np.pi))[::-1]])  # (2K, 3)
    return DrapedPanel(name, outline, [], (front_part, back_part))
