"""The robot in PyBullet: mimic joints follow, FK agrees, collisions and images."""

from __future__ import annotations

import numpy as np
import pytest

from rdsl.backends.pybullet.simulator import CollisionChecker, Simulation, adjacent_links
from rdsl.robots.kinematics import ChainKinematics
from rdsl.robots.model import RobotModel


def test_a_gripper_command_drives_its_mimic_finger(yumi: RobotModel) -> None:
    with Simulation(yumi) as sim:
        sim.reset(yumi.start_configuration())
        sim.command(["gripper_l_joint"], [0.02], [0.0])
        for _ in range(240):
            sim.step()
        positions, _ = sim.joint_state()
    assert positions["gripper_l_joint"] == pytest.approx(0.02, abs=1e-5)
    assert positions["gripper_l_joint_m"] == pytest.approx(0.02, abs=1e-5)
    assert positions["gripper_r_joint_m"] == pytest.approx(0.0, abs=1e-5)  # not commanded
    assert sim.time == pytest.approx(1.0)


def test_pybullet_and_pinocchio_agree_on_the_tool_centre_point(yumi: RobotModel,
                                                                right_arm: ChainKinematics) -> None:
    kin = right_arm
    ready = yumi.start_configuration("ready")
    with CollisionChecker(yumi) as twin:
        twin.set_joints(ready)
        pose = twin.link_pose("yumi_tcp_r")
    assert np.allclose(pose, kin.fk(kin.joint_vector(ready)), atol=1e-6)


def test_collisions_between_the_arms_are_found_and_disabled_pairs_are_not(
        yumi: RobotModel) -> None:
    crossed = yumi.start_configuration() | {"yumi_joint_1_l": -1.5, "yumi_joint_1_r": 1.5}
    with CollisionChecker(yumi) as checker:
        assert checker.contacts(yumi.start_configuration("ready")) == set()
        found = checker.contacts(crossed)
    skip = yumi.disabled_collisions | adjacent_links(yumi)
    assert found and not any(frozenset(pair) in skip for pair in found)
    left = set(yumi.groups["left_arm"].links) | {"gripper_l_base"}
    assert any((a in left) != (b in left) for a, b in found)  # one link of each arm


def test_the_tiny_renderer_draws_the_robot(yumi: RobotModel) -> None:
    with Simulation(yumi) as sim:
        sim.reset(yumi.start_configuration())
        image = sim.render(160, 120)
    assert image.shape == (120, 160, 3) and image.dtype == np.uint8
    assert image.std() > 5  # not a blank background


def test_a_held_arm_stays_exactly_put_while_the_other_arm_moves(yumi: RobotModel) -> None:
    left = list(yumi.groups["left_arm"].joints) + ["gripper_l_joint"]
    right = list(yumi.groups["right_arm"].joints)
    start = yumi.start_configuration()
    with Simulation(yumi) as sim:
        sim.reset(start | {"gripper_l_joint": 0.025})
        left_slots, right_slots = sim.slots(left), sim.slots(right)
        assert sim.branches(left_slots).isdisjoint(sim.branches(right_slots))
        sim.hold(sim.branches(left_slots))
        assert sim.held_branches() == sim.branches(left_slots)
        for k in range(480):  # the right arm swings for 2 s
            swing = [start[j] + 0.8 * np.sin(k / 240 * 3) for j in right]
            sim.command_slots(right_slots, swing, [0.0] * len(right), False)
            sim.step()
        held, _ = sim.joint_state()
        assert all(held[j] == (start | {"gripper_l_joint": 0.025})[j] for j in left)
        assert abs(held["yumi_joint_1_r"] - start["yumi_joint_1_r"]) > 0.1
        sim.release(sim.branches(left_slots))
        sim.command(["yumi_joint_1_l"], [start["yumi_joint_1_l"] + 0.1], [0.0])
        for _ in range(240):
            sim.step()
        moved, _ = sim.joint_state()
    assert sim.held_branches() == frozenset()
    assert moved["yumi_joint_1_l"] == pytest.approx(start["yumi_joint_1_l"] + 0.1, abs=1e-4)
    assert moved["yumi_joint_2_l"] == pytest.approx(start["yumi_joint_2_l"], abs=1e-4)
