"""ruckig trajectories: time-optimal within the limits, every joint arriving at the same time."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rdsl.backends.planning.trajectory import JointTrajectory, rest_to_rest_duration
from rdsl.robots.limits import JointLimits, joint_limits
from rdsl.robots.model import RobotModel

ARM = [JointLimits(3.14, 6.28, 62.8)] * 4 + [JointLimits(6.98, 13.96, 139.6)] * 3
angles = st.lists(st.floats(-2.5, 2.5), min_size=7, max_size=7)


@settings(max_examples=60, deadline=None)
@given(angles, angles)
def test_all_joints_arrive_together_within_the_limits(start: list[float],
                                                      target: list[float]) -> None:
    trajectory = JointTrajectory(ARM, start, target)
    moving = [i for i in range(7) if abs(target[i] - start[i]) > 1e-3]
    if not moving:
        return
    duration = trajectory.duration
    # no joint can arrive faster than its velocity limit allows
    assert all(duration >= abs(target[i] - start[i]) / ARM[i].velocity - 1e-9 for i in moving)
    assert trajectory.sample(duration)[0] == pytest.approx(target, abs=1e-9)
    assert trajectory.sample(0.0)[0] == pytest.approx(start, abs=1e-9)
    # synchronised: shortly before the end every moving joint is still on its way
    before, _ = trajectory.sample(0.97 * duration)
    assert all(abs(before[i] - target[i]) > 1e-12 for i in moving)
    times = np.linspace(0.0, duration, 200)
    velocities = np.array([trajectory.sample(t)[1] for t in times])
    limits = np.array([lim.velocity for lim in ARM])
    assert (np.abs(velocities) <= limits + 1e-6).all()
    accelerations = np.diff(velocities, axis=0) / (times[1] - times[0])
    assert (np.abs(accelerations) <= np.array([lim.acceleration for lim in ARM]) * 1.01).all()


def test_time_optimal_for_one_joint() -> None:
    """A long single-joint move cruises at the velocity limit: T = d/v + v/a + a/j."""
    lim = JointLimits(1.0, 2.0, 20.0)
    duration = rest_to_rest_duration({"j": lim}, ["j"], [0.0], [3.0])
    assert duration == pytest.approx(3.0 / 1.0 + 1.0 / 2.0 + 2.0 / 20.0, rel=1e-6)


def test_no_motion_takes_no_time() -> None:
    trajectory = JointTrajectory(ARM, [0.1] * 7, [0.1] * 7)
    assert trajectory.duration == 0.0
    assert trajectory.sample(5.0) == ([0.1] * 7, [0.0] * 7)


def test_a_start_velocity_above_the_limit_is_clipped() -> None:
    trajectory = JointTrajectory([JointLimits(1.0, 2.0, 20.0)], [0.0], [0.5], [3.0])
    assert trajectory.sample(trajectory.duration)[0] == pytest.approx([0.5])


def test_panda_uses_the_published_franka_limits(panda: RobotModel) -> None:
    limits = joint_limits(panda)
    assert [limits[f"panda_joint{i}"].acceleration for i in range(1, 8)] == [
        15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0]
    assert [limits[f"panda_joint{i}"].jerk for i in range(1, 8)] == [
        7500.0, 3750.0, 5000.0, 6250.0, 7500.0, 10000.0, 10000.0]
    assert limits["panda_joint1"].velocity == pytest.approx(panda.joints["panda_joint1"].velocity)


def test_yumi_limits_follow_the_documented_rule(yumi: RobotModel) -> None:
    limits = joint_limits(yumi)
    for name in yumi.groups["left_arm"].joints:
        velocity = yumi.joints[name].velocity
        assert limits[name] == JointLimits(velocity, 2 * velocity, 20 * velocity)
    assert limits["gripper_l_joint"].acceleration == 0.5
    assert all(math.isfinite(lim.jerk) and lim.jerk > 0 for lim in limits.values())
