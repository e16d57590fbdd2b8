"""Garment attributes: the vocabulary shared by captions, user prompts and generated patterns.

One `GarmentAttributes` describes a garment in words a caption can say: what it is (top, skirt, pants,
dress, jumpsuit), its parts (top and bottom type, waistband, collar, hood, neckline, cuffs, slit) and its
lengths as the SewingLDM paper's classes (supplementary, "Dataset Annotation Details"). It is read from three
sources, and every reading says the same things in the same words:

- `design_attributes`: from GarmentCode design parameters (the `design:` tree of `*_design_params.yaml`).
  It describes the garment GarmentCode *builds*: where GarmentCode ignores, overrides or clamps a parameter
  (strapless only for fitted bodices, no collar on an asymmetric bodice, minimum lengths...) the attribute
  follows the built garment, so that a caption never promises what the pattern lacks.
- `pattern_attributes`: from a pattern's geometry by rules (panels present, edge labels, stitches, lengths in
  cm measured on the panels against the body's landmarks), so that generated patterns can be scored.
- `captions.prompt_attributes`: from text, partially.

A field is None where it is unknown or does not apply (no sleeve length without a top); "none" states
that a part is absent. `attribute_agreement` compares two readings on the fields both know.

Lengths are the paper's ranges over GarmentCode's length parameters: fractions of the waist line (tops), of
the arm (sleeves), of the leg from the hip line to the floor (skirts, pants), of the hip line (waistbands).
Geometry measures them in cm and divides by the body's lengths (`BodyLengths`, GarmentCode's mean body by
default: every GarmentCodeData sample is made for it).
"""

from __future__ import annotations

import dataclasses
from collections import defaultdict
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..pattern import curves, panel_slots
from ..pattern.geometry import edge_length_of, edge_polylines, outline, polygon_area
from ..pattern.placement import euler_to_matrix, panel_to_world
from ..pattern.spec import Panel, Specification
from .body import MEASUREMENTS, derived_values

# ---------------------------------------------------------------------------------------------------------
# Vocabulary
# ---------------------------------------------------------------------------------------------------------

NONE = "none"  # the part is absent (None: unknown or not applicable)

KINDS = ("top", "skirt", "pants", "dress", "jumpsuit")
TOPS = ("shirt", "fitted shirt")  # GarmentCode's Shirt (loose, no darts) and FittedShirt (darted bodice)
BOTTOMS = ("pants", "straight skirt", "pencil skirt", "circle skirt", "asymmetric circle skirt",
           "godet skirt", "multi-level skirt", "paneled skirt")
WAISTBANDS = ("straight", "fitted")
WAISTBAND_WIDTHS = ("narrow", "regular", "wide")
TOP_LENGTHS = ("waist length", "cropped", "hip length", "tunic length", "knee length", "maxi length")
BOTTOM_LENGTHS = ("mini", "short", "above knee", "knee length", "below knee", "mid calf", "high ankle", "ankle length")
SLEEVE_LENGTHS = ("sleeveless", "short", "elbow length", "three quarter", "long")
CUFFS = ("band", "flared", "band and flare")  # GarmentCode's CuffBand, CuffSkirt, CuffBandSkirt
COLLARS = ("turtleneck", "lapel", "hood")
NECKLINES = ("round", "scoop", "wavy", "curved", "V", "square", "trapezoid")


@dataclass(frozen=True)
class GarmentAttributes:
    """What a caption can say about a garment; None: unknown or not applicable, "none": absent.

    Side-specific fields describe the right half (GarmentCode's main design); the `left_` ones differ from
    them only on an asymmetric top.
    """

    kind: str | None = None  # KINDS; a top with a bottom is one garment (GarmentCode sews them together)
    top: str | None = None  # TOPS or NONE
    bottom: str | None = None  # BOTTOMS or NONE
    waistband: str | None = None  # WAISTBANDS or NONE
    waistband_width: str | None = None  # WAISTBAND_WIDTHS
    top_length: str | None = None  # TOP_LENGTHS
    bottom_length: str | None = None  # BOTTOM_LENGTHS (pants have no "mini")
    sleeve_length: str | None = None  # SLEEVE_LENGTHS
    left_sleeve_length: str | None = None
    sleeve_cuffs: str | None = None  # CUFFS or NONE, of a sleeve
    left_sleeve_cuffs: str | None = None
    pant_cuffs: str | None = None  # CUFFS or NONE
    collar: str | None = None  # COLLARS or NONE
    hood: bool | None = None  # collar == "hood"; a prompt may say "no hood" without naming a collar
    neckline: str | None = None  # NECKLINES, front; None on a strapless side
    left_neckline: str | None = None
    back_neckline: str | None = None
    strapless: bool | None = None
    left_strapless: bool | None = None
    asymmetric: bool | None = None  # the top's halves differ
    slit: bool | None = None  # a slit or cut of at least SLIT_MIN_CM in a skirt

    def known(self) -> dict[str, Any]:
        """The fields that are not None."""
        return {k: v for k, v in dataclasses.asdict(self).items() if v is not None}


ATTRIBUTE_NAMES: tuple[str, ...] = tuple(f.name for f in dataclasses.fields(GarmentAttributes))


def attribute_agreement(a: GarmentAttributes, b: GarmentAttributes) -> dict[str, bool]:
    """For each field known to both readings: whether they agree ("attribute accuracy" is the mean)."""
    known_a, known_b = a.known(), b.known()
    return {name: known_a[name] == known_b[name] for name in ATTRIBUTE_NAMES if name in known_a and name in known_b}


def garment_kind(top: str, bottom: str, top_length: str | None) -> str | None:
    """top + bottom is a dress or jumpsuit; a top alone is a (shirt) dress from knee length on; None without either."""
    if top != NONE and bottom != NONE:
        return "jumpsuit" if bottom == "pants" else "dress"
    if top != NONE:
        return "dress" if top_length in ("knee length", "maxi length") else "top"
    if bottom != NONE:
        return "pants" if bottom == "pants" else "skirt"
    return None


# ---------------------------------------------------------------------------------------------------------
# Length classes: the paper's ranges (supplementary, "Dataset Annotation Details")
# ---------------------------------------------------------------------------------------------------------

# (upper bound, class), ascending. A value takes the first class whose range holds it, ends included: the
# paper's ranges share their ends, and GarmentCode's defaults sit on some of them (waistband width 0.2).
Bins = tuple[tuple[float, str], ...]
SHIRT_LENGTH_BINS: Bins = ((1.0, "cropped"), (1.5, "hip length"), (2.4, "tunic length"), (2.8, "knee length"),
                           (np.inf, "maxi length"))  # shirt.length x waist_line, neck to hem
SKIRT_LENGTH_BINS: Bins = ((0.0, "mini"), (0.25, "short"), (0.4, "above knee"), (0.5, "knee length"),
                           (0.55, "below knee"), (0.65, "mid calf"), (0.85, "high ankle"), (np.inf, "ankle length"))
PANTS_LENGTH_BINS: Bins = ((0.3, "short"), (0.4, "above knee"), (0.5, "knee length"), (0.55, "below knee"),
                           (0.65, "mid calf"), (0.8, "high ankle"), (np.inf, "ankle length"))  # hip line to hem
