"""Body measurements: GarmentCode's 26 values, the values it derives from them, and a joint model of adult bodies.

- `MEASUREMENTS`, `BodyMeasurementsIn`: what each value is (cm or degrees), the range an adult body takes,
  and the request model built from that table.
- `derived_values`: what GarmentCode computes from the measurements (BodyParameters.eval_dependencies and
  the front/back fractions of its garment programs).
- `RATIO_LIMITS`, `consistency_problems`: measurements that must agree with each other.
- `JOINT_MODEL`, `complete_measurements`, `sample_bodies`: a multivariate Gaussian over the 26 values (a
  small linear factor model); missing values are its conditional mean given the known ones.
- `MEASUREMENT_ORDER`, `normalize_body`, `denormalize_body`: the diffusion model's body condition.

Runtime needs numpy and pydantic only. docs/body.md has the tables, the model, its sources and figures.
"""

from __future__ import annotations

import difflib
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from functools import cached_property
from typing import Annotated, Any, NamedTuple

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, ValidationError, WrapValidator, create_model, model_validator
from pydantic_core import InitErrorDetails, PydanticCustomError

# ---------------------------------------------------------------------------------------------------------
# Schema
# ---------------------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class Measurement:
    """One GarmentCode body measurement: unit, meaning, the range an adult body takes and its default."""

    unit: str  # "cm" or "deg"
    meaning: str  # after GarmentCode's "Body Measurements" definitions (docs/body_measurements_garmentcode.pdf)
    low: float
    high: float
    reason: str  # why the range is [low, high]
    default: float  # GarmentCode's mean_all.yaml


