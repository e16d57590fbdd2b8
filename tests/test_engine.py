"""The garment engine: its geometry, its fidelity to real GarmentCodeData samples, how its patterns follow
the body, and the sampler's validity and reproducibility."""

from __future__ import annotations

import copy
import json
from pathlib import Path

import numpy as np
import pytest

from model_export.data import load_yaml, read_design_values
from model_export.engine import edges as E
from model_export.engine.component import UnsupportedDesign
from model_export.engine.fidelity import compare_with_real, same_topology
from model_export.engine.garment import WAIST_LABEL, build_pattern, design_values
from model_export.engine.sample import DEFAULT_SPACE, remake_designs, sample_garments
from service.conditions.body import sample_bodies
from service.pattern.geometry import labelled_length
from service.pattern.metrics import ReconstructionScores
from service.pattern.spec import parse_specification
from service.pattern.validation import validate_specification

DATA = Path(__file__).resolve().parents[2] / "shared" / "data" / "garmentcodedata"
needs_data = pytest.mark.skipif(not DATA.exists(), reason="the shared GarmentCodeData samples are not on this machine")
needs_space = pytest.mark.skipif(not DEFAULT_SPACE.exists(), reason="GarmentCode's design space file is not on this machine")

# One real sample of each lower garment, with and without waistbands, cuffs, cuts, slits and tiers.
REAL = ["rand_0CPIL3JGXE", "rand_033UAN6C0K", "rand_0OCUW7VTOG", "rand_04IMMO8WDD", "rand_1TDTWJLQZ9",
        "rand_0FEH12CSYX", "rand_09OHSXSIJE", "rand_2QPNU9PXFC", "rand_0ST16BRT1M", "rand_0BC49T2K2O",
        "rand_3M2ONX1D40",  # ... a sleeveless shirt with two necklines, a strapless fitted top, an asymmetric
        "rand_07SXFM3OXA", "rand_194LO8IL86", "rand_61KRISBRVQ"]  # fitted top, a fitted top over pants


# --- geometry ---------------------------------------------------------------------------------------------


def test_curve_from_tangent_arrives_along_the_tangent():
    edge = E.curve_from_tangent([0, 0], [10, 40], end_tangent=(0, 1), guess=(0.75, 0))
    arrival = edge.end - edge.controls[0]
    assert abs(arrival[0]) < 1e-12 and arrival[1] > 0
    both = E.curve_from_tangent([0, 10], [8, 0], start_tangent=(0, -1), end_tangent=(1, 0))
    np.testing.assert_allclose(both.controls[0], [0, 0], atol=1e-12)


def test_split_by_length_keeps_the_curve():
    edge = E.quadratic([0, 0], [30, 5], [12, 20])
    pieces = E.split_by_length(edge, [0.3, 0.7])
    assert pieces[0].start is edge.start and pieces[-1].end is edge.end
    np.testing.assert_array_equal(pieces[0].end, pieces[1].start)
    assert abs(pieces[0].length() - 0.3 * edge.length()) < 0.01
    assert abs(sum(p.length() for p in pieces) - edge.length()) < 0.01
    arc = E.arc_from_radius([0, 0], [20, 0], 15.0)
    arcs = E.split_by_length(arc, [0.25, 0.75])
    assert abs(sum(a.length() for a in arcs) - arc.length()) < 1e-9
    assert all(abs(a.relative_params()[0] - 15.0) < 1e-9 for a in arcs)


def test_insert_v_opens_as_asked():
    base = E.line([0, 0], [40, 0])
    pieces, (a, b) = E.insert_v(base, 20.0, 4.0, 10.0, right=True)
    assert len(pieces) == 4 and a.end is b.start
    np.testing.assert_allclose(a.start, [18, 0])
    np.testing.assert_allclose(b.end, [22, 0])
    np.testing.assert_allclose(a.end, [20, -10])  # to the right of +x
    snapped, _ = E.insert_v(base, 39.7, 0.6, 5.0)
    assert len(snapped) == 3 and snapped[-1].end is base.end  # no sliver at the end


# --- fidelity to real samples -------------------------------------------------------------------------------


@needs_data
@pytest.mark.parametrize("sample_id", REAL)
def test_engine_reproduces_real_samples(sample_id):
    folder = DATA / sample_id
    design = read_design_values(folder / f"{sample_id}_design_params.yaml")
    ours = parse_specification(build_pattern(design, load_yaml(folder / f"{sample_id}_body_measurements.yaml")))
    real = parse_specification(json.loads((folder / f"{sample_id}_specification.json").read_text()))
    assert same_topology(real, ours)
    scores = ReconstructionScores()
    scores.add(real, ours, True)
    summary = scores.summary()
    assert summary["panel_l2_cm"] < 0.05 and summary["translation_l2_cm"] < 1.0 and summary["rotation_l2"] < 1e-3
    assert summary["stitch_acc"] == 1.0
    for name, panel in real.pattern.panels.items():  # labels and curve types too
        for e_real, e_ours in zip(panel.edges, ours.pattern.panels[name].edges):
            assert (e_real.label or None) == (e_ours.label or None)
            assert (e_real.curvature.type if e_real.curvature else None) == (e_ours.curvature.type if e_ours.curvature else None)


