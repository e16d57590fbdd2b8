"""Garment attributes: read from design parameters and from pattern geometry, they say the same things."""

from __future__ import annotations

import copy

import numpy as np
import pytest
import yaml
from conftest import GARMENTCODE, GARMENTCODEDATA, needs_shared_data

from model_export.data import find_samples
from service.conditions.attributes import (
    ATTRIBUTE_NAMES,
    MEAN_BODY,
    SHIRT_LENGTH_BINS,
    SKIRT_LENGTH_BINS,
    WAISTBAND_WIDTH_BINS,
    GarmentAttributes,
    attribute_agreement,
    design_attributes,
    length_class,
    parts_drawn_otherwise,
    pattern_attributes,
)
from service.pattern import curves
from service.pattern.representation import decode_pattern, encode_pattern
from service.pattern.spec import parse_specification, specification_to_dict

# ---------------------------------------------------------------------------------------------------------
# Real data: the geometric reading agrees with the design's
# ---------------------------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def agreement() -> dict[str, float]:
    """Share of the GarmentCodeData samples on which pattern_attributes(spec) == design_attributes(design), per field."""
    samples = find_samples(GARMENTCODEDATA)
    same: dict[str, list[bool]] = {name: [] for name in ATTRIBUTE_NAMES}
    for sample in samples:
        design = design_attributes(sample.load_design()).known()
        pattern = pattern_attributes(sample.load_pattern()).known()
        for name in ATTRIBUTE_NAMES:
            same[name].append(design.get(name) == pattern.get(name))  # both unknown counts as agreeing
    return {name: float(np.mean(values)) for name, values in same.items()}


@needs_shared_data
def test_geometry_reads_every_attribute_of_the_design_on_at_least_99_percent_of_the_real_samples(agreement):
    print("\nattribute agreement, pattern geometry vs design parameters:")
    for name, share in agreement.items():
        print(f"  {name:20s} {100 * share:6.2f}%")
    assert len(find_samples(GARMENTCODEDATA)) == 2761
    assert min(agreement.values()) >= 0.99, {k: v for k, v in agreement.items() if v < 0.99}


@needs_shared_data
def test_a_decoded_pattern_reads_as_its_original():
    """Generated patterns come out of the representation: slot names, re-based panels, float32 values."""
    for sample in find_samples(GARMENTCODEDATA)[::25]:
        spec = sample.load_pattern()
        assert pattern_attributes(decode_pattern(encode_pattern(spec))) == pattern_attributes(spec), sample.sample_id


@needs_shared_data
def test_noisy_patterns_are_read_without_errors():
    rng = np.random.default_rng(0)
    for sample in find_samples(GARMENTCODEDATA)[::60]:
        document = specification_to_dict(sample.load_pattern())
        for panel in document["pattern"]["panels"].values():
            panel["vertices"] = (np.asarray(panel["vertices"]) + rng.normal(0, 0.5, (len(panel["vertices"]), 2))).tolist()
        assert pattern_attributes(parse_specification(document)).kind is not None


@needs_shared_data
def test_mean_body_is_garmentcodes_mean_all_body():
    body = yaml.safe_load((GARMENTCODE / "bodies" / "mean_all.yaml").read_text())["body"]
    assert MEAN_BODY.waist_line == body["waist_line"] and MEAN_BODY.arm_length == body["arm_length"]
    assert MEAN_BODY.leg_length == pytest.approx(body["height"] - body["head_l"] - body["waist_line"] - body["hips_line"])


# ---------------------------------------------------------------------------------------------------------
# Design parameters, hand-made
# ---------------------------------------------------------------------------------------------------------


def v(value) -> dict:
    return {"v": value}


def make_design(upper=None, bottom=None, wb=None, **groups) -> dict:
    """A design tree with the meta choices and the given parameter groups (values wrapped in {'v': ...})."""
    def wrap(tree):
        return {k: wrap(x) if isinstance(x, dict) else v(x) for k, x in tree.items()}
    design = {"meta": {"upper": v(upper), "bottom": v(bottom), "wb": v(wb)}}
    design.update({name.replace("_", "-"): wrap(tree) for name, tree in groups.items()})
    return design


def test_a_top_with_a_skirt_is_a_dress_with_pants_a_jumpsuit_and_a_knee_length_shirt_a_shirt_dress():
    assert design_attributes(make_design("Shirt", "SkirtCircle")).kind == "dress"
    assert design_attributes(make_design("FittedShirt", "Pants")).kind == "jumpsuit"
    assert design_attributes(make_design(None, "PencilSkirt")).kind == "skirt"
    assert design_attributes(make_design("Shirt", shirt={"length": 2.6})).kind == "dress"
    assert design_attributes(make_design("Shirt", shirt={"length": 1.2})).kind == "top"