SLEEVE_LENGTH_BINS: Bins = ((0.4, "short"), (0.6, "elbow length"), (0.8, "three quarter"), (np.inf, "long"))
WAISTBAND_WIDTH_BINS: Bins = ((0.2, "narrow"), (0.5, "regular"), (np.inf, "wide"))  # x hips_line
_BIN_TOLERANCE = 1e-4  # geometry reproduces a parameter to ~1e-7: a default on a bound stays in its class


def length_class(value: float, bins: Bins) -> str:
    """The class of a length parameter (values below the first range take the first class)."""
    for upper, name in bins:
        if value <= upper + _BIN_TOLERANCE:
            return name
    return bins[-1][1]


# ---------------------------------------------------------------------------------------------------------
# The body's lengths
# ---------------------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class BodyLengths:
    """The body measurements (cm) that GarmentCode's length parameters are fractions of."""

    waist_line: float  # nape to waist: shirt length unit
    hips_line: float  # waist to hip level: the rise and waistband width unit
    leg_length: float  # hip level to floor: skirt and pants length unit
    arm_length: float  # sleeve length unit
    waist: float  # girths, whose mix at the skirt's top tells its rise
    hips: float
    waist_back_width: float
    hip_back_width: float

    @staticmethod
    def from_measurements(measurements: Mapping[str, float]) -> BodyLengths:
        values = {**measurements, **derived_values(measurements)}
        return BodyLengths(values["waist_line"], values["hips_line"], values["_leg_length"], values["arm_length"],
                           values["waist"], values["hips"], values["waist_back_width"], values["hip_back_width"])


MEAN_BODY = BodyLengths.from_measurements({name: m.default for name, m in MEASUREMENTS.items()})  # mean_all.yaml

# GarmentCode's own limits, which the built garment shows
MIN_PIECE_CM = 5.0  # shortest skirt, skirt tier and sleeve body
MAX_CUFF_SHARE = 0.7  # a sleeve cuff takes at most 70% of the sleeve length
SLIT_MIN_CM = 2.0  # a shorter opening is not a slit (Skirt2's bottom_cut is ~1 cm at most)

# ---------------------------------------------------------------------------------------------------------
# From design parameters
# ---------------------------------------------------------------------------------------------------------

_TOP_OF = {"Shirt": "shirt", "FittedShirt": "fitted shirt"}
_BOTTOM_OF = {"Pants": "pants", "Skirt2": "straight skirt", "PencilSkirt": "pencil skirt", "SkirtCircle": "circle skirt",
              "AsymmSkirtCircle": "asymmetric circle skirt", "GodetSkirt": "godet skirt",
              "SkirtLevels": "multi-level skirt", "SkirtManyPanels": "paneled skirt"}
_LENGTH_GROUP = {"Pants": "pants", "Skirt2": "skirt", "PencilSkirt": "pencil-skirt", "SkirtCircle": "flare-skirt",
                 "AsymmSkirtCircle": "flare-skirt", "SkirtManyPanels": "flare-skirt", "SkirtLevels": "levels-skirt"}
_WAISTBAND_OF = {"StraightWB": "straight", "FittedWB": "fitted"}
_CUFF_OF = {"CuffBand": "band", "CuffSkirt": "flared", "CuffBandSkirt": "band and flare"}
_COLLAR_OF = {"Turtle": "turtleneck", "SimpleLapel": "lapel", "Hood2Panels": "hood"}
_NECKLINE_OF = {"CircleNeckHalf": "round", "CircleArcNeckHalf": "scoop", "CurvyNeckHalf": "wavy",
                "Bezier2NeckHalf": "curved", "VNeckHalf": "V", "SquareNeckHalf": "square", "TrapezoidNeckHalf": "trapezoid"}


def _value(design: Mapping, path: str, default: Any = None) -> Any:
    """The chosen value (`v`) of a dotted parameter path, or `default` where the design lacks it."""
    node: Any = design
    for key in path.split("."):
        if not isinstance(node, Mapping) or key not in node:
            return default
        node = node[key]
    return node.get("v", default) if isinstance(node, Mapping) else default


def _design_neckline(design: Mapping, path: str, angle_path: str) -> str:
    shape = _value(design, path, "CircleNeckHalf")
    if shape == "TrapezoidNeckHalf" and _value(design, angle_path, 95) == 90:
        return "square"  # a trapezoid with a right angle is a square neckline
    return _NECKLINE_OF.get(shape, "round")


def _design_sleeve(design: Mapping, prefix: str, strapless: bool) -> tuple[str, str | None]:
    """(sleeve length class, cuffs) of one side; a strapless side has no sleeve whatever its parameters say."""
    if strapless or _value(design, f"{prefix}sleeve.sleeveless", True):
        return "sleeveless", None
    length = length_class(_value(design, f"{prefix}sleeve.length", 0.3), SLEEVE_LENGTH_BINS)
    return length, _CUFF_OF.get(_value(design, f"{prefix}sleeve.cuff.type"), NONE)


def _design_skirt_length(design: Mapping, bottom: str, fitted_top: bool, body: BodyLengths) -> tuple[float, float]:
    """(length below the hip line as a fraction of the leg, depth from the skirt's top in cm) as GarmentCode builds it.

    A fitted bodice forces the skirt's top to the waist (rise 1); a tiered skirt keeps its own rise for its
    length, so under a fitted bodice its hem rises. Skirts and tiers are at least MIN_PIECE_CM long.
    """
    group = _LENGTH_GROUP.get(bottom)
    if bottom == "GodetSkirt":
        group = "pencil-skirt" if _value(design, "godet-skirt.base", "PencilSkirt") == "PencilSkirt" else "skirt"
    length = float(_value(design, f"{group}.length", 0.2))
    rise = float(_value(design, f"{group}.rise", 1.0))
    fit_rise = 1.0 if fitted_top else rise
    below_hips = length * body.leg_length
    if bottom == "SkirtLevels":
        tiers = int(_value(design, "levels-skirt.num_levels", 1))
        base_share = float(_value(design, "levels-skirt.base_length_frac", 0.5))
        tier = max((1.0 - base_share) * below_hips / tiers, MIN_PIECE_CM)
        depth = rise * body.hips_line + base_share * below_hips + tiers * tier
    elif bottom == "PencilSkirt" or (bottom == "GodetSkirt" and group == "pencil-skirt"):
        depth = fit_rise * body.hips_line + below_hips  # fitted skirts have no minimum
    else:
        depth = max(fit_rise * body.hips_line + below_hips, MIN_PIECE_CM)
    return (depth - fit_rise * body.hips_line) / body.leg_length, depth


def _design_slit(design: Mapping, bottom: str, below_hips: float, depth: float) -> bool:
    """Pencil skirts have slits (fractions of their length below the hips), circle skirts a cut (of their length).

    Tiered and godet skirts build their base without them; other skirts have none worth the name.
    """
    if bottom == "PencilSkirt":
        share = max(float(_value(design, f"pencil-skirt.{side}_slit", 0.0)) for side in ("front", "back", "left", "right"))
        return share * below_hips >= SLIT_MIN_CM
    if bottom in ("SkirtCircle", "AsymmSkirtCircle"):
        cut = bool(_value(design, "flare-skirt.cut.add", False))
        return cut and float(_value(design, "flare-skirt.cut.depth", 0.5)) * depth >= SLIT_MIN_CM
    return False