# Ranges are wide on purpose: they hold every adult body (far beyond the 1st-99th percentiles of ANSUR II /
# CAESAR) and every body GarmentCode ships, yet a value in inches, mm or m usually falls outside them.
# The order is that of GarmentCode's definition table and is MEASUREMENT_ORDER: do not reorder.
MEASUREMENTS: dict[str, Measurement] = {
    # Circumferences, measured parallel to the floor
    "waist": Measurement("cm", "Waist circumference, about midway between the ribs and the hip bones", 50, 160,
                         "very slim to severely obese adult waists", 84.3338),
    "bust": Measurement("cm", "Bust (chest) circumference through the bust points", 65, 160,
                        "adult chests from very slim to obese", 99.8407),
    "underbust": Measurement("cm", "Circumference right below the bust", 55, 150,
                             "adult rib cages; a little under the bust range", 86.2455),
    "hips": Measurement("cm", "Hip circumference through the bum points", 70, 170,
                        "adult hips from very slim to obese", 103.478),
    "leg_circ": Measurement("cm", "Circumference of the thickest part of one thigh", 35, 95,
                            "adult thighs from very slim to obese", 60.2039),
    "wrist": Measurement("cm", "Wrist circumference, thinnest part of the arm at the root of the hand", 12, 26,
                         "adult wrists; up to 26 keeps GarmentCode's m_smpl_average_A40 (25)", 16.5945),
    # Back sections, from the balance line on one side to the balance line on the other, on the back
    "waist_back_width": Measurement("cm", "Back part of the waist circumference, balance line to balance line", 22, 80,
                                    "about half of the waist range", 39.1358),
    "back_width": Measurement("cm", "Back part of the bust circumference, balance line to balance line", 28, 80,
                              "about half of the bust range", 47.6761),
    "hip_back_width": Measurement("cm", "Back part of the hip circumference, balance line to balance line", 35, 90,
                                  "about half of the hip range", 54.8237),
    # Distances
    "neck_w": Measurement("cm", "Width of the neck base, measured on the back from balance line to balance line", 12, 30,
                          "adult neck bases, slim women to heavy men", 18.9328),
    "waist_line": Measurement("cm", "Nape of the neck to the waist on the back, along the body surface", 25, 55,
                              "adult back waist lengths", 36.8913),
    "waist_over_bust_line": Measurement("cm", "Neck base to the waist line in front, over the bust point, as a tape measure", 28, 60,
                                        "adult front waist lengths, flat to full busts", 40.5603),
    "bust_line": Measurement("cm", "Shoulder level to the bust points along the front (part of waist_over_bust_line)", 15, 40,
                             "adult shoulder-to-bust-point lengths", 25.6947),
    "arm_length": Measurement("cm", "Shoulder to wrist", 40, 85,
                              "adult arms are 45-65; up to 85 keeps the f/m_smpl_average_A40 bodies (80, a longer convention)", 53.9697),
    "height": Measurement("cm", "Stature, feet to the top of the head", 140, 210,
                          "adult statures, beyond the 0.1st female to 99.9th male percentile", 171.99),
    "head_l": Measurement("cm", "Nape of the neck to the top of the head, straight line", 18, 35,
                          "adult head-and-neck heights", 26.3262),
    "shoulder_w": Measurement("cm", "Outer end of the left collarbone to the outer end of the right one", 25, 55,
                              "adult shoulder breadths, narrow women to broad men", 36.4568),
    "armscye_depth": Measurement("cm", "Shoulder to the bottom of the underarm pit, on the back", 8, 24,
                                 "adult armhole depths; GarmentCode's SMPL bodies use 15-17.5", 12.8679),
    "bust_points": Measurement("cm", "Distance between the two bust points", 10, 30,
                               "adult bust-point spans, men to full-busted women", 16.9463),
    "hips_line": Measurement("cm", "Vertical distance from the waist level to the hip level", 10, 40,
                             "adult waist-to-hip depths", 23.4837),
    "bum_points": Measurement("cm", "Distance between the two peak points of the buttocks", 10, 30,
                              "adult buttock-peak spans", 18.2342),
    "crotch_hip_diff": Measurement("cm", "Vertical distance from the hip level down to the crotch", 3, 20,
                                   "adult hip-to-crotch depths", 8.81363),
    "vert_bust_line": Measurement("cm", "Vertical distance from the nape of the neck down to the bust level", 12, 35,
                                  "adult nape-to-bust heights", 21.1388),
    # Angles
    "hip_inclination": Measurement("deg", "Waist-to-hip angle of the body side; 0 is a vertical side", 0, 30,
                                   "straight (0) to strongly flared sides", 9.86489),
    "shoulder_incl": Measurement("deg", "Slope of the line from the neck base to the end of the collarbone", 5, 40,
                                 "square to steeply sloping shoulders; the SMPL bodies use 10", 21.6777),
    "arm_pose_angle": Measurement("deg", "Arm pose at the shoulder joint of the body mesh, used to place sleeves", 30, 60,
                                  "A-poses; GarmentCode's body meshes are posed at 40-46", 45.483),
}
MEASUREMENT_ORDER: tuple[str, ...] = tuple(MEASUREMENTS)
_INDEX = {name: i for i, name in enumerate(MEASUREMENT_ORDER)}
_LOW = np.array([m.low for m in MEASUREMENTS.values()])  # (26,)
_HIGH = np.array([m.high for m in MEASUREMENTS.values()])  # (26,)


# ---------------------------------------------------------------------------------------------------------
# Derived values
# ---------------------------------------------------------------------------------------------------------


class Derived(NamedTuple):
    """A value GarmentCode computes from the measurements, and where it does so."""

    unit: str
    meaning: str
    inputs: tuple[str, ...]  # measurements or earlier derived values; computed only when all are present
    compute: Callable[[Mapping[str, Any]], Any]
    source: str


