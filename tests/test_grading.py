"""Grading a pattern from one body to another (service.pattern.grading), against the garment engine's own patterns."""

import numpy as np
import pytest

from model_export.engine.garment import build_pattern
from model_export.engine.sample import DEFAULT_SPACE, sample_design
from model_export.engine.component import ImpossibleDesign, UnsupportedDesign
from model_export.data import load_yaml
from service.conditions.body import complete_measurements, sample_bodies
from service.pattern.geometry import labelled_length
from service.pattern.grading import BodyGrading, grade_pattern, landmark_heights
from service.pattern.metrics import ReconstructionScores
from service.pattern.spec import parse_specification, specification_to_dict
from service.pattern.validation import validate_specification
from test_engine import _design

MEAN = complete_measurements({})
BODIES = [complete_measurements(b) for b in sample_bodies(4, seed=8)]
needs_space = pytest.mark.skipif(not DEFAULT_SPACE.exists(), reason="GarmentCode's design space file is not on this machine")


def test_grading_to_the_same_body_returns_the_pattern_unchanged(skirt_spec):
    assert specification_to_dict(grade_pattern(skirt_spec, MEAN, MEAN)) == specification_to_dict(skirt_spec)


def test_the_maps_of_a_body_to_itself_are_the_identity():
    grading = BodyGrading(MEAN, dict(MEAN))
    points = np.random.default_rng(0).uniform([-60, -20, -30], [60, 190, 30], size=(50, 3))  # (50, 3) cm
    for lower in (False, True):
        assert np.allclose(grading.torso(points, lower=lower, shift=7.0), points, atol=1e-9)
    axis = np.array([0.6, -0.8, 0.0])
    assert np.allclose(grading.arm(points, np.array([20.0, 140.0, 0.0]), axis), points, atol=1e-9)


def test_landmarks_rise_from_the_floor_for_every_body():
    for body in [MEAN] + BODIES:
        assert np.all(np.diff(landmark_heights(body)) > 0)


@pytest.mark.parametrize("body", BODIES, ids=[f"body{i}" for i in range(len(BODIES))])
def test_a_graded_skirt_fits_the_waist_the_engine_makes_for_that_body(body):
    design = _design(wb="StraightWB")  # a waistband at the waist, no ease: its top is the body's waist
    graded = grade_pattern(parse_specification(build_pattern(design, MEAN)), MEAN, body)
    made = parse_specification(build_pattern(design, body))
    assert labelled_length(graded, "lower_interface") == pytest.approx(labelled_length(made, "lower_interface"), rel=0.01)
    assert not validate_specification(graded)


def test_grading_keeps_the_structure_and_moves_the_geometry(skirt_spec):
    body = max(BODIES, key=lambda b: b["hips"])
    graded = grade_pattern(skirt_spec, MEAN, body)
    assert graded.pattern.stitches == skirt_spec.pattern.stitches
    for name, panel in skirt_spec.pattern.panels.items():
        other = graded.pattern.panels[name]
        assert [e.endpoints for e in other.edges] == [e.endpoints for e in panel.edges]
        assert [e.curvature.type if e.curvature else None for e in other.edges] == \
               [e.curvature.type if e.curvature else None for e in panel.edges]
        assert other.rotation == panel.rotation and other.vertices != panel.vertices


@needs_space
def test_graded_patterns_come_closer_to_the_engines_and_stay_valid():
    space, rng = load_yaml(DEFAULT_SPACE), np.random.default_rng(3)
    graded_scores, ungraded_scores, made = ReconstructionScores(), ReconstructionScores(), 0
    bodies = iter(BODIES * 5)
    while made < 12:
        design = sample_design(space, rng)
        try:
            source = parse_specification(build_pattern(design, MEAN))
            body = next(bodies)
            reference = parse_specification(build_pattern(design, body))
        except (UnsupportedDesign, ImpossibleDesign):
            continue
        if len(reference.pattern.panels) != len(source.pattern.panels):
            continue
        made += 1
        graded = grade_pattern(source, MEAN, body)
        assert not validate_specification(graded)
        graded_scores.add(reference, graded, True)
        ungraded_scores.add(reference, source, True)
    assert graded_scores.summary()["panel_l2_cm"] < 0.85 * ungraded_scores.summary()["panel_l2_cm"]
    assert graded_scores.summary()["translation_l2_cm"] < ungraded_scores.summary()["translation_l2_cm"]


@needs_space
def test_sleeves_follow_the_arm_length():
    design = load_yaml(DEFAULT_SPACE.parent / "t-shirt.yaml")  # GarmentCode's t-shirt: short sleeves
    long_armed = dict(MEAN, arm_length=MEAN["arm_length"] * 1.1)
    graded = grade_pattern(parse_specification(build_pattern(design, MEAN)), MEAN, long_armed)
    source = parse_specification(build_pattern(design, MEAN))
    for name in ("left_sleeve_f", "right_sleeve_b"):
        before = np.ptp(np.asarray(source.pattern.panels[name].vertices)[:, 0])
        after = np.ptp(np.asarray(graded.pattern.panels[name].vertices)[:, 0])
        assert after == pytest.approx(1.1 * before, rel=0.02)
