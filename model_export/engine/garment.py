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

from .bottoms import BOTTOMS, Component, ImpossibleDesign, UnsupportedDesign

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


def garment_components(design: dict, body: dict) -> list[Component]:
    meta = design["meta"]
    if meta.get("upper"):
        raise UnsupportedDesign(f"upper garment {meta['upper']!r} has no program yet")
    if meta.get("wb"):
        raise UnsupportedDesign(f"waistband {meta['wb']!r} has no program yet")
    bottom = meta.get("bottom")
    if not bottom:
        raise ImpossibleDesign("the design has neither an upper nor a lower garment")
    if bottom not in BOTTOMS:
        raise UnsupportedDesign(f"lower garment {bottom!r} has no program yet")
    lower = BOTTOMS[bottom](body, design)
    # The waist edges of the outermost lower part carry the hanging label (no belt or upper above them).
    for panel in lower.panels:
        for k in panel.interfaces[lower.top[panel.name]]:
            panel.edges[k] = panel.edges[k].labelled(WAIST_LABEL)
    return [lower]


def build_pattern(design: Mapping[str, Any], body: Mapping[str, Any], name: str = "garment") -> dict:
    """The specification JSON of the garment; raises UnsupportedDesign / ImpossibleDesign instead of a bad pattern."""
    values = design_values(design)
    components = garment_components(values, complete_body(body))
    panels, stitches = {}, []
    for component in components:
        for panel in component.panels:
            panels[panel.name] = panel.assembly()
            stitches += [[{"panel": panel.name, "edge": a}, {"panel": panel.name, "edge": b}]
                         for a, b in panel.inner_stitches]
    for component in components:
        stitches += [[{"panel": pa, "edge": ea}, {"panel": pb, "edge": eb}] for (pa, ea), (pb, eb) in component.stitches]
    spec = {
        "pattern": {"panels": panels, "stitches": stitches, "panel_order": sorted(panels)},
        "parameters": {},
        "parameter_order": [],
        "properties": {"curvature_coords": "relative", "normalize_panel_translation": False, "units_in_meter": 100,
                       "normalized_edge_loops": True, "engine": "sewingldm-garment-engine"},
    }
    problems = validate_specification(parse_specification(spec))
    if problems:
        raise ImpossibleDesign("; ".join(str(p) for p in problems[:3]))
    return spec
