"""Lengths drawn as a prompt asks: hems, sleeve ends and a waistband's edge moved into the asked class.

The denoiser places hems within a class or two of the asked one (docs/results.md, session 24: 40% of asked bottom
lengths and 73% of sleeve lengths right), and the classes are a few centimetres wide. A pattern maker lengthens or
shortens a garment at its hem, and so does `fit_lengths`: the hem's vertices move down or up by the centimetres
that bring the length, as `attributes.length_shares` reads it on the wearer's body, to LENGTH_MARGIN inside the
asked class, and the pieces sewn below the hem (trouser cuffs, sleeve cuffs) move with it.

- Trousers: the four leg panels' hems, and their cuffs moved down.
- Skirts: the hem piece of every gore: the front and back of a plain or circle skirt, the last tier of a tiered
  one, each panel of a many-panel skirt, a godet skirt's front and back with their inserts scaled about their apex
  to the slits' new length. A piece cut under a circular arc (circle skirts) lengthens radially around the arc's
  centre, so that its hem stays concentric; others lengthen straight down.
- Sleeves: the far end of both sleeve panels of a side, along the sleeve's axis, and that side's cuffs moved out.
- A loose shirt's length: the torso panels' hems, and a waistband or bottom sewn below them moved down.
- A waistband's width: its lower edge, and a bottom sewn to it moved down.

A length is left as drawn where the move would make the pattern invalid (a hem pulled above the hips) or would not
read as asked after two tries.
"""

from __future__ import annotations

import numpy as np

from ..pattern import curves, panel_slots
from ..pattern.geometry import edge_polylines
from ..pattern.grading import panel_points, rebuilt_panel
from ..pattern.placement import euler_to_matrix
from ..pattern.spec import Specification
from ..pattern.validation import validate_specification
from .attributes import (
    MEAN_BODY, PANTS_LENGTH_BINS, SHIRT_LENGTH_BINS, SKIRT_LENGTH_BINS, SLEEVE_LENGTH_BINS, WAISTBAND_WIDTH_BINS,
    BodyLengths, Bins, GarmentAttributes, length_class, length_shares,
)

LENGTH_MARGIN = 0.15  # a fitted length lands this share of its class's range inside it (0.05 of the unit past an open end)
HEM_BAND = 0.15  # a piece's hem: its vertices within this share of its depth from the lowest
SEAM_MATCH = 0.02  # a scaled godet insert's sides match their slit's to this share, or as well as they were drawn
MIN_EDGE_DROP = 0.1  # a shortened piece's edges up from its hem keep this share of their drop at least
FIELDS = ("top_length", "waistband_width", "bottom_length", "sleeve_length", "left_sleeve_length")


def fit_lengths(spec: Specification, asked: GarmentAttributes, body: BodyLengths = MEAN_BODY) -> tuple[Specification, list[str]]:
    """(the pattern with each length `asked` names moved into its class, read on `body`; what was changed:
    'bottom_length: mid calf -> knee length (-6.1 cm)'). The pattern is returned as given when nothing changed."""
    changes = []
    problems = None
    shares = length_shares(spec, body) if any(getattr(asked, f) is not None for f in FIELDS) else {}
    for field in FIELDS:
        style = getattr(asked, field)
        share = shares.get(field)
        if style is None or share is None:
            continue
        bins = _bins(spec, field)
        before = length_class(share, bins)
        target = _target_share(share, bins, style)
        if before == style or target is None:
            continue
        unit = {"bottom_length": body.leg_length, "waistband_width": body.hips_line, "top_length": body.waist_line}.get(
            field, body.arm_length)
        delta = (target - share) * unit  # cm; exact for a bottom, a first guess for a sleeve (its usable length is shorter)
        for _ in range(2):
            moved = _lengthened(spec, field, delta)
            if moved is None:
                break
            got = length_shares(moved, body).get(field)
            if got is None or abs(got - share) < 1e-9:
                break
            if length_class(got, bins) == style:
                problems = {str(p) for p in validate_specification(spec)} if problems is None else problems
                found = {str(p) for p in validate_specification(moved)}
                if not found - problems:
                    changes.append(f"{field}: {before} -> {style} ({delta:+.1f} cm)")
                    spec, problems = moved, found
                    shares = length_shares(spec, body)  # a hem moved: the lengths read anew
                break
            delta *= (target - share) / (got - share)  # the length moves linearly with the hem: one secant step
    return spec, changes


