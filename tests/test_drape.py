"""The geometric drape: panels follow the body, fans hang as cones with one hem height, seams meet."""

from __future__ import annotations

import numpy as np
import pytest

from service.conditions.body import complete_measurements
from service.conditions.drape import BodyProxy, drape_pattern
from service.pattern.spec import parse_specification

from conftest import needs_shared_data, shared_specification_files


def half_circle_skirt(waist_radius: float = 13.4, length: float = 50.0) -> dict:
    """A full circle skirt as GarmentCode lays it out: two half annuli, front and back (the back mirrored, not
    turned), side seams stitched, the waist arc split at its middle."""
    r, big = waist_radius, waist_radius + length

    def panel(z: float, mirror: float) -> dict:
        vertices = [[-r, 0.0], [-big, 0.0], [big, 0.0], [r, 0.0], [0.0, -r]]
        edges = [{"endpoints": [0, 1]}, {"endpoints": [1, 2], "curvature": {"type": "circle", "params": [big, 0, 1]}},
                 {"endpoints": [2, 3]}, {"endpoints": [3, 4], "curvature": {"type": "circle", "params": [r, 0, 0]}},
                 {"endpoints": [4, 0], "curvature": {"type": "circle", "params": [r, 0, 0]}}]
        if mirror < 0:  # mirrored: x flipped, so the winding (and the face) turns around
            vertices = [[-x, y] for x, y in vertices]
            for e in edges:
                if "curvature" in e:
                    e["curvature"]["params"][2] = 1 - e["curvature"]["params"][2]
        return {"translation": [0.0, 95.0, z], "rotation": [0.0, 0.0, 0.0], "vertices": vertices, "edges": edges}

    return {"pattern": {
        "panels": {"skirt_front": panel(17.5, 1.0), "skirt_back": panel(-12.5, -1.0)},
        "stitches": [[{"panel": "skirt_front", "edge": 0}, {"panel": "skirt_back", "edge": 0}],
                     [{"panel": "skirt_front", "edge": 2}, {"panel": "skirt_back", "edge": 2}]],
        "panel_order": ["skirt_front", "skirt_back"],
    }, "properties": {"units_in_meter": 100, "curvature_coords": "relative", "normalize_panel_translation": False,
                      "normalized_edge_loops": True}}


def test_a_circle_skirt_hangs_as_a_flared_cone_with_one_hem_height():
    spec = parse_specification(half_circle_skirt())
    draped = {p.name: p.outline for p in drape_pattern(spec)}
    front, back = draped["skirt_front"], draped["skirt_back"]
    assert np.isfinite(front).all() and front.shape[1] == 3
    # Laid flat, the fan's hem runs from 95 cm at the sides down to 32 cm; worn, it hangs at one height.
    hem = front[front[:, 1] < front[:, 1].min() + 20]
    radius = np.hypot(hem[:, 0], hem[:, 2] - 0.0)
    assert front[:, 1].max() - front[:, 1].min() < 55  # not the flat fan's 63 cm, and shorter than its 50 cm fabric
    assert np.ptp(radius) < 0.5 * radius.mean()
    # Flared: the hem is well outside the waist, but far inside the flat fan's 63 cm.
    waist = front[front[:, 1] > front[:, 1].max() - 1.0]
    assert 1.6 * np.hypot(waist[:, 0], waist[:, 2]).mean() < radius.mean() < 50.0
    # Front in front of the body, back behind it.
    assert front[:, 2].mean() > 5.0 and back[:, 2].mean() < -5.0


def test_the_side_seams_of_front_and_back_meet():
    spec = parse_specification(half_circle_skirt())
    draped = {p.name: p.outline for p in drape_pattern(spec)}
    # The side edges are the straight edges 0 and 2; their points are the first few of each outline.
    for a, b in ((draped["skirt_front"], draped["skirt_back"]),):
        left_front = a[np.argmin(a[:, 0])]
        right_back = b[np.argmax(np.abs(b[:, 0]) * (b[:, 0] < 0))]
        assert np.hypot(*(left_front[[0, 2]] - right_back[[0, 2]])) < 8.0


def test_a_fitted_panel_stays_outside_the_body_and_follows_it(skirt_spec):
    proxy = BodyProxy()
    for panel in drape_pattern(skirt_spec, proxy=proxy):
        s = proxy.torso.origin[1] - panel.outline[:, 1]
        radius = np.hypot(panel.outline[:, 0], panel.outline[:, 2] - np.interp(s, proxy.torso.depths, proxy.torso.centre_offsets))
        smallest = np.minimum(np.interp(s, proxy.torso.depths, proxy.torso.half_widths),
                              np.interp(s, proxy.torso.depths, proxy.torso.half_depths))
        assert (radius > 0.95 * smallest).all()


