import math

import numpy as np

import pytest

from conftest import needs_shared_data
from service.pattern.validation import validate_document, validate_specification


def test_every_shared_sample_is_valid(shared_specs):
    invalid = {str(path): validate_specification(spec) for path, spec in shared_specs}
    invalid = {k: v for k, v in invalid.items() if v}
    assert not invalid


def test_hand_made_pattern_is_valid(skirt_spec):
    assert validate_specification(skirt_spec) == []


def _front(document):
    return document["pattern"]["panels"]["skirt_front"]


CORRUPTIONS = {
    "open loop": (lambda d: _front(d)["edges"][1].update(endpoints=[1, 3]), "loop is open"),
    "endpoint out of range": (lambda d: _front(d)["edges"][3].update(endpoints=[3, 9]), "outside the"),
    "non-finite vertex": (lambda d: _front(d)["vertices"][2].__setitem__(0, math.nan), "finite"),
    "infinite translation": (lambda d: _front(d)["translation"].__setitem__(1, math.inf), "finite"),
    "two edges": (lambda d: _front(d).update(edges=_front(d)["edges"][:2]), "at least 3 edges"),
    "stitch names a missing panel": (lambda d: d["pattern"]["stitches"][0][0].update(panel="sleeve"), "no panel named"),
    "stitch names a missing edge": (lambda d: d["pattern"]["stitches"][0][1].update(edge=7), "has no edge 7"),
    "edge stitched twice": (lambda d: d["pattern"]["stitches"][1][0].update(edge=1), "already stitched"),
    "stitch joins an edge to itself": (lambda d: d["pattern"]["stitches"][0][1].update(panel="skirt_front", edge=1), "two different edges"),
    "bow-tie outline": (lambda d: _front(d).update(vertices=[_front(d)["vertices"][i] for i in (0, 2, 1, 3)]), "intersects itself"),
    "zero area": (lambda d: _front(d).update(vertices=[[0, 0], [10, 0], [20, 0], [30, 0]]) or _front(d)["edges"][2].pop("curvature"), "degenerate"),
    "radius below half the chord": (lambda d: d["pattern"]["panels"]["skirt_back"]["edges"][2]["curvature"].update(params=[3.0, 0, 1]), "shorter than half"),
    "negative radius": (lambda d: d["pattern"]["panels"]["skirt_back"]["edges"][2]["curvature"].update(params=[-3.0, 0, 1]), "positive"),
    "zero-length edge": (lambda d: _front(d)["vertices"].__setitem__(1, list(_front(d)["vertices"][0])), "zero-length"),
    "non-finite curvature": (lambda d: _front(d)["edges"][2]["curvature"].update(params=[[math.nan, 0.1]]), "finite"),
    "unknown curvature type": (lambda d: _front(d)["edges"][2]["curvature"].update(type="spline"), "curvature"),
    "panel order names no panel": (lambda d: d["pattern"]["panel_order"].append("hood"), "names no panel"),
}


@pytest.mark.parametrize("name", sorted(CORRUPTIONS))
def test_corrupted_pattern_is_caught_with_where_and_what(skirt_document, name):
    corrupt, expected = CORRUPTIONS[name]
    corrupt(skirt_document)
    _, problems = validate_document(skirt_document)
    assert problems, name
    assert any(expected in p.what or expected in p.where for p in problems), problems
    assert all(p.where for p in problems)


@needs_shared_data
def test_corrupted_real_samples_are_caught(shared_specs):
    for path, spec in shared_specs[:50]:
        document = spec.model_dump(mode="json", exclude_none=True)
        panel = next(iter(document["pattern"]["panels"].values()))
        panel["edges"][0]["endpoints"] = [panel["edges"][0]["endpoints"][0], len(panel["vertices"]) + 3]
        _, problems = validate_document(document)
        assert problems, path


def test_a_tiny_dart_fold_like_garmentcodes_own_is_tolerated(skirt_document):
    # A V notch cut into the top edge whose tip pokes 0.1 cm past the bottom edge: 0.002 cm^2 folded over.
    _front(skirt_document).update(
        vertices=[[0, 0], [20, 0], [20, 20], [14, 20], [10, -0.1], [6, 20], [0, 20]],
        edges=[{"endpoints": [k, (k + 1) % 7]} for k in range(7)],
    )
    skirt_document["pattern"]["stitches"] = []
    assert validate_document(skirt_document)[1] == []
    _front(skirt_document)["vertices"][4] = [10, -3.0]  # 3 cm past: 1.6 cm^2 folded, a real crossing
    assert any("intersects itself" in p.what for p in validate_document(skirt_document)[1])


