import numpy as np
import pytest

from service.pattern import representation as rep
from service.pattern.compare import compare_patterns
from service.pattern.placement import euler_to_matrix, panel_to_world
from service.pattern.spec import parse_specification
from service.pattern.standardization import compute_statistics, destandardize, standardize


def test_every_shared_sample_round_trips_exactly(shared_specs):
    worst = 0.0
    for path, spec in shared_specs:
        diff = compare_patterns(spec, rep.decode_pattern(rep.encode_pattern(spec)))
        assert diff.exact, (path, diff)
        worst = max(worst, diff.vertex_error_cm, diff.world_error_cm)
    assert worst < 1e-3


def test_hand_made_pattern_round_trips_exactly(skirt_spec):
    diff = compare_patterns(skirt_spec, rep.decode_pattern(rep.encode_pattern(skirt_spec)))
    assert diff.exact, diff


def test_tensor_shape_and_padding(skirt_spec):
    tensor = rep.encode_pattern(skirt_spec)
    assert tensor.edge_features.shape == (39 * 37, 29)
    features = tensor.panel_edges()
    binary = features[..., rep.BINARY_COLUMNS]
    assert set(np.unique(binary)) <= {-1.0, 1.0}
    assert int((features[..., rep.EDGE_MASK] > 0).sum()) == 8
    padding = features[features[..., rep.EDGE_MASK] < 0]
    assert not padding[:, rep.CONTINUOUS_COLUMNS].any()


def test_stitch_tag_is_the_mean_of_both_edges_3d_endpoints_on_both_sides(skirt_spec):
    features = rep.encode_pattern(skirt_spec).panel_edges()
    front, back = skirt_spec.pattern.panels["skirt_front"], skirt_spec.pattern.panels["skirt_back"]

    def ends(panel, k):
        v = np.asarray(panel.vertices)[list(panel.edges[k].endpoints)]
        return panel_to_world(v, euler_to_matrix(panel.rotation), panel.translation)

    expected = np.concatenate([ends(front, 1), ends(back, 3)]).mean(axis=0)
    slot_front, slot_back = 24, 25
    np.testing.assert_allclose(features[slot_front, 1, rep.STITCH_TAG], expected)
    np.testing.assert_allclose(features[slot_back, 3, rep.STITCH_TAG], expected)
    assert features[slot_front, 0, rep.STITCH_MASK] == -1 and not features[slot_front, 0, rep.STITCH_TAG].any()
    assert features[slot_front, 3, rep.STITCH_REVERSE] == 1 and features[slot_front, 1, rep.STITCH_REVERSE] == -1


def test_edge_types_and_attachments_are_coded(skirt_spec):
    features = rep.encode_pattern(skirt_spec).panel_edges()
    front, back = features[24], features[25]
    assert tuple(front[0, rep.EDGE_TYPE]) == (-1, -1)  # straight
    assert tuple(front[2, rep.EDGE_TYPE]) == (-1, 1)  # quadratic
    assert tuple(back[0, rep.EDGE_TYPE]) == (1, -1)  # cubic
    assert tuple(back[2, rep.EDGE_TYPE]) == (1, 1)  # circle
    assert tuple(front[0, rep.ATTACHMENT]) == (-1, -1, 1)  # lower_interface


def test_rebased_panels_keep_every_vertex_at_its_3d_point(skirt_spec):
    tensor = rep.encode_pattern(skirt_spec)
    bare = rep.decode_pattern(tensor.edge_features)  # without the origins: first vertex at (0, 0)
    for name, panel in skirt_spec.pattern.panels.items():
        decoded = bare.pattern.panels[name]
        assert decoded.vertices[0] == (0.0, 0.0)
        a = panel_to_world(np.asarray(panel.vertices), euler_to_matrix(panel.rotation), panel.translation)
        b = panel_to_world(np.asarray(decoded.vertices), euler_to_matrix(decoded.rotation), decoded.translation)
        np.testing.assert_allclose(a, b, atol=1e-9)