@needs_data
def test_compare_counts_every_sample():
    kinds = compare_with_real(DATA, limit=40)
    assert sum(k.samples for k in kinds.values()) == 40
    built = sum(k.samples - k.rejected - k.unsupported for k in kinds.values())
    assert built >= 38  # every garment type has a program; a rare design may be rejected
    assert sum(k.same_topology for k in kinds.values()) >= 0.9 * built


# --- made to measure ----------------------------------------------------------------------------------------


def _design(**meta) -> dict:
    """A plain design: pencil skirt, natural waist, no flare, no slits; waistband at the natural waist."""
    return {
        "meta": {"upper": None, "wb": None, "bottom": "PencilSkirt", **meta},
        "waistband": {"waist": 1.0, "width": 0.2},
        "pencil-skirt": {"length": 0.5, "rise": 1.0, "flare": 1.0, "low_angle": 0, "front_slit": 0, "back_slit": 0,
                         "left_slit": 0, "right_slit": 0, "style_side_cut": None},
        "skirt": {"length": 0.4, "rise": 1.0, "ruffle": 1.0, "bottom_cut": 0.0, "flare": 10.0},
    }


def _labelled_length(spec: dict, label: str) -> float:
    return labelled_length(parse_specification(spec), label)


BODIES = sample_bodies(6, seed=3)


@pytest.mark.parametrize("body", BODIES, ids=[f"body{i}" for i in range(len(BODIES))])
def test_patterns_follow_the_body(body):
    # The waistband's top is the body's waist (waistband.waist = 1: no ease)...
    belted = build_pattern(_design(wb="StraightWB"), body)
    assert abs(_labelled_length(belted, WAIST_LABEL) - body["waist"]) < 0.05
    # ...and a straight pencil skirt's hem is its hip girth (flare 1: the hips' width falls straight down).
    skirt = build_pattern(_design(), body)
    spec = parse_specification(skirt)
    hem = 0.0
    for panel in spec.pattern.panels.values():
        v = np.asarray(panel.vertices)
        low = [e for e in panel.edges if abs(v[e.endpoints[0]][1] - v[:, 1].min()) < 1e-6
               and abs(v[e.endpoints[1]][1] - v[:, 1].min()) < 1e-6]
        hem += sum(float(np.hypot(*(v[e.endpoints[1]] - v[e.endpoints[0]]))) for e in low)
    assert abs(hem - body["hips"]) < 0.05
    assert not validate_specification(spec)


SHIRT = {
    "shirt": {"strapless": False, "length": 1.2, "width": 1.05, "flare": 1.0},
    "sleeve": {"sleeveless": True, "armhole_shape": "ArmholeCurve", "connecting_width": 0.2, "smoothing_coeff": 0.25},
    "collar": {"f_collar": "CircleNeckHalf", "b_collar": "CircleNeckHalf", "width": 0.2, "fc_depth": 0.4, "bc_depth": 0.2,
               "fc_angle": 95, "bc_angle": 95, "f_bezier_x": 0.3, "f_bezier_y": 0.55, "b_bezier_x": 0.15,
               "b_bezier_y": 0.1, "f_flip_curve": False, "b_flip_curve": False, "component": {"style": None}},
    "left": {"enable_asym": False},
}


@pytest.mark.parametrize("body", BODIES[:3], ids=["body0", "body1", "body2"])
def test_a_straight_shirt_follows_the_bust(body):
    # A straight shirt (no flare) is its bust girth times its width ease all the way down to the hem.
    spec = parse_specification(build_pattern({**_design(upper="Shirt", bottom=None), **SHIRT}, body))
    hem = 0.0
    for name, panel in spec.pattern.panels.items():
        v = np.asarray(panel.vertices)
        hem += sum(float(np.hypot(*(v[e.endpoints[1]] - v[e.endpoints[0]]))) for e in panel.edges
                   if abs(v[e.endpoints[0]][1]) < 1e-6 and abs(v[e.endpoints[1]][1]) < 1e-6)
    assert abs(hem - 1.05 * body["bust"]) < 0.05
    assert {"right_ftorso", "right_btorso", "left_ftorso", "left_btorso"} == set(spec.pattern.panels)


def test_bigger_bodies_get_bigger_patterns():
    small, large = sorted(BODIES, key=lambda b: b["waist"])[0], sorted(BODIES, key=lambda b: b["waist"])[-1]
    design = _design(wb="FittedWB", bottom="Skirt2")
    assert _labelled_length(build_pattern(design, small), WAIST_LABEL) < _labelled_length(build_pattern(design, large), WAIST_LABEL)


