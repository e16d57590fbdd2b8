import copy

import numpy as np

from conftest import GARMENTCODEDATA, needs_shared_data, with_loose_cuff
from service.inference.autoencoder import PatternAutoEncoderRuntime
from service.pattern import postprocess
from service.pattern import representation as rep
from service.pattern.postprocess import binarize, decode_and_validate, repair_edge_features
from service.pattern.spec import parse_specification
from service.pattern.validation import validate_specification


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


def _darted_front(skirt_document, vertices):
    """The skirt's front alone, its outline replaced by straight edges through `vertices`. The back goes with the
    stitches: two panels sewn to nothing would be two pieces, and decoding keeps only the larger."""
    front = skirt_document["pattern"]["panels"]["skirt_front"]
    front.update(vertices=vertices, edges=[{"endpoints": [k, (k + 1) % len(vertices)]} for k in range(len(vertices))])
    skirt_document["pattern"]["panels"].pop("skirt_back", None)
    skirt_document["pattern"]["panel_order"] = ["skirt_front"]
    skirt_document["pattern"]["stitches"] = []
    return parse_specification(skirt_document)


def _front_vertices(spec):
    return np.asarray(spec.pattern.panels["skirt_front"].vertices)


def test_a_dart_whose_tip_pokes_through_the_opposite_edge_is_pulled_back_inside(skirt_document):
    # A V dart cut from the top edge, its tip 3 cm past the bottom edge: 1.6 cm^2 folded over.
    vertices = [[0, 0], [20, 0], [20, 20], [14, 20], [10, -3.0], [6, 20], [0, 20]]
    spec = _darted_front(skirt_document, vertices)
    assert validate_specification(spec)
    decoded = decode_and_validate(rep.encode_pattern(spec).edge_features)
    assert decoded.valid, decoded.problems
    assert any("edges 0 and 3 crossed" in r or "edges 0 and 4 crossed" in r for r in decoded.repairs), decoded.repairs
    repaired = _front_vertices(decoded.specification)
    assert 0 < repaired[4, 1] < 1.0  # the tip is back inside, just past the bottom edge
    others = [0, 1, 2, 3, 5, 6]
    np.testing.assert_allclose(repaired[others], np.asarray(vertices, dtype=float)[others], atol=1e-9)


def test_a_dart_whose_legs_cross_at_the_base_gets_its_base_untangled(skirt_document):
    # The dart's second leg ends right of where its first leg starts, so the rest of the top edge crosses the first leg.
    vertices = [[0, 0], [20, 0], [20, 20], [11, 20], [10, 10], [12.5, 19], [0, 20]]
    spec = _darted_front(skirt_document, vertices)
    assert validate_specification(spec)
    decoded = decode_and_validate(rep.encode_pattern(spec).edge_features)
    assert decoded.valid, decoded.problems
    repaired = _front_vertices(decoded.specification)
    assert len(repaired) == 7 and repaired[4, 1] < 12  # still a dart about as deep, no edge removed
    assert np.abs(repaired - np.asarray(vertices)).max() < 4.0


def test_untangling_is_deterministic(skirt_document):
    spec = _darted_front(skirt_document, [[0, 0], [20, 0], [20, 20], [11, 20], [10, 10], [12.5, 19], [0, 20]])
    features = rep.encode_pattern(spec).edge_features
    first, second = [], []
    np.testing.assert_array_equal(repair_edge_features(features, first), repair_edge_features(features, second))
    assert first == second and first


def test_an_outline_that_no_small_move_untangles_is_drawn_toward_a_convex_loop(skirt_document, monkeypatch):
    monkeypatch.setattr(postprocess, "MAX_UNTANGLE_MOVES", 0)
    spec = _darted_front(skirt_document, [[0, 0], [20, 0], [20, 20], [14, 20], [10, -3.0], [6, 20], [0, 20]])
    decoded = decode_and_validate(rep.encode_pattern(spec).edge_features)
    assert decoded.valid, decoded.problems
    assert any("convex loop" in r for r in decoded.repairs)
    assert len(decoded.specification.pattern.panels["skirt_front"].edges) == 7


def test_an_arc_bulging_across_the_opposite_edge_is_pulled_toward_its_chord_not_straightened(skirt_document):
    top = skirt_document["pattern"]["panels"]["skirt_front"]["edges"][2]
    top["curvature"]["params"] = [[0.5, 2.5]]  # the top curve sags 5 cm below the bottom edge
    spec = parse_specification(skirt_document)
    assert validate_specification(spec)
    decoded = decode_and_validate(rep.encode_pattern(spec).edge_features)
    assert decoded.valid, decoded.problems
    curvature = decoded.specification.pattern.panels["skirt_front"].edges[2].curvature
    assert curvature.type == "quadratic" and 1.5 < curvature.params[0][1] < 2.0
    assert any("pulled edge 2 toward its chord" in r for r in decoded.repairs)


