"""The code search: Adam steps on the pre-quantization latent, straight through the rounding, best codes kept."""

import numpy as np
import pytest

from service.inference.code_search import (CodeDescent, default_move_steps, descend_by_moves, kept_steps,
                                          move_steps_for, quantize, round_in_stages, search_codes)

LEVELS = 2


def quadratic_towards(goal: np.ndarray):
    """The gradient of ||codes - goal||^2, and the loss: a decoder whose best codes are `goal`."""
    def gradient(codes):
        return 2 * (codes - goal), float(((codes - goal) ** 2).sum())

    return gradient


def test_the_search_walks_the_codes_to_the_best_ones_across_rounding_steps():
    rng = np.random.default_rng(0)
    goal = quantize(rng.standard_normal((12, 6)) * 2, LEVELS)  # (T, d) on the grid
    start = np.clip(goal + rng.choice([-0.5, 0.5], goal.shape), -1, 1) * 0.9  # most values a level away
    codes, losses, _ = search_codes(quadratic_towards(goal), start, LEVELS, steps=60)
    assert losses[0] > 1.0  # the encoder's codes, scored first
    np.testing.assert_array_equal(codes, goal)
    assert len(losses) == 61 and min(losses) == 0.0
    assert set(np.unique(codes)) <= {-1.0, -0.5, 0.0, 0.5, 1.0}


def test_zero_steps_give_the_encoders_codes():
    bounded = np.linspace(-0.99, 0.99, 36).reshape(6, 6).astype(np.float32)
    codes, losses, _ = search_codes(quadratic_towards(np.zeros((6, 6))), bounded, LEVELS, steps=0)
    np.testing.assert_array_equal(codes, quantize(np.arctanh(bounded), LEVELS))
    np.testing.assert_array_equal(codes, np.round(bounded * LEVELS) / LEVELS)
    assert len(losses) == 1


def test_the_search_never_returns_codes_worse_than_the_encoders():
    goal = np.full((4, 6), 0.5)
    start = np.full((4, 6), 0.5, dtype=np.float32)  # already the best codes

    def misleading(codes):  # a gradient that points away from the best codes
        _, loss = quadratic_towards(goal)(codes)
        return -np.ones_like(codes), loss

    codes, losses, _ = search_codes(misleading, start, LEVELS, steps=30)
    assert losses[-1] > losses[0]  # the steps went uphill
    np.testing.assert_array_equal(codes, quantize(np.arctanh(start), LEVELS))


def test_the_search_is_deterministic_and_takes_bounded_latents_at_the_ends():
    goal = np.zeros((3, 6))
    start = np.array([[1.0, -1.0, 0.2, 0.7, -0.3, 0.0]] * 3, dtype=np.float32)  # |bounded| = 1: z would be infinite
    first, losses_a, _ = search_codes(quadratic_towards(goal), start, LEVELS, steps=40)
    again, losses_b, _ = search_codes(quadratic_towards(goal), start, LEVELS, steps=40)
    np.testing.assert_array_equal(first, again)
    assert losses_a == losses_b and np.isfinite(losses_a).all()
    assert losses_a[-1] < losses_a[0]


@pytest.mark.parametrize("levels", [1, 3])
def test_codes_stay_on_the_grid_of_any_level_count(levels):
    rng = np.random.default_rng(1)
    codes, _, _ = search_codes(quadratic_towards(np.zeros((5, 6))), np.tanh(rng.standard_normal((5, 6))), levels, steps=5)
    assert np.allclose(codes * levels, np.round(codes * levels)) and np.abs(codes).max() <= 1


def test_the_codes_kept_along_the_way_are_the_best_of_a_shorter_search():
    rng = np.random.default_rng(2)
    goal = quantize(rng.standard_normal((8, 6)) * 2, LEVELS)
    start = np.tanh(rng.standard_normal((8, 6))).astype(np.float32)
    codes, losses, (after_5, after_20) = search_codes(quadratic_towards(goal), start, LEVELS, steps=40, keep_at=(5, 20))
    for k, kept in ((5, after_5), (20, after_20)):
        shorter, shorter_losses, _ = search_codes(quadratic_towards(goal), start, LEVELS, steps=k)
        np.testing.assert_array_equal(kept, shorter)
        assert shorter_losses == losses[: k + 1]
    assert quadratic_towards(goal)(codes)[1] <= quadratic_towards(goal)(after_20)[1] <= quadratic_towards(goal)(after_5)[1]


def test_rounding_in_stages_lands_on_the_best_codes_and_on_the_grid():
    rng = np.random.default_rng(3)
    goal = quantize(rng.standard_normal((12, 6)) * 2, LEVELS)
    start = np.clip(goal + rng.choice([-0.5, 0.5], goal.shape), -1, 1) * 0.9
    codes = round_in_stages(quadratic_towards(goal), start, LEVELS, steps=390)
    np.testing.assert_array_equal(codes, goal)
    assert codes.dtype == np.float32 and set(np.unique(codes)) <= {-1.0, -0.5, 0.0, 0.5, 1.0}
    np.testing.assert_array_equal(round_in_stages(quadratic_towards(goal), start, LEVELS, steps=390), codes)  # deterministic


def test_rounding_in_stages_lets_free_values_make_up_for_the_rounded_ones():
    """A loss over pairs of values that must sum to 0.6. Off the grid each value goes to 0.3, which alone rounds to 0.5:
    sums of 1.0, 0.4 away. Rounded in stages, a value's partner, still free, moves to make up for it and is rounded
    the other way: sums of 0.5, the nearest the grid of halves holds."""
    def paired(codes):
        sums = codes[:, 0] + codes[:, 1]  # (T,)
        grad = np.zeros_like(codes)
        grad[:, 0] = grad[:, 1] = 2 * (sums - 0.6)
        return grad, float(((sums - 0.6) ** 2).sum())

    start = np.zeros((8, 2))
    free = CodeDescent(paired, start)
    free.steps(300)
    assert np.allclose(quantize(np.arctanh(free.codes), LEVELS).sum(axis=1), 1.0)  # rounding all at once
    codes = round_in_stages(paired, start, LEVELS, steps=300)
    np.testing.assert_allclose(codes.sum(axis=1), 0.5)