def design_attributes(design: Mapping, body: BodyLengths = MEAN_BODY) -> GarmentAttributes:
    """The attributes of the garment GarmentCode builds from a design (the YAML's `design:` tree, values under `v`)."""
    design = design.get("design", design)
    upper, bottom_name, belt = _value(design, "meta.upper"), _value(design, "meta.bottom"), _value(design, "meta.wb")
    top = _TOP_OF.get(upper, NONE)
    bottom = _BOTTOM_OF.get(bottom_name, NONE)
    fields: dict[str, Any] = {"top": top, "bottom": bottom, "waistband": _WAISTBAND_OF.get(belt, NONE)}
    if belt in _WAISTBAND_OF:
        fields["waistband_width"] = length_class(float(_value(design, "waistband.width", 0.2)), WAISTBAND_WIDTH_BINS)
    if top != NONE:
        fitted = top == "fitted shirt"
        asym = bool(_value(design, "left.enable_asym", False))
        left = "left." if asym else ""
        # GarmentCode makes only a fitted bodice strapless, and a strapless side has no sleeve or neckline
        strapless = fitted and bool(_value(design, "shirt.strapless", False))
        left_strapless = fitted and bool(_value(design, f"{left}shirt.strapless", False))
        fields["strapless"], fields["left_strapless"] = strapless, left_strapless
        fields["asymmetric"] = asym and not (strapless and left_strapless)  # two strapless fitted halves are alike
        # GarmentCode's fitted bodice always ends at the waist, whatever shirt.length says
        shirt_length = length_class(float(_value(design, "shirt.length", 1.2)), SHIRT_LENGTH_BINS)
        fields["top_length"] = "waist length" if fitted else shirt_length
        fields["sleeve_length"], fields["sleeve_cuffs"] = _design_sleeve(design, "", strapless)
        fields["left_sleeve_length"], fields["left_sleeve_cuffs"] = _design_sleeve(design, left, left_strapless)
        # An asymmetric or strapless bodice gets no collar piece; a turtleneck or hood sets a round neckline
        style = None if asym or strapless or left_strapless else _value(design, "collar.component.style")
        collar = _COLLAR_OF.get(style, NONE)
        fields["collar"], fields["hood"] = collar, collar == "hood"
        front = "round" if collar in ("turtleneck", "hood") else _design_neckline(design, "collar.f_collar", "collar.fc_angle")
        fields["neckline"] = None if strapless else front
        fields["left_neckline"] = None if left_strapless else (
            _design_neckline(design, "left.collar.f_collar", "left.collar.fc_angle") if asym else front)
        back = "round" if collar != NONE else _design_neckline(design, "collar.b_collar", "collar.bc_angle")
        fields["back_neckline"] = None if strapless else back
    if bottom == "pants":
        fields["bottom_length"] = length_class(float(_value(design, "pants.length", 0.3)), PANTS_LENGTH_BINS)
        fields["pant_cuffs"] = _CUFF_OF.get(_value(design, "pants.cuff.type"), NONE)
    elif bottom != NONE:
        share, depth = _design_skirt_length(design, bottom_name, top == "fitted shirt", body)
        fields["bottom_length"] = length_class(share, SKIRT_LENGTH_BINS)
        fields["slit"] = _design_slit(design, bottom_name, share * body.leg_length, depth)
    fields["kind"] = garment_kind(top, bottom, fields.get("top_length"))
    return GarmentAttributes(**fields)


# ---------------------------------------------------------------------------------------------------------
# From pattern geometry
# ---------------------------------------------------------------------------------------------------------

SIDES = ("right", "left")
DART_TIP_DEG = 320.0  # a dart's tip turns the outline almost fully back (GarmentCode's: 344-352 degrees)
MIDLINE_CM = 0.5  # a round neckline's arc is centred on the body's midline (world x = 0)
SQUARE_NECK_DEG = 0.5  # a square neckline drops vertically from the shoulder; a trapezoid's slants
ASYMMETRY_SHARE = 0.015  # halves of a top whose panel areas or perimeters differ by more are asymmetric
# The same for a decoded pattern (the generator's, read by the garment check and the evaluation): its halves
# differ by a median 8% on symmetric designs (p90 22%: the auto-encoder's error, 1.1.2), so 1.5% called 87% of
# them asymmetric. 0.3 was chosen on the reconstructions of 335 training tops (session 11; 0.2-0.3 score alike):
# read right 17.3% -> 95.2% (exact patterns at 0.3 would be 96.7%: a third of the asymmetric designs differ only in
# a neckline, by 8-30%); on the validation split's reconstructions 13.0% -> 93.2%.
DECODED_ASYMMETRY_SHARE = 0.3
HIGH_LOW_SHARE = 0.96  # a skirt whose front is shorter than this share of its back is high-low (pencil backs: 1-3% longer)
SLIT_CONTINUES_DEG = 25.0  # an open stretch of a side seam continues the seam's direction (a hem meets it at ~90)
RADIAL_SAMPLES = 96  # points per curved edge where a skirt's radial length is read


class _Geometry:
    """What the rules read of a specification: its panels, which panels each edge is stitched to, points in cm."""

    def __init__(self, spec: Specification):
        self.panels: dict[str, Panel] = spec.pattern.panels
        partners: dict[tuple[str, int], set[str]] = defaultdict(set)
        for stitch in spec.pattern.stitches:
            a, b = stitch[0], stitch[1]
            partners[(a.panel, a.edge)].add(b.panel)
            partners[(b.panel, b.edge)].add(a.panel)
        self.partners = partners

    def vertices(self, name: str) -> np.ndarray:
        """(n, 2) vertices in the panel's own frame."""
        return np.asarray(self.panels[name].vertices, dtype=np.float64)

    def world(self, points: np.ndarray, name: str) -> np.ndarray:
        """Panel-frame points (k, 2) of a panel -> world points (k, 3)."""
        panel = self.panels[name]
        return panel_to_world(points, euler_to_matrix(panel.rotation), panel.translation)

    def outline(self, name: str) -> np.ndarray:
        """(M, 2) closed outline, curves sampled, panel frame."""
        return outline(self.panels[name])

    def polyline(self, name: str, k: int) -> np.ndarray:
        return edge_polylines(self.panels[name])[k]

    def edge_length(self, name: str, k: int) -> float:
        """Length (cm) of an edge: exact for lines and arcs (girths are measured with it)."""
        return edge_length_of(self.panels[name], k)

    def edges_stitched_to(self, name: str, others) -> list[int]:
        """Edges of a panel stitched to any of the panels `others`."""
        return [k for k in range(len(self.panels[name].edges)) if self.partners[(name, k)] & set(others)]


def _is_bottom(name: str) -> bool:
    return panel_slots.panel_label(name) == "leg"