# In evaluation order: later entries may use earlier ones. The "_" names are BodyParameters.eval_dependencies'
# own (assets/bodies/body_params.py); the fractions are computed inside GarmentCode's garment programs.
DERIVED: dict[str, Derived] = {
    "_waist_level": Derived("cm", "Height of the waist above the floor", ("height", "head_l", "waist_line"),
                            lambda m: m["height"] - m["head_l"] - m["waist_line"], "body_params.py"),
    "_leg_length": Derived("cm", "Height of the hip level above the floor; skirt and pants lengths are fractions of it",
                           ("_waist_level", "hips_line"), lambda m: m["_waist_level"] - m["hips_line"], "body_params.py"),
    "_base_sleeve_balance": Derived("cm", "Shoulder width where sleeves attach (2 cm in from the collarbone ends)",
                                    ("shoulder_w",), lambda m: m["shoulder_w"] - 2.0, "body_params.py"),
    # GarmentCode falls back to bust_line for bodies measured without vert_bust_line (the SMPL A40 ones)
    "_bust_line": Derived("cm", "Bust depth used for necklines and darts: 2/3 vert_bust_line + 1/3 bust_line",
                          ("bust_line",),
                          lambda m: (2.0 / 3.0 * m["vert_bust_line"] + 1.0 / 3.0 * m["bust_line"]
                                     if "vert_bust_line" in m else m["bust_line"]),
                          "body_params.py"),
    "_hip_inclination": Derived("deg", "Half the hip inclination, the slope given to skirt and pants sides",
                                ("hip_inclination",), lambda m: m["hip_inclination"] / 2.0, "body_params.py"),
    "_shoulder_incl": Derived("deg", "Shoulder inclination used by bodices and sleeves (unchanged)",
                              ("shoulder_incl",), lambda m: m["shoulder_incl"], "body_params.py"),
    "_armscye_depth": Derived("cm", "Armhole depth with 2.5 cm ease", ("armscye_depth",),
                              lambda m: m["armscye_depth"] + 2.5, "body_params.py"),
    "front_frac": Derived("1", "Share of the bust in each front half: (bust - back_width) / 2 / bust",
                          ("bust", "back_width"), lambda m: (m["bust"] - m["back_width"]) / 2.0 / m["bust"], "bodice.py"),
    "waist_back_frac": Derived("1", "Share of the waist on the back: waist_back_width / waist",
                               ("waist", "waist_back_width"), lambda m: m["waist_back_width"] / m["waist"], "bands.py"),
    "hips_back_frac": Derived("1", "Share of the hips on the back: hip_back_width / hips",
                              ("hips", "hip_back_width"), lambda m: m["hip_back_width"] / m["hips"], "bands.py"),
}


def derived_values(measurements: Mapping[str, Any]) -> dict[str, Any]:
    """The `DERIVED` values whose inputs are present (all of them for a complete body).

    Plain arithmetic, so a mapping of equal-length numpy arrays gives arrays.
    """
    known = dict(measurements)
    out = {}
    for name, d in DERIVED.items():
        if all(i in known for i in d.inputs):
            out[name] = known[name] = d.compute(known)
    return out


# ---------------------------------------------------------------------------------------------------------
# Consistency between measurements
# ---------------------------------------------------------------------------------------------------------


class RatioLimit(NamedTuple):
    """A plausible adult range of numerator / denominator, and why it matters."""

    numerator: str
    denominator: str
    low: float
    high: float
    reason: str


# Wide enough for real adults measured with GarmentCode's definitions (and for every body GarmentCode ships);
# outside them a pattern is broken or the values do not describe one body.
RATIO_LIMITS: tuple[RatioLimit, ...] = (
    RatioLimit("back_width", "bust", 0.38, 0.62, "the bodice front is bust - back_width; the back arc is about half"),
    RatioLimit("waist_back_width", "waist", 0.36, 0.62, "the waistband front is waist - waist_back_width"),
    RatioLimit("hip_back_width", "hips", 0.40, 0.66, "the skirt front is hips - hip_back_width"),
    RatioLimit("underbust", "bust", 0.70, 1.05, "the rib cage is at most about as wide as the bust"),
    RatioLimit("waist", "hips", 0.55, 1.20, "waist-to-hip ratios of adults, hourglass to apple"),
    RatioLimit("waist", "bust", 0.55, 1.20, "waist-to-bust ratios of adults"),
    RatioLimit("leg_circ", "hips", 0.45, 0.75, "a thigh is roughly 0.6 of the hips"),
    RatioLimit("vert_bust_line", "waist_line", 0.40, 0.85, "the bust level lies between the nape and the waist"),
    RatioLimit("bust_line", "waist_over_bust_line", 0.45, 0.85, "the bust points lie on the way from the shoulder to the waist"),
    RatioLimit("bust_points", "shoulder_w", 0.30, 0.70, "the bust points lie within the shoulders"),
    RatioLimit("_leg_length", "height", 0.40, 0.58, "the hip level is about half the stature up"),
)