@pytest.mark.parametrize("family_names", [
    ["pant_f_l", "pant_b_l", "pant_f_r", "pant_b_r"],
    ["skirt_front", "skirt_back", "skirt_front_0", "skirt_back_0"],
    ["skirt_front", "skirt_back", "ins_skirt_front_0", "ins_skirt_back_0"],
    ["skirt_panel_0", "skirt_panel_1", "skirt_panel_2", "skirt_panel_3"],
])
def test_bottom_names_come_back_from_geometry(shared_specs, family_names):
    for _, spec in shared_specs:
        if set(family_names) <= set(spec.pattern.panels):
            decoded = rep.decode_pattern(rep.encode_pattern(spec).edge_features)
            assert set(decoded.pattern.panels) == set(spec.pattern.panels)
            return
    pytest.fail(f"no shared sample has {family_names}")


def test_unknown_edge_label_is_an_error(skirt_document):
    skirt_document["pattern"]["panels"]["skirt_front"]["edges"][1]["label"] = "pocket_edge"
    with pytest.raises(rep.RepresentationError, match="pocket_edge"):
        rep.encode_pattern(parse_specification(skirt_document))


def test_unknown_panel_name_is_an_error(skirt_document):
    panels = skirt_document["pattern"]["panels"]
    panels["pocket"] = panels.pop("skirt_back")
    skirt_document["pattern"]["stitches"] = []
    with pytest.raises(rep.RepresentationError, match="pocket"):
        rep.encode_pattern(parse_specification(skirt_document))


def test_too_many_edges_is_an_error_unless_the_padding_grows(skirt_spec):
    with pytest.raises(rep.RepresentationError, match="more than"):
        rep.encode_pattern(skirt_spec, max_edges=3)
    assert rep.encode_pattern(skirt_spec, max_edges=None).max_edges == rep.MAX_EDGES


def test_standardization_round_trips_on_active_entries(shared_specs):
    tensors = [rep.encode_pattern(spec).edge_features for _, spec in shared_specs[:200]]
    stats = compute_statistics(tensors)
    for features in tensors[:20]:
        np.testing.assert_allclose(destandardize(standardize(features, stats), stats), features, atol=1e-9)
    standardized = np.concatenate([standardize(f, stats) for f in tensors])
    real = standardized[standardized[:, rep.EDGE_MASK] > 0]
    assert abs(real[:, 0].mean()) < 1e-6 and real[:, 0].std() == pytest.approx(1.0, abs=1e-6)


def test_approximate_stitch_tags_still_pair_closest_first():
    tags = np.array([[0.0, 0, 0], [0.4, 0, 0], [10.0, 0, 0], [10.3, 0, 0], [0.5, 0.2, 0], [20.0, 0, 0]])
    pairs = rep.pair_stitched_edges(tags)
    assert (2, 3) in pairs and len(pairs) == 3 and len({i for p in pairs for i in p}) == 6


def test_stitch_pairing_weighs_where_the_edges_are_against_imprecise_tags():
    """Two stitches whose decoded tags lie closer across the stitches than within them: the tags alone pair the
    wrong edges; the edges' 3D midpoints (a true pair's tag is their mean) pair the right ones."""
    tags = np.array([[0.0, 9.0, 0.0], [0.0, -1.0, 0.0], [0.0, 11.0, 0.0], [0.0, 21.0, 0.0]])
    midpoints = np.array([[-30.0, 0.0, 0.0], [30.0, 0.0, 0.0], [-30.0, 20.0, 0.0], [30.0, 20.0, 0.0]])
    assert rep.pair_stitched_edges(tags) == [(0, 2), (1, 3)]
    assert rep.pair_stitched_edges(tags, midpoints, geometry_weight=0.25) == [(0, 1), (2, 3)]
    assert rep.pair_stitched_edges(tags, midpoints, geometry_weight=0.25, max_cost=12.0) == []  # each costs 12.5
