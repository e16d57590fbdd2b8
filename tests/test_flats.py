"""Test flats (benchmarks/flats.py): fashion flats drawn in several hands, each a usable sketch for the model."""

import dataclasses
import importlib.util
import itertools
import sys
from pathlib import Path

import numpy as np
import pytest
from PIL import Image

from service.conditions.attributes import GarmentAttributes
from service.conditions.sketch import SKETCH_SIZE, preprocess_sketch

BENCHMARKS = Path(__file__).resolve().parents[1] / "benchmarks"


def _load(name: str):
    if name not in sys.modules:
        spec = importlib.util.spec_from_file_location(name, BENCHMARKS / f"{name}.py")
        module = importlib.util.module_from_spec(spec)
        sys.modules[name] = module
        spec.loader.exec_module(module)
    return sys.modules[name]


flats = _load("flats")
CASES = list(itertools.product(flats.FLAT_NAMES, flats.STYLE_NAMES))


@pytest.fixture(scope="module")
def drawings() -> dict[tuple[str, str], Image.Image]:
    """Every flat in every style at seed 0."""
    return {(name, style): flats.draw_flat(name, style, 0) for name, style in CASES}


@pytest.fixture(scope="module")
def inputs(drawings) -> dict[tuple[str, str], np.ndarray]:
    """What the model sees of each drawing."""
    return {case: preprocess_sketch(image) for case, image in drawings.items()}


def test_every_flat_draws_the_same_image_in_every_style_for_a_seed(drawings):
    for name, style in CASES:
        again = flats.draw_flat(name, style, 0)
        assert again.size == drawings[name, style].size and again.mode == drawings[name, style].mode
        np.testing.assert_array_equal(np.asarray(again), np.asarray(drawings[name, style]), err_msg=f"{name} / {style}")


def test_another_seed_draws_another_image(drawings):
    for name, style in CASES:
        other = flats.draw_flat(name, style, 1)
        same = other.size == drawings[name, style].size and np.array_equal(np.asarray(other), np.asarray(drawings[name, style]))
        assert not same, f"{name} / {style}"


@pytest.mark.parametrize("name,style", CASES)
def test_every_drawing_is_a_sketch_the_preprocessing_accepts(inputs, name, style):
    x = inputs[name, style]
    assert x.shape == (SKETCH_SIZE, SKETCH_SIZE) and x.dtype == np.float32
    ink = x > 0.5
    assert 0.02 < ink.mean() < 0.5  # strokes: neither blank nor a filled blob
    rows, cols = np.nonzero(ink.any(axis=1))[0], np.nonzero(ink.any(axis=0))[0]
    # The crop fills the square along the drawing's longer side, with the 6% margin round it.
    assert max(rows.max() - rows.min(), cols.max() - cols.min()) + 1 > 0.8 * SKETCH_SIZE
    assert abs((rows.max() + rows.min()) / 2 - SKETCH_SIZE / 2) < 0.1 * SKETCH_SIZE
    assert abs((cols.max() + cols.min()) / 2 - SKETCH_SIZE / 2) < 0.1 * SKETCH_SIZE


def test_the_styles_draw_each_garment_differently(inputs):
    for name in flats.FLAT_NAMES:
        for a, b in itertools.combinations(flats.STYLE_NAMES, 2):
            difference = np.abs(inputs[name, a] - inputs[name, b]).mean()
            assert difference > 0.02, f"{name}: {a} and {b} look alike to the model ({difference:.3f})"


def _paper(image: Image.Image) -> np.ndarray:
    """The median colour (3,) of the image's border: the paper (or the transparent ground, as white)."""
    if image.mode == "RGBA":
        white = Image.new("RGBA", image.size, (255, 255, 255, 255))
        image = Image.alpha_composite(white, image)
    rgb = np.asarray(image.convert("RGB"), dtype=np.float32)  # (H, W, 3)
    border = np.concatenate([rgb[0], rgb[-1], rgb[:, 0], rgb[:, -1]])
    return np.median(border, axis=0)


def test_the_drawings_span_sizes_aspects_polarities_and_tinted_paper(drawings):
    sizes = {image.size for image in drawings.values()}
    aspects = {round(w / h, 1) for w, h in sizes}
    assert len(sizes) >= 20 and len(aspects) >= 4
    papers = {style: [_paper(drawings[name, style]) for name in flats.FLAT_NAMES] for style in flats.STYLE_NAMES}
    dark = [s for s, p in papers.items() if all(colour.mean() < 64 for colour in p)]
    tinted = [s for s, p in papers.items() if all(colour.mean() > 128 and np.ptp(colour) > 8 for colour in p)]
    assert dark and tinted  # light on dark, and coloured ink on tinted paper
    light = [s for s, p in papers.items() if all(colour.mean() > 200 for colour in p)]
    assert len(light) >= 3


def test_the_expected_schema_is_complete():
    assert set(flats.FLAT_NAMES) == set(flats.GARMENTS) and len(set(flats.FLAT_NAMES)) == len(flats.FLATS)
    for name, expected in flats.FLATS:
        assert set(expected) == set(flats.EXPECTED_SCHEMA), name
        for key, value in expected.items():
            assert value in flats.EXPECTED_SCHEMA[key], f"{name}: {key} = {value!r}"
        if expected["kind"] in ("skirt", "pants"):
            assert expected["bottom"] == expected["kind"], name
        if expected["kind"] == "top":
            assert expected["bottom"] is None, name
    for key, values in flats.EXPECTED_SCHEMA.items():  # every value is checked by some flat
        assert set(values) == {expected[key] for _, expected in flats.FLATS}, key


def test_a_generated_pattern_is_scored_in_the_schemas_terms():
    checked_properties = _load("sketch_recognition").checked_properties
    hoodie = GarmentAttributes(kind="top", top="shirt", bottom="none", sleeve_length="long", left_sleeve_length="long", hood=True)
    assert checked_properties(hoodie) == dict(flats.FLATS)["hoodie"]
    strapless = GarmentAttributes(kind="dress", top="fitted shirt", bottom="circle skirt", sleeve_length="sleeveless",
                                  left_sleeve_length="sleeveless", hood=False, strapless=True)
    assert checked_properties(strapless) == dict(flats.FLATS)["strapless dress"]
    # A dress shows a skirt below the waist, cut in one with the bodice (a long shirt) or sewn to it.
    long_shirt = GarmentAttributes(kind="dress", top="shirt", bottom="none", sleeve_length="short", left_sleeve_length="short", hood=False)
    sewn_skirt = dataclasses.replace(long_shirt, bottom="straight skirt")
    assert checked_properties(long_shirt) == checked_properties(sewn_skirt) == dict(flats.FLATS)["shirt dress"]
    unreadable_bottom = GarmentAttributes(kind=None, top="none", bottom=None)
    assert checked_properties(unreadable_bottom)["bottom"] == "unknown"


def test_an_unknown_flat_or_style_is_a_clear_error():
    with pytest.raises(ValueError, match="no flat named"):
        flats.draw_flat("ball gown", "pen")
    with pytest.raises(ValueError, match="no style named"):
        flats.draw_flat("t-shirt", "crayon")