def _bins(spec: Specification, field: str) -> Bins:
    if field == "waistband_width":
        return WAISTBAND_WIDTH_BINS
    if field == "top_length":
        return SHIRT_LENGTH_BINS
    if field != "bottom_length":
        return SLEEVE_LENGTH_BINS
    return PANTS_LENGTH_BINS if "pant_f_l" in spec.pattern.panels or "pant_f_r" in spec.pattern.panels else SKIRT_LENGTH_BINS


def _target_share(share: float, bins: Bins, style: str) -> float | None:
    """The share nearest `share` that lies LENGTH_MARGIN inside the class `style` (None: no such class here)."""
    names = [name for _, name in bins]
    if style not in names:
        return None  # trousers have no "mini"
    k = names.index(style)
    low = bins[k - 1][0] if k > 0 else None
    high = bins[k][0]
    if low is None:
        return min(share, high - 0.05)
    if not np.isfinite(high):
        return max(share, low + 0.05)
    margin = LENGTH_MARGIN * (high - low)
    return float(np.clip(share, low + margin, high - margin))


def _lengthened(spec: Specification, field: str, delta: float) -> Specification | None:
    """The pattern with the hem that `field` reads moved `delta` cm further from its top (negative: shorter), or None
    where the garment has no such hem to move."""
    document = spec.model_dump(mode="json", exclude_none=True)
    panels = spec.pattern.panels
    if field == "top_length":
        torso = [n for n in ("right_ftorso", "right_btorso", "left_ftorso", "left_btorso") if n in panels]
        if not torso:
            return None
        for name in torso:
            document["pattern"]["panels"][name] = _moved_hem(panels[name], [], delta)
            if document["pattern"]["panels"][name] is None:
                return None
        if any(_is_lower(other.panel) for _, other in _sewn_sides(spec, torso)):  # a band or bottom sewn to the hem moves down with it
            for name in panels:
                if _is_lower(name):
                    document["pattern"]["panels"][name]["translation"][1] -= delta
    elif field == "waistband_width":
        bands = [n for n in ("wb_front", "wb_back") if n in panels]
        if not bands:
            return None
        for name in bands:
            document["pattern"]["panels"][name] = _moved_band_edge(panels[name], delta)
        hangs = any(panel_slots.panel_label(other.panel) == "leg" for _, other in _sewn_sides(spec, bands))
        for name in panels if hangs else ():  # a bottom sewn to the band moves down with its lower edge
            if panel_slots.panel_label(name) == "leg":
                document["pattern"]["panels"][name]["translation"][1] -= delta
    elif field == "bottom_length":
        pieces, below = _bottom_hem_pieces(spec)
        if not pieces:
            return None
        inserts = [n for n in below if n.startswith("ins_")]
        for name in pieces:
            document["pattern"]["panels"][name] = _moved_hem(panels[name], _top_edges(spec, name), delta,
                                                             _slit_ends(spec, name, inserts))
            if document["pattern"]["panels"][name] is None:
                return None
        for name in below:
            if name.startswith("ins_"):
                document["pattern"]["panels"][name] = _scaled_insert(spec, document, name)
                if document["pattern"]["panels"][name] is None:
                    return None
            else:  # cuffs hang from the hem: they move down with it
                document["pattern"]["panels"][name]["translation"][1] -= delta
    else:
        side = "right" if field == "sleeve_length" else "left"
        sleeves = [n for n in (f"{side}_sleeve_f", f"{side}_sleeve_b") if n in panels]
        if not sleeves:
            return None
        axis = None
        for name in sleeves:
            moved = _moved_sleeve_end(spec, name, side, delta)
            if moved is None:
                return None
            document["pattern"]["panels"][name], direction = moved
            axis = euler_to_matrix(panels[name].rotation)[:, 0] * direction  # (3,) the sleeve's way out, in the world
        for name in panels:
            if name.startswith(f"sl_{side}_cuff"):
                document["pattern"]["panels"][name]["translation"] = (np.asarray(panels[name].translation) + delta * axis).tolist()
    return Specification.model_validate(document)


def _moving_points(panel, edge_curves, count: int, vertices: set[int]) -> np.ndarray:
    """(count,) bool over `grading.panel_points`' rows: the given vertices, and the curve points of every edge between
    two of them (a hem's own curve moves with its ends; a seam from the hem up keeps its control points)."""
    moving = np.zeros(count, dtype=bool)
    moving[list(vertices)] = True
    for index, _, row in edge_curves:
        if set(panel.edges[index].endpoints) <= vertices:
            moving[row:row + (2 if panel.edges[index].curvature.type == curves.CUBIC else 1)] = True
    return moving


