"""Necklines drawn in the shape a prompt asks for (`service.conditions.necklines`)."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import GARMENTCODEDATA, needs_shared_data

from model_export.data import find_samples
from service.conditions.attributes import NECKLINES, GarmentAttributes, design_attributes, panel_neckline
from service.conditions.necklines import NECKLINE_PANELS, shape_necklines
from service.pattern.placement import euler_to_matrix, panel_to_world
from service.pattern.spec import parse_specification
from service.pattern.validation import validate_specification


def torso_document(collar: bool = False) -> dict:
    """A front bodice half as GarmentCode lays it out (its panel x is the body's x, the midline at x = 0), with a
    V neckline from the shoulder (-8, 50) to the centre front (0, 40); a side panel sewn to its side seam (edge 4),
    and optionally a collar sewn to the neckline."""
    panels = {
        "right_ftorso": {
            "translation": [0.0, 100.0, 15.0], "rotation": [0.0, 0.0, 0.0],
            "vertices": [[0.0, 0.0], [0.0, 40.0], [-8.0, 50.0], [-18.0, 47.0], [-21.0, 30.0], [-20.0, 0.0]],
            "edges": [{"endpoints": [0, 1]}, {"endpoints": [1, 2], "label": "right_collar"}, {"endpoints": [2, 3]},
                      {"endpoints": [3, 4]}, {"endpoints": [4, 5]}, {"endpoints": [5, 0]}],
        },
        "right_btorso": {
            "translation": [0.0, 100.0, -15.0], "rotation": [0.0, 180.0, 0.0],
            "vertices": [[0.0, 0.0], [20.0, 0.0], [21.0, 30.0], [18.0, 47.0], [8.0, 50.0], [0.0, 48.0]],
            "edges": [{"endpoints": [0, 1]}, {"endpoints": [1, 2]}, {"endpoints": [2, 3]}, {"endpoints": [3, 4]},
                      {"endpoints": [4, 5], "label": "right_collar"}, {"endpoints": [5, 0]}],
        },
    }
    stitches = [[{"panel": "right_ftorso", "edge": 4}, {"panel": "right_btorso", "edge": 1}]]
    if collar:
        panels["right_collar_front"] = {
            "translation": [0.0, 145.0, 16.0], "rotation": [0.0, 0.0, 0.0],
            "vertices": [[0.0, 0.0], [12.8, 0.0], [12.8, 4.0], [0.0, 4.0]],
            "edges": [{"endpoints": [0, 1]}, {"endpoints": [1, 2]}, {"endpoints": [2, 3]}, {"endpoints": [3, 0]}],
        }
        stitches.append([{"panel": "right_ftorso", "edge": 1}, {"panel": "right_collar_front", "edge": 0}])
    return {"pattern": {"panels": panels, "stitches": stitches, "panel_order": list(panels)},
            "properties": {"curvature_coords": "relative", "units_in_meter": 100, "normalize_panel_translation": False}}


def world_point(spec, name: str, vertex) -> np.ndarray:
    panel = spec.pattern.panels[name]
    return panel_to_world(np.asarray([vertex], dtype=np.float64), euler_to_matrix(panel.rotation), panel.translation)[0]


@pytest.mark.parametrize("style", NECKLINES)
def test_each_neckline_is_drawn_as_asked_between_the_same_ends(style):
    spec = parse_specification(torso_document())
    assert panel_neckline(spec, "right_ftorso", "right_collar") == "V"
    shaped, changes = shape_necklines(spec, GarmentAttributes(neckline=style, back_neckline=style))
    assert panel_neckline(shaped, "right_ftorso", "right_collar") == style
    assert panel_neckline(shaped, "right_btorso", "right_collar") == style
    assert validate_specification(shaped) == []
    assert changes == ([] if style == "V" else [f"right_ftorso: V -> {style}"]) + ([] if style == "V" else [f"right_btorso: V -> {style}"])
    front = shaped.pattern.panels["right_ftorso"]
    ks = [k for k, e in enumerate(front.edges) if e.label == "right_collar"]
    ends = [front.vertices[front.edges[ks[0]].endpoints[0]], front.vertices[front.edges[ks[-1]].endpoints[1]]]
    assert ends == [[0.0, 40.0], [-8.0, 50.0]] or ends == [(0.0, 40.0), (-8.0, 50.0)]  # the generator's ends stay
    # The side seam is still sewn to the back's side seam, whatever edges were added before it.
    (a, b), = [s[:2] for s in shaped.pattern.stitches]
    side = front.edges[a.edge]
    assert [tuple(front.vertices[v]) for v in side.endpoints] == [(-21.0, 30.0), (-20.0, 0.0)] and b.edge == 1
    # Shaped once more into the first shape: the V it was, vertex for vertex.
    back_again, _ = shape_necklines(shaped, GarmentAttributes(neckline="V", back_neckline="V"))
    assert back_again.pattern.panels["right_ftorso"].vertices == spec.pattern.panels["right_ftorso"].vertices
    assert back_again.pattern.stitches == spec.pattern.stitches


def test_a_round_neckline_is_one_circle_centred_on_the_midline():
    from service.pattern import curves

    shaped, _ = shape_necklines(parse_specification(torso_document()), GarmentAttributes(neckline="round"))
    panel = shaped.pattern.panels["right_ftorso"]
    edge = next(e for e in panel.edges if e.label == "right_collar")
    start, end = (np.asarray(panel.vertices[v], dtype=np.float64) for v in edge.endpoints)
    center = curves.circle_center(start, end, *edge.curvature.params)
    assert world_point(shaped, "right_ftorso", center)[0] == pytest.approx(0.0, abs=1e-9)
    # It opens the neck wider than the V between the same points: its middle lies inside the panel's side.
    middle = curves.sample_edge(start, end, "circle", edge.curvature.params, n=3)[1]
    assert middle[0] < (start[0] + end[0]) / 2 and middle[1] < (start[1] + end[1]) / 2


def test_what_is_stated_otherwise_or_sewn_to_a_collar_stays_as_drawn():
    spec = parse_specification(torso_document())
    same, changes = shape_necklines(spec, GarmentAttributes(neckline="V", collar="none"))
    assert changes == [] and same == spec
    unstated, changes = shape_necklines(spec, GarmentAttributes(sleeve_length="long"))
    assert changes == [] and unstated == spec
    collared = parse_specification(torso_document(collar=True))
    kept, changes = shape_necklines(collared, GarmentAttributes(neckline="round", back_neckline="round"))
    assert changes == ["right_btorso: V -> round"]  # the front's neckline is sewn to the collar: its length must stay
    assert kept.pattern.panels["right_ftorso"] == collared.pattern.panels["right_ftorso"]


@needs_shared_data
def test_real_necklines_take_every_shape_and_stay_valid():
    """On real tops: each asked shape is drawn where the neckline is free, and the pattern stays valid; a pattern asked
    for its own design's necklines is returned as it is."""
    drawn = left = 0
    tops = [s for s in find_samples(GARMENTCODEDATA)[:400:4] if "right_ftorso" in s.load_pattern().pattern.panels]
    assert len(tops) > 30
    for sample in tops:
        spec = sample.load_pattern()
        own = design_attributes(sample.load_design())
        assert shape_necklines(spec, own)[1] == [], sample.sample_id
        sewn = {(side.panel, side.edge) for stitch in spec.pattern.stitches for side in stitch[:2]}
        free = [(name, label) for places in NECKLINE_PANELS.values() for name, label in places
                if panel_neckline(spec, name, label) is not None  # a strapless top has none
                and not any(e.label == label and (name, k) in sewn for k, e in enumerate(spec.pattern.panels[name].edges))]
        for style in NECKLINES:
            shaped, _ = shape_necklines(spec, GarmentAttributes(neckline=style, left_neckline=style, back_neckline=style,
                                                                asymmetric=False))
            assert validate_specification(shaped) == [], (sample.sample_id, style)
            for name, label in free:  # those sewn to a collar or hood keep theirs
                got = panel_neckline(shaped, name, label)
                drawn += got == style
                left += got != style
    assert drawn > 30 * left  # the rest: a new shape that would cross the panel's other edges
