"""Timed joint paths tracked in a real PyBullet simulation of the YuMi (the back end's
position controller, 1/240 s steps, no IK while stepping): the TCP measured by forward
kinematics of the simulated joints after every step."""

from __future__ import annotations

import math
from collections.abc import Iterator, Sequence

import numpy as np
import pytest

from rdsl.backends.planning.model_planner import ModelPlanner, model_planner_for
from rdsl.backends.planning.paths import arc_path, straight_path
from rdsl.backends.pybullet.path_checks import (
    Motion,
    closest_approach,
    distance_from_path,
    finished_step,
    pose_error,
    track,
)
from rdsl.backends.pybullet.paths import (
    motion_limits,
    timed_follow,
    timed_path,
    timed_via,
    together,
)
from rdsl.backends.pybullet.simulator import Simulation
from rdsl.ir.poses import cvector_to_matrix
from rdsl.ir.vectors import CVectorValue
from rdsl.robots.model import RobotModel
from tests.backends.pybullet.test_paths import PICK, RIGHT_PICK, at, joints_of, plan


@pytest.fixture(scope="module")
def planner(yumi: RobotModel) -> ModelPlanner:
    return model_planner_for(yumi)


@pytest.fixture(scope="module")
def sim(yumi: RobotModel) -> Iterator[Simulation]:
    with Simulation(yumi) as simulation:
        yield simulation


def reset(sim: Simulation, planner: ModelPlanner, **arms: Sequence[float]) -> None:
    state = planner.model.start_configuration()
    for arm, q in arms.items():
        state.update(zip(joints_of(planner, arm), q, strict=True))
    sim.reset(state)


@pytest.mark.parametrize("kind", ["moveLinear", "moveArc"])
def test_a_tracked_path_stays_within_1_mm_of_the_ideal_path_at_every_step(
        sim: Simulation, planner: ModelPlanner, kind: str) -> None:
    start = at(planner, "left_arm", PICK)
    end = (0.40, 0.30, 0.20, 180.0, 0.0, 120.0)
    via = (0.46, 0.25, 0.14)
    fields = {"vias": (CVectorValue((*via, 0.0, 0.0, 0.0)),)} if kind == "moveArc" else {}
    planned = plan(planner, "left_arm", kind, start, end, **fields)
    assert planned.joint_path is not None
    timed = timed_path(planned.joint_path, planned.tcp_path,
                       motion_limits(planner.model, joints_of(planner, "left_arm"), kind))
    ideal = (straight_path(cvector_to_matrix(PICK), cvector_to_matrix(end))
             if kind == "moveLinear" else
             arc_path(cvector_to_matrix(PICK), via, cvector_to_matrix(end)))
    reset(sim, planner, left_arm=start)
    tracked = track(sim, [Motion(joints_of(planner, "left_arm"), timed)], extra=0.1)
    assert tracked.steps == math.ceil((timed.duration + 0.1) * 240 - 1e-9)
    kin = planner.kinematics("left_arm")
    deviations = [distance_from_path(ideal, kin.fk(q)[:3, 3]) for q in tracked.positions[0]]
    assert max(deviations) < 1e-3
    assert np.abs(tracked.positions[0][-1] - np.array(timed.target)).max() < 1e-4
    # it moved along the whole path (not standing at the start)
    travelled = np.linalg.norm(kin.fk(tracked.positions[0][-1])[:3, 3]
                               - kin.fk(start)[:3, 3])
    assert travelled > 0.1


