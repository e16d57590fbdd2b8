import numpy as np
import pytest

from service.pattern import curves

START, END = np.array([0.0, 0.0]), np.array([10.0, 0.0])


def test_relative_control_point_is_a_fraction_along_plus_a_fraction_of_length_along_the_left_normal():
    point = curves.relative_to_absolute(START, END, np.array([[0.25, 0.5]]))
    np.testing.assert_allclose(point, [[2.5, 5.0]])  # left of +x is +y, 0.5 of 10 cm


def test_relative_and_absolute_control_points_are_inverse():
    rel = np.array([[0.3, -0.2], [0.8, 0.35]])
    start, end = np.array([1.0, 2.0]), np.array([-4.0, 7.5])
    np.testing.assert_allclose(curves.absolute_to_relative(start, end, curves.relative_to_absolute(start, end, rel)), rel, atol=1e-12)


@pytest.mark.parametrize("right, side", [(True, -1.0), (False, 1.0)])
def test_circle_right_flag_bulges_to_the_right_of_start_to_end(right, side):
    points = curves.sample_edge(START, END, "circle", [6.0, 0, int(right)], 16)
    middle = points[8]
    assert np.sign(middle[1]) == side


def test_large_arc_is_the_longer_way_round():
    small = curves.edge_length(START, END, "circle", [6.0, 0, 1])
    large = curves.edge_length(START, END, "circle", [6.0, 1, 1])
    assert large > 2 * np.pi * 6.0 / 2 > small
    assert small + large == pytest.approx(2 * np.pi * 6.0)


def test_semicircle_length_and_radius():
    assert curves.edge_length(START, END, "circle", [5.0, 0, 0]) == pytest.approx(np.pi * 5.0)
    points = curves.sample_edge(START, END, "circle", [5.0, 0, 0], 32)
    np.testing.assert_allclose(np.linalg.norm(points - [5.0, 0.0], axis=1), 5.0, atol=1e-9)


@pytest.mark.parametrize("large_arc", [0, 1])
@pytest.mark.parametrize("right", [0, 1])
def test_circle_from_points_recovers_the_arc_flags(large_arc, right):
    points = curves.sample_edge(START, END, "circle", [7.0, large_arc, right], 16)
    radius, large, is_right = curves.circle_from_points(START, END, points[5])
    assert radius == pytest.approx(7.0) and large == bool(large_arc) and is_right == bool(right)


def test_bezier_curves_start_and_end_at_the_edge_endpoints():
    for kind, params in (("quadratic", [[0.5, 0.3]]), ("cubic", [[0.2, 0.3], [0.8, -0.3]])):
        points = curves.sample_edge(START, END, kind, params, 10)
        np.testing.assert_allclose(points[[0, -1]], [START, END])


def test_quadratic_midpoint_is_halfway_to_its_control_point():
    points = curves.sample_edge(START, END, "quadratic", [[0.5, 0.4]], 2)
    np.testing.assert_allclose(points[1], [5.0, 2.0])  # control at (5, 4); B(1/2) is halfway from the chord


def test_straight_length_is_the_distance():
    assert curves.edge_length(START, np.array([3.0, 4.0]), "straight", None) == 5.0