def test_repair_leaves_an_already_valid_pattern_as_it_is(skirt_spec):
    features = rep.encode_pattern(skirt_spec).edge_features
    repairs = []
    repaired = repair_edge_features(features, repairs)
    assert repairs == []
    np.testing.assert_allclose(repaired, features, rtol=0, atol=1e-12)


# The two shared samples whose skirt_front darts poke a few mm past a curve (0.125 and 0.016 cm^2 folded over):
# their outlines cross, and validation tolerates it.
TOLERATED_FOLD_SAMPLES = ("rand_4ZBU17U56F", "rand_GF6CJS3DUN")


@needs_shared_data
def test_repair_leaves_real_patterns_and_their_tolerated_folds_as_they_are(shared_specs):
    tolerated = [spec for path, spec in shared_specs if path.parent.name in TOLERATED_FOLD_SAMPLES]
    assert len(tolerated) == 2
    for spec in tolerated + [spec for _, spec in shared_specs[:20]]:
        features = rep.encode_pattern(spec).edge_features
        repairs = []
        repaired = repair_edge_features(features, repairs)
        assert repairs == []
        np.testing.assert_allclose(repaired, features, rtol=0, atol=1e-9)


@needs_shared_data
def test_every_reconstructed_validation_pattern_is_valid_after_repair():
    from model_export.ae.evaluate import evaluate_autoencoder
    from model_export.data import find_samples, split_samples

    _, validation = split_samples(find_samples(GARMENTCODEDATA))
    result = evaluate_autoencoder(PatternAutoEncoderRuntime(), validation)
    assert result["metrics"]["patterns"] == len(validation) == 268
    assert result["failures"] == []


def _least_move_bisecting_every_candidate(outline):
    """The untangling step without dropping candidates early: each move bisected to the end, then its margin."""
    count = len(outline.crossings)

    def fewer(move, t):
        rows = move.rows(t)
        after = None if rows is None else postprocess._Outline.of(rows)
        return after if after is not None and len(after.crossings) < count else None

    best = None
    for move in sorted(postprocess._untangling_moves(outline), key=lambda m: m.reach):
        after = fewer(move, 1.0)
        if after is None:
            continue
        low, high = 0.0, 1.0
        for _ in range(postprocess.MOVE_BISECTIONS):
            middle = (low + high) / 2
            trial = fewer(move, middle)
            low, high, after = (low, middle, trial) if trial is not None else (middle, high, after)
        margin = min(1.0, high + postprocess.UNTANGLE_MARGIN_CM / move.reach)
        trial = fewer(move, margin)
        if trial is not None:
            high, after = margin, trial
        if best is None or high * move.reach < best[0]:  # the first of equals, as min() keeps it
            best = (high * move.reach, move.what, after)
    return best


def test_dropping_candidates_that_cannot_win_chooses_the_same_move_as_bisecting_them_all(skirt_spec, skirt_document):
    outlines = [postprocess._Outline.of(rep.encode_pattern(_darted_front(skirt_document, vertices)).edge_features
                                        .reshape(rep.NUM_SLOTS, -1, rep.NUM_FEATURES)[slot][:7])
                for vertices, slot in (([[0, 0], [20, 0], [20, 20], [11, 20], [10, 10], [12.5, 19], [0, 20]], 24),
                                       ([[0, 0], [20, 0], [20, 20], [14, 20], [10, -3.0], [6, 20], [0, 20]], 24))]
    for seed in range(12):  # noisy skirts: whatever folds among their panels
        f = repair_edge_features(binarize(_noisy(skirt_spec, 0.6, seed)), untangle=False).reshape(rep.NUM_SLOTS, -1, rep.NUM_FEATURES)
        for slot in (24, 25):
            outlines.append(postprocess._Outline.of(f[slot][f[slot, :, rep.EDGE_MASK] > 0]))
    folded = [outline for outline in outlines if outline.folds()]
    assert len(folded) >= 4
    for outline in folded:
        chosen, expected = postprocess._least_untangling_move(outline), _least_move_bisecting_every_candidate(outline)
        assert (chosen is None) == (expected is None)
        if chosen is not None:
            assert chosen[:2] == expected[:2]
            np.testing.assert_array_equal(chosen[2].rows, expected[2].rows)