def test_the_descent_leaves_frozen_values_and_rounds_the_nearest_first():
    goal = np.full((2, 5), 0.9)
    descent = CodeDescent(quadratic_towards(goal), np.array([[0.1, 0.26, 0.49, 0.7, -0.95]] * 2))
    descent.round_nearest(0.4, LEVELS)  # 4 of the 10 values: the two nearest the grid in each row (0.49 -> 0.5, -0.95 -> -1)
    np.testing.assert_array_equal(descent.codes[:, [2, 4]], [[0.5, -1.0]] * 2)
    assert descent.frozen.sum() == 4
    descent.steps(200)
    np.testing.assert_array_equal(descent.codes[:, [2, 4]], [[0.5, -1.0]] * 2)
    np.testing.assert_allclose(descent.codes[:, [0, 1, 3]], 0.9, atol=1e-3)


def counted(gradient):
    """`gradient`, and a list that grows by one at each of its calls."""
    calls = []

    def wrapped(codes):
        calls.append(np.array(codes))
        return gradient(codes)

    return wrapped, calls


def test_the_moves_walk_the_codes_level_by_level_to_the_best_ones():
    rng = np.random.default_rng(4)
    goal = quantize(rng.standard_normal((6, 6)) * 2, LEVELS)
    start = np.clip(goal + rng.choice([-1.0, -0.5, 0.5, 1.0], goal.shape), -1, 1)  # on the grid, 1-2 levels off
    levels_off = int(np.abs(start - goal).sum() / 0.5)
    gradient, calls = counted(quadratic_towards(goal))
    codes, loss = descend_by_moves(gradient, start, LEVELS, evaluations=500)
    np.testing.assert_array_equal(codes, goal)
    assert loss == 0.0 and codes.dtype == np.float32
    assert len(calls) == 1 + levels_off  # each scored move was taken: the gradient ranks a quadratic's moves right
    np.testing.assert_array_equal(descend_by_moves(quadratic_towards(goal), start, LEVELS, evaluations=500)[0], codes)


def test_the_moves_stop_at_their_budget_and_never_end_above_the_start():
    goal = np.full((3, 6), 1.0)
    start = np.full((3, 6), -1.0)
    gradient, calls = counted(quadratic_towards(goal))
    codes, loss = descend_by_moves(gradient, start, LEVELS, evaluations=5)
    assert len(calls) == 6 and np.abs(codes - start).sum() == 5 * 0.5
    assert loss == quadratic_towards(goal)(codes)[1] < quadratic_towards(goal)(start)[1]

    def misleading(codes):  # every move the gradient ranks first goes uphill
        _, value = quadratic_towards(goal)(codes)
        return -np.ones_like(codes), value

    codes, loss = descend_by_moves(misleading, goal, LEVELS, evaluations=100)
    np.testing.assert_array_equal(codes, goal)  # no move lowered the loss: the start comes back
    assert loss == 0.0
    assert descend_by_moves(quadratic_towards(goal), start, LEVELS, evaluations=0)[1] == quadratic_towards(goal)(start)[1]


def test_the_moves_leave_the_minimum_that_stalls_the_search():
    """Pairs of values that must sum to 0.6 (as in the rounding test above). The search moves both values of a pair
    together, so their rounded sum jumps from 0 to 1.0; a move changes one value alone and reaches 0.5."""
    def paired(codes):
        sums = codes[:, 0] + codes[:, 1]  # (T,)
        grad = np.zeros_like(codes)
        grad[:, 0] = grad[:, 1] = 2 * (sums - 0.6)
        return grad, float(((sums - 0.6) ** 2).sum())

    searched, losses, _ = search_codes(paired, np.zeros((8, 2)), LEVELS, steps=100)
    np.testing.assert_allclose(searched.sum(axis=1), 1.0)
    codes, loss = descend_by_moves(paired, searched, LEVELS, evaluations=100)
    np.testing.assert_allclose(codes.sum(axis=1), 0.5)
    assert loss < min(losses)


def test_the_kept_candidates_and_the_default_moves_scale_with_the_search():
    assert kept_steps(50) == (25,) and kept_steps(10) == (5,)  # half of a short search, as before session 36
    assert kept_steps(200) == (25, 50, 75, 100, 125, 150, 175)
    assert default_move_steps(0) == 0 and default_move_steps(50) == 100
    assert default_move_steps(200) == default_move_steps(400) == 400  # MAX_MOVE_STEPS: more moves stall
    assert move_steps_for(400, None) == 400 and move_steps_for(400, 0) == 0 and move_steps_for(50, 7) == 7


def test_the_manifest_key_of_an_evaluation_names_what_differs_from_the_default():
    from model_export.commands import metrics_key

    assert metrics_key(400, 0, 400) == "metrics"
    assert metrics_key(0, 0, 0) == "metrics_search_steps_0"  # the encoder's codes, as before session 36
    assert metrics_key(50, 0, 100) == "metrics_search_steps_50"
    assert metrics_key(50, 0, 0) == "metrics_search_steps_50_move_steps_0"
    assert metrics_key(50, 390, 100) == "metrics_search_steps_50_rounding_steps_390"
    assert metrics_key(400, 0, 0) == "metrics_search_steps_400_move_steps_0"
