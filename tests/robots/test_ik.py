"""Inverse kinematics: accuracy, limits, determinism, failure reporting, and a property."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from rdsl.robots.kinematics import (
    ORIENTATION_TOLERANCE_RAD,
    POSITION_TOLERANCE_M,
    ChainKinematics,
)
from rdsl.robots.model import RobotModel


def _errors(kin: ChainKinematics, q: np.ndarray, target: np.ndarray) -> tuple[float, float]:
    reached = kin.fk(q)
    position = float(np.linalg.norm(reached[:3, 3] - target[:3, 3]))
    angle = float(np.linalg.norm(pin.log3(reached[:3, :3].T @ target[:3, :3])))
    return position, angle


def _start(robot: RobotModel, kin: ChainKinematics) -> np.ndarray:
    values = robot.start_configuration()
    return np.array([values[j] for j in kin.joint_names])


@pytest.mark.parametrize(("robot_name", "group"), [
    ("yumi", "left_arm"), ("yumi", "right_arm"), ("panda", "panda_arm")])
def test_ik_from_the_start_state_reaches_random_targets(
    request: pytest.FixtureRequest, robot_name: str, group: str
) -> None:
    robot: RobotModel = request.getfixturevalue(robot_name)
    kin = ChainKinematics(robot, group)
    start = _start(robot, kin)
    rng = np.random.default_rng(11)
    for _ in range(25):
        target = kin.fk(rng.uniform(kin.lower, kin.upper))
        result = kin.ik(target, start, start)
        assert result.ok
        position, angle = _errors(kin, result.q, target)
        assert position < POSITION_TOLERANCE_M and angle < ORIENTATION_TOLERANCE_RAD
        assert math.isclose(position, result.position_error_m, abs_tol=1e-9)
        assert np.all(result.q >= kin.lower) and np.all(result.q <= kin.upper)


def test_ik_is_deterministic(left_arm: ChainKinematics, yumi: RobotModel) -> None:
    start = _start(yumi, left_arm)
    rng = np.random.default_rng(5)
    targets = [left_arm.fk(rng.uniform(left_arm.lower, left_arm.upper)) for _ in range(10)]
    first = [left_arm.ik(t, start, start).q for t in targets]
    fresh = ChainKinematics(yumi, "left_arm")  # a second instance: no hidden state either
    for _ in range(2):
        again = [fresh.ik(t, start, start).q for t in targets]
        assert all(np.array_equal(a, b) for a, b in zip(first, again, strict=True))


def test_rest_pull_resolves_redundancy_toward_rest(left_arm: ChainKinematics,
                                                   yumi: RobotModel) -> None:
    ready = np.array([yumi.groups["left_arm"].states["ready"][j] for j in left_arm.joint_names])
    target = left_arm.fk(ready)
    seed = left_arm.clamp(ready + np.array([0.3, -0.2, 0.4, 0.1, -0.3, 0.2, 0.1]))
    result = left_arm.ik(target, seed, rest=ready)
    assert result.ok
    # A 7-joint arm has a one-dimensional family of solutions; the pull makes the solver
    # end closer to `rest` than where it started.
    assert np.linalg.norm(result.q - ready) < np.linalg.norm(seed - ready)


def test_seeded_with_the_solution_needs_no_iteration(left_arm: ChainKinematics) -> None:
    q = np.radians([10.0, -40.0, 20.0, 30.0, 40.0, 20.0, 10.0])
    result = left_arm.ik(left_arm.fk(q), q, q)
    assert result.ok and result.iterations == 0 and np.array_equal(result.q, q)


def test_unreachable_target_is_not_ok(left_arm: ChainKinematics, yumi: RobotModel) -> None:
    target = np.eye(4)
    target[:3, 3] = [1.5, 0.2, 0.3]  # far beyond the arm's reach of about 0.6 m
    start = _start(yumi, left_arm)
    result = left_arm.ik(target, start, start)
    assert not result.ok
    assert result.position_error_m > 0.5
    position, angle = _errors(left_arm, result.q, target)  # the errors are those of q
    assert math.isclose(position, result.position_error_m, rel_tol=1e-9)
    assert math.isclose(angle, result.orientation_error_rad, rel_tol=1e-6, abs_tol=1e-9)
    assert np.all(result.q >= left_arm.lower) and np.all(result.q <= left_arm.upper)


@settings(max_examples=40, deadline=None,
          suppress_health_check=[HealthCheck.function_scoped_fixture])
@given(data=st.data())
def test_property_ik_from_a_nearby_seed_reaches_fk_of_random_q(
    left_arm: ChainKinematics, data: st.DataObject
) -> None:
    q = np.array([
        data.draw(st.floats(float(lo), float(hi), allow_nan=False), label=f"q{i}")
        for i, (lo, hi) in enumerate(zip(left_arm.lower, left_arm.upper, strict=True))
    ])
    noise = np.array(data.draw(st.lists(st.floats(-0.1, 0.1), min_size=7, max_size=7),
                               label="seed offset"))
    target = left_arm.fk(q)
    result = left_arm.ik(target, left_arm.clamp(q + noise), q)
    assert result.ok
    position, angle = _errors(left_arm, result.q, target)
    assert position < POSITION_TOLERANCE_M and angle < ORIENTATION_TOLERANCE_RAD


def test_groups_without_a_tcp_have_no_chain_kinematics(yumi: RobotModel) -> None:
    for group in ("both_arms", "left_gripper"):
        with pytest.raises(ValueError, match="no tool centre point"):
            ChainKinematics(yumi, group)


def test_joint_vector_round_trip(left_arm: ChainKinematics, yumi: RobotModel) -> None:
    start = yumi.start_configuration("ready")
    q = left_arm.joint_vector(start)
    assert q.shape == (7,) and q[0] == start["yumi_joint_1_l"]
    assert left_arm.joint_values(q) == {j: start[j] for j in left_arm.joint_names}
    with pytest.raises(KeyError):
        left_arm.joint_vector({"yumi_joint_1_l": 0.0})
