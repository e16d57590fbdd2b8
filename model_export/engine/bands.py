"""Waistbands: a straight band of two rectangles, front and back, sized to the body where it sits."""

from __future__ import annotations

from .bottoms import skirt_panel
from .circle_skirts import sector_from_widths
from .component import Component, front_back, lerp
from .edges import polyline
from .panel import PanelDraft

BAND_FRONT_Z, BAND_BACK_Z = 20.0, -15.0


def band_panel(name: str, width: float, depth: float, match: float | None = None) -> PanelDraft:
    """A rectangle `width` around the body and `depth` tall; `match`: the body length its long sides sew to."""
    loop = polyline([0, 0], [0, depth], [width, depth], [width, 0], [0, 0])
    panel = PanelDraft(name, loop, label="body")
    ruffle = width / match if match else 1.0
    panel.interfaces = {
        "right": panel.interface([loop[0]]),
        "top": panel.interface([loop[1]], ruffle).reverse(True),
        "left": panel.interface([loop[2]]),
        "bottom": panel.interface([loop[3]], ruffle),
    }
    panel.top_center_pivot()
    panel.center_x()
    return panel


def band_girths(body: dict, design: dict, rise: float) -> dict:
    """The band's girths at its top and bottom lines and the back's shares of them; its depth in cm.

    The band sits on top of a lower garment of the given rise: from that line up by its width (a share of
    the waist-to-hip depth), never above the natural waist."""
    d = design["waistband"]
    waist, hips = d["waist"] * body["waist"], d["waist"] * body["hips"]
    waist_back, hips_back = body["waist_back_width"] / body["waist"], body["hip_back_width"] / body["hips"]
    width = d["width"]
    rise = min(rise, 1 - width)
    return {
        "top": lerp(hips, waist, rise + width), "top_back": lerp(hips_back, waist_back, rise + width),
        "bottom": lerp(hips, waist, rise), "bottom_back": lerp(hips_back, waist_back, rise),
        "depth": width * body["hips_line"],
    }


def straight_waistband(body: dict, design: dict, rise: float = 1.0) -> Component:
    g = band_girths(body, design, rise)
    back_width = g["top"] * g["top_back"]
    front = band_panel("wb_front", g["top"] - back_width, g["depth"], body["waist"] - body["waist_back_width"])
    back = band_panel("wb_back", back_width, g["depth"], body["waist_back_width"])
    return _band(body, front, back, rise)


def fitted_waistband(body: dict, design: dict, rise: float = 1.0) -> Component:
    """A yoke: two ring sectors whose arcs follow the body's girths at the band's top and bottom lines."""
    g = band_girths(body, design, rise)
    front_match, back_match = body["waist"] - body["waist_back_width"], body["waist_back_width"]
    front = sector_from_widths("wb_front", g["depth"], g["top"] * (1 - g["top_back"]), g["bottom"] * (1 - g["bottom_back"]),
                               label="body", top_match=front_match, bottom_match=front_match)
    back = sector_from_widths("wb_back", g["depth"], g["top"] * g["top_back"], g["bottom"] * g["bottom_back"],
                              label="body", top_match=back_match, bottom_match=back_match)
    return _band(body, front, back, rise)


def _band(body: dict, front: PanelDraft, back: PanelDraft, rise: float) -> Component:
    front.translate_by([0, body["_waist_level"], BAND_FRONT_Z])
    back.translate_by([0, body["_waist_level"], BAND_BACK_Z])
    return front_back(front, back, rise)


BANDS = {"StraightWB": straight_waistband, "FittedWB": fitted_waistband}


# ------------------------------------------------------------------------------------------------------
# Cuffs (at the hem of pants and sleeves). `cuff` holds the cuff design with two values the garment sets:
# `b_width`, the girth it is sewn to (cm), and `cuff_len`, its length (cm).
# ------------------------------------------------------------------------------------------------------

CUFF_Z = 15.0


def _front_back(front: PanelDraft, back: PanelDraft) -> Component:
    front.translate_by([0, 0, CUFF_Z])
    back.translate_by([0, 0, -CUFF_Z])
    return front_back(front, back)


def cuff_band(tag: str, cuff: dict, length: float | None = None) -> Component:
    """A straight band: two rectangles, half the girth each."""
    length = cuff["cuff_len"] if length is None else length
    return _front_back(band_panel(f"{tag}_cuff_f", cuff["b_width"] / 2, length),
                       band_panel(f"{tag}_cuff_b", cuff["b_width"] / 2, length))


def cuff_skirt(tag: str, cuff: dict, length: float | None = None) -> Component:
    """A flared cuff: two small skirt panels, gathered at the top by `skirt_ruffle`."""
    length = cuff["cuff_len"] if length is None else length
    width = cuff["b_width"]
    flare = (cuff["skirt_flare"] - 1) * width / 2
    shared = {"waist_length": width / 2, "length": length, "ruffles": cuff["skirt_ruffle"], "flare": flare,
              "bottom_cut": 0.0}
    return _front_back(skirt_panel(f"{tag}_cuff_skirt_f", **shared), skirt_panel(f"{tag}_cuff_skirt_b", **shared))


def cuff_band_skirt(tag: str, cuff: dict) -> Component:
    """A band with a flared cuff below it."""
    band = cuff_band(tag, cuff, length=cuff["cuff_len"] * (1 - cuff["skirt_fraction"]))
    skirt = cuff_skirt(tag, cuff, length=cuff["cuff_len"] * cuff["skirt_fraction"])
    skirt.place_below(band, gap=2.0)
    both = Component(band.panels + skirt.panels, seams=band.seams + skirt.seams)
    both.sew(band.interfaces["bottom"], skirt.interfaces["top"])
    both.interfaces = {"top": band.interfaces["top"], "bottom": skirt.interfaces["bottom"]}
    return both


CUFFS = {"CuffBand": cuff_band, "CuffSkirt": cuff_skirt, "CuffBandSkirt": cuff_band_skirt}
