"""Lengths drawn as a prompt asks (`service.conditions.lengths`)."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import GARMENTCODEDATA, needs_shared_data

from model_export.data import find_samples
from service.conditions.attributes import (
    PANTS_LENGTH_BINS, SHIRT_LENGTH_BINS, SKIRT_LENGTH_BINS, SLEEVE_LENGTH_BINS, WAISTBAND_WIDTH_BINS, GarmentAttributes,
    length_shares,
    pattern_attributes,
)
from service.conditions.lengths import fit_lengths
from service.pattern.spec import parse_specification
from service.pattern.validation import validate_specification


def skirt_document() -> dict:
    """A two-panel A-line skirt as GarmentCode cuts one: upright panels, the waist (lower_interface) on top at world
    height 100, the hem 60 cm below it (mid calf on the mean body), the side seams sewn front to back."""
    def panel(z: float) -> dict:
        return {"translation": [0.0, 40.0, z], "rotation": [0.0, 0.0, 0.0],
                "vertices": [[-27.0, 0.0], [27.0, 0.0], [22.0, 60.0], [-22.0, 60.0]],
                "edges": [{"endpoints": [0, 1]}, {"endpoints": [1, 2]}, {"endpoints": [2, 3], "label": "lower_interface"},
                          {"endpoints": [3, 0]}]}
    return {"pattern": {"panels": {"skirt_front": panel(15.0), "skirt_back": panel(-15.0)},
                        "stitches": [[{"panel": "skirt_front", "edge": 1}, {"panel": "skirt_back", "edge": 3}],
                                     [{"panel": "skirt_front", "edge": 3}, {"panel": "skirt_back", "edge": 1}]],
                        "panel_order": ["skirt_front", "skirt_back"]},
            "properties": {"curvature_coords": "relative", "units_in_meter": 100, "normalize_panel_translation": False}}


@pytest.mark.parametrize("style", ["short", "knee length", "ankle length"])
def test_a_skirt_is_lengthened_or_shortened_at_its_hem_into_the_asked_class(style):
    spec = parse_specification(skirt_document())
    assert pattern_attributes(spec).bottom_length == "mid calf"
    fitted, changes = fit_lengths(spec, GarmentAttributes(bottom_length=style))
    shorter = style != "ankle length"
    assert pattern_attributes(fitted).bottom_length == style and validate_specification(fitted) == []
    assert len(changes) == 1 and changes[0].startswith(f"bottom_length: mid calf -> {style} ({'-' if shorter else '+'}")
    for name in ("skirt_front", "skirt_back"):
        before, after = spec.pattern.panels[name], fitted.pattern.panels[name]
        assert after.vertices[2:] == before.vertices[2:]  # the waist stays where it was
        hem = after.vertices[0][1]
        assert after.vertices[1][1] == hem and (hem > 0) == shorter  # the hem moved, level
    front, back = fitted.pattern.panels["skirt_front"], fitted.pattern.panels["skirt_back"]
    assert front.vertices == back.vertices  # front and back hang alike: the seams between them stay equal
    assert fit_lengths(fitted, GarmentAttributes(bottom_length=style))[1] == []  # already as asked: left alone


def test_lengths_not_asked_for_or_out_of_reach_stay():
    spec = parse_specification(skirt_document())
    assert fit_lengths(spec, GarmentAttributes(neckline="V"))[0] == spec
    assert fit_lengths(spec, GarmentAttributes(sleeve_length="long"))[1] == []  # no sleeve to lengthen
    # A hem may not climb past the vertices above it: here nearly to the waist.
    cut = parse_specification(skirt_document())
    assert _lengthened_hem_refused(cut)


def _lengthened_hem_refused(spec) -> bool:
    """Whether moving the skirt's hem up by 95% of its drop is refused (`lengths._lengthened` gives None)."""
    from service.conditions.lengths import _lengthened

    return _lengthened(spec, "bottom_length", -0.95 * 60.0) is None and _lengthened(spec, "bottom_length", -0.5 * 60.0) is not None