def _interior_angles(g: _Geometry, name: str) -> np.ndarray:
    """Interior angle (degrees) of a panel's outline at each vertex, from the tangents of the edges meeting there.

    GarmentCode's edge loops run vertex i -> i + 1, so edge i - 1 ends where edge i starts, at its vertex.
    """
    lines = edge_polylines(g.panels[name])
    starts = [g.panels[name].edges[k].endpoints[0] for k in range(len(lines))]
    angles = np.full(len(g.panels[name].vertices), 180.0)
    clockwise = polygon_area(g.outline(name)) < 0
    for k, line in enumerate(lines):
        to_prev = lines[k - 1][-2] - line[0]  # back along the edge that ends here
        to_next = line[1] - line[0]
        cross = to_next[0] * to_prev[1] - to_next[1] * to_prev[0]
        turn = np.degrees(np.arctan2(cross, float(to_next @ to_prev))) % 360.0  # next -> prev, counterclockwise
        angles[starts[k]] = 360.0 - turn if clockwise else turn
    return angles


def _convex_hull(points: np.ndarray) -> np.ndarray:
    """Counterclockwise convex hull (h, 2) of points (k, 2), by the monotone chain, starting at the leftmost point."""
    order = sorted(map(tuple, np.round(points, 9)))

    def chain(sequence):
        out: list[tuple[float, float]] = []
        for p in sequence:
            while len(out) >= 2 and ((out[-1][0] - out[-2][0]) * (p[1] - out[-2][1])
                                     - (out[-1][1] - out[-2][1]) * (p[0] - out[-2][0])) <= 0:
                out.pop()
            out.append(p)
        return out

    lower, upper = chain(order), chain(reversed(order))
    return np.array(lower[:-1] + upper[:-1])


def _lower_hull_height(points: np.ndarray, x: float) -> float:
    """Height of the lower side of the points' convex hull at x: the hem line under notches and slits."""
    hull = _convex_hull(points)
    lower = hull[: int(np.argmax(hull[:, 0])) + 1]  # leftmost -> rightmost along the bottom
    return float(np.interp(x, lower[:, 0], lower[:, 1]))


def _line_intersection(a: np.ndarray, b: np.ndarray) -> np.ndarray | None:
    """Where the line through the two points of `a` (2, 2) meets the line through those of `b`."""
    da, db = a[1] - a[0], b[1] - b[0]
    det = da[0] * -db[1] + db[0] * da[1]
    if abs(det) < 1e-9:
        return None
    t = ((b[0, 0] - a[0, 0]) * -db[1] + db[0] * (b[0, 1] - a[0, 1])) / det
    return a[0] + t * da


# --- top -------------------------------------------------------------------------------------------------


def _torso(side: str) -> tuple[str, str]:
    return f"{side}_ftorso", f"{side}_btorso"


def _shirt_length(g: _Geometry, body: BodyLengths) -> float | None:
    """shirt.length of a loose shirt: the back torso from its hem up to its virtual shoulder corner, in waist lines.

    GarmentCode draws the torso up to a straight shoulder line and then cuts the armhole out of the corner; the
    side seam and the shoulder seam (the two seams with the front) keep the lines that meet at that corner.
    """
    for side in SIDES:
        front, back = _torso(side)
        if front not in g.panels or back not in g.panels:
            continue
        corners = g.world(g.vertices(back), back)[:, :2]  # (n, 2) world x, y
        seams = [corners[list(g.panels[back].edges[k].endpoints)] for k in g.edges_stitched_to(back, [front])]
        if len(seams) != 2:
            continue
        side_seam, shoulder = sorted(seams, key=lambda seam: seam[:, 1].mean())
        corner = _line_intersection(side_seam, shoulder)
        if corner is not None:
            hem = g.world(g.outline(back), back)[:, 1].min()
            return float(corner[1] - hem) / body.waist_line
    return None


def _cuffs(g: _Geometry, band: str, flare: str) -> str:
    has_band, has_flare = band in g.panels, flare in g.panels
    return "band and flare" if has_band and has_flare else "band" if has_band else "flared" if has_flare else NONE


def _sleeve_share(body_cm: float, opening_cm: float, cuff_cm: float, arm_cm: float) -> float:
    """sleeve.length from the built sleeve.

    GarmentCode makes the sleeve body `length * (arm - opening) - cuff` long, at least MIN_PIECE_CM, where
    `opening` is the armhole's extent along the arm and the cuff is `cuff_len * arm`, at most 70% of the
    sleeve. A body at its minimum hides the length, unless the cuff was capped (then it holds 70% of it).
    """
    usable = arm_cm - opening_cm
    if usable < 1.0:  # an armhole as long as the arm: the sleeve is its opening, read how far it reaches
        return (body_cm + opening_cm + cuff_cm) / arm_cm
    if cuff_cm > 0 and abs(body_cm - MIN_PIECE_CM) < 1e-3:
        return min(cuff_cm / (MAX_CUFF_SHARE * arm_cm), (MIN_PIECE_CM + cuff_cm) / usable)
    return (body_cm + cuff_cm) / usable


def _sleeve(g: _Geometry, side: str, body: BodyLengths) -> tuple[str | None, str | None]:
    """(sleeve length class, cuffs) of one side: GarmentCode builds a sleeve along its panels' x axis."""
    name = f"{side}_sleeve_f"
    if not any(n in g.panels for n in _torso(side)):
        return None, None  # no such half
    if name not in g.panels:
        return "sleeveless", None
    cuffs = _cuffs(g, f"sl_{side}_cuff_f", f"sl_{side}_cuff_skirt_f")
    share = _sleeve_length_share(g, side, body)
    return (None if share is None else length_class(share, SLEEVE_LENGTH_BINS)), cuffs


def _sleeve_length_share(g: _Geometry, side: str, body: BodyLengths) -> float | None:
    """A sleeve's length as GarmentCode's sleeve.length (the value `sleeve_length` classes), None without one."""
    name = f"{side}_sleeve_f"
    if name not in g.panels or not any(n in g.panels for n in _torso(side)):
        return None
    armhole = g.edges_stitched_to(name, _torso(side))
    if not armhole:
        return None
    x = g.vertices(name)[:, 0]
    arm_x = np.concatenate([g.polyline(name, k)[:, 0] for k in armhole])
    # the sleeve body runs from the armhole to the far end of the panel, the opening
    body_cm = arm_x.min() - x.min() if arm_x.mean() > x.mean() else x.max() - arm_x.max()
    cuff_cm = sum(float(np.ptp(g.vertices(c)[:, 1])) for c in (f"sl_{side}_cuff_f", f"sl_{side}_cuff_skirt_f") if c in g.panels)
    return _sleeve_share(float(body_cm), float(np.ptp(arm_x)), cuff_cm, body.arm_length)


def _collar(g: _Geometry) -> str:
    if "right_hood" in g.panels or "left_hood" in g.panels:
        return "hood"
    pieces = [n for n in panel_slots.UPPER_SLOTS if "_collar_" in n and n in g.panels]
    if not pieces:
        return NONE
    # a lapel's front piece has a curved outer edge; a turtleneck is straight bands
    return "lapel" if any(e.curvature is not None for n in pieces for e in g.panels[n].edges) else "turtleneck"