def test_unknown_parts_are_reported():
    with pytest.raises(UnsupportedDesign, match="Kilt"):
        build_pattern(_design(bottom="Kilt"), BODIES[0])


# --- sampler ------------------------------------------------------------------------------------------------


@needs_space
def test_sampler_writes_valid_reproducible_garments(tmp_path):
    first = sample_garments(4, seed=5, out_dir=tmp_path / "a")
    again = sample_garments(4, seed=5, out_dir=tmp_path / "b")
    assert first.written == again.written == 4
    names = sorted(p.name for p in (tmp_path / "a").iterdir())
    assert names == sorted(p.name for p in (tmp_path / "b").iterdir())
    for name in names:
        files = [f"{name}_specification.json", f"{name}_design_params.yaml", f"{name}_body_measurements.yaml"]
        for f in files:
            assert (tmp_path / "a" / name / f).read_bytes() == (tmp_path / "b" / name / f).read_bytes()
        spec = parse_specification(json.loads((tmp_path / "a" / name / files[0]).read_text()))
        assert not validate_specification(spec)
        body = load_yaml(tmp_path / "a" / name / files[2])["body"]
        assert "_waist_level" in body and 140 <= body["height"] <= 210


@needs_data
def test_remake_on_sampled_bodies(tmp_path):
    source = tmp_path / "src"
    source.mkdir()
    (source / REAL[0]).symlink_to(DATA / REAL[0])
    report = remake_designs(source, tmp_path / "out", bodies=3, seed=1)
    assert report.written == 3
    waists = []
    for k in range(3):
        body = load_yaml(tmp_path / "out" / f"{REAL[0]}_b{k}" / f"{REAL[0]}_b{k}_body_measurements.yaml")["body"]
        waists.append(body["waist"])
    assert len(set(waists)) == 3


@needs_data
def test_hooded_top_variant_makes_hoodies_of_upper_garments(tmp_path):
    from model_export.data import find_samples
    from model_export.dataset import sample_design
    from model_export.engine.variants import hooded_top
    from service.conditions.attributes import design_attributes, pattern_attributes, recognition_properties

    source = tmp_path / "src"
    source.mkdir()
    for sample_id in ("rand_3M2ONX1D40", "rand_0CPIL3JGXE"):  # a sleeveless shirt over a skirt; a skirt alone
        (source / sample_id).symlink_to(DATA / sample_id)
    skirt = read_design_values(DATA / "rand_0CPIL3JGXE" / "rand_0CPIL3JGXE_design_params.yaml")
    assert hooded_top(skirt) is None  # no upper garment to put a hood on
    report = remake_designs(source, tmp_path / "out", bodies=1, seed=3, variant="hooded-top")
    assert report.written == 1
    [sample] = find_samples(tmp_path / "out")
    assert sample.sample_id == "rand_3M2ONX1D40_hooded_top_b0"
    hoodie = {"kind": "top", "sleeves": True, "hood": True, "bottom": None}
    assert recognition_properties(design_attributes(sample_design(sample))) == hoodie
    spec = parse_specification(json.loads(sample.specification.read_text()))
    assert not validate_specification(spec)
    assert recognition_properties(pattern_attributes(spec)) == hoodie


def test_design_values_reads_both_forms():
    tree = {"design": {"meta": {"upper": {"v": None}, "bottom": {"v": "Pants", "range": ["Pants"]}}}}
    assert design_values(tree) == {"meta": {"upper": None, "bottom": "Pants"}}
    assert design_values(copy.deepcopy(design_values(tree))) == design_values(tree)


def test_body_variants_stay_on_their_designs_side_of_the_split():
    from model_export.data import is_validation_id

    ids = [f"rand_{i:06d}" for i in range(400)]
    assert any(is_validation_id(i) for i in ids) and not all(is_validation_id(i) for i in ids)
    for i in ids:
        assert is_validation_id(f"{i}_b0") == is_validation_id(f"{i}_b17") == is_validation_id(i)
        assert is_validation_id(f"{i}_hooded_top_b0") == is_validation_id(i)


@needs_space
def test_sampler_on_the_mean_body_puts_every_garment_on_it(tmp_path):
    from service.conditions.body import complete_measurements

    report = sample_garments(3, seed=2, out_dir=tmp_path, mean_body=True)
    assert report.written == 3
    mean = complete_measurements({})
    for folder in tmp_path.iterdir():
        body = load_yaml(folder / f"{folder.name}_body_measurements.yaml")["body"]
        assert all(abs(body[name] - value) < 1e-9 for name, value in mean.items())
    with pytest.raises(ValueError, match="one body"):
        sample_garments(1, seed=2, out_dir=tmp_path / "x", bodies_per_design=2, mean_body=True)