def _sewn_sides(spec: Specification, names) -> list:
    """(stitch side on one of the panels `names`, the side it is sewn to) for every stitch that has one."""
    return [(side, other) for stitch in spec.pattern.stitches
            for side, other in ((stitch[0], stitch[1]), (stitch[1], stitch[0])) if side.panel in names]


def _is_lower(name: str) -> bool:
    return name.startswith("wb_") or panel_slots.panel_label(name) == "leg"


def _moved_band_edge(panel, delta: float) -> dict:
    """A waistband panel's JSON with its lower half's vertices moved `delta` cm down (wider). GarmentCode cuts a
    band upright: its width runs along the panel's y axis."""
    points, edge_curves = panel_points(panel)
    count = len(panel.vertices)
    y = points[:count, 1]
    lower = set(np.flatnonzero(y < 0.5 * (y.min() + y.max())).tolist())
    moving = _moving_points(panel, edge_curves, len(points), lower)
    moved = points.copy()
    moved[moving, 1] -= delta
    return rebuilt_panel(panel, moved, edge_curves, np.asarray(panel.translation, dtype=np.float64))


def _bottom_hem_pieces(spec: Specification) -> tuple[list[str], list[str]]:
    """(the panels whose hems make the bottom's length, the panels sewn below them that move with the hem)."""
    panels = spec.pattern.panels
    legs = [n for n in panels if panel_slots.panel_label(n) == "leg"]
    try:
        family = panel_slots.pattern_bottom_family(legs)
    except panel_slots.PanelNameError:
        return [], []
    if family == panel_slots.PANTS:
        return [n for n in ("pant_f_l", "pant_b_l", "pant_f_r", "pant_b_r") if n in panels], [n for n in legs if "_cuff" in n]
    if family == panel_slots.MANY_PANELS:
        return [n for n in legs if n.startswith("skirt_panel_")], []
    if family == panel_slots.SKIRT:
        return [n for n in ("skirt_front", "skirt_back") if n in panels], []
    if family == panel_slots.GODET:  # the inserts sewn into the hem's slits grow with them
        return [n for n in ("skirt_front", "skirt_back") if n in panels], [n for n in legs if n.startswith("ins_")]
    if family == panel_slots.LEVELS:
        last = max((k for k in range(5) if f"skirt_front_{k}" in panels or f"skirt_back_{k}" in panels), default=None)
        return ([n for n in (f"skirt_front_{last}", f"skirt_back_{last}") if n in panels] if last is not None else []), []
    return [], []  # no bottom


def _scaled_insert(spec: Specification, document: dict, name: str) -> dict | None:
    """A godet insert's JSON scaled about its apex (its highest point) so that its sides match the slits they are sewn
    into, as the slits are in `document` (their hem ends moved), or None where the slit's sides grew unlike. GarmentCode
    cuts an insert as a fan whose sides are the slit's."""
    from ..pattern.geometry import edge_length_of
    from ..pattern.spec import Panel

    insert = spec.pattern.panels[name]
    sewn = [(side.edge, other) for side, other in _sewn_sides(spec, [name]) if edge_length_of(insert, side.edge) > 0]
    if not sewn:
        return None
    sides = np.array([edge_length_of(insert, k) for k, _ in sewn])  # (m,) the insert's sewn sides
    before = np.array([edge_length_of(spec.pattern.panels[o.panel], o.edge) for _, o in sewn]) / sides  # slit / side
    after = np.array([edge_length_of(Panel.model_validate(document["pattern"]["panels"][o.panel]), o.edge) for _, o in sewn]) / sides
    scale = float(after.mean())
    # One scale fits both sides of a slit only as well as they grew alike: the seams may not end worse matched than
    # they were drawn (or than SEAM_MATCH).
    if np.abs(after / scale - 1).max() > max(SEAM_MATCH, np.abs(before - 1).max()):
        return None
    points, edge_curves = panel_points(insert)
    top = points[int(np.argmax(points[:len(insert.vertices), 1]))]  # the fan's apex, at the slit's top
    scaled = top + (points - top) * scale
    return rebuilt_panel(insert, scaled, edge_curves, np.asarray(insert.translation, dtype=np.float64))


def _top_edges(spec: Specification, name: str) -> list[int]:
    """The edges a bottom piece hangs from: those sewn to a panel above it (a bodice, a waistband, the tier above) or
    labelled as the waist."""
    panel = spec.pattern.panels[name]
    tops = {k for k, edge in enumerate(panel.edges) if edge.label == "lower_interface"}
    tops |= {side.edge for side, other in _sewn_sides(spec, [name])
             if panel_slots.panel_label(other.panel) != "leg" or _is_above(other.panel, name)}
    return sorted(tops)