def test_only_a_fitted_bodice_is_strapless_and_a_strapless_side_has_no_sleeve_neckline_or_collar():
    sleeved = {"sleeveless": False, "length": 1.0}
    loose = design_attributes(make_design("Shirt", shirt={"strapless": True}, sleeve=sleeved))
    assert loose.strapless is False and loose.sleeve_length == "long"
    fitted = design_attributes(make_design("FittedShirt", shirt={"strapless": True}, sleeve=sleeved,
                                           collar={"component": {"style": "Turtle"}}))
    assert fitted.strapless and fitted.sleeve_length == "sleeveless" and fitted.sleeve_cuffs is None
    assert fitted.neckline is None and fitted.collar == "none" and fitted.top_length == "waist length"


def test_an_asymmetric_bodice_has_no_collar_piece_and_its_left_half_follows_the_left_parameters():
    design = make_design("Shirt", collar={"component": {"style": "Hood2Panels"}, "f_collar": "VNeckHalf"},
                         sleeve={"sleeveless": False, "length": 0.3},
                         left={"enable_asym": True, "sleeve": {"sleeveless": False, "length": 0.7,
                                                                "cuff": {"type": "CuffBand"}},
                               "collar": {"f_collar": "SquareNeckHalf"}})
    a = design_attributes(design)
    assert a.asymmetric and a.collar == "none" and a.hood is False
    assert (a.sleeve_length, a.left_sleeve_length, a.left_sleeve_cuffs) == ("short", "three quarter", "band")
    assert (a.neckline, a.left_neckline) == ("V", "square")


def test_a_turtleneck_rounds_the_neckline_and_a_right_angled_trapezoid_is_square():
    turtle = design_attributes(make_design("Shirt", collar={"component": {"style": "Turtle"}, "f_collar": "VNeckHalf"}))
    assert (turtle.collar, turtle.neckline, turtle.back_neckline) == ("turtleneck", "round", "round")
    square = design_attributes(make_design("Shirt", collar={"f_collar": "TrapezoidNeckHalf", "fc_angle": 90}))
    assert square.neckline == "square"


def test_length_classes_are_the_papers_ranges_with_their_ends_included():
    assert length_class(0.2, WAISTBAND_WIDTH_BINS) == "narrow"  # GarmentCode's default width sits on the bound
    assert length_class(0.2000001, WAISTBAND_WIDTH_BINS) == "narrow"
    assert length_class(0.21, WAISTBAND_WIDTH_BINS) == "regular"
    assert [length_class(x, SKIRT_LENGTH_BINS) for x in (-0.2, 0.1, 0.3, 0.45, 0.52, 0.6, 0.7, 0.9)] == [
        "mini", "short", "above knee", "knee length", "below knee", "mid calf", "high ankle", "ankle length"]
    assert length_class(3.5, SHIRT_LENGTH_BINS) == "maxi length"


def test_skirt_lengths_follow_what_garmentcode_builds_minimum_length_and_a_fitted_bodices_rise():
    # the sampler may ask for a negative length: GarmentCode keeps 5 cm, a mini skirt still
    assert design_attributes(make_design(None, "SkirtCircle", flare_skirt={"length": -0.2, "rise": 0.5})).bottom_length == "mini"
    # a tiered skirt keeps its own rise for its length, but under a fitted bodice its top sits at the waist
    # (0.35 of the leg below the hips at rise 0.5 leaves 0.35 - 0.5 x 23.5 / 85.3 = 0.21 below them at rise 1)
    tiers = {"length": 0.35, "rise": 0.5, "num_levels": 1, "base_length_frac": 0.5, "base": "SkirtCircle"}
    assert design_attributes(make_design(None, "SkirtLevels", levels_skirt=tiers)).bottom_length == "above knee"
    assert design_attributes(make_design("FittedShirt", "SkirtLevels", levels_skirt=tiers)).bottom_length == "short"


def test_slits_count_from_two_centimetres_and_only_where_garmentcode_builds_them():
    pencil = make_design(None, "PencilSkirt", pencil_skirt={"length": 0.5, "front_slit": 0.3})
    assert design_attributes(pencil).slit is True
    pencil["pencil-skirt"]["front_slit"]["v"] = 0.02  # 0.9 cm
    assert design_attributes(pencil).slit is False
    godet = make_design(None, "GodetSkirt", pencil_skirt={"length": 0.5, "front_slit": 0.3})
    assert design_attributes(godet).slit is False
    assert design_attributes(make_design(None, "Pants")).slit is None