def test_a_tracked_follower_keeps_the_offset_within_1_mm_and_half_a_degree(
        sim: Simulation, planner: ModelPlanner) -> None:
    left = at(planner, "left_arm", (0.40, 0.12, 0.20, 180.0, 0.0, 90.0))
    right = at(planner, "right_arm", (0.40, -0.12, 0.20, 180.0, 0.0, -90.0))
    kin_l, kin_r = planner.kinematics("left_arm"), planner.kinematics("right_arm")
    offset = np.linalg.inv(kin_l.fk(left)) @ kin_r.fk(right)
    master = plan(planner, "left_arm", "moveLinear", left, (0.45, 0.10, 0.32, 180.0, 10.0, 80))
    follower = plan(planner, "right_arm", "follow", right, None, master_path=master.tcp_path,
                    offset=offset, master_duration=master.duration)
    assert master.joint_path is not None and follower.joint_path is not None
    timed_m, timed_s = timed_follow(
        master.joint_path, master.tcp_path,
        motion_limits(planner.model, joints_of(planner, "left_arm"), "moveLinear"),
        follower.joint_path, follower.tcp_path,
        motion_limits(planner.model, joints_of(planner, "right_arm"), "follow"))
    reset(sim, planner, left_arm=left, right_arm=right)
    tracked = track(sim, [Motion(joints_of(planner, "left_arm"), timed_m),
                          Motion(joints_of(planner, "right_arm"), timed_s)], extra=0.05)
    errors = [pose_error(kin_r.fk(qs), kin_l.fk(qm) @ offset)
              for qm, qs in zip(*tracked.positions, strict=True)]
    assert max(e[0] for e in errors) < 1e-3
    assert max(e[1] for e in errors) < math.radians(0.5)
    moved = kin_r.fk(tracked.positions[1][-1])[:3, 3] - kin_r.fk(right)[:3, 3]
    assert np.linalg.norm(moved) > 0.1


def test_a_together_step_starts_and_ends_within_one_step(
        sim: Simulation, planner: ModelPlanner) -> None:
    left = at(planner, "left_arm", PICK)
    right = at(planner, "right_arm", RIGHT_PICK)
    line = plan(planner, "left_arm", "moveLinear", left, (0.42, 0.22, 0.14, 180.0, 0.0, 90.0))
    vias = ((0.45, -0.30, 0.20, 180.0, 0.0, -90.0), (0.35, -0.35, 0.15, 180.0, 0.0, -60.0))
    via = plan(planner, "right_arm", "moveVia", right, (0.40, -0.25, 0.10, 180.0, 0.0, -90.0),
               vias=tuple(CVectorValue(v) for v in vias))
    assert line.joint_path is not None and via.joint_path is not None
    assert via.tcp_path is not None
    timed_line = timed_path(line.joint_path, line.tcp_path,
                            motion_limits(planner.model, joints_of(planner, "left_arm"),
                                          "moveLinear"))
    timed_via_path = timed_via(via.joint_path, via.tcp_path, via.via_poses,
                               motion_limits(planner.model, joints_of(planner, "right_arm"),
                                             "moveVia"), planner.kinematics("right_arm").fk)
    assert timed_via_path.duration - timed_line.duration > 0.5  # far apart unscaled
    step = together([timed_line, timed_via_path])
    reset(sim, planner, left_arm=left, right_arm=right)
    tracked = track(sim, [Motion(joints_of(planner, "left_arm"), step[0]),
                          Motion(joints_of(planner, "right_arm"), step[1])], extra=0.3)
    starts, ends = [], []
    end_step = math.ceil(timed_via_path.duration * 240 - 1e-9) - 1
    for positions, velocities, begin, target in zip(
            tracked.positions, tracked.velocities, (left, right),
            (timed_line.target, timed_via_path.target), strict=True):
        moved = np.flatnonzero(np.abs(positions - np.array(begin)).max(axis=1) > 1e-9)
        starts.append(int(moved[0]))
        ends.append(finished_step(positions, velocities, target, end_step, math.inf))
    assert starts[0] == starts[1] == 0
    assert abs(ends[0] - ends[1]) <= 1 and ends[0] < len(tracked.positions[0])
    # the simulated right arm passes each via within 1 mm
    kin = planner.kinematics("right_arm")
    tcp = np.array([kin.fk(q)[:3, 3] for q in tracked.positions[1]])
    for v in vias:
        assert closest_approach(tcp, v[:3]) < 1e-3
    assert closest_approach(tcp, (9.0, 9.0, 9.0)) > 1.0
