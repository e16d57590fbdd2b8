import math

import numpy as np
import pytest
import yaml
from pydantic import ValidationError

from service.conditions.body import (
    DERIVED,
    JOINT_MODEL,
    MEASUREMENT_ORDER,
    MEASUREMENTS,
    BodyMeasurementsIn,
    complete_measurements,
    consistency_problems,
    denormalize_body,
    derived_values,
    normalize_body,
    sample_bodies,
)
from conftest import GARMENTCODE, GARMENTCODEDATA

BODIES = GARMENTCODE / "bodies"
BODY_NAMES = ["mean_all", "mean_female", "mean_male", "f_smpl_average_A40", "m_smpl_average_A40"]
needs_bodies = pytest.mark.skipif(
    not BODIES.is_dir(), reason="GarmentCode's bodies (../shared/data/garmentcode/bodies) are not on this machine"
)
LENGTHS = ["arm_length", "waist_line", "waist_over_bust_line", "head_l", "hips_line", "vert_bust_line", "shoulder_w"]


def load_body(name: str) -> dict[str, float]:
    return yaml.safe_load((BODIES / f"{name}.yaml").read_text())["body"]


def model_errors(**values) -> list[dict]:
    with pytest.raises(ValidationError) as err:
        BodyMeasurementsIn(**values)
    return err.value.errors()


# --- schema -------------------------------------------------------------------------------------------------


@needs_bodies
def test_schema_covers_exactly_the_measurements_of_mean_all_and_defaults_to_its_values():
    mean_all = load_body("mean_all")
    assert set(MEASUREMENTS) == set(mean_all)
    assert {name: m.default for name, m in MEASUREMENTS.items()} == mean_all


def test_measurement_order_is_fixed_because_trained_models_depend_on_it():
    assert MEASUREMENT_ORDER == (
        "waist", "bust", "underbust", "hips", "leg_circ", "wrist", "waist_back_width", "back_width", "hip_back_width",
        "neck_w", "waist_line", "waist_over_bust_line", "bust_line", "arm_length", "height", "head_l", "shoulder_w",
        "armscye_depth", "bust_points", "hips_line", "bum_points", "crotch_hip_diff", "vert_bust_line",
        "hip_inclination", "shoulder_incl", "arm_pose_angle",
    )


def test_every_range_holds_its_default_and_units_are_cm_or_degrees():
    for name, m in MEASUREMENTS.items():
        assert m.low < m.default < m.high, name
        assert m.unit in ("cm", "deg"), name


@needs_bodies
@pytest.mark.parametrize("name", BODY_NAMES)
def test_every_body_garmentcode_ships_is_accepted(name):
    values = load_body(name)
    assert BodyMeasurementsIn(**values).model_dump(exclude_none=True) == values


@pytest.mark.parametrize("name, value", [("height", 139.9), ("height", 211.0), ("hip_inclination", -1.0), ("waist", 1000.0)])
def test_out_of_range_value_is_rejected_naming_the_field_and_its_range(name, value):
    (error,) = model_errors(**{name: value})
    m = MEASUREMENTS[name]
    assert error["loc"] == (name,)
    assert error["msg"].startswith(f"{name} must be within {m.low}-{m.high} {m.unit}")


def test_bounds_themselves_are_accepted():
    assert BodyMeasurementsIn(height=140, waist=160.0).height == 140.0


@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf])
def test_non_finite_value_is_rejected(value):
    (error,) = model_errors(height=value)
    assert error["loc"] == ("height",) and error["type"] == "finite_number"


@pytest.mark.parametrize("value", ["172", True])
def test_a_string_or_boolean_is_not_a_measurement(value):
    (error,) = model_errors(height=value)
    assert error["loc"] == ("height",)


def test_unknown_name_is_rejected_at_its_location_with_the_closest_known_one():
    (error,) = model_errors(hip=100.0, height=170.0)
    assert error["loc"] == ("hip",)
    assert error["msg"] == "'hip' is not a GarmentCode body measurement (did you mean 'hips'?)"


def test_derived_name_is_rejected_as_derived():
    (error,) = model_errors(_waist_level=100.0)
    assert error["loc"] == ("_waist_level",) and "derived by GarmentCode" in error["msg"]


def test_values_given_together_must_agree():
    (error,) = model_errors(bust=70.0, back_width=60.0)  # the bodice front would be 10 cm of a 70 cm bust
    assert "back_width / bust" in error["msg"]
    assert BodyMeasurementsIn(back_width=60.0).back_width == 60.0  # alone it is fine: the bust will be estimated


