"""Pose conversions (rdsl.ir.poses): URDF rpy convention, CVector <-> 4x4, distances."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given
from hypothesis import strategies as st

from rdsl.ir.poses import (
    angular_distance,
    cvector_to_matrix,
    cvector_to_si,
    matrix_to_cvector,
    matrix_to_rpy,
    rot_x,
    rot_y,
    rot_z,
    rpy_to_matrix,
)

angles = st.floats(-math.pi + 1e-6, math.pi, allow_nan=False)
# away from gimbal lock: |pitch| at least ~0.6 degrees below 90
pitches = st.floats(-math.pi / 2 + 0.01, math.pi / 2 - 0.01, allow_nan=False)
lengths = st.floats(-2.0, 2.0, allow_nan=False)


def test_urdf_convention_is_extrinsic_xyz() -> None:
    # roll 90 about X, then yaw 90 about Z (fixed axes): the X axis ends on +Y, the Y axis on +Z
    r = rpy_to_matrix(math.pi / 2, 0.0, math.pi / 2)
    np.testing.assert_allclose(r @ [1, 0, 0], [0, 1, 0], atol=1e-12)
    np.testing.assert_allclose(r @ [0, 1, 0], [0, 0, 1], atol=1e-12)
    np.testing.assert_allclose(rpy_to_matrix(0.3, -0.2, 1.1), rot_z(1.1) @ rot_y(-0.2) @ rot_x(0.3))


@given(angles, pitches, angles)
def test_rpy_round_trip_away_from_gimbal_lock(roll: float, pitch: float, yaw: float) -> None:
    back = matrix_to_rpy(rpy_to_matrix(roll, pitch, yaw))
    np.testing.assert_allclose(back, (roll, pitch, yaw), atol=1e-7)


@given(angles, st.sampled_from([math.pi / 2, -math.pi / 2]), angles)
def test_gimbal_lock_gives_same_rotation_with_zero_roll(
    roll: float, pitch: float, yaw: float
) -> None:
    r = rpy_to_matrix(roll, pitch, yaw)
    back = matrix_to_rpy(r)
    assert back[0] == 0.0
    assert angular_distance(rpy_to_matrix(*back), r) < 1e-7


@given(lengths, lengths, lengths, angles, pitches, angles)
def test_cvector_matrix_round_trip(
    x: float, y: float, z: float, roll: float, pitch: float, yaw: float
) -> None:
    cv = (x, y, z, math.degrees(roll), math.degrees(pitch), math.degrees(yaw))
    m = cvector_to_matrix(cv)
    assert m.shape == (4, 4)
    np.testing.assert_allclose(m[3], [0, 0, 0, 1])
    np.testing.assert_allclose(matrix_to_cvector(m), cv, atol=1e-6)


def test_cvector_units_are_metres_and_degrees() -> None:
    m = cvector_to_matrix([0.4, 0.2, 0.25, 180, 0, 90])
    np.testing.assert_allclose(m[:3, 3], [0.4, 0.2, 0.25])
    # yaw 90 after roll 180: x -> +y, y -> +x, z -> -z
    np.testing.assert_allclose(m[:3, :3], [[0, 1, 0], [1, 0, 0], [0, 0, -1]], atol=1e-12)
    np.testing.assert_allclose(cvector_to_si([1, 2, 3, 180, -90, 45]),
                               [1, 2, 3, math.pi, -math.pi / 2, math.pi / 4])


def test_canonical_angles_prefer_plus_pi() -> None:
    assert matrix_to_cvector(cvector_to_matrix([0, 0, 0, -180, 0, 0]))[3] == 180.0


@given(angles, pitches, angles, st.floats(0.0, math.pi, allow_nan=False))
def test_angular_distance_of_a_known_rotation(
    roll: float, pitch: float, yaw: float, delta: float
) -> None:
    r = rpy_to_matrix(roll, pitch, yaw)
    assert math.isclose(angular_distance(r, r @ rot_x(delta)), delta, abs_tol=1e-9)
    assert math.isclose(angular_distance(r @ rot_z(delta), r), delta, abs_tol=1e-9)


@st.composite
def rotations(draw: st.DrawFn) -> np.ndarray:
    """A rotation matrix from a random unit quaternion (covers gimbal lock neighbourhoods)."""
    q = np.array([draw(st.floats(-1, 1)) for _ in range(4)])
    norm = float(np.linalg.norm(q))
    if norm < 1e-3:
        q, norm = np.array([1.0, 0.0, 0.0, 0.0]), 1.0
    w, x, y, z = q / norm
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])


@given(rotations())
def test_any_rotation_survives_matrix_to_rpy_and_back(r: np.ndarray) -> None:
    roll, pitch, yaw = matrix_to_rpy(r)
    assert -math.pi < roll <= math.pi and -math.pi < yaw <= math.pi
    assert -math.pi / 2 <= pitch <= math.pi / 2
    # near gimbal lock the angles are ill-conditioned, the rotation they give is not
    assert angular_distance(rpy_to_matrix(roll, pitch, yaw), r) < 1e-6