@needs_shared_data
def test_real_garments_take_every_asked_length_and_stay_valid():
    """On real patterns: each other class of each length they have is reached (godet skirts' hems are left: their
    inserts are sewn into them), and a pattern asked for its own lengths is returned as it is."""
    reached = missed = 0
    for sample in find_samples(GARMENTCODEDATA)[:400:5]:
        spec = sample.load_pattern()
        drawn = pattern_attributes(spec)
        assert fit_lengths(spec, drawn)[1] == [], sample.sample_id
        fields = {"waistband_width": WAISTBAND_WIDTH_BINS, "sleeve_length": SLEEVE_LENGTH_BINS, "top_length": SHIRT_LENGTH_BINS,
                  "bottom_length": PANTS_LENGTH_BINS if drawn.bottom == "pants" else SKIRT_LENGTH_BINS}
        for field, bins in fields.items():
            if field not in length_shares(spec) or (field == "bottom_length" and drawn.bottom == "godet skirt"):
                continue
            for _, style in bins:
                fitted, changes = fit_lengths(spec, GarmentAttributes(**{field: style}))
                assert validate_specification(fitted) == [], (sample.sample_id, field, style)
                got = getattr(pattern_attributes(fitted), field) == style
                reached += got
                missed += not got
                assert got == (bool(changes) or getattr(drawn, field) == style)
    # The misses: shorter hems that would climb past a slit's apex, and sleeves already at their cuff's cap.
    assert reached > 8 * missed, (reached, missed)  # 760 and 89 (session 24)


@needs_shared_data
def test_a_sleeve_end_moves_along_the_sleeve_with_its_cuff():
    sample = next(s for s in find_samples(GARMENTCODEDATA)[:200] if {"right_sleeve_f", "sl_right_cuff_f"} <= set(s.load_pattern().pattern.panels))
    spec = sample.load_pattern()
    drawn = pattern_attributes(spec).sleeve_length
    style = "short" if drawn != "short" else "long"
    fitted, _ = fit_lengths(spec, GarmentAttributes(sleeve_length=style))
    assert pattern_attributes(fitted).sleeve_length == style
    moved = np.subtract(fitted.pattern.panels["sl_right_cuff_f"].translation, spec.pattern.panels["sl_right_cuff_f"].translation)
    assert np.linalg.norm(moved) > 1.0  # the cuff went with the sleeve's end
    assert fitted.pattern.panels["sl_right_cuff_f"].vertices == spec.pattern.panels["sl_right_cuff_f"].vertices
    assert fitted.pattern.panels["left_sleeve_f"] == spec.pattern.panels["left_sleeve_f"]  # the right sleeve was asked


@needs_shared_data
def test_a_godet_skirts_inserts_grow_with_its_slits():
    from service.pattern.geometry import edge_length_of

    sample = next(s for s in find_samples(GARMENTCODEDATA) if "ins_skirt_front_0" in s.load_pattern().pattern.panels
                  and pattern_attributes(s.load_pattern()).bottom_length in ("knee length", "below knee", "mid calf"))
    spec = sample.load_pattern()
    fitted, changes = fit_lengths(spec, GarmentAttributes(bottom_length="ankle length"))
    assert changes and pattern_attributes(fitted).bottom_length == "ankle length" and validate_specification(fitted) == []
    panels = fitted.pattern.panels
    sewn = [(a, b) for a, b, *_ in fitted.pattern.stitches if a.panel.startswith("ins_") or b.panel.startswith("ins_")]
    assert sewn
    for a, b in sewn:  # each insert's sides still match the slit they are sewn into
        assert edge_length_of(panels[a.panel], a.edge) == pytest.approx(edge_length_of(panels[b.panel], b.edge), rel=0.02)
    assert any(edge_length_of(panels[a.panel], a.edge) > edge_length_of(spec.pattern.panels[a.panel], a.edge) + 1 for a, _ in sewn)
