"""The tiered skirt: a base skirt with tiers sewn one below the other, each tier gathered onto the hem above."""

from __future__ import annotations

from service.pattern.placement import euler_to_matrix

from .bottoms import pencil_skirt, skirt2
from .circle_skirts import asymmetric_skirt_circle, skirt_circle
from .component import Component

TIER_GAP_CM = 5.0
SKIRTS = {"PencilSkirt": pencil_skirt, "Skirt2": skirt2, "SkirtCircle": skirt_circle,
          "AsymmSkirtCircle": asymmetric_skirt_circle}


def skirt_levels(body: dict, design: dict, rise: float | None = None) -> Component:
    d = design["levels-skirt"]
    total = d["length"] * body["_leg_length"]
    base_length = total * d["base_length_frac"]
    tier_length = (total - base_length) / d["num_levels"]
    rise = d["rise"] if rise is None else rise
    base_length += body["hips_line"] * d["rise"]  # from the waist line, down to where the hip line would be
    base = SKIRTS[d["base"]](body, design, rise=rise, length=base_length, slits=False)
    angle = design["pencil-skirt"]["low_angle"] if d["base"] == "PencilSkirt" else 0.0  # a slanted hem
    parts = [base]
    panels, seams = list(base.panels), list(base.seams)
    for i in range(d["num_levels"]):
        # A tier is a skirt whose "waist" is the hem above, lengthened by the tier's gathering.
        above = parts[-1]
        tier_body = dict(body)
        tier_body["waist"] = d["level_ruffle"] * sum(e.length() for e in above.interfaces["bottom"].edges())
        tier_body["waist_back_width"] = d["level_ruffle"] * sum(e.length() for e in above.interfaces["bottom_b"].edges())
        tier = SKIRTS[d["level"]](tier_body, design, length=tier_length, slits=False, tag=str(i), top_ruffles=False)
        tier.rotate_by(euler_to_matrix([0.0, 0.0, -angle]))
        tier.place_by_interface(tier.interfaces["top"], above.interfaces["bottom"], gap=TIER_GAP_CM)
        tier.sew(above.interfaces["bottom"], tier.interfaces["top"])
        panels += tier.panels
        seams += tier.seams
        parts.append(tier)
    return Component(panels, interfaces={"top": base.interfaces["top"]}, seams=seams, rise=rise,
                     length=sum(part.vertical_length() for part in parts))
