"""Garment sketches: drawing a placed pattern, augmentations, and the one preprocessing step for any image."""

import io

import numpy as np
import pytest
from PIL import Image, ImageDraw

from service.conditions.sketch import (
    LOOKS, SKETCH_SIZE, SketchError, StrokeStyle, clean_drawings, draped_views, draw_sketch, preprocess_sketch, projected_views,
    random_style, sketch_input,
)


def test_a_sketch_is_ink_on_zero_at_the_model_size(skirt_spec):
    x = sketch_input(skirt_spec, "front")
    assert x.shape == (SKETCH_SIZE, SKETCH_SIZE) and x.dtype == np.float32
    assert 0.0 <= x.min() and x.max() <= 1.0
    assert 0.01 < (x > 0.5).mean() < 0.5  # strokes, not a filled blob or nothing
    assert x[0].max() < 0.5 and x[-1].max() < 0.5  # a margin around the drawing


@pytest.mark.parametrize("project", [projected_views, draped_views])
def test_the_back_view_mirrors_the_front_and_reverses_the_painters_order(skirt_spec, project):
    views = project(skirt_spec)
    assert len(views["front"]) == len(views["back"]) == len(skirt_spec.pattern.panels)
    np.testing.assert_allclose(views["back"][-1].outline[:, 0], -views["front"][0].outline[:, 0])
    np.testing.assert_allclose(views["back"][-1].outline[:, 1], views["front"][0].outline[:, 1])


@pytest.mark.parametrize("look", LOOKS)
def test_every_look_draws_the_garment_where_the_clean_drawing_does(skirt_spec, look):
    clean = preprocess_sketch(draw_sketch(skirt_spec, "front", StrokeStyle(width_px=3)))
    other = preprocess_sketch(draw_sketch(skirt_spec, "front", StrokeStyle(look=look, width_px=3), np.random.default_rng(0)))
    assert 0.01 < (other > 0.5).mean() < 0.5
    # Ink of the other look lies near the clean lines: within 3 px at the model's size.
    from service.conditions.sketch import max_filter

    near = max_filter((clean > 0.3).astype(np.uint8), 7) > 0
    assert ((other > 0.5) & near).sum() / (other > 0.5).sum() > 0.8


def test_random_styles_cover_every_look():
    rng = np.random.default_rng(0)
    assert {random_style(rng).look for _ in range(60)} == set(LOOKS)


def test_an_unknown_look_is_an_error(skirt_spec):
    with pytest.raises(ValueError, match="look must be one of"):
        draw_sketch(skirt_spec, "front", StrokeStyle(look="watercolour"))


def test_drawings_are_deterministic_for_a_seed(skirt_spec):
    a = sketch_input(skirt_spec, "front", random_style(np.random.default_rng(3)), np.random.default_rng(4))
    b = sketch_input(skirt_spec, "front", random_style(np.random.default_rng(3)), np.random.default_rng(4))
    np.testing.assert_array_equal(a, b)


@pytest.mark.parametrize("light_on_dark", [False, True])
def test_polarity_colour_and_size_of_an_upload_do_not_change_what_the_model_sees(skirt_spec, light_on_dark):
    clean = preprocess_sketch(draw_sketch(skirt_spec, "front", StrokeStyle(width_px=3)))
    styled = StrokeStyle(width_px=3, light_on_dark=light_on_dark, tint=(0.1, 0.1, 0.6))
    image = draw_sketch(skirt_spec, "front", styled).resize((700, 700))
    other = preprocess_sketch(image)
    overlap = ((clean > 0.5) & (other > 0.5)).sum() / max(1, (clean > 0.5).sum())
    assert overlap > 0.6


def test_transparent_png_strokes_count_as_ink():
    image = Image.new("RGBA", (300, 200), (0, 0, 0, 0))
    ImageDraw.Draw(image).rectangle([40, 30, 260, 170], outline=(0, 0, 0, 255), width=4)
    x = preprocess_sketch(image)
    assert (x > 0.5).mean() > 0.02


def test_a_photo_edge_map_with_noise_is_cropped_to_the_drawing_not_the_noise():
    rng = np.random.default_rng(0)
    paper = np.full((400, 400), 235.0) + rng.normal(0, 20, (400, 400))
    paper[150:152, 100:300] = 10  # a 2 px wide line in the middle
    paper[150:250, 100:102] = 10
    x = preprocess_sketch(Image.fromarray(np.clip(paper, 0, 255).astype(np.uint8), "L"))
    # The drawing (200 x 100 px) fills the width of the square: cropped to it, not to the noisy page.
    cols = np.nonzero((x > 0.5).sum(axis=0) > 0)[0]
    assert cols.max() - cols.min() > 0.8 * SKETCH_SIZE