def _ratio_ok(values: Mapping[str, Any], limit: RatioLimit):
    ratio = values[limit.numerator] / values[limit.denominator]
    return (ratio >= limit.low) & (ratio <= limit.high)  # bool or (n,) bool for arrays


def consistency_problems(measurements: Mapping[str, float]) -> list[str]:
    """What breaks `RATIO_LIMITS`, checking only the limits whose values are all present; [] when consistent."""
    values = {**measurements, **derived_values(measurements)}
    problems = []
    for limit in RATIO_LIMITS:
        if limit.numerator in values and limit.denominator in values and not _ratio_ok(values, limit):
            ratio = values[limit.numerator] / values[limit.denominator]
            problems.append(f"{limit.numerator} / {limit.denominator} = {ratio:.3f} is outside the plausible "
                            f"{limit.low}-{limit.high} ({limit.reason})")
    return problems


# ---------------------------------------------------------------------------------------------------------
# Request model (generated from MEASUREMENTS; its field descriptions are our OpenAPI document's)
# ---------------------------------------------------------------------------------------------------------


_RANGE_MESSAGE = "{name} must be within {low}-{high} {unit} ({reason}); got {value}"


def _range_context(name: str, value: Any) -> dict[str, Any]:
    m = MEASUREMENTS[name]
    return {"name": name, "low": m.low, "high": m.high, "unit": m.unit, "reason": m.reason, "value": value}


def _range_error(name: str) -> WrapValidator:
    """Turns pydantic's one-sided ge/le error into one that names the whole range and its reason."""

    def check(value: Any, handler):
        try:
            return handler(value)
        except ValidationError as err:
            if not {e["type"] for e in err.errors()} & {"greater_than_equal", "less_than_equal"}:
                raise
            raise PydanticCustomError("out_of_range", _RANGE_MESSAGE, _range_context(name, value)) from None

    return WrapValidator(check)


def _unknown_name_message(name: str) -> str:
    if name in DERIVED:
        return f"'{name}' is derived by GarmentCode from the measurements, leave it out"
    close = difflib.get_close_matches(name, MEASUREMENT_ORDER, n=1)
    hint = f"did you mean '{close[0]}'?" if close else "known ones are " + ", ".join(MEASUREMENT_ORDER)
    return f"'{name}' is not a GarmentCode body measurement ({hint})"


class _BodyMeasurementsBase(BaseModel):
    model_config = ConfigDict(extra="forbid")

    @model_validator(mode="before")
    @classmethod
    def _known_names(cls, data: Any) -> Any:
        # extra="forbid" alone says only "Extra inputs are not permitted"; say what was meant, at the name's location
        unknown = [k for k in data if k not in MEASUREMENTS] if isinstance(data, Mapping) else []
        if unknown:
            raise ValidationError.from_exception_data(cls.__name__, [
                InitErrorDetails(type=PydanticCustomError("unknown_measurement", "{message}", {"message": _unknown_name_message(k)}),
                                 loc=(k,), input=data[k])
                for k in unknown
            ])
        return data

    @model_validator(mode="after")
    def _consistent(self):
        problems = consistency_problems(self.model_dump(exclude_none=True))
        if problems:
            raise PydanticCustomError("inconsistent_measurements", "{message}", {"message": "; ".join(problems)})
        return self


def _request_field(name: str, m: Measurement):
    number = Annotated[float, Field(ge=m.low, le=m.high, allow_inf_nan=False, strict=True)]
    unit = "degrees" if m.unit == "deg" else m.unit
    description = f"{m.meaning}, in {unit}. Range {m.low}-{m.high} ({m.reason}); mean body {m.default}."
    return Annotated[number | None, _range_error(name), Field(description=description)], None


BodyMeasurementsIn = create_model(
    "BodyMeasurementsIn",
    __base__=_BodyMeasurementsBase,
    __doc__="Body measurements in cm and degrees, under GarmentCode's names. Any subset may be given: the others are "
            "estimated from the given ones. Values given together must describe one body (e.g. back_width is about "
            "half of bust, waist / hips is within 0.55-1.2).",
    **{name: _request_field(name, m) for name, m in MEASUREMENTS.items()},
)