def _fold_area_by_winding_grid(points, cell=0.05):
    """Reference reading of the fold area: winding numbers at the centres of a fine grid of cells."""
    from service.pattern.geometry import polygon_area

    lo, hi = points.min(axis=0), points.max(axis=0)
    xs, ys = np.arange(lo[0] + cell / 2, hi[0], cell), np.arange(lo[1] + cell / 2, hi[1], cell)
    q = np.stack(np.meshgrid(xs, ys), axis=-1).reshape(-1, 2)
    a, b = points, np.roll(points, -1, axis=0)
    qx, qy = q[:, :1], q[:, 1:]
    side = (b[:, 0] - a[:, 0]) * (qy - a[:, 1]) - (qx - a[:, 0]) * (b[:, 1] - a[:, 1])
    w = (((a[:, 1] <= qy) & (b[:, 1] > qy)) & (side > 0)).sum(1) - (((a[:, 1] > qy) & (b[:, 1] <= qy)) & (side < 0)).sum(1)
    orientation = 1 if polygon_area(points) > 0 else -1
    return np.count_nonzero((w != 0) & (w != orientation)) * cell * cell


@pytest.mark.parametrize("tip", [(10.0, -3.0), (10.0, -0.5), (4.0, -6.0)])
def test_the_scanline_fold_area_agrees_with_a_winding_number_grid(tip):
    from service.pattern.validation import fold_area

    # A square whose top edge has a V notch; the notch tip pierces the bottom edge by a variable amount.
    outline = np.array([[0, 0], [20, 0], [20, 20], [14, 20], list(tip), [6, 20], [0, 20]], dtype=float)
    assert abs(fold_area(outline) - _fold_area_by_winding_grid(outline)) < 0.05 + 0.02 * _fold_area_by_winding_grid(outline)


def _fold_area_by_dense_scanlines(points, max_cells=250_000):
    """Reference: the same scanlines, every (scanline, segment) pair in one dense table."""
    from service.pattern.geometry import polygon_area

    lo, hi = points.min(axis=0), points.max(axis=0)
    cell = max(0.05, float(np.sqrt(np.prod(hi - lo) / max_cells)))
    ys = np.arange(lo[1] + cell / 2, hi[1], cell)[:, None]
    a, b = points, np.roll(points, -1, axis=0)
    direction = ((a[:, 1] <= ys) & (b[:, 1] > ys)).astype(int) - ((a[:, 1] > ys) & (b[:, 1] <= ys)).astype(int)
    dy = np.where(b[:, 1] != a[:, 1], b[:, 1] - a[:, 1], 1.0)
    x = np.where(direction != 0, a[:, 0] + (ys - a[:, 1]) * (b[:, 0] - a[:, 0]) / dy, np.inf)
    order = np.argsort(x, axis=1)
    x_sorted = np.take_along_axis(x, order, axis=1)
    winding = -np.cumsum(np.take_along_axis(direction, order, axis=1), axis=1)[:, :-1]
    with np.errstate(invalid="ignore"):
        span = x_sorted[:, 1:] - x_sorted[:, :-1]
    orientation = 1 if polygon_area(points) > 0 else -1
    return float(span[(winding != 0) & (winding != orientation) & np.isfinite(span)].sum() * cell)


def test_the_fold_area_forms_only_crossing_pairs_and_equals_the_dense_table():
    from service.pattern.validation import fold_area

    rng = np.random.default_rng(3)
    for k in range(200):
        m = int(rng.integers(4, 300))
        angle = np.sort(rng.random(m)) * 2 * np.pi
        radius = 20 + rng.normal(size=m) * rng.choice([0.5, 3.0, 10.0])  # up to deep folds
        points = np.stack([np.cos(angle) * radius, np.sin(angle) * radius * rng.uniform(0.5, 2)], axis=1)
        if k % 4 == 0:
            points = np.round(points)  # horizontal segments
        if k % 4 == 1:  # vertices exactly on scanlines: the ends of the half-open rule
            lo, hi = points.min(axis=0), points.max(axis=0)
            cell = max(0.05, float(np.sqrt(np.prod(hi - lo) / 250_000)))
            ys = np.arange(lo[1] + cell / 2, hi[1], cell)
            inner = (points[:, 1] > lo[1]) & (points[:, 1] < hi[1])
            nearest = np.clip(np.searchsorted(ys, points[:, 1]), 0, len(ys) - 1)
            points[inner, 1] = ys[nearest[inner]]
        assert fold_area(points) == pytest.approx(_fold_area_by_dense_scanlines(points), rel=1e-12, abs=1e-12)
