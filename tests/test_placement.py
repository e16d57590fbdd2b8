import numpy as np
import pytest

from service.pattern.placement import euler_to_matrix, matrix_to_euler, matrix_to_quaternion, panel_to_world, quaternion_to_matrix


def _axis(axis: int, degrees: float) -> np.ndarray:
    rotation = [0.0, 0.0, 0.0]
    rotation[axis] = degrees
    return euler_to_matrix(rotation)


def test_rotation_is_rz_ry_rx():
    rx, ry, rz = 20.0, -35.0, 50.0
    np.testing.assert_allclose(euler_to_matrix([rx, ry, rz]), _axis(2, rz) @ _axis(1, ry) @ _axis(0, rx), atol=1e-12)


def test_ninety_degrees_about_y_turns_panel_x_into_minus_world_z():
    world = panel_to_world(np.array([[1.0, 0.0]]), euler_to_matrix([0, 90, 0]), [0.0, 0.0, 0.0])
    np.testing.assert_allclose(world, [[0.0, 0.0, -1.0]], atol=1e-12)


def test_world_point_is_rotated_then_translated():
    world = panel_to_world(np.array([[0.0, 2.0]]), euler_to_matrix([90, 0, 0]), [1.0, 1.0, 1.0])
    np.testing.assert_allclose(world, [[1.0, 1.0, 3.0]], atol=1e-12)  # +y turns into +z about x


@pytest.mark.parametrize("euler", [[0, 0, 0], [10, -80, 33], [180, 76.9, -180], [-45, 12, 170], [0, -87.6, 0]])
def test_euler_matrix_and_quaternion_round_trip(euler):
    matrix = euler_to_matrix(euler)
    np.testing.assert_allclose(euler_to_matrix(matrix_to_euler(matrix)), matrix, atol=1e-12)
    quaternion = matrix_to_quaternion(matrix)
    assert quaternion[0] >= 0 and np.linalg.norm(quaternion) == pytest.approx(1.0)
    np.testing.assert_allclose(quaternion_to_matrix(quaternion), matrix, atol=1e-12)


def test_euler_angles_with_y_inside_plus_minus_ninety_come_back_unchanged():
    np.testing.assert_allclose(matrix_to_euler(euler_to_matrix([10, -80, 33])), [10, -80, 33], atol=1e-9)


def test_gimbal_lock_still_gives_the_same_rotation():
    matrix = euler_to_matrix([30, 90, 0])
    np.testing.assert_allclose(euler_to_matrix(matrix_to_euler(matrix)), matrix, atol=1e-9)


def test_batched_rotations_equal_the_rotations_one_by_one():
    rng = np.random.default_rng(5)
    quaternions = np.concatenate([rng.normal(size=(20, 4)), [[0.0, 0.0, 0.0, 0.0]]])  # a zero one reads as identity
    matrices = quaternion_to_matrix(quaternions)
    assert matrices.shape == (21, 3, 3)
    for q, m in zip(quaternions, matrices):
        np.testing.assert_allclose(quaternion_to_matrix(q), m, atol=1e-15)
    np.testing.assert_array_equal(matrices[-1], np.eye(3))
    locked = euler_to_matrix([30.0, 90.0, 0.0])  # gimbal lock: all of rx +- rz in rx
    stacked = np.stack([locked, *matrices[:5]])
    angles = matrix_to_euler(stacked)
    assert angles.shape == (6, 3)
    for m, a in zip(stacked, angles):
        np.testing.assert_allclose(euler_to_matrix(a), m, atol=1e-9)
        np.testing.assert_allclose(matrix_to_euler(m), a, atol=1e-12)