def _neckline(g: _Geometry, name: str, label: str) -> str | None:
    """The neckline shape of a torso panel from its edges labelled as the collar line."""
    if name not in g.panels:
        return None
    panel = g.panels[name]
    edges = [e for e in panel.edges if e.label == label]
    if not edges:
        return None
    curved = [e for e in edges if e.curvature is not None]
    if curved:
        c = curved[0].curvature
        if c.type == curves.QUADRATIC:
            return "curved"
        if c.type == curves.CUBIC:
            return "wavy"
        vertices = g.vertices(name)
        start, end = vertices[curved[0].endpoints[0]], vertices[curved[0].endpoints[1]]
        center = curves.circle_center(start, end, float(c.params[0]), bool(c.params[1]), bool(c.params[2]))
        # a round neckline is one circle through both halves: its centre is on the midline
        return "round" if abs(g.world(center[None], name)[0, 0]) < MIDLINE_CM else "scoop"
    if len(edges) == 1:
        return "V"
    corners = g.world(g.vertices(name), name)
    drops = [corners[e.endpoints[1]] - corners[e.endpoints[0]] for e in edges]
    vertical = any(abs(d[0]) <= np.tan(np.radians(SQUARE_NECK_DEG)) * abs(d[1]) for d in drops)
    return "square" if vertical else "trapezoid"


def panel_neckline(spec: Specification, name: str, label: str) -> str | None:
    """The neckline shape (NECKLINES) of one torso panel, read from its edges labelled `label` (None: no such edges)."""
    return _neckline(_Geometry(spec), name, label)


def _strapless(g: _Geometry, side: str) -> bool | None:
    names = [n for n in _torso(side) if n in g.panels]
    if not names:
        return None
    return any(e.label == "strapless_top" for n in names for e in g.panels[n].edges)


def _half_signature(g: _Geometry, side: str) -> np.ndarray:
    """Area and perimeter (cm^2, cm) of each torso and sleeve panel of one half, 0 where absent."""
    values = []
    for part in ("ftorso", "btorso", "sleeve_f", "sleeve_b"):
        name = f"{side}_{part}"
        if name in g.panels:
            points = g.outline(name)
            values += [abs(polygon_area(points)), float(np.sum(np.hypot(*(np.roll(points, -1, axis=0) - points).T)))]
        else:
            values += [0.0, 0.0]
    return np.array(values)


def _fitted(g: _Geometry, torso: list[str]) -> bool:
    return any(np.max(_interior_angles(g, n)) > DART_TIP_DEG for n in torso)  # darts: a fitted bodice


def _top_fields(g: _Geometry, body: BodyLengths, asymmetry_share: float) -> dict[str, Any]:
    torso = [n for side in SIDES for n in _torso(side) if n in g.panels]
    if not torso:
        return {"top": NONE}
    fitted = _fitted(g, torso)
    fields: dict[str, Any] = {"top": "fitted shirt" if fitted else "shirt"}
    if fitted:
        fields["top_length"] = "waist length"  # GarmentCode's fitted bodice always ends at the waist
    else:
        share = _shirt_length(g, body)
        fields["top_length"] = None if share is None else length_class(share, SHIRT_LENGTH_BINS)
    fields["sleeve_length"], fields["sleeve_cuffs"] = _sleeve(g, "right", body)
    fields["left_sleeve_length"], fields["left_sleeve_cuffs"] = _sleeve(g, "left", body)
    fields["strapless"], fields["left_strapless"] = _strapless(g, "right"), _strapless(g, "left")
    collar = _collar(g)
    fields["collar"], fields["hood"] = collar, collar == "hood"
    fields["neckline"] = _neckline(g, "right_ftorso", "right_collar")
    fields["left_neckline"] = _neckline(g, "left_ftorso", "left_collar")
    fields["back_neckline"] = _neckline(g, "right_btorso", "right_collar")
    if all(n in g.panels for side in SIDES for n in _torso(side)):
        right, left = _half_signature(g, "right"), _half_signature(g, "left")
        fields["asymmetric"] = bool(np.max(np.abs(right - left) / np.maximum(np.maximum(right, left), 1.0)) > asymmetry_share)
    return fields


# --- waistband -------------------------------------------------------------------------------------------


def _waistband_fields(g: _Geometry, body: BodyLengths) -> dict[str, Any]:
    names = [n for n in ("wb_front", "wb_back") if n in g.panels]
    if not names:
        return {"waistband": NONE}
    fitted = any(e.curvature is not None for n in names for e in g.panels[n].edges)  # a fitted band follows the body's curve
    return {"waistband": "fitted" if fitted else "straight",
            "waistband_width": length_class(_waistband_width_share(g, body), WAISTBAND_WIDTH_BINS)}


def _waistband_width_share(g: _Geometry, body: BodyLengths) -> float | None:
    """The waistband's width at its middle as a share of the hip line (the value `waistband_width` classes)."""
    names = [n for n in ("wb_front", "wb_back") if n in g.panels]
    if not names:
        return None
    points = g.outline(names[0])
    middle = 0.5 * (points[:, 0].min() + points[:, 0].max())
    heights = _crossings_at(points, middle)
    width = float(np.ptp(heights)) if len(heights) >= 2 else float(np.ptp(points[:, 1]))
    return width / body.hips_line


def _crossings_at(points: np.ndarray, x: float) -> np.ndarray:
    """Heights where a closed outline (M, 2) crosses the vertical line at x."""
    a, b = points, np.roll(points, -1, axis=0)
    crossing = (a[:, 0] - x) * (b[:, 0] - x) <= 0
    crossing &= a[:, 0] != b[:, 0]
    t = (x - a[crossing, 0]) / (b[crossing, 0] - a[crossing, 0])
    return a[crossing, 1] + t * (b[crossing, 1] - a[crossing, 1])


# --- bottom ----------------------------------------------------------------------------------------------


def _waist_edges(g: _Geometry, name: str) -> list[int]:
    """Edges of a bottom panel on the garment's waist: sewn to the top or waistband, or GarmentCode's waist label."""
    return [k for k, e in enumerate(g.panels[name].edges)
            if e.label == "lower_interface" or any(not _is_bottom(o) for o in g.partners[(name, k)])]


def _piece_depth(g: _Geometry, name: str, top_edges: list[int]) -> float:
    """Length (cm) of one piece of a skirt or leg from its top edges down to its hem.

    A piece under a circular arc (circle skirts and their tiers) is an annulus sector: its length runs radially,
    the farthest outline point from the arc's centre less the arc's radius. Other pieces hang along their y
    axis (GarmentCode draws them upright): from the top down to the hem line below the middle of the top.
    The hem line is the lower hull of the vertices, so slits and notches do not shorten it, a tilted hem
    (pencil skirt's low_angle) is read at the middle where its length is designed, and a curved hem between
    corners (many-panel skirts) is read at the corners, as designed.
    """
    panel, vertices = g.panels[name], g.vertices(name)
    tops = [panel.edges[k] for k in top_edges]
    if tops and all(e.curvature is not None and e.curvature.type == curves.CIRCLE for e in tops):
        c = tops[0].curvature
        start, end = vertices[tops[0].endpoints[0]], vertices[tops[0].endpoints[1]]
        center = curves.circle_center(start, end, float(c.params[0]), bool(c.params[1]), bool(c.params[2]))
        radius = float(np.hypot(*(start - center)))
        hem = outline(panel, samples=RADIAL_SAMPLES)  # a high-low hem is not concentric: sample it finely
        return float(np.max(np.hypot(*(hem - center).T)) - radius)
    top_points = vertices[[i for e in tops for i in e.endpoints]] if tops else vertices
    middle = 0.5 * (top_points[:, 0].min() + top_points[:, 0].max())
    return float(top_points[:, 1].max() - _lower_hull_height(vertices, middle))