# ---------------------------------------------------------------------------------------------------------
# Pattern geometry, hand-made
# ---------------------------------------------------------------------------------------------------------


def _panel(vertices, curvatures=None, labels=None, translation=(0.0, 0.0, 0.0)) -> dict:
    edges = []
    for k in range(len(vertices)):
        edge = {"endpoints": [k, (k + 1) % len(vertices)]}
        if curvatures and curvatures.get(k):
            edge["curvature"] = curvatures[k]
        if labels and labels.get(k):
            edge["label"] = labels[k]
        edges.append(edge)
    return {"translation": list(translation), "rotation": [0.0, 0.0, 0.0], "vertices": [list(p) for p in vertices],
            "edges": edges}


def _stitch(a: str, ea: int, b: str, eb: int) -> list:
    return [{"panel": a, "edge": ea}, {"panel": b, "edge": eb}]


def _document(panels: dict, stitches: list) -> dict:
    return {"pattern": {"panels": panels, "stitches": stitches, "panel_order": list(panels)}}


def shirt_document(dart: bool = False, strapless: bool = False) -> dict:
    """Right half of a loose shirt: the back's side seam x = -25 up to 30 cm, its shoulder line of slope 0.4 through
    (-10, 50), so the virtual corner is at (-25, 44): 44 cm from the hem, 1.19 waist lines (hip length)."""
    back = [(0, 0), (-25, 0), (-25, 30), (-17, 47.2), (-10, 50), (-10, 46), (0, 46)]  # a square back neckline
    front = [(0, 0), (-25, 0), (-25, 30), (-17, 47.2), (-10, 50), (0, 40)]  # a V front neckline
    if dart:  # a waist dart in the front hem
        front[1:1] = [(-10, 0), (-11, 12), (-12, 0)]
    panels = {"right_btorso": _panel(back, labels={4: "right_collar", 5: "right_collar"}, translation=(0, 95, -15)),
              "right_ftorso": _panel(front, labels={len(front) - 2: "strapless_top" if strapless else "right_collar"},
                                     translation=(0, 95, 15))}
    offset = 3 if dart else 0
    stitches = [_stitch("right_btorso", 1, "right_ftorso", 1 + offset), _stitch("right_btorso", 3, "right_ftorso", 3 + offset)]
    return _document(panels, stitches)


def test_shirt_length_is_read_at_the_corner_where_the_side_and_shoulder_seams_meet():
    a = pattern_attributes(parse_specification(shirt_document()))
    assert (a.top, a.kind, a.bottom, a.top_length) == ("shirt", "top", "none", "hip length")
    assert 44.0 / MEAN_BODY.waist_line == pytest.approx(1.1927, abs=1e-4)
    assert (a.sleeve_length, a.neckline, a.back_neckline, a.strapless) == ("sleeveless", "V", "square", False)
    assert a.left_sleeve_length is None and a.asymmetric is None  # the pattern has no left half to compare


def test_a_dart_makes_a_fitted_shirt_and_a_strapless_label_a_strapless_top():
    fitted = pattern_attributes(parse_specification(shirt_document(dart=True, strapless=True)))
    assert fitted.top == "fitted shirt" and fitted.top_length == "waist length" and fitted.strapless


def _arc(start, end, through) -> dict:
    radius, large_arc, right = curves.circle_from_points(np.array(start), np.array(end), np.array(through))
    return {"type": "circle", "params": [radius, int(large_arc), int(right)]}


def circle_skirt_document(length_share: float, front_share: float = 1.0) -> dict:
    """Front and back annulus sectors of a circle skirt at rise 1 (top = the waist), length_share x leg below the hips."""
    half = np.radians(60.0)
    inner = MEAN_BODY.waist / (4 * half)  # each panel's top arc holds half the waist
    panels = {}
    for name, share in (("skirt_front", front_share), ("skirt_back", 1.0)):
        outer = inner + share * (MEAN_BODY.hips_line + length_share * MEAN_BODY.leg_length)
        p1, p2 = (-inner * np.sin(half), -inner * np.cos(half)), (inner * np.sin(half), -inner * np.cos(half))
        q2, q1 = (outer * np.sin(half), -outer * np.cos(half)), (-outer * np.sin(half), -outer * np.cos(half))
        panels[name] = _panel([p1, p2, q2, q1], curvatures={0: _arc(p1, p2, (0, -inner)), 2: _arc(q2, q1, (0, -outer))},
                              labels={0: "lower_interface"}, translation=(0, 110, 15 if name == "skirt_front" else -15))
    return _document(panels, [_stitch("skirt_front", 1, "skirt_back", 1), _stitch("skirt_front", 3, "skirt_back", 3)])