def test_a_blank_image_is_a_clear_error():
    with pytest.raises(SketchError, match="no visible lines"):
        preprocess_sketch(Image.new("RGB", (64, 64), "white"))


def test_a_jpeg_round_trip_keeps_the_drawing(skirt_spec):
    buffer = io.BytesIO()
    draw_sketch(skirt_spec, "front").save(buffer, "JPEG", quality=60)
    x = preprocess_sketch(Image.open(io.BytesIO(buffer.getvalue())))
    clean = preprocess_sketch(draw_sketch(skirt_spec, "front"))
    assert ((x > 0.5) & (clean > 0.5)).sum() / (clean > 0.5).sum() > 0.7


@pytest.mark.parametrize("size", [1, 3, 4, 7])
def test_the_numpy_dilation_is_the_square_max_filter(size):
    from PIL import ImageFilter

    from service.conditions.sketch import max_filter

    rng = np.random.default_rng(size)
    image = (rng.random((23, 31)) > 0.93).astype(np.uint8) * rng.integers(1, 255, (23, 31)).astype(np.uint8)
    ours = max_filter(image, size)
    if size % 2:  # Pillow's MaxFilter takes odd sizes only
        theirs = np.asarray(Image.fromarray(image, "L").filter(ImageFilter.MaxFilter(size)))
        np.testing.assert_array_equal(ours, theirs)
    assert ours.shape == image.shape and (ours >= image).all()


def test_a_symmetric_flat_is_its_own_mirror_image_and_keeps_the_silhouette_without_seams(skirt_spec):
    from service.pattern.render import BODY_FRAME_CM

    views = draped_views(skirt_spec)["front"]
    from service.conditions.sketch import draw_outlines

    flat = np.asarray(draw_outlines(views, StrokeStyle(look="flat", width_px=3, symmetric=True, seam_share=0.0)), dtype=np.float32)
    ink = (255.0 - flat) > 128  # (H, W)
    # The body's centre line x = 0 sits at a known column of the body frame; mirrored about it, the ink is the same.
    x0, _, x1, y1 = BODY_FRAME_CM
    side = max(x1 - x0, y1 - BODY_FRAME_CM[1])
    centre_px = (0.0 - (x0 + x1) / 2) / side * ink.shape[1] + ink.shape[1] / 2
    cols = np.nonzero(ink.any(axis=0))[0]
    assert abs((cols.min() + cols.max() + 1) / 2 - centre_px) < 2.0
    mirrored = np.zeros_like(ink)
    shift = int(round(2 * centre_px)) - 1
    for c in range(ink.shape[1]):
        if 0 <= shift - c < ink.shape[1]:
            mirrored[:, c] = ink[:, shift - c]
    assert (ink & mirrored).sum() / ink.sum() > 0.9
    # Without seams it is the outline of the garment alone: less ink than the line drawing of every panel.
    line = (255.0 - np.asarray(draw_outlines(views, StrokeStyle(width_px=3)), dtype=np.float32)) > 128
    assert 0.3 * line.sum() < ink.sum() < line.sum()


def test_sleeves_are_drawn_over_the_bodice_in_both_views():
    from service.conditions.sketch import _views

    def square(z: float, x: float = 0.0, y: float = 0.0) -> np.ndarray:  # (4, 3) a panel's outline at depth z
        return np.array([[x - 1.0, y, z], [x + 1.0, y, z], [x + 1.0, y + 2.0, z], [x - 1.0, y + 2.0, z]])

    front_bodice, back_bodice, sleeve = square(8.0, y=10.0), square(-8.0, y=20.0), square(0.0, x=5.0)
    views = _views([(front_bodice, []), (sleeve, []), (back_bodice, [])], on_top=[False, True, False])
    bottoms = {name: [float(p.outline[:, 1].min()) for p in drawn] for name, drawn in views.items()}
    assert bottoms == {"front": [20.0, 10.0, 0.0], "back": [10.0, 20.0, 0.0]}  # far bodice, near bodice, sleeve
    # Without marks, the painter's order is by depth alone: the sleeve lies between the two bodice panels.
    plain = _views([(front_bodice, []), (sleeve, []), (back_bodice, [])])
    assert [float(p.outline[:, 1].min()) for p in plain["front"]] == [20.0, 0.0, 10.0]


def test_clean_drawings_are_the_preprocessed_clean_line_drawings_of_both_views(skirt_spec):
    drawings = clean_drawings(skirt_spec)
    for view in ("front", "back"):
        np.testing.assert_array_equal(drawings[view], sketch_input(skirt_spec, view, StrokeStyle()))