# ---------------------------------------------------------------------------------------------------------
# Joint model: a multivariate Gaussian built as a linear factor model
# ---------------------------------------------------------------------------------------------------------


class _Variation(NamedTuple):
    """How one measurement varies among adults of one sex (sd, unit of the measurement) and with which factor."""

    sd: float
    stature: float  # correlation with the within-sex stature factor
    girth: float  # correlation with the within-sex girth (size, adiposity) factor
    shape: float  # correlation with the within-sex bust-vs-hips factor: + top-heavy, - pear-shaped
    male_minus_female: float  # GarmentCode's mean_male.yaml - mean_female.yaml


# Standard deviations are within-sex adult values after ANSUR II and CAESAR summary statistics for the closest
# traditional measurement; correlations are chosen to give the within-sex correlations those surveys report
# (docs/body.md). Both are approximations. stature**2 + girth**2 + shape**2 < 1 leaves room for own noise.
_VARIATION: dict[str, _Variation] = {
    "waist": _Variation(9.0, 0.15, 0.90, 0.00, 8.659),
    "bust": _Variation(7.0, 0.20, 0.88, 0.35, 5.379),
    "underbust": _Variation(6.5, 0.20, 0.88, 0.30, 12.279),
    "hips": _Variation(7.5, 0.30, 0.85, -0.35, -1.241),
    "leg_circ": _Variation(5.0, 0.20, 0.80, -0.35, -0.671),
    "wrist": _Variation(0.9, 0.35, 0.55, 0.10, 1.601),
    "waist_back_width": _Variation(4.3, 0.15, 0.85, 0.00, 2.932),
    "back_width": _Variation(3.6, 0.25, 0.80, 0.35, 4.552),
    "hip_back_width": _Variation(4.2, 0.30, 0.80, -0.35, -1.764),
    "neck_w": _Variation(1.2, 0.20, 0.65, 0.10, 2.564),
    "waist_line": _Variation(2.2, 0.70, 0.20, 0.00, 2.594),
    "waist_over_bust_line": _Variation(2.4, 0.60, 0.40, 0.25, 1.624),
    "bust_line": _Variation(1.8, 0.45, 0.45, 0.20, 0.356),
    "arm_length": _Variation(2.6, 0.85, 0.05, 0.00, 5.212),
    "height": _Variation(6.8, 0.99, 0.00, 0.00, 12.679),
    "head_l": _Variation(1.4, 0.45, 0.10, 0.00, 1.732),
    "shoulder_w": _Variation(1.9, 0.45, 0.35, 0.30, 3.815),
    "armscye_depth": _Variation(1.3, 0.40, 0.40, 0.10, 0.481),
    "bust_points": _Variation(1.5, 0.10, 0.60, 0.20, 1.608),
    "hips_line": _Variation(2.0, 0.45, 0.10, -0.10, 1.864),
    "bum_points": _Variation(1.5, 0.15, 0.60, -0.20, 0.065),
    "crotch_hip_diff": _Variation(1.5, 0.30, 0.30, -0.10, 2.057),
    "vert_bust_line": _Variation(1.6, 0.60, 0.25, 0.10, 0.811),
    "hip_inclination": _Variation(3.0, 0.00, 0.20, -0.55, -5.933),
    "shoulder_incl": _Variation(3.5, 0.00, 0.20, 0.00, 1.601),
    # a property of the posed mesh, not of the person: GarmentCode's means differ by 0.01 deg
    "arm_pose_angle": _Variation(0.3, 0.00, 0.00, 0.00, -0.010),
}