def test_a_broader_body_makes_the_same_skirt_wider_at_the_hips():
    spec = parse_specification(half_circle_skirt(length=20.0))
    slim = complete_measurements({"hips": 90.0, "waist": 70.0})
    broad = complete_measurements({"hips": 130.0, "waist": 110.0})
    width = {}
    for name, body in (("slim", slim), ("broad", broad)):
        front = next(p.outline for p in drape_pattern(spec, body) if p.name == "skirt_front")
        width[name] = np.ptp(front[:, 0])
    assert width["broad"] > width["slim"]


@needs_shared_data
def test_real_garments_drape_to_finite_outlines_near_the_body():
    from service.pattern.spec import load_specification

    from service.pattern.geometry import outline

    proxy = BodyProxy()
    for path in shared_specification_files()[:120]:
        spec = load_specification(path)
        flat_y = [p.translation[1] + outline(p)[:, 1] for p in spec.pattern.panels.values()]  # unrotated heights, roughly
        low, high = min(0.0, min(y.min() for y in flat_y)), max(proxy.measurements["height"], max(y.max() for y in flat_y))
        for panel in drape_pattern(spec, proxy=proxy):
            assert np.isfinite(panel.outline).all(), (path.name, panel.name)
            assert np.abs(panel.outline[:, 0]).max() < 120 and np.abs(panel.outline[:, 2]).max() < 120, (path.name, panel.name)
            # Never below the floor or the flat layout (GarmentCode lays a few long tiers through the floor).
            assert low - 10 < panel.outline[:, 1].min() and panel.outline[:, 1].max() < high + 10, (path.name, panel.name)
            for line in panel.folds:
                assert np.isfinite(line).all()


@needs_shared_data
def test_sleeves_follow_the_arm_pose():
    from service.pattern.spec import load_specification

    proxy = BodyProxy()
    checked = 0
    for path in shared_specification_files()[:200]:
        spec = load_specification(path)
        for panel in drape_pattern(spec, proxy=proxy):
            if "sleeve" not in panel.name:
                continue
            sign = 1.0 if panel.outline[:, 0].mean() > 0 else -1.0
            arm = proxy.arms[sign]
            rel = panel.outline - arm.origin
            along = rel @ arm.axis
            across = np.linalg.norm(rel - along[:, None] * arm.axis, axis=1)
            far = along > 10.0  # away from the shoulder the sleeve is a tube around the arm
            if far.sum() >= 3:
                assert np.median(across[far]) < 25.0, (path.name, panel.name)
                checked += 1
    if checked == 0:
        pytest.skip("no sleeved garment among the first 200 samples")


def hood_halves(depth: float = 24.0, height: float = 50.0) -> dict:
    """Two hood halves as GarmentCode places them: flat rectangles turned to face sideways beside the head, their
    front edges (the face opening) forward, their back edges (the centre back seam) behind, stitched at the back."""
    def panel(sign: float) -> dict:
        return {"translation": [sign * 10.8, 150.5, -10.8], "rotation": [0.0, sign * 90.0, 0.0],
                "vertices": [[0.0, 0.0], [depth, 0.0], [depth, height], [0.0, height]],
                "edges": [{"endpoints": [k, (k + 1) % 4]} for k in range(4)]}

    return {"pattern": {
        "panels": {"left_hood": panel(1.0), "right_hood": panel(-1.0)},
        "stitches": [[{"panel": "left_hood", "edge": 3}, {"panel": "right_hood", "edge": 3}]],
        "panel_order": ["left_hood", "right_hood"],
    }, "properties": {"units_in_meter": 100, "curvature_coords": "relative", "normalize_panel_translation": False,
                      "normalized_edge_loops": True}}


def test_a_hood_is_worn_up_as_a_dome_round_the_head_that_frames_the_face():
    proxy = BodyProxy()
    body = proxy.measurements
    draped = {p.name: p for p in drape_pattern(parse_specification(hood_halves()), proxy=proxy)}
    assert set(draped) == {"left_hood", "right_hood"}
    for name, sign in (("left_hood", 1.0), ("right_hood", -1.0)):
        hood = draped[name]
        x, y = hood.outline[:, 0] * sign, hood.outline[:, 1]
        assert np.all(x >= -1e-6), name  # each half stays on its own side of the head
        assert y.min() == pytest.approx(proxy.heights["neck"] - 2.0) and y.max() == pytest.approx(body["height"] + 3.0)
        front, back = hood.surface  # split at the silhouette: the drawing's outlines
        width = 2.0 * float(np.abs(front[:, 0]).max())
        assert 20.0 < width < 32.0, width  # about as wide as a head with room in it, not a narrow peak
        assert float(np.abs(back[:, 0]).min()) < 1e-6  # the back part reaches the centre back seam
        # The face opening: the front part's inner edge is widest half-way up and closes at the neckline.
        inner = front[: len(front) // 2]
        assert abs(inner[0, 0]) < 1e-6 and 0.4 * width / 2 < np.abs(inner[:, 0]).max() < 0.9 * width / 2
    # Front view: the front parts lie in front of the back parts, so they are drawn over them.
    assert draped["left_hood"].surface[0][:, 2].mean() > draped["left_hood"].surface[1][:, 2].mean()