def _chain_depth(g: _Geometry, chain: list[str]) -> float | None:
    """Length (cm) of pieces sewn one below the other (skirt and tiers, pant leg and cuffs), each from its own top."""
    pieces = [n for n in chain if n in g.panels]
    if not pieces:
        return None
    depth = _piece_depth(g, pieces[0], _waist_edges(g, pieces[0]))
    for above, piece in zip(pieces, pieces[1:]):
        depth += _piece_depth(g, piece, g.edges_stitched_to(piece, [above]))
    return depth


def _has_top_darts(g: _Geometry, name: str, waist_edges: list[int]) -> bool:
    """A dart in the waist: a dart tip whose neighbouring vertices both lie on waist edges."""
    on_waist = {i for k in waist_edges for i in g.panels[name].edges[k].endpoints}
    angles = _interior_angles(g, name)
    n = len(angles)
    return any(angles[i] > DART_TIP_DEG and (i - 1) % n in on_waist and (i + 1) % n in on_waist for i in range(n))


def _has_slit(g: _Geometry, name: str) -> bool:
    """An opening of at least SLIT_MIN_CM in a skirt panel's free boundary (edges neither stitched nor on the waist).

    Two forms: a notch cut up from the hem (pencil front/back slits, circle-skirt cuts), two free edges meeting
    at a reflex vertex that deep beyond the notch's mouth; and an unstitched stretch at the hem end of a side
    seam (pencil side slits), a free edge that continues a stitched seam from one of its ends only (a hem
    meets seams at both of its ends).
    """
    panel, vertices = g.panels[name], g.vertices(name)
    edges = panel.edges
    free = [k for k, e in enumerate(edges) if not g.partners[(name, k)] and e.label != "lower_interface"]
    free_at: dict[int, list[int]] = defaultdict(list)
    for k in free:
        for i in edges[k].endpoints:
            free_at[i].append(k)
    angles = _interior_angles(g, name)
    for tip, legs in free_at.items():
        if len(legs) == 2 and angles[tip] > 180.0:
            mouth = [next(i for i in edges[k].endpoints if i != tip) for k in legs]
            if _distance_to_segment(vertices[tip], vertices[mouth[0]], vertices[mouth[1]]) >= SLIT_MIN_CM:
                return True
    seams = [k for k in range(len(edges)) if any(_is_bottom(o) and o != name for o in g.partners[(name, k)])]
    on_seam = {i for s in seams for i in edges[s].endpoints}
    for k in free:
        ends = [i for i in edges[k].endpoints if i in on_seam]
        if len(ends) != 1 or g.edge_length(name, k) < SLIT_MIN_CM:
            continue
        seam = next(s for s in seams if ends[0] in edges[s].endpoints)
        if _directions_continue(g, name, k, seam, ends[0]):
            return True
    return False


def _distance_to_segment(point: np.ndarray, a: np.ndarray, b: np.ndarray) -> float:
    ab = b - a
    t = float(np.clip((point - a) @ ab / max(float(ab @ ab), 1e-12), 0.0, 1.0))
    return float(np.hypot(*(point - (a + t * ab))))


def _directions_continue(g: _Geometry, name: str, first: int, second: int, vertex: int) -> bool:
    """Whether two edges meeting at a vertex run on in one direction through it (within SLIT_CONTINUES_DEG)."""
    at = g.vertices(name)[vertex]

    def away(k: int) -> np.ndarray:
        points = g.polyline(name, k)
        near, far = (points[0], points[1]) if np.allclose(points[0], at) else (points[-1], points[-2])
        return (far - near) / max(float(np.hypot(*(far - near))), 1e-12)

    return float(away(first) @ away(second)) < -np.cos(np.radians(SLIT_CONTINUES_DEG))


def _rise_from_girth(circumference: float, body: BodyLengths) -> float:
    """The rise of a bottom whose top is cut to the body's girth there: GarmentCode's girth at rise r is
    hips - (hips - waist) * r, from the hip line (r = 0) up to the waist (r = 1; the range is [0.5, 1])."""
    return float(np.clip((body.hips - circumference) / (body.hips - body.waist), 0.5, 1.0))


def _rise_from_split(front_over_back: float, body: BodyLengths) -> float:
    """The rise of a gathered two-panel skirt from how its top splits between front and back.

    Gathering scales both panels alike, but GarmentCode splits the girth at rise r between a back of
    hip_back - (hip_back - waist_back) * r and the front the rest: the ratio front / back fixes r.
    """
    r, h, w = front_over_back, body.hips, body.waist
    hb, wb = body.hip_back_width, body.waist_back_width
    slope = (1 + r) * (hb - wb) - (h - w)
    if abs(slope) < 1e-9:  # a split no rise gives (only a malformed pattern)
        return 1.0
    return float(np.clip(((1 + r) * hb - h) / slope, 0.5, 1.0))


def _bottom_reading(g: _Geometry, body: BodyLengths) -> tuple[dict[str, Any], float | None]:
    """(the bottom's fields, its length as a share of the leg from the hip line: the value `bottom_length` classes)."""
    legs = [n for n in g.panels if _is_bottom(n)]
    try:
        family = panel_slots.pattern_bottom_family(legs)
    except panel_slots.PanelNameError:
        return {}, None
    if family is None:
        return {"bottom": NONE}, None
    circumference = sum(g.edge_length(n, k) for n in legs for k in _waist_edges(g, n))
    high_low = False
    if family == panel_slots.PANTS:
        bottom = "pants"
        depth = _chain_depth(g, ["pant_f_l", "pant_l_cuff_f", "pant_l_cuff_skirt_f"]) or _chain_depth(
            g, ["pant_f_r", "pant_r_cuff_f", "pant_r_cuff_skirt_f"])
        gathered = False
    elif family == panel_slots.MANY_PANELS:
        bottom = "paneled skirt"
        depth = max(_piece_depth(g, n, _waist_edges(g, n)) for n in legs)
        gathered = False
    else:
        tiers = [f"_{k}" for k in range(5)] if family == panel_slots.LEVELS else []
        front = _chain_depth(g, ["skirt_front"] + [f"skirt_front{t}" for t in tiers])
        back = _chain_depth(g, ["skirt_back"] + [f"skirt_back{t}" for t in tiers])
        high_low = front is not None and back is not None and front < HIGH_LOW_SHARE * back
        depth = back if high_low or front is None else front  # a high-low skirt is as long as its back
        base = [n for n in ("skirt_front", "skirt_back") if n in g.panels]
        arcs = all(e.curvature is not None and e.curvature.type == curves.CIRCLE
                   for n in base for e in (g.panels[n].edges[k] for k in _waist_edges(g, n)))
        darts = any(_has_top_darts(g, n, _waist_edges(g, n)) for n in base)
        # a straight panel without darts is gathered into its waist: its top is longer than the body's girth
        gathered = not arcs and not darts
        if family == panel_slots.SKIRT:
            bottom = ("asymmetric circle skirt" if high_low else "circle skirt") if arcs else (
                "pencil skirt" if darts else "straight skirt")
        else:
            bottom = "multi-level skirt" if family == panel_slots.LEVELS else "godet skirt"
    fields: dict[str, Any] = {"bottom": bottom}
    share = None
    if depth is not None:
        tops = [sum(g.edge_length(n, k) for k in _waist_edges(g, n)) for n in ("skirt_front", "skirt_back") if n in g.panels]
        if gathered and len(tops) == 2 and min(tops) > 0:
            rise = _rise_from_split(tops[0] / tops[1], body)
        else:
            rise = _rise_from_girth(circumference, body)
        share = (depth - rise * body.hips_line) / body.leg_length
        fields["bottom_length"] = length_class(share, PANTS_LENGTH_BINS if bottom == "pants" else SKIRT_LENGTH_BINS)
    if bottom == "pants":
        fields["pant_cuffs"] = _cuffs(g, "pant_l_cuff_f", "pant_l_cuff_skirt_f") if "pant_f_l" in g.panels else _cuffs(
            g, "pant_r_cuff_f", "pant_r_cuff_skirt_f")
    else:
        fields["slit"] = any(_has_slit(g, n) for n in legs if not n.startswith("ins_"))
    return fields, share