def _is_above(other: str, name: str) -> bool:
    """Whether a skirt piece hangs below another: a tier below the base skirt or the tier before it."""
    def level(n: str) -> int:
        tail = n.rsplit("_", 1)[-1]
        return int(tail) + 1 if tail.isdigit() and n.startswith("skirt_") and not n.startswith("skirt_panel_") else 0
    return other.startswith("skirt_") and level(other) < level(name)


def _slit_ends(spec: Specification, name: str, inserts: list[str]) -> set[int]:
    """The hem ends of a godet skirt panel's slits: the vertices of its edges sewn to inserts, but their apexes."""
    panel = spec.pattern.panels[name]
    edges = [side.edge for side, other in _sewn_sides(spec, [name]) if other.panel in inserts]
    ends = [v for k in edges for v in panel.edges[k].endpoints]
    apexes = {v for v in ends if ends.count(v) > 1}  # the two sides of a slit meet at its apex
    return set(ends) - apexes


def _moved_hem(panel, top_edges: list[int], delta: float, also: set[int] = frozenset()) -> dict | None:
    """One piece's JSON with its hem moved `delta` cm away from its top: radially around the top's arc centre for a
    piece cut under a circular arc, else down its y axis (GarmentCode cuts skirt and trouser pieces upright). `also`:
    vertices that move with the hem wherever they lie (a godet slit's hem ends). None where a shorter hem would
    climb past the vertices above it."""
    points, edge_curves = panel_points(panel)  # (k, 2): vertices, then curve points
    vertices = points[:len(panel.vertices)]
    tops = [panel.edges[k] for k in top_edges]
    center = None
    if tops and all(e.curvature is not None and e.curvature.type == curves.CIRCLE for e in tops):
        c = tops[0].curvature
        center = curves.circle_center(vertices[tops[0].endpoints[0]], vertices[tops[0].endpoints[1]], *c.params)
        depth = np.hypot(*(points - center).T)  # (k,) radial: how far down each point hangs
    else:
        depth = -points[:, 1]
    on_top = {v for e in tops for v in e.endpoints}
    lowest, highest = depth[:len(vertices)].max(), depth[:len(vertices)].min()
    hem = {v for v in range(len(vertices)) if v not in on_top and depth[v] >= lowest - HEM_BAND * (lowest - highest)} | set(also)
    moving = _moving_points(panel, edge_curves, len(points), hem)
    # A shorter hem may not climb past the vertices above it (a slit's apex, a hip corner): every edge from a hem
    # vertex up to one that stays keeps at least MIN_EDGE_DROP of its drop.
    for edge in panel.edges if delta < 0 else ():
        a, b = edge.endpoints
        if (a in hem) != (b in hem):
            low, high = (a, b) if a in hem else (b, a)
            drop = depth[low] - depth[high]
            if drop > 0 and drop + delta < MIN_EDGE_DROP * drop:
                return None
    moved = points.copy()
    if center is None:
        moved[moving, 1] -= delta
    else:
        out = points[moving] - center
        moved[moving] = center + out * ((np.hypot(*out.T) + delta) / np.hypot(*out.T))[:, None]
    return rebuilt_panel(panel, moved, edge_curves, np.asarray(panel.translation, dtype=np.float64))


def _moved_sleeve_end(spec: Specification, name: str, side: str, delta: float) -> tuple[dict, float] | None:
    """(a sleeve panel's JSON with its far end, the opening, moved `delta` cm out along its x axis, that way as +1
    or -1), or None where the sleeve is not sewn to a bodice. GarmentCode builds a sleeve along its panel x axis
    from the armhole, the edges sewn to the bodice, to the opening."""
    panel = spec.pattern.panels[name]
    torso = {f"{side}_ftorso", f"{side}_btorso"}
    armhole = {s.edge for s, other in _sewn_sides(spec, [name]) if other.panel in torso}
    if not armhole:
        return None
    points, edge_curves = panel_points(panel)
    x = points[:len(panel.vertices), 0]
    arm_x = np.concatenate([edge_polylines(panel)[k][:, 0] for k in sorted(armhole)])
    direction = -1.0 if arm_x.mean() > x.mean() else 1.0  # the opening lies away from the armhole
    low, high = x.min(), x.max()
    band = HEM_BAND * (high - low)
    far = x <= low + band if direction < 0 else x >= high - band
    moving = _moving_points(panel, edge_curves, len(points), set(np.flatnonzero(far).tolist()))
    moved = points.copy()
    moved[moving, 0] += direction * delta
    return rebuilt_panel(panel, moved, edge_curves, np.asarray(panel.translation, dtype=np.float64)), direction