@dataclass(frozen=True)
class JointModel:
    """x = mean + loadings @ f + noise_sd * e with f ~ N(0, I_k), e ~ N(0, I_26): a Gaussian, PD by construction."""

    mean: np.ndarray  # (26,) cm / degrees, in MEASUREMENT_ORDER
    loadings: np.ndarray  # (26, k) cm / degrees per factor standard deviation
    noise_sd: np.ndarray  # (26,) > 0
    factors: tuple[str, ...]  # (k,) names of the loadings' columns

    @cached_property
    def covariance(self) -> np.ndarray:
        return self.loadings @ self.loadings.T + np.diag(self.noise_sd**2)  # (26, 26)

    @cached_property
    def std(self) -> np.ndarray:
        return np.sqrt(np.diag(self.covariance))  # (26,)

    @cached_property
    def correlation(self) -> np.ndarray:
        return self.covariance / np.outer(self.std, self.std)  # (26, 26)

    def conditional_mean(self, given: Mapping[int, float]) -> np.ndarray:
        """(26,) E[x | x_i = v for i, v in given]; the given entries come back as given."""
        g = np.array(sorted(given), dtype=int)  # (G,)
        x = self.mean.copy()  # (26,)
        if g.size == 0:
            return x
        rest = np.setdiff1d(np.arange(x.size), g)  # (26 - G,)
        values = np.array([given[i] for i in g], dtype=np.float64)  # (G,)
        cov = self.covariance
        x[rest] += cov[np.ix_(rest, g)] @ np.linalg.solve(cov[np.ix_(g, g)], values - self.mean[g])
        x[g] = values
        return x

    def draw(self, rng: np.random.Generator, n: int) -> np.ndarray:
        """(n, 26) independent draws."""
        f = rng.standard_normal((n, self.loadings.shape[1]))  # (n, k)
        e = rng.standard_normal((n, self.mean.size))  # (n, 26)
        return self.mean + f @ self.loadings.T + e * self.noise_sd


def _build_joint_model() -> JointModel:
    v = [_VARIATION[name] for name in MEASUREMENT_ORDER]
    sd = np.array([x.sd for x in v])  # (26,)
    r = np.array([[x.stature, x.girth, x.shape] for x in v])  # (26, 3)
    # Sex enters as one more factor: a 50/50 mixture of two means d apart has the covariance of loadings d/2
    sex = np.array([x.male_minus_female for x in v]) / 2.0  # (26,)
    loadings = np.column_stack([sex, sd[:, None] * r])  # (26, 4)
    noise_sd = sd * np.sqrt(1.0 - (r**2).sum(axis=1))  # (26,)
    mean = np.array([MEASUREMENTS[name].default for name in MEASUREMENT_ORDER])
    return JointModel(mean, loadings, noise_sd, ("sex", "stature", "girth", "bust_vs_hips"))


JOINT_MODEL = _build_joint_model()


# ---------------------------------------------------------------------------------------------------------
# Completion and sampling
# ---------------------------------------------------------------------------------------------------------


def _checked(given: Mapping[str, float]) -> dict[str, float]:
    """The measurements of `given` as floats; ValueError for unknown names, non-finite or out-of-range values."""
    unknown = [k for k in given if k not in MEASUREMENTS]
    if unknown:
        raise ValueError("; ".join(_unknown_name_message(k) for k in unknown))
    out = {}
    for name, value in given.items():
        value = float(value)
        if not MEASUREMENTS[name].low <= value <= MEASUREMENTS[name].high:  # also catches NaN
            raise ValueError(_RANGE_MESSAGE.format(**_range_context(name, value)))
        out[name] = value
    return out


def complete_measurements(given: Mapping[str, float]) -> dict[str, float]:
    """All 26 measurements: `given` unchanged, the others the joint model's conditional mean given them.

    Estimates are then kept within `RATIO_LIMITS` (moving the estimated side of a ratio) and within their
    ranges. Given values are only range-checked: when they disagree with each other (`consistency_problems`,
    which `BodyMeasurementsIn` rejects) the result does too. `{}` gives the mean body (mean_all.yaml).
    """
    given = _checked(given)
    x = JOINT_MODEL.conditional_mean({_INDEX[k]: v for k, v in given.items()})  # (26,)
    body = dict(zip(MEASUREMENT_ORDER, x.tolist()))
    for limit in RATIO_LIMITS:
        num, den = limit.numerator, limit.denominator
        if num in DERIVED or den in DERIVED:
            continue  # a derived value is not estimated on its own
        if num not in given:
            body[num] = min(max(body[num], limit.low * body[den]), limit.high * body[den])
        elif den not in given:
            body[den] = min(max(body[den], body[num] / limit.high), body[num] / limit.low)
    for name, m in MEASUREMENTS.items():
        if name not in given:  # last, so that an estimate is always within its range
            body[name] = min(max(body[name], m.low), m.high)
    return body