def _loose_shirt_length(g: _Geometry, body: BodyLengths) -> float | None:
    """A loose shirt's `_shirt_length`; None for a fitted bodice (it always ends at the waist) or no top."""
    torso = [n for side in SIDES for n in _torso(side) if n in g.panels]
    return None if not torso or _fitted(g, torso) else _shirt_length(g, body)


def length_shares(spec: Specification, body: BodyLengths = MEAN_BODY) -> dict[str, float]:
    """The lengths `pattern_attributes` classes, as the fractions its bins cut: "bottom_length" (of the leg, from
    the hip line), "sleeve_length" and "left_sleeve_length" (GarmentCode's sleeve.length), "waistband_width" (of the
    hip line), "top_length" (a loose shirt's, in waist lines; a fitted bodice always ends at the waist). Absent where
    not read."""
    g = _Geometry(spec)
    shares = {"bottom_length": _bottom_reading(g, body)[1], "sleeve_length": _sleeve_length_share(g, "right", body),
              "left_sleeve_length": _sleeve_length_share(g, "left", body), "waistband_width": _waistband_width_share(g, body),
              "top_length": _loose_shirt_length(g, body)}
    return {name: share for name, share in shares.items() if share is not None}


def pattern_attributes(spec: Specification, body: BodyLengths = MEAN_BODY, decoded: bool = False) -> GarmentAttributes:
    """The attributes read back from a pattern's geometry (panels, labels, stitches, lengths against `body`).

    decoded: the pattern came out of the auto-encoder's decoder (a generated one), so a left-right difference
    is read against the decoder's error (`DECODED_ASYMMETRY_SHARE`), not against exact geometry."""
    g = _Geometry(spec)
    fields = _top_fields(g, body, DECODED_ASYMMETRY_SHARE if decoded else ASYMMETRY_SHARE)
    fields.update(_waistband_fields(g, body))
    fields.update(_bottom_reading(g, body)[0])
    if fields.get("bottom") is not None:
        fields["kind"] = garment_kind(fields["top"], fields["bottom"], fields.get("top_length"))
    return GarmentAttributes(**fields)


# ---------------------------------------------------------------------------------------------------------
# What a garment is, in a few words: the properties a request must not contradict
# ---------------------------------------------------------------------------------------------------------

DEFINING_PROPERTIES = ("kind", "sleeves", "hood", "strapless", "bottom")


def defining_properties(a: GarmentAttributes) -> dict[str, Any]:
    """The properties that say what a garment is, where the reading knows them: kind, sleeves or not, a hood or
    not, strapless or not, and the bottom as NONE / "pants" / "skirt" (any skirt). A user who asks for a hoodie and
    gets a dress, or draws pants and gets a skirt, got the wrong garment; a neckline or a length off by a class is
    a lesser miss. Unknown properties are left out."""
    out: dict[str, Any] = {}
    if a.kind is not None:
        out["kind"] = a.kind
    has_top = {"top": True, "dress": True, "jumpsuit": True, "skirt": False, "pants": False}.get(a.kind) if a.top is None else a.top != NONE
    if has_top is False:
        out.update(sleeves=False, hood=False, strapless=False)
    elif has_top:
        lengths = [length for length in (a.sleeve_length, a.left_sleeve_length) if length is not None]
        if lengths:
            out["sleeves"] = any(length != "sleeveless" for length in lengths)
        if a.hood is not None:
            out["hood"] = bool(a.hood)
        if a.strapless is not None:
            out["strapless"] = bool(a.strapless)
    bottom = a.bottom if a.bottom is not None else {"top": NONE, "skirt": "skirt", "pants": "pants", "jumpsuit": "pants"}.get(a.kind)
    if bottom is not None:
        out["bottom"] = NONE if bottom == NONE else ("pants" if bottom == "pants" else "skirt")
    return out


def contradictions(requested: GarmentAttributes, found: GarmentAttributes) -> list[str]:
    """The defining properties that `requested` states and `found` states otherwise (or cannot tell)."""
    asked, got = defining_properties(requested), defining_properties(found)
    return [name for name in DEFINING_PROPERTIES if name in asked and got.get(name) != asked[name]]


# Parts a prompt names whose kind the pipeline redraws for, besides the defining properties (a skirt for "pants"):
# - the waistband: "a straight waistband" drawn fitted is the wrong band. GarmentCode's StraightWB and FittedWB are
#   different panels, with their edges in another order, so every seam to the band is numbered otherwise;
# - the bottom: "a godet skirt" drawn as a pencil skirt is another garment.
# On validation [30:268], seed 0, guidance 3, with the redraws `pipeline.NAMED_PART_DRAWS` allows, the waistband reads as
# named in 80.4% of patterns before and 90.7% after (text + sketch + body; text + body: 77.6 -> 88.8%), the bottom in
# 92.9 -> 95.8%; over two seeds and both, Stitch Acc gains 0.5-1.6 points (docs/results.md, session 25).
# Redrawing for an asymmetry, a slit, a neckline or a hem length gained 0.6 points of attribute accuracy at most, and
# cost Panel Acc, Stitch Acc or Panel L2: necklines and hem lengths are drawn in instead (`necklines`, `lengths`).
NAMED_PARTS = ("waistband", "bottom")


def parts_drawn_otherwise(requested: GarmentAttributes, found: GarmentAttributes) -> list[str]:
    """The `NAMED_PARTS` that `requested` names and `found` reads otherwise (a fitted band for a straight one, or none)."""
    return [name for name in NAMED_PARTS if getattr(requested, name) is not None and getattr(found, name) != getattr(requested, name)]