def test_a_circle_skirts_length_runs_radially_below_a_top_cut_to_the_waist():
    a = pattern_attributes(parse_specification(circle_skirt_document(0.45)))
    assert (a.kind, a.top, a.bottom, a.bottom_length, a.waistband, a.slit) == (
        "skirt", "none", "circle skirt", "knee length", "none", False)
    assert a.sleeve_length is None and a.neckline is None  # no top: nothing to say


def test_a_circle_skirt_with_a_shorter_front_is_high_low_and_as_long_as_its_back():
    a = pattern_attributes(parse_specification(circle_skirt_document(0.6, front_share=0.7)))
    assert (a.bottom, a.bottom_length) == ("asymmetric circle skirt", "mid calf")


def test_a_straight_two_panel_skirt_without_darts(skirt_spec):
    a = pattern_attributes(skirt_spec)
    assert (a.kind, a.bottom, a.top) == ("skirt", "straight skirt", "none")


def test_agreement_compares_only_what_both_readings_know():
    prompt = GarmentAttributes(kind="skirt", bottom_length="mini")
    pattern = GarmentAttributes(kind="skirt", top="none", bottom="pencil skirt", bottom_length="short", slit=True)
    assert attribute_agreement(prompt, pattern) == {"kind": True, "bottom_length": False}
    assert attribute_agreement(GarmentAttributes(), pattern) == {}


def test_design_attributes_accept_a_whole_design_file_and_a_partial_design():
    design = make_design("Shirt", "Pants")
    assert design_attributes({"design": copy.deepcopy(design)}) == design_attributes(design)
    assert design_attributes({}).kind is None and design_attributes({}).bottom == "none"


@needs_shared_data
def test_decoded_tops_are_read_symmetric_within_the_decoders_error_and_exact_ones_keep_the_exact_threshold():
    """A decoded pattern's halves differ by the auto-encoder's error: read as a decoded pattern, the reconstructions
    of symmetric validation tops are symmetric (at the exact threshold, nearly all would read asymmetric), and a
    pattern whose sleeve exists on one side only is asymmetric either way."""
    from model_export.data import split_samples
    from service.inference.autoencoder import PatternAutoEncoderRuntime

    autoencoder = PatternAutoEncoderRuntime()
    symmetric, exact, read_decoded, read_exact = 0, 0, 0, 0
    for sample in split_samples(find_samples(GARMENTCODEDATA))[1][:120]:
        if design_attributes(sample.load_design()).asymmetric is not False:
            continue
        decoded = autoencoder.reconstruct(sample.load_pattern())
        if not decoded.valid or pattern_attributes(decoded.specification, decoded=True).asymmetric is None:
            continue
        symmetric += 1
        read_decoded += pattern_attributes(decoded.specification, decoded=True).asymmetric is False
        read_exact += pattern_attributes(decoded.specification).asymmetric is False
        exact += pattern_attributes(sample.load_pattern(), decoded=True).asymmetric is False
    assert symmetric >= 40
    assert read_decoded >= 0.85 * symmetric and read_exact <= 0.5 * symmetric, (symmetric, read_decoded, read_exact)
    assert exact == symmetric
    one_sleeve = next(s for s in find_samples(GARMENTCODEDATA)
                      if (d := design_attributes(s.load_design())).asymmetric and (d.sleeve_length == "sleeveless") != (d.left_sleeve_length == "sleeveless"))
    assert pattern_attributes(one_sleeve.load_pattern(), decoded=True).asymmetric is True


# ---------------------------------------------------------------------------------------------------------
# The panel slots a description fixes
# ---------------------------------------------------------------------------------------------------------


def _slots(*names: str) -> list[int]:
    from service.pattern.panel_slots import SLOT_OF_NAME

    return [SLOT_OF_NAME[n] for n in names]


