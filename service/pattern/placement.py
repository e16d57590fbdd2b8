"""3D placement of panels: GarmentCode's Euler rotation, quaternions, and panel-to-world transforms.

Convention (GarmentCode / Maya, scipy's extrinsic 'xyz'): `rotation` = (rx, ry, rz) in degrees and
    R = Rz(rz) @ Ry(ry) @ Rx(rx),    world = R @ [x, y, 0] + translation     (cm)
for a point (x, y) of the panel's 2D frame. The world frame is the body's: y up, z towards the viewer
of the front, x to the body's left. Quaternions are (w, x, y, z) with w >= 0.
"""

from __future__ import annotations

import numpy as np


def euler_to_matrix(rotation_deg) -> np.ndarray:
    """(3,) Euler degrees -> (3, 3) rotation matrix R = Rz @ Ry @ Rx."""
    rx, ry, rz = np.deg2rad(np.asarray(rotation_deg, dtype=np.float64))
    cx, sx, cy, sy, cz, sz = np.cos(rx), np.sin(rx), np.cos(ry), np.sin(ry), np.cos(rz), np.sin(rz)
    return np.array(
        [
            [cy * cz, sx * sy * cz - cx * sz, cx * sy * cz + sx * sz],
            [cy * sz, sx * sy * sz + cx * cz, cx * sy * sz - sx * cz],
            [-sy, sx * cy, cx * cy],
        ]
    )


def matrix_to_euler(matrix: np.ndarray) -> np.ndarray:
    """(..., 3, 3) rotations -> (..., 3) Euler degrees with ry in [-90, 90], the inverse of `euler_to_matrix`."""
    m = np.asarray(matrix, dtype=np.float64)
    cos_y = np.hypot(m[..., 0, 0], m[..., 1, 0])  # (...)
    ry = np.arctan2(-m[..., 2, 0], cos_y)
    locked = cos_y <= 1e-9  # gimbal lock: only rx +- rz is defined, put it all in rx
    rx = np.where(locked, np.arctan2(-m[..., 1, 2], m[..., 1, 1]), np.arctan2(m[..., 2, 1], m[..., 2, 2]))
    rz = np.where(locked, 0.0, np.arctan2(m[..., 1, 0], m[..., 0, 0]))
    return np.rad2deg(np.stack([rx, ry, rz], axis=-1))


def matrix_to_quaternion(matrix: np.ndarray) -> np.ndarray:
    """(3, 3) rotation -> (4,) unit quaternion (w, x, y, z), w >= 0 (Shepperd's method)."""
    m = matrix
    trace = m[0, 0] + m[1, 1] + m[2, 2]
    if trace > 0:
        s = 2.0 * np.sqrt(trace + 1.0)
        q = np.array([0.25 * s, (m[2, 1] - m[1, 2]) / s, (m[0, 2] - m[2, 0]) / s, (m[1, 0] - m[0, 1]) / s])
    elif m[0, 0] > m[1, 1] and m[0, 0] > m[2, 2]:
        s = 2.0 * np.sqrt(1.0 + m[0, 0] - m[1, 1] - m[2, 2])
        q = np.array([(m[2, 1] - m[1, 2]) / s, 0.25 * s, (m[0, 1] + m[1, 0]) / s, (m[0, 2] + m[2, 0]) / s])
    elif m[1, 1] > m[2, 2]:
        s = 2.0 * np.sqrt(1.0 + m[1, 1] - m[0, 0] - m[2, 2])
        q = np.array([(m[0, 2] - m[2, 0]) / s, (m[0, 1] + m[1, 0]) / s, 0.25 * s, (m[1, 2] + m[2, 1]) / s])
    else:
        s = 2.0 * np.sqrt(1.0 + m[2, 2] - m[0, 0] - m[1, 1])
        q = np.array([(m[1, 0] - m[0, 1]) / s, (m[0, 2] + m[2, 0]) / s, (m[1, 2] + m[2, 1]) / s, 0.25 * s])
    q = q / np.linalg.norm(q)
    return -q if q[0] < 0 else q


def quaternion_to_matrix(quaternion) -> np.ndarray:
    """(..., 4) quaternions (w, x, y, z), normalised here -> (..., 3, 3) rotation matrices (identity for a zero one)."""
    q = np.asarray(quaternion, dtype=np.float64)
    norm = np.linalg.norm(q, axis=-1, keepdims=True)  # (..., 1)
    q = np.where(norm > 1e-12, q / np.where(norm > 1e-12, norm, 1.0), np.array([1.0, 0.0, 0.0, 0.0]))
    w, x, y, z = q[..., 0], q[..., 1], q[..., 2], q[..., 3]
    rows = [
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ]
    return np.stack([np.stack(row, axis=-1) for row in rows], axis=-2)


def panel_to_world(points_2d: np.ndarray, rotation_matrix: np.ndarray, translation) -> np.ndarray:
    """Panel-frame points (k, 2) cm -> world points (k, 3) cm."""
    return points_2d @ rotation_matrix[:, :2].T + np.asarray(translation, dtype=np.float64)