def recognition_properties(a: GarmentAttributes) -> dict[str, Any]:
    """The four properties a sketch-recognition check scores: kind, sleeves or not, hood or not (unknown counts as
    none), and what is seen below the waist: "pants", "skirt", None (nothing: a top) or "unknown" (it could not be
    read). A dress shows a skirt whether it is cut in one with the bodice (GarmentCode's long shirt) or sewn to it
    at the waist; which of the two it is cannot be told from a drawing with a belt, and is not scored."""
    found = defining_properties(a)
    bottom = found.get("bottom", "unknown")
    if a.kind == "dress" and bottom == NONE:
        bottom = "skirt"
    return {"kind": a.kind, "sleeves": bool(found.get("sleeves", False)), "hood": bool(found.get("hood", False)),
            "bottom": None if bottom == NONE else bottom}


# ---------------------------------------------------------------------------------------------------------
# The panel slots a description fixes
# ---------------------------------------------------------------------------------------------------------

_FAMILY_OF_BOTTOM = {"pants": panel_slots.PANTS, "straight skirt": panel_slots.SKIRT, "pencil skirt": panel_slots.SKIRT,
                     "circle skirt": panel_slots.SKIRT, "asymmetric circle skirt": panel_slots.SKIRT,
                     "godet skirt": panel_slots.GODET, "multi-level skirt": panel_slots.LEVELS,
                     "paneled skirt": panel_slots.MANY_PANELS}
# The bottom slots every garment of a family fills, from the smallest count of GarmentCode's design space: two
# legs of two panels, a skirt's front and back, and besides them one tier (num_levels >= 1), two godets a side
# (num_inserts >= 4) or four gores (n_panels >= 4).
_LEAST_BOTTOM_PANELS = {panel_slots.PANTS: 4, panel_slots.SKIRT: 2, panel_slots.LEVELS: 4, panel_slots.GODET: 6,
                        panel_slots.MANY_PANELS: 4}
_SIDE_SLOTS = {  # per side of the top: (sleeve panels, band cuff panels, flared cuff panels)
    "right": (("right_sleeve_f", "right_sleeve_b"), ("sl_right_cuff_f", "sl_right_cuff_b"),
              ("sl_right_cuff_skirt_f", "sl_right_cuff_skirt_b")),
    "left": (("left_sleeve_f", "left_sleeve_b"), ("sl_left_cuff_f", "sl_left_cuff_b"),
             ("sl_left_cuff_skirt_f", "sl_left_cuff_skirt_b")),
}
_PANT_CUFF_SLOTS = (("pant_l_cuff_f", "pant_l_cuff_b", "pant_r_cuff_f", "pant_r_cuff_b"),  # band
                    ("pant_l_cuff_skirt_f", "pant_l_cuff_skirt_b", "pant_r_cuff_skirt_f", "pant_r_cuff_skirt_b"))  # flare
_COLLAR_SLOTS = ("left_collar_back", "left_collar_front", "right_collar_front", "right_collar_back")
_HOOD_SLOTS = ("left_hood", "right_hood")
_TOP_SLOTS = tuple(n for n in panel_slots.UPPER_SLOTS if not n.startswith("wb_"))  # the waistband goes with any garment
_TORSO_SLOTS = ("right_ftorso", "right_btorso", "left_ftorso", "left_btorso")


def _cuff_parts(cuffs: str) -> tuple[bool, bool]:
    """(a band, a flare) of GarmentCode's cuff: CuffBand, CuffSkirt or CuffBandSkirt."""
    return cuffs in ("band", "band and flare"), cuffs in ("flared", "band and flare")


def attribute_slots(a: GarmentAttributes) -> tuple[np.ndarray, np.ndarray]:
    """((39,) bool the panel slots a garment so described leaves empty, (39,) bool those it fills), from the
    fields it states only: a prompt that says "sleeveless" leaves the sleeves and their cuffs empty, one that says
    "a pencil skirt" fills its front and back and leaves every gore, tier and godet empty, one that says "banded
    cuffs" fills the cuff bands and leaves the flares empty. Unknown fields fix nothing: a caption that leaves out
    the cuffs says nothing of them. Counts no word states (how many tiers, godets or gores past the least the
    design space allows) are left to the drawing. A slot is never both."""
    empty, filled = np.zeros(panel_slots.NUM_SLOTS, dtype=bool), np.zeros(panel_slots.NUM_SLOTS, dtype=bool)

    def mark(target: np.ndarray, names) -> None:
        target[[panel_slots.slot_of(n) for n in names]] = True

    has_top = {"top": True, "dress": True, "jumpsuit": True, "skirt": False, "pants": False}.get(a.kind) if a.top is None else a.top != NONE
    bottom = a.bottom if a.bottom is not None else {"top": NONE, "skirt": None, "pants": "pants", "jumpsuit": "pants"}.get(a.kind)
    if a.bottom is None and a.kind == "skirt":
        bottom = "skirt"  # some skirt: its front and back, whatever the family
    if has_top is False:
        mark(empty, _TOP_SLOTS)
    elif has_top:
        mark(filled, _TORSO_SLOTS)
        for side, length, cuffs, strapless in (("right", a.sleeve_length, a.sleeve_cuffs, a.strapless),
                                               ("left", a.left_sleeve_length, a.left_sleeve_cuffs, a.left_strapless)):
            sleeve, band, flare = _SIDE_SLOTS[side]
            if length == "sleeveless" or strapless:
                mark(empty, sleeve + band + flare)
                continue
            if length is not None:
                mark(filled, sleeve)
            if cuffs is not None:
                has_band, has_flare = _cuff_parts(cuffs)
                mark(filled if has_band else empty, band)
                mark(filled if has_flare else empty, flare)
                if cuffs != NONE:
                    mark(filled, sleeve)  # cuffs end a sleeve
        collar = "hood" if a.hood and a.collar is None else a.collar
        if a.strapless or a.left_strapless:
            collar = NONE  # GarmentCode puts no collar on a strapless bodice
        if collar is not None:
            mark(filled if collar in ("turtleneck", "lapel") else empty, _COLLAR_SLOTS)
            mark(filled if collar == "hood" else empty, _HOOD_SLOTS)
        elif a.hood is False:
            mark(empty, _HOOD_SLOTS)
    if a.waistband is not None:
        mark(empty if a.waistband == NONE else filled, ("wb_back", "wb_front"))
    first = panel_slots.FIRST_BOTTOM_SLOT
    if bottom == NONE:
        empty[first:] = True
    elif bottom == "skirt":
        filled[first:first + 2] = True
    elif bottom is not None:
        family = _FAMILY_OF_BOTTOM[bottom]
        names = panel_slots.BOTTOM_SLOT_NAMES[family]
        empty[first:] = [name is None for name in names]
        filled[first:first + _LEAST_BOTTOM_PANELS[family]] = True
        if family == panel_slots.PANTS and a.pant_cuffs is not None:
            has_band, has_flare = _cuff_parts(a.pant_cuffs)
            mark(filled if has_band else empty, _PANT_CUFF_SLOTS[0])
            mark(filled if has_flare else empty, _PANT_CUFF_SLOTS[1])
    return empty & ~filled, filled
