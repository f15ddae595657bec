"""Cartesian paths (B3): the ideal paths, their sampling, IK along them, the duration model."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rdsl.backends.planning.paths import (
    MAX_ANGLE_RAD,
    MAX_STEP_M,
    PathError,
    arc_path,
    follower_poses,
    path_duration,
    sample_fractions,
    solve_path,
    straight_path,
)
from rdsl.ir.poses import Matrix, angular_distance, cvector_to_matrix
from rdsl.robots.kinematics import ChainKinematics
from rdsl.robots.limits import JointLimits
from tests.robot_models import model

PICK = (0.40, 0.20, 0.10, 180.0, 0.0, 90.0)

coordinate = st.floats(-0.5, 0.5)
angle = st.floats(-180.0, 180.0)
poses = st.tuples(coordinate, coordinate, coordinate, angle, angle, angle).map(cvector_to_matrix)


@settings(max_examples=60, deadline=None)
@given(poses, poses)
def test_straight_samples_are_at_most_5_mm_and_2_degrees_apart(a: Matrix, b: Matrix) -> None:
    path = straight_path(a, b)
    fractions = sample_fractions(path)
    assert fractions[0] == 0.0 and fractions[-1] == 1.0
    samples = [path.pose_at(s) for s in fractions]
    np.testing.assert_allclose(samples[0], a, atol=1e-12)
    np.testing.assert_allclose(samples[-1], b, atol=1e-9)
    for p, q in zip(samples, samples[1:], strict=False):
        assert np.linalg.norm(q[:3, 3] - p[:3, 3]) <= MAX_STEP_M + 1e-12
        assert angular_distance(p[:3, :3], q[:3, :3]) <= MAX_ANGLE_RAD + 1e-9
    for s in fractions:  # on the segment, at the fraction of its length
        expected = a[:3, 3] + s * (b[:3, 3] - a[:3, 3])
        assert np.linalg.norm(path.pose_at(s)[:3, 3] - expected) < 1e-12


@settings(max_examples=60, deadline=None)
@given(poses, st.tuples(coordinate, coordinate, coordinate), poses)
def test_an_arc_passes_its_three_points_on_one_circle(a: Matrix, via: tuple[float, ...],
                                                      b: Matrix) -> None:
    try:
        arc = arc_path(a, via, b)
    except PathError as err:
        assert err.code == "arc-collinear"
        return
    fractions = sample_fractions(arc)
    positions = [arc.position_at(s) for s in fractions]
    assert arc.centre is not None
    for p in positions:
        assert abs(np.linalg.norm(p - arc.centre) - arc.radius) < 1e-9 * max(1.0, arc.radius)
    for p, q in zip(positions, positions[1:], strict=False):
        assert np.linalg.norm(q - p) <= MAX_STEP_M + 1e-12
    np.testing.assert_allclose(positions[0], a[:3, 3], atol=1e-9 * max(1.0, arc.radius))
    np.testing.assert_allclose(positions[-1], b[:3, 3], atol=1e-9 * max(1.0, arc.radius))
    # the via lies on the arc between the start and the end
    via_angle = math.atan2(float((np.array(via) - arc.centre) @ arc.v),
                           float((np.array(via) - arc.centre) @ arc.u)) % (2 * math.pi)
    assert 0.0 < via_angle < arc.sweep
    assert np.linalg.norm(arc.position_at(via_angle / arc.sweep) - np.array(via)) < 1e-8 * max(
        1.0, arc.radius)


def test_collinear_or_coincident_arc_points_are_named() -> None:
    a, b = cvector_to_matrix((0.4, 0.2, 0.1, 180, 0, 90)), cvector_to_matrix(
        (0.4, 0.4, 0.1, 180, 0, 90))
    for via in ((0.4, 0.3, 0.1), (0.4, 0.2, 0.1), (0.4, 0.5, 0.1)):
        with pytest.raises(PathError) as caught:
            arc_path(a, via, b)
        assert caught.value.code == "arc-collinear"
        assert "[0.4, 0.2, 0.1]" in caught.value.message
        assert f"[{via[0]:.4g}, {via[1]:.4g}, {via[2]:.4g}]" in caught.value.message
        assert "[0.4, 0.4, 0.1]" in caught.value.message


def _reach(kin: ChainKinematics, pose: Matrix) -> np.ndarray:
    """Joints that put the chain at `pose`, solved from its robot's start state."""
    robot = model("panda" if kin.group.startswith("panda") else "yumi")
    start = kin.joint_vector(robot.start_configuration())
    result = kin.ik(pose, seed=start, rest=start)
    assert result.ok
    return result.q


@pytest.mark.parametrize(("arm", "start", "end"), [
    ("left_arm", PICK, (0.45, 0.25, 0.15, 180.0, 0.0, 120.0)),
    ("panda_arm", (0.4, 0.0, 0.4, 180.0, 0.0, 0.0), (0.5, 0.1, 0.3, 180.0, 20.0, 30.0)),
])
def test_ik_follows_a_straight_path_within_1_mm_and_1_degree(
        request: pytest.FixtureRequest, arm: str, start: tuple[float, ...],
        end: tuple[float, ...]) -> None:
    kin: ChainKinematics = request.getfixturevalue(arm)
    a, b = cvector_to_matrix(start), cvector_to_matrix(end)
    path = straight_path(a, b)
    fractions = sample_fractions(path)
    solution = solve_path(kin, [path.pose_at(s) for s in fractions], _reach(kin, a), fractions)
    assert solution.ok and solution.fraction == 1.0 and solution.reason == ""
    assert len(solution.joints) == len(fractions)
    for s, q in zip(fractions, solution.joints, strict=True):
        reached, ideal = kin.fk(q), path.pose_at(s)
        assert np.linalg.norm(reached[:3, 3] - ideal[:3, 3]) < 1e-3
        assert angular_distance(reached[:3, :3], ideal[:3, :3]) < math.radians(1)
    for p, q in zip(solution.joints, solution.joints[1:], strict=False):
        assert np.abs(np.subtract(q, p)).max() <= math.radians(10)