def test_a_stitch_whose_decoded_tags_disagree_by_centimetres_is_kept(skirt_spec):
    """A decoder's two tags of one stitch differ (a median 8.4 cm for auto-encoder 1.1.1): still one stitch."""
    features = rep.encode_pattern(skirt_spec).edge_features.copy()
    stitched = np.nonzero(features[:, rep.STITCH_MASK] > 0)[0]
    pairs = rep.pair_stitched_edges(features[stitched, rep.STITCH_TAG])
    a, b = stitched[pairs[0][0]], stitched[pairs[0][1]]
    features[a, rep.STITCH_TAG] += [5.0, 0.0, 0.0]
    features[b, rep.STITCH_TAG] -= [0.0, 5.0, 0.0]  # the two tags 7.1 cm apart
    decoded = decode_and_validate(features)
    assert decoded.valid and len(decoded.specification.pattern.stitches) == 2
    assert not any("without a partner" in r for r in decoded.repairs)


def _seams(features):
    """The skirt's stitched rows, as its two seams: [(front row, back row), ...]."""
    stitched = np.nonzero(features[:, rep.STITCH_MASK] > 0)[0]
    pairs = [tuple(int(stitched[k]) for k in pair) for pair in rep.pair_stitched_edges(features[stitched, rep.STITCH_TAG])]
    assert len(pairs) == 2 and all(a // rep.MAX_EDGES == 24 and b // rep.MAX_EDGES == 25 for a, b in pairs)
    return stitched, pairs


def test_panels_sewn_apart_are_sewn_back_by_exchanging_partners_or_pairing_free_edges(skirt_spec):
    # The godet case: each panel's two side edges paired with each other, so the skirt falls apart in two.
    features = rep.encode_pattern(skirt_spec).edge_features.copy()
    stitched, seams = _seams(features)
    (front_a, back_a), (front_b, back_b) = seams
    cost = rep.stitch_pair_costs(features[stitched, rep.STITCH_TAG], postprocess._edge_midpoints(features, stitched),
                                 postprocess.STITCH_GEOMETRY_WEIGHT)
    repairs = []
    joined = postprocess._joining_pieces(features, stitched, cost, [(front_a, front_b), (back_a, back_b)], repairs)
    assert sorted(joined) == sorted(seams) and len(repairs) == 1 and "sewed" in repairs[0]
    # No pairs at all: one seam is enough to make the skirt one piece; the other edges stay free.
    repairs = []
    joined = postprocess._joining_pieces(features, stitched, cost, [], repairs)
    assert len(joined) == 1 and joined[0] in seams
    # Already one piece: nothing changes.
    assert postprocess._joining_pieces(features, stitched, cost, seams[:1], []) == seams[:1]


def test_a_seam_whose_one_edge_the_decoder_did_not_flag_is_sewn_where_the_tag_points(skirt_spec, skirt_document):
    features = rep.encode_pattern(skirt_spec).edge_features.copy()
    _, ((front_a, back_a), (front_b, back_b)) = _seams(features)
    features[[back_a, front_b, back_b], rep.STITCH_MASK] = -1.0  # of the two seams only one edge reads as stitched
    # With a cuff of two panels, sewn to each other and to nothing else: the skirt is sewn whole, the search goes on
    # for the cuff (weighing exchanges with the new stitch's pair), and the cuff is dropped.
    document = with_loose_cuff(skirt_document)
    panels = document["pattern"]["panels"]
    panels["sl_right_cuff_b"] = {**copy.deepcopy(panels["sl_right_cuff_f"]), "translation": [40.0, 100.0, -5.0]}
    document["pattern"]["panel_order"].append("sl_right_cuff_b")
    document["pattern"]["stitches"].append([{"panel": "sl_right_cuff_f", "edge": 1}, {"panel": "sl_right_cuff_b", "edge": 3}])
    with_cuff = rep.encode_pattern(parse_specification(document)).edge_features.copy()
    with_cuff[[back_a, front_b, back_b], rep.STITCH_MASK] = -1.0
    decoded = decode_and_validate(with_cuff)
    assert decoded.valid and sorted(decoded.apart) == ["sl_right_cuff_b", "sl_right_cuff_f"], decoded.problems
    assert len(decoded.specification.pattern.stitches) == 1
    decoded = decode_and_validate(features)
    assert decoded.valid and decoded.apart == [], decoded.problems
    (stitch,) = decoded.specification.pattern.stitches
    assert {(side.panel, side.edge) for side in stitch[:2]} == {("skirt_front", skirt_spec.pattern.stitches[0][0].edge),
                                                                 ("skirt_back", skirt_spec.pattern.stitches[0][1].edge)}
    assert any("sewed panels apart from the garment back to it" in r for r in decoded.repairs), decoded.repairs
    features[front_a, rep.STITCH_TAG] += [0.0, 0.0, 10.0]  # the tag puts the partner 20 cm off: not sewn, dropped
    decoded = decode_and_validate(features)
    assert decoded.valid and len(decoded.apart) == 1 and decoded.specification.pattern.stitches == []


def test_a_panel_in_a_slot_its_bottom_has_none_in_is_dropped_with_its_stitches(skirt_spec):
    features = rep.encode_pattern(skirt_spec).edge_features.copy().reshape(rep.NUM_SLOTS, rep.MAX_EDGES, rep.NUM_FEATURES)
    extra = 37  # bottom slot 13: with the skirt's two panels it reads as pants, which have 12 bottom slots
    features[extra] = features[25]
    features[extra, :, rep.TRANSLATION] += 40.0
    decoded = decode_and_validate(features.reshape(-1, rep.NUM_FEATURES))
    assert decoded.valid, decoded.problems
    assert set(decoded.specification.pattern.panels) == {"skirt_front", "skirt_back"}
    assert len(decoded.specification.pattern.stitches) == 2  # the copy took its stitch tags along; none is kept
    assert any("slot 37: dropped its panel" in r and "has no panel there" in r for r in decoded.repairs)


def _with_loose_cuff(skirt_document):
    return parse_specification(with_loose_cuff(skirt_document))


def test_a_garment_is_one_piece_and_a_panel_sewn_to_nothing_is_another(skirt_spec, skirt_document):
    from service.pattern.geometry import garment_pieces

    assert [sorted(p) for p in garment_pieces(skirt_spec)] == [["skirt_back", "skirt_front"]]
    assert garment_pieces(_with_loose_cuff(copy.deepcopy(skirt_document))) == [["skirt_front", "skirt_back"], ["sl_right_cuff_f"]]
    skirt_document["pattern"]["stitches"] = []  # two panels sewn to nothing: two pieces, the larger first
    pieces = garment_pieces(parse_specification(skirt_document))
    assert len(pieces) == 2 and all(len(p) == 1 for p in pieces)


def test_the_main_piece_keeps_the_garment_and_drops_what_is_sewn_apart(skirt_spec, skirt_document):
    from service.pattern.postprocess import main_piece

    assert main_piece(skirt_spec) is skirt_spec
    repairs = []
    kept = main_piece(_with_loose_cuff(skirt_document), repairs)
    assert set(kept.pattern.panels) == {"skirt_front", "skirt_back"}
    assert kept.pattern.panel_order == ["skirt_back", "skirt_front"]
    assert [[s.model_dump() for s in st[:2]] for st in kept.pattern.stitches] == [[s.model_dump() for s in st[:2]] for st in skirt_spec.pattern.stitches]
    assert kept.pattern.stitches[1][2] == "right_wrong"
    assert not validate_specification(kept)
    assert repairs == ["dropped 1 panels sewn apart from the garment: sl_right_cuff_f"]


def test_a_decoded_pattern_comes_in_one_piece(skirt_spec, skirt_document):
    # A decoder's cuff with no sleeve to sew it to: decoding drops it, says so, and names it.
    decoded = decode_and_validate(rep.encode_pattern(_with_loose_cuff(skirt_document)).edge_features)
    assert decoded.valid and decoded.apart == ["sl_right_cuff_f"]
    assert set(decoded.specification.pattern.panels) == {"skirt_front", "skirt_back"}
    assert "dropped 1 panels sewn apart from the garment: sl_right_cuff_f" in decoded.repairs
    whole = decode_and_validate(rep.encode_pattern(skirt_spec).edge_features)
    assert whole.valid and whole.apart == [] and set(whole.specification.pattern.panels) == {"skirt_front", "skirt_back"}


@needs_shared_data
def test_every_real_garment_is_one_piece(shared_specs):
    from service.pattern.geometry import garment_pieces

    apart = [path.name for path, spec in shared_specs if len(garment_pieces(spec)) > 1]
    assert not apart, apart[:5]


def test_connected_roots_groups_linked_nodes_and_ignores_links_to_unknown_nodes():
    from service.pattern.geometry import connected_roots

    roots = connected_roots([0, 1, 2, 3, 4], [(0, 1), (3, 4), (1, 0), (2, 9)])
    assert roots[0] == roots[1] and roots[3] == roots[4]
    assert len({roots[0], roots[2], roots[3]}) == 3  # three components: {0, 1}, {2}, {3, 4}
    assert roots[2] == 2 and 9 not in roots
    chain = connected_roots(range(6), [(i, i + 1) for i in range(5)])  # one long chain: a single root
    assert len(set(chain.values())) == 1