def test_the_slots_a_description_fixes():
    from service.conditions.attributes import attribute_slots
    from service.pattern.panel_slots import FIRST_BOTTOM_SLOT, NUM_SLOTS

    empty, filled = attribute_slots(GarmentAttributes())
    assert not empty.any() and not filled.any()  # nothing stated, nothing fixed
    empty, filled = attribute_slots(GarmentAttributes(kind="top", bottom="none", sleeve_length="sleeveless", hood=True, collar="hood"))
    assert empty[_slots("right_sleeve_f", "right_sleeve_b", "sl_right_cuff_f", "sl_right_cuff_skirt_b")].all()
    assert not empty[_slots("left_sleeve_f")].any()  # the left side was not stated
    assert empty[FIRST_BOTTOM_SLOT:].all() and empty[_slots("right_collar_front", "left_collar_back")].all()
    assert filled[_slots("right_hood", "left_hood", "right_ftorso", "left_btorso")].all()
    # Banded cuffs: the bands and their sleeves filled, the flares empty.
    empty, filled = attribute_slots(GarmentAttributes(sleeve_cuffs="band", top="shirt"))
    assert filled[_slots("sl_right_cuff_f", "sl_right_cuff_b", "right_sleeve_f")].all()
    assert empty[_slots("sl_right_cuff_skirt_f", "sl_right_cuff_skirt_b")].all()
    # A pencil skirt: no top; its front and back, and none of the gores, tiers or godets.
    empty, filled = attribute_slots(GarmentAttributes(kind="skirt", bottom="pencil skirt"))
    assert filled.sum() == 2 and filled[FIRST_BOTTOM_SLOT:FIRST_BOTTOM_SLOT + 2].all()
    assert empty.sum() == NUM_SLOTS - 2 - 2  # all but those two and the waistband, which goes with any bottom
    # Tiers: at least one below the skirt's top piece, and how many more is the drawing's to say.
    empty, filled = attribute_slots(GarmentAttributes(bottom="multi-level skirt"))
    assert filled[FIRST_BOTTOM_SLOT:FIRST_BOTTOM_SLOT + 4].all() and not filled[FIRST_BOTTOM_SLOT + 4:].any()
    assert not empty[FIRST_BOTTOM_SLOT + 4:FIRST_BOTTOM_SLOT + 12].any() and empty[FIRST_BOTTOM_SLOT + 12:].all()
    # Pants with band cuffs; a strapless top has no sleeves, collar or hood whatever else is said.
    empty, filled = attribute_slots(GarmentAttributes(bottom="pants", pant_cuffs="band"))
    assert filled[_slots("pant_f_l", "pant_b_r", "pant_l_cuff_f", "pant_r_cuff_b")].all()
    assert empty[_slots("pant_l_cuff_skirt_f", "pant_r_cuff_skirt_b")].all()
    empty, filled = attribute_slots(GarmentAttributes(top="fitted shirt", strapless=True, sleeve_length="long", collar="lapel"))
    assert empty[_slots("right_sleeve_f", "right_collar_front", "right_hood")].all() and not (empty & filled).any()


@needs_shared_data
def test_no_real_garment_fills_a_slot_its_description_or_captions_leave_empty():
    """On every GarmentCodeData sample: what its whole design and four of its captions fix holds for its pattern."""
    from model_export.dataset import sample_rng
    from service.conditions.attributes import attribute_slots
    from service.conditions.captions import caption_variants, prompt_attributes
    from service.pattern.panel_slots import occupied_slots

    fixed = []
    for sample in find_samples(GARMENTCODEDATA):
        truth = occupied_slots(sample.load_pattern().pattern.panels)
        design = design_attributes(sample.load_design())
        captions = caption_variants(design, int(sample_rng(sample.sample_id, 0, "slots").integers(2**31)), 4)
        for attributes in [design] + [prompt_attributes(c) for c in captions]:
            empty, filled = attribute_slots(attributes)
            assert not (empty & truth).any() and not (filled & ~truth).any(), (sample.sample_id, attributes.known())
            fixed.append((empty | filled).mean())
    assert np.mean(fixed) > 0.5  # the rules fix most slots, not none


def test_a_named_waistband_drawn_as_another_kind_or_left_out_is_a_part_drawn_otherwise():
    straight = GarmentAttributes(waistband="straight")
    assert parts_drawn_otherwise(straight, GarmentAttributes(waistband="fitted")) == ["waistband"]
    assert parts_drawn_otherwise(straight, GarmentAttributes(waistband="none")) == ["waistband"]
    assert parts_drawn_otherwise(straight, GarmentAttributes(waistband="straight", hood=True)) == []
    assert parts_drawn_otherwise(GarmentAttributes(hood=True), GarmentAttributes(waistband="fitted")) == []  # not named: free
    # A circle skirt cut to the waist has no band: read as none, it is what "no waistband" asks.
    assert parts_drawn_otherwise(GarmentAttributes(waistband="none"), pattern_attributes(parse_specification(circle_skirt_document(0.45)))) == []
