import numpy as np

from service.pattern import representation as rep
from service.pattern.postprocess import binarize, decode_and_validate, repair_edge_features


def _noisy(spec, scale, seed=0):
    features = rep.encode_pattern(spec).edge_features.copy()
    real = features[:, rep.EDGE_MASK] > 0
    noise = np.random.default_rng(seed).normal(scale=scale, size=features.shape)
    noise[:, rep.BINARY_COLUMNS] = 0
    features[real] += noise[real]
    features[:, rep.BINARY_COLUMNS] *= 3.0  # logits rather than signs
    return features


def test_repaired_loops_close_exactly_and_panels_have_one_placement(skirt_spec):
    repaired = repair_edge_features(binarize(_noisy(skirt_spec, 0.3))).reshape(rep.NUM_SLOTS, -1, rep.NUM_FEATURES)
    for slot in (24, 25):
        rows = repaired[slot][repaired[slot, :, rep.EDGE_MASK] > 0]
        np.testing.assert_allclose(rows[:, rep.EDGE_VECTOR].sum(axis=0), 0.0, atol=1e-9)
        assert np.ptp(rows[:, rep.ROTATION], axis=0).max() == 0 and np.ptp(rows[:, rep.TRANSLATION], axis=0).max() == 0


def test_a_noisy_decoder_output_decodes_to_a_valid_pattern_with_its_stitches(skirt_spec):
    decoded = decode_and_validate(_noisy(skirt_spec, 0.05))
    assert decoded.valid, decoded.problems
    assert len(decoded.specification.pattern.stitches) == 2


def test_an_arc_too_short_for_its_chord_is_lengthened(skirt_spec):
    features = rep.encode_pattern(skirt_spec).edge_features.copy()
    row = 25 * rep.MAX_EDGES + 2  # skirt_back's arc
    features[row, rep.CIRCLE_RADIUS] = 1.0
    repairs = []
    repaired = repair_edge_features(features, repairs)
    assert repaired[row, rep.CIRCLE_RADIUS] >= np.linalg.norm(repaired[row, rep.EDGE_VECTOR]) / 2
    assert any("arc radii" in r for r in repairs)


def test_a_stitched_edge_without_a_partner_is_freed(skirt_spec):
    features = rep.encode_pattern(skirt_spec).edge_features.copy()
    lone = 24 * rep.MAX_EDGES + 0
    features[lone, rep.STITCH_MASK] = 1.0
    features[lone, rep.STITCH_TAG] = [500.0, 500.0, 500.0]
    decoded = decode_and_validate(features)
    assert decoded.valid and len(decoded.specification.pattern.stitches) == 2
    assert any("without a partner" in r for r in decoded.repairs)


def test_a_panel_of_two_edges_is_dropped_and_nothing_left_is_reported(skirt_spec):
    features = rep.encode_pattern(skirt_spec).edge_features.copy()
    features[:, rep.EDGE_MASK] = -1.0
    features[24 * rep.MAX_EDGES : 24 * rep.MAX_EDGES + 2, rep.EDGE_MASK] = 1.0
    decoded = decode_and_validate(features)
    assert not decoded.valid and decoded.problems