# Squared Mahalanobis distance that 99% of the joint model's bodies are within (chi-square, 26 degrees of
# freedom). Cutting the draws at it drops the 1% least typical combinations of values and keeps the model's
# correlations (the kept distribution is still elliptical); per-measurement cuts would bias them.
SAMPLE_MAX_MAHALANOBIS2 = 45.6417


def _plausible(x: np.ndarray) -> np.ndarray:
    """(n,) bool: the rows of (n, 26) draws within their ranges, every ratio limit and the Mahalanobis cut."""
    ok = np.all((x >= _LOW) & (x <= _HIGH), axis=1)
    d = x - JOINT_MODEL.mean  # (n, 26)
    ok &= np.einsum("ni,ni->n", d, np.linalg.solve(JOINT_MODEL.covariance, d.T).T) <= SAMPLE_MAX_MAHALANOBIS2
    columns = {name: x[:, i] for i, name in enumerate(MEASUREMENT_ORDER)}
    values = {**columns, **derived_values(columns)}
    for limit in RATIO_LIMITS:
        ok &= _ratio_ok(values, limit)
    return ok


_SAMPLE_BATCH = 1024  # fixed, so that the first k bodies of a seed do not depend on how many are asked for


def sample_bodies(n: int, seed: int) -> list[dict[str, float]]:
    """`n` adult bodies drawn from the joint model, implausible draws (`_plausible`, about 2%) rejected.

    The same seed gives the same bodies, and `sample_bodies(k, seed)` is the start of `sample_bodies(n, seed)`.
    """
    if n < 0:
        raise ValueError(f"n must be >= 0, got {n}")
    rng = np.random.default_rng(seed)
    kept = [np.empty((0, len(MEASUREMENT_ORDER)))]
    while sum(len(x) for x in kept) < n:
        x = JOINT_MODEL.draw(rng, _SAMPLE_BATCH)  # (batch, 26)
        kept.append(x[_plausible(x)])
    return [dict(zip(MEASUREMENT_ORDER, row.tolist())) for row in np.concatenate(kept)[:n]]


# ---------------------------------------------------------------------------------------------------------
# Normalisation: the diffusion model's body condition
# ---------------------------------------------------------------------------------------------------------


def normalize_body(measurements: Mapping[str, float]) -> np.ndarray:
    """(26,) float32 z-scores (x - mean) / std of the joint model, in MEASUREMENT_ORDER.

    Needs all 26 values (fill missing ones with `complete_measurements` first); GarmentCode's derived "_"
    values, as its YAML files carry them, are ignored.
    """
    unknown = [k for k in measurements if k not in MEASUREMENTS and k not in DERIVED]
    if unknown:
        raise ValueError("; ".join(_unknown_name_message(k) for k in unknown))
    missing = [k for k in MEASUREMENT_ORDER if k not in measurements]
    if missing:
        raise ValueError(f"missing measurements {missing}; complete them with complete_measurements first")
    x = np.array([measurements[k] for k in MEASUREMENT_ORDER], dtype=np.float64)  # (26,)
    return ((x - JOINT_MODEL.mean) / JOINT_MODEL.std).astype(np.float32)


def denormalize_body(z: np.ndarray) -> dict[str, float]:
    """The inverse of `normalize_body`: (26,) z-scores -> measurements in cm / degrees."""
    z = np.asarray(z, dtype=np.float64)
    if z.shape != (len(MEASUREMENT_ORDER),):
        raise ValueError(f"expected shape ({len(MEASUREMENT_ORDER)},), got {z.shape}")
    return dict(zip(MEASUREMENT_ORDER, (JOINT_MODEL.mean + z * JOINT_MODEL.std).tolist()))
