import io
import xml.etree.ElementTree as ET

import pytest
from PIL import Image

from service.pattern.render import BODY_FRAME_CM, pattern_drawing, render_png, render_svg


@pytest.mark.parametrize("view", ["flat", "front", "back"])
def test_every_view_renders_as_svg_and_png(skirt_spec, view):
    root = ET.fromstring(render_svg(skirt_spec, view))
    assert root.tag.endswith("svg") and len(root.findall("{http://www.w3.org/2000/svg}path")) >= 2
    image = Image.open(io.BytesIO(render_png(skirt_spec, view, width_px=300)))
    assert image.width == 300 and image.getextrema() != ((255, 255), (255, 255), (255, 255))


def test_flat_view_names_panels_and_marks_both_sides_of_each_stitch(skirt_spec):
    drawing = pattern_drawing(skirt_spec, "flat")
    assert {text for text, _ in drawing.labels} == {"skirt_front", "skirt_back"}
    assert sorted(n for n, _ in drawing.stitch_marks) == [0, 0, 1, 1]


def test_placed_views_share_the_body_frame_and_the_back_mirrors_the_front(skirt_spec):
    front, back = pattern_drawing(skirt_spec, "front"), pattern_drawing(skirt_spec, "back")
    assert front.frame == back.frame == BODY_FRAME_CM
    fx = {n: o[:, 0].mean() for n, o in front.outlines}
    bx = {n: o[:, 0].mean() for n, o in back.outlines}
    assert all(abs(fx[n] + bx[n]) < 1e-9 for n in fx)


def test_unknown_view_is_an_error(skirt_spec):
    with pytest.raises(ValueError, match="view"):
        render_svg(skirt_spec, "side")
