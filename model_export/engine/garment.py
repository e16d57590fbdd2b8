"""A whole garment from a design and a body: the programs of its parts, labelled, assembled into GarmentCode JSON.

`design` is a GarmentCode design-parameter tree as its files hold it ({"design": {group: {name: {"v": ...}}}}),
or just its chosen values ({group: {name: value}}); `body` holds the 26 measurements, and GarmentCode's
derived `_` values are computed where absent.
"""

from __future__ import annotations

from typing import Any, Mapping

from service.conditions.body import derived_values
from service.pattern.spec import parse_specification
from service.pattern.validation import validate_specification

from .bands import BANDS
from .bottoms import pencil_skirt, skirt2
from .circle_skirts import asymmetric_skirt_circle, skirt_circle
from .godets import godet_skirt
from .levels import skirt_levels
from .many_panels import skirt_many_panels
from .pants import pants
from .tops import UPPERS
from .component import Component, ImpossibleDesign, UnsupportedDesign
from .interfaces import MatchError, Seam

WAIST_LABEL = "lower_interface"  # GarmentCode's label of the edges a garment hangs from at the waist


def design_values(design: Mapping[str, Any]) -> dict:
    """The chosen values of a design tree: {group: {name: value}}, nested as the tree is."""
    tree = design.get("design", design)

    def values(node):
        if isinstance(node, Mapping):
            if "v" in node:
                return node["v"]
            return {key: values(child) for key, child in node.items()}
        return node

    return values(tree)


def complete_body(body: Mapping[str, Any]) -> dict:
    tree = dict(body.get("body", body))
    return {**derived_values(tree), **tree}


BOTTOMS = {"PencilSkirt": pencil_skirt, "Skirt2": skirt2, "SkirtCircle": skirt_circle,
           "AsymmSkirtCircle": asymmetric_skirt_circle, "GodetSkirt": godet_skirt, "SkirtLevels": skirt_levels,
           "SkirtManyPanels": skirt_many_panels, "Pants": pants}
BELT_GAP_CM = 5.0
LENGTH_TOLERANCE_CM = 1.0  # how far below a waistband its skirt is laid out before sewing


def garment_components(design: dict, body: dict) -> tuple[list[Component], list[Seam]]:
    """The garment's parts, top to bottom (upper, waistband, lower), and the seams between them."""
    meta = design["meta"]
    upper_name, bottom, belt_name = meta.get("upper"), meta.get("bottom"), meta.get("wb")
    if not upper_name and not bottom:
        raise ImpossibleDesign("the design has neither an upper nor a lower garment")
    for name, programs, what in ((upper_name, UPPERS, "upper garment"), (bottom, BOTTOMS, "lower garment"),
                                 (belt_name, BANDS, "waistband")):
        if name and name not in programs:
            raise UnsupportedDesign(f"{what} {name!r} has no program yet")
    parts, seams = [], []
    if upper_name:
        parts.append(UPPERS[upper_name](body, design))
    # A fitted top holds the lower garment at the natural waist.
    lower = BOTTOMS[bottom](body, design, rise=1.0 if upper_name == "FittedShirt" else None) if bottom else None
    if belt_name:
        belt = BANDS[belt_name](body, design, rise=lower.rise if lower else 1.0)
        _attach(parts, belt, seams)
        belt.interfaces["top"].label(WAIST_LABEL)
    if lower:
        _attach(parts, lower, seams)
        if not belt_name:
            lower.interfaces["top"].label(WAIST_LABEL)  # the waist edges of the topmost lower part hang the garment
    return parts, seams


def _attach(parts: list[Component], part: Component, seams: list[Seam]) -> None:
    """Lay `part` out below the last part and sew its top to that part's bottom."""
    if parts:
        part.place_by_interface(part.interfaces["top"], parts[-1].interfaces["bottom"], gap=BELT_GAP_CM)
        seams.append(Seam(parts[-1].interfaces["bottom"], part.interfaces["top"]))
    parts.append(part)


def build_pattern(design: Mapping[str, Any], body: Mapping[str, Any]) -> dict:
    """The specification JSON of the garment; raises UnsupportedDesign / ImpossibleDesign instead of a bad pattern."""
    values, full = design_values(design), complete_body(body)
    try:
        components, joins = garment_components(values, full)
    except MatchError as error:
        raise ImpossibleDesign(str(error)) from None
    panels, stitches = {}, []
    by_name = {panel.name: panel for c in components for panel in c.panels}

    def side(name: str, key: int) -> dict:
        return {"panel": name, "edge": by_name[name].index(key)}

    for component in components:
        for panel in component.panels:
            panels[panel.name] = panel.assembly()
            stitches += [[side(panel.name, a), side(panel.name, b)] for a, b in panel.inner_stitches]
    for seam in [s for c in components for s in c.seams] + joins:
        stitches += [[side(*a), side(*b)] + (["right_wrong"] if right_wrong else []) for a, b, right_wrong in seam.pairs()]
    spec = {
        "pattern": {"panels": panels, "stitches": stitches, "panel_order": sorted(panels)},
        "parameters": {},
        "parameter_order": [],
        "properties": {"curvature_coords": "relative", "normalize_panel_translation": False, "units_in_meter": 100,
                       "normalized_edge_loops": True, "engine": "sewingldm-garment-engine"},
    }
    problems = validate_specification(parse_specification(spec))
    if problems:
        raise ImpossibleDesign("invalid pattern: " + "; ".join(str(p) for p in problems[:3]))
    # GarmentCode's rule for a garment longer than the body: the lengths of its parts may not add up to more
    # than the floor-to-chin height. Hems may still reach the floor, as some in GarmentCodeData do.
    extent = sum(c.vertical_length() for c in components)
    if extent > full["height"] - full["head_l"] + LENGTH_TOLERANCE_CM:
        raise ImpossibleDesign(f"too long: {extent:.0f} cm, more than the body's {full['height'] - full['head_l']:.0f} cm below the chin")
    return spec