def test_openapi_schema_carries_bounds_unit_and_meaning():
    schema = BodyMeasurementsIn.model_json_schema()
    assert schema["additionalProperties"] is False and set(schema["properties"]) == set(MEASUREMENTS)
    height = schema["properties"]["height"]
    number = next(s for s in height["anyOf"] if s.get("type") == "number")
    assert (number["minimum"], number["maximum"]) == (140, 210)
    assert "Stature" in height["description"] and "in cm" in height["description"]


# --- derived values -----------------------------------------------------------------------------------------


@pytest.mark.skipif(not GARMENTCODEDATA.is_dir(), reason="the GarmentCodeData samples are not on this machine")
def test_derived_values_are_those_garmentcode_stored_with_its_bodies():
    path = next(GARMENTCODEDATA.glob("*/*_body_measurements.yaml"))
    stored = yaml.safe_load(path.read_text())["body"]
    ours = derived_values({k: v for k, v in stored.items() if k in MEASUREMENTS})
    for name, value in stored.items():
        if name.startswith("_"):
            assert ours[name] == pytest.approx(value, abs=1e-9), name


def test_garment_program_fractions():
    values = derived_values(
        {"bust": 100.0, "back_width": 48.0, "waist": 80.0, "waist_back_width": 36.0, "hips": 100.0, "hip_back_width": 54.0}
    )
    assert values["front_frac"] == pytest.approx(0.26)
    assert values["waist_back_frac"] == pytest.approx(0.45)
    assert values["hips_back_frac"] == pytest.approx(0.54)


def test_bust_line_falls_back_to_bust_line_without_vert_bust_line():
    assert derived_values({"bust_line": 23.0})["_bust_line"] == 23.0
    assert derived_values({"bust_line": 23.0, "vert_bust_line": 24.0})["_bust_line"] == pytest.approx(2 / 3 * 24 + 1 / 3 * 23)


def test_derived_values_need_all_their_inputs():
    assert set(derived_values({"height": 170.0, "head_l": 25.0})) == set()
    assert set(derived_values(complete_measurements({}))) == set(DERIVED)


# --- joint model and completion -----------------------------------------------------------------------------


def test_joint_model_is_positive_definite_and_centred_on_the_mean_body():
    assert np.linalg.eigvalsh(JOINT_MODEL.covariance).min() > 0
    np.testing.assert_array_equal(JOINT_MODEL.mean, [MEASUREMENTS[k].default for k in MEASUREMENT_ORDER])


@needs_bodies
def test_sex_factor_is_garmentcodes_male_minus_female_mean():
    female, male = load_body("mean_female"), load_body("mean_male")
    sex = JOINT_MODEL.loadings[:, JOINT_MODEL.factors.index("sex")]
    np.testing.assert_allclose(2 * sex, [male[k] - female[k] for k in MEASUREMENT_ORDER], atol=1e-3)


def test_nothing_given_is_the_mean_body():
    assert complete_measurements({}) == {k: MEASUREMENTS[k].default for k in MEASUREMENT_ORDER}


def test_a_tall_person_gets_longer_lengths_than_a_short_one():
    def lengths(given):
        completed = complete_measurements(given)
        return {**completed, **derived_values(completed)}

    tall, short, mean = lengths({"height": 195.0}), lengths({"height": 155.0}), lengths({})
    for name in LENGTHS + ["_leg_length"]:
        assert short[name] < mean[name] < tall[name], name  # conditional on the height, not the mean body


@needs_bodies
def test_given_height_bust_waist_hips_come_back_unchanged():
    given = {k: load_body("mean_female")[k] for k in ("height", "bust", "waist", "hips")}
    completed = complete_measurements(given)
    assert set(completed) == set(MEASUREMENTS)
    assert {k: completed[k] for k in given} == given


@needs_bodies
@pytest.mark.parametrize("name", ["mean_female", "mean_male"])
def test_estimate_from_height_bust_waist_hips_is_closer_than_the_mean_body(name):
    truth = load_body(name)
    given = {k: truth[k] for k in ("height", "bust", "waist", "hips")}
    estimate, mean = complete_measurements(given), complete_measurements({})
    rest = [k for k in MEASUREMENT_ORDER if k not in given and MEASUREMENTS[k].unit == "cm"]
    error = np.mean([abs(estimate[k] - truth[k]) for k in rest])
    assert error < 0.5 * np.mean([abs(mean[k] - truth[k]) for k in rest])