@pytest.mark.parametrize(("arm", "start", "via", "end"), [
    ("left_arm", PICK, (0.45, 0.25, 0.10), (0.40, 0.30, 0.10, 180.0, 0.0, 90.0)),
    ("panda_arm", (0.4, 0.0, 0.4, 180.0, 0.0, 0.0), (0.45, 0.05, 0.45),
     (0.4, 0.1, 0.4, 180.0, 0.0, 45.0)),
])
def test_ik_follows_an_arc_within_1_mm(request: pytest.FixtureRequest, arm: str,
                                       start: tuple[float, ...], via: tuple[float, ...],
                                       end: tuple[float, ...]) -> None:
    left_arm: ChainKinematics = request.getfixturevalue(arm)
    a, b = cvector_to_matrix(start), cvector_to_matrix(end)
    arc = arc_path(a, via, b)
    fractions = sample_fractions(arc)
    solution = solve_path(left_arm, [arc.pose_at(s) for s in fractions], _reach(left_arm, a),
                          fractions)
    assert solution.ok
    assert arc.centre is not None
    for s, q in zip(fractions, solution.joints, strict=True):
        reached = left_arm.fk(q)
        assert np.linalg.norm(reached[:3, 3] - arc.position_at(s)) < 1e-3
        # and on the circle itself, not only near the sample
        assert abs(np.linalg.norm(reached[:3, 3] - arc.centre) - arc.radius) < 1e-3


def test_a_path_through_an_unreachable_region_reports_its_feasible_fraction(
        left_arm: ChainKinematics) -> None:
    a, b = cvector_to_matrix(PICK), cvector_to_matrix((0.40, 0.20, 0.90, 180.0, 0.0, 90.0))
    path = straight_path(a, b)
    fractions = sample_fractions(path)
    solution = solve_path(left_arm, [path.pose_at(s) for s in fractions],
                          _reach(left_arm, a), fractions)
    assert not solution.ok
    assert 0.0 < solution.fraction < 1.0
    assert solution.fraction in fractions
    assert len(solution.joints) == fractions.index(solution.fraction) + 1
    assert "% of the path" in solution.reason
    last = left_arm.fk(solution.joints[-1])  # the last feasible sample is on the path
    assert np.linalg.norm(last[:3, 3] - path.pose_at(solution.fraction)[:3, 3]) < 1e-3


def test_follower_poses_keep_the_relative_pose() -> None:
    x = cvector_to_matrix((0.0, -0.3, 0.0, 0.0, 0.0, 180.0))
    master = [cvector_to_matrix((0.4, 0.1 * k, 0.2, 180.0, 0.0, 10.0 * k)) for k in range(4)]
    for m, s in zip(master, follower_poses(master, x), strict=True):
        np.testing.assert_allclose(np.linalg.inv(m) @ s, x, atol=1e-12)


def trapezoid(distance: float, velocity: float, acceleration: float) -> float:
    """Rest-to-rest time of one joint over `distance` (bang-coast-bang)."""
    if distance >= velocity * velocity / acceleration:
        return distance / velocity + velocity / acceleration
    return 2.0 * math.sqrt(distance / acceleration)


@settings(max_examples=60, deadline=None)
@given(st.floats(0.01, 3.0), st.integers(1, 40), st.floats(0.2, 3.0), st.floats(0.5, 20.0),
       st.floats(0.05, 1.0))
def test_the_duration_of_one_joint_is_the_trapezoidal_profile(
        distance: float, samples: int, velocity: float, acceleration: float,
        scale: float) -> None:
    path = [(distance * k / samples, 0.0) for k in range(samples + 1)]
    limits = [JointLimits(velocity, acceleration, 10 * acceleration), JointLimits(1, 1, 1)]
    expected = trapezoid(distance, velocity * scale, acceleration)
    assert path_duration(path, limits, speed_scale=scale) == pytest.approx(expected, rel=1e-9)


def test_the_cartesian_speed_limit_bounds_the_duration() -> None:
    path = [(0.001 * k,) for k in range(101)]  # 0.1 rad, fast joint
    limits = [JointLimits(10.0, 100.0, 1000.0)]
    free = path_duration(path, limits)
    limited = path_duration(path, limits, cartesian_length=0.5, speed_limit=0.1)
    assert free == pytest.approx(trapezoid(0.1, 10.0, 100.0))
    assert limited >= 0.5 / 0.1  # the TCP's 0.5 m at 0.1 m/s
    assert path_duration(path, limits, 0.5, 0.1, speed_scale=0.5) > limited
    assert path_duration([(0.0,), (0.0,)], limits, 0.0, 0.1) == 0.0
