"""Pose conversions: URDF roll-pitch-yaw, CVectors and homogeneous matrices (docs/language.md A4).

Units are part of every name's contract:
- `rpy` angles are radians, `R = Rz(yaw) @ Ry(pitch) @ Rx(roll)` (the URDF `rpy` convention);
- a CVector is `(x, y, z, roll, pitch, yaw)` in metres and degrees, as the language writes it;
- an SI pose is `(x, y, z, roll, pitch, yaw)` in metres and radians, as traces write it.

`matrix_to_rpy` returns the canonical angles of a rotation: roll and yaw in (-pi, pi], pitch
in [-pi/2, pi/2]; at gimbal lock (pitch = +-90 degrees) roll is 0 and yaw carries the rest.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TypeAlias

import numpy as np
import numpy.typing as npt

Matrix: TypeAlias = npt.NDArray[np.float64]
Pose6: TypeAlias = tuple[float, float, float, float, float, float]

GIMBAL_EPS = 1e-9
"""cos(pitch) below this is treated as gimbal lock (roll and yaw act about the same axis)."""


def rot_x(angle: float) -> Matrix:
    """Rotation by `angle` radians about X."""
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rot_y(angle: float) -> Matrix:
    """Rotation by `angle` radians about Y."""
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def rot_z(angle: float) -> Matrix:
    """Rotation by `angle` radians about Z."""
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def rpy_to_matrix(roll: float, pitch: float, yaw: float) -> Matrix:
    """URDF rpy (radians) to a 3x3 rotation matrix: `Rz(yaw) @ Ry(pitch) @ Rx(roll)`."""
    return rot_z(yaw) @ rot_y(pitch) @ rot_x(roll)


def _canonical_angle(angle: float) -> float:
    """Map -pi (and values rounding to it) to pi, so that (-pi, pi] is the range."""
    return math.pi if angle <= -math.pi + 1e-12 else angle


def matrix_to_rpy(rotation: Matrix) -> tuple[float, float, float]:
    """A 3x3 rotation matrix to canonical URDF rpy (radians); see the module docstring."""
    r = np.asarray(rotation, dtype=float)
    cos_pitch = math.hypot(r[0, 0], r[1, 0])
    pitch = math.atan2(-r[2, 0], cos_pitch)
    if cos_pitch < GIMBAL_EPS:  # R = Rz(yaw) Ry(+-90): column 1 is (-sin yaw, cos yaw, 0)
        return 0.0, pitch, _canonical_angle(math.atan2(-r[0, 1], r[1, 1]))
    roll = math.atan2(r[2, 1], r[2, 2])
    yaw = math.atan2(r[1, 0], r[0, 0])
    return _canonical_angle(roll), pitch, _canonical_angle(yaw)


def cvector_to_si(cvector: Sequence[float]) -> Pose6:
    """A CVector (metres, degrees) to an SI pose (metres, radians); angles are not wrapped."""
    x, y, z, roll, pitch, yaw = (float(v) for v in cvector)
    return (x, y, z, math.radians(roll), math.radians(pitch), math.radians(yaw))


def cvector_to_matrix(cvector: Sequence[float]) -> Matrix:
    """A CVector `(x, y, z, roll, pitch, yaw)` in metres and degrees to a 4x4 homogeneous matrix."""
    x, y, z, roll, pitch, yaw = cvector_to_si(cvector)
    pose = np.eye(4)
    pose[:3, :3] = rpy_to_matrix(roll, pitch, yaw)
    pose[:3, 3] = (x, y, z)
    return pose


def matrix_to_cvector(pose: Matrix) -> Pose6:
    """A 4x4 homogeneous matrix to a CVector in metres and (canonical) degrees."""
    m = np.asarray(pose, dtype=float)
    roll, pitch, yaw = matrix_to_rpy(m[:3, :3])
    x, y, z = (float(v) for v in m[:3, 3])
    return (x, y, z, math.degrees(roll), math.degrees(pitch), math.degrees(yaw))


def matrix_to_si(pose: Matrix) -> Pose6:
    """A 4x4 homogeneous matrix to an SI pose (metres, canonical radians), as traces write it."""
    m = np.asarray(pose, dtype=float)
    roll, pitch, yaw = matrix_to_rpy(m[:3, :3])
    x, y, z = (float(v) for v in m[:3, 3])
    return (x, y, z, roll, pitch, yaw)


def angular_distance(a: Matrix, b: Matrix) -> float:
    """The angle (radians, in [0, pi]) of the rotation that takes orientation `a` to `b`.

    atan2 of the sine and cosine parts of `a.T @ b`: accurate near 0 and pi, unlike acos.
    """
    r = np.asarray(a, dtype=float).T @ np.asarray(b, dtype=float)
    sin_part = 0.5 * math.hypot(r[2, 1] - r[1, 2], r[0, 2] - r[2, 0], r[1, 0] - r[0, 1])
    cos_part = 0.5 * (float(np.trace(r)) - 1.0)
    return math.atan2(sin_part, cos_part)