@pytest.mark.parametrize("name", MEASUREMENT_ORDER)
def test_one_extreme_value_gives_a_body_within_ranges_and_consistent(name):
    for value in (MEASUREMENTS[name].low, MEASUREMENTS[name].high):
        completed = complete_measurements({name: value})
        assert all(MEASUREMENTS[k].low <= v <= MEASUREMENTS[k].high for k, v in completed.items())
        assert consistency_problems(completed) == []


def test_completing_any_subset_of_a_plausible_body_gives_a_consistent_body():
    rng = np.random.default_rng(0)
    for full in sample_bodies(300, seed=3):
        names = rng.choice(MEASUREMENT_ORDER, size=rng.integers(0, 27), replace=False)
        assert consistency_problems(complete_measurements({k: full[k] for k in names})) == []


@pytest.mark.parametrize("given, message", [({"hip": 1.0}, "did you mean 'hips'"), ({"height": 400.0}, "height must be within"),
                                            ({"height": math.nan}, "height must be within")])
def test_completion_rejects_what_the_request_model_rejects(given, message):
    with pytest.raises(ValueError, match=message):
        complete_measurements(given)


# --- sampling -----------------------------------------------------------------------------------------------


def test_sampled_bodies_are_reproducible_for_a_seed():
    assert sample_bodies(50, seed=7) == sample_bodies(50, seed=7)
    assert sample_bodies(50, seed=7) != sample_bodies(50, seed=8)
    assert sample_bodies(3000, seed=7)[:50] == sample_bodies(50, seed=7)  # asking for more does not change the first


def test_zero_bodies_is_an_empty_list():
    assert sample_bodies(0, seed=0) == []


def test_sampled_bodies_are_within_ranges_and_consistent():
    for b in sample_bodies(2000, seed=1):
        assert all(MEASUREMENTS[k].low <= v <= MEASUREMENTS[k].high for k, v in b.items())
        assert consistency_problems(b) == []


def test_sampled_bodies_vary_like_adults():
    x = np.array([[b[k] for k in MEASUREMENT_ORDER] for b in sample_bodies(5000, seed=2)])  # (5000, 26)
    column = {k: x[:, i] for i, k in enumerate(MEASUREMENT_ORDER)}
    low, high = np.percentile(column["height"], [1, 99])
    assert 147 < low < 155 and 190 < high < 198
    waist_to_hips = np.percentile(column["waist"] / column["hips"], [5, 95])
    assert waist_to_hips[0] < 0.72 and waist_to_hips[1] > 0.9


def test_sampled_correlations_are_the_models():
    x = np.array([[b[k] for k in MEASUREMENT_ORDER] for b in sample_bodies(20000, seed=0)])  # (20000, 26)
    assert np.abs(np.corrcoef(x.T) - JOINT_MODEL.correlation).max() < 0.05


# --- normalisation ------------------------------------------------------------------------------------------


def test_normalized_mean_body_is_zero_in_float32():
    z = normalize_body(complete_measurements({}))
    assert z.dtype == np.float32 and z.shape == (len(MEASUREMENT_ORDER),)
    np.testing.assert_array_equal(z, 0.0)


def test_normalize_and_denormalize_are_inverse_within_1e_6_standard_deviations():
    # float32 z-scores carry ~1e-7 relative precision, so the round trip is exact to 1e-6 in z units
    for b in sample_bodies(100, seed=4):
        back = denormalize_body(normalize_body(b))
        error = np.abs([back[k] - b[k] for k in MEASUREMENT_ORDER]) / JOINT_MODEL.std  # (26,) in z units
        assert error.max() < 1e-6
    z = np.random.default_rng(5).standard_normal(len(MEASUREMENT_ORDER)).astype(np.float32)
    np.testing.assert_allclose(normalize_body(denormalize_body(z)), z, atol=1e-6)


def test_normalize_needs_all_measurements_and_ignores_garmentcodes_derived_values():
    full = complete_measurements({"height": 180.0})
    with pytest.raises(ValueError, match="missing measurements"):
        normalize_body({"height": 180.0})
    np.testing.assert_array_equal(normalize_body({**full, **derived_values(full)}), normalize_body(full))

