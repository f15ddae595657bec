"""Model resolution: joint order, TCPs, subgroups, states, start configuration, overlap."""

from __future__ import annotations

import math

from rdsl.robots.library import ROBOT_NAMES, load_robot
from rdsl.robots.model import RobotModel

ARM_ORDER = ("1", "2", "7", "3", "4", "5", "6")


def test_library_names() -> None:
    assert ROBOT_NAMES == ("yumi", "panda")
    assert all(load_robot(name).groups for name in ROBOT_NAMES)


def test_yumi_groups_in_srdf_order(yumi: RobotModel) -> None:
    assert list(yumi.groups) == [
        "left_arm", "right_arm", "left_gripper", "right_gripper", "both_arms"]
    assert yumi.base_link == "yumi_body"
    assert yumi.default_start_state == "home"


def test_yumi_arm_chains_in_physical_order(yumi: RobotModel) -> None:
    for side, arm in (("l", "left_arm"), ("r", "right_arm")):
        g = yumi.groups[arm]
        assert g.joints == tuple(f"yumi_joint_{k}_{side}" for k in ARM_ORDER)
        assert g.tcp_link == f"yumi_tcp_{side}"
        assert g.is_chain and g.chains == (("yumi_body", f"yumi_tcp_{side}"),)
        assert yumi.group_joint_types(arm) == ("revolute",) * 7
        assert g.links[0] == f"yumi_link_1_{side}" and g.links[-1] == f"yumi_tcp_{side}"


def test_yumi_both_arms_is_left_then_right(yumi: RobotModel) -> None:
    g = yumi.groups["both_arms"]
    assert len(g.joints) == 14
    assert g.joints == yumi.groups["left_arm"].joints + yumi.groups["right_arm"].joints
    assert g.subgroups == ("left_arm", "right_arm")
    assert not g.is_chain and g.tcp_link is None and len(g.chains) == 2
    for state in ("home", "ready"):
        both = g.states[state]
        assert list(both) == list(g.joints)
        arms = yumi.groups["left_arm"].states[state] | yumi.groups["right_arm"].states[state]
        assert both == arms


def test_yumi_grippers_exclude_the_mimic_finger(yumi: RobotModel) -> None:
    for side in "lr":
        g = yumi.groups[f"{'left' if side == 'l' else 'right'}_gripper"]
        assert g.joints == (f"gripper_{side}_joint",)
        assert yumi.joints[f"gripper_{side}_joint_m"].mimic == f"gripper_{side}_joint"
        assert yumi.group_joint_types(g.name) == ("prismatic",)
        assert g.states == {"open": {f"gripper_{side}_joint": 0.025},
                            "close": {f"gripper_{side}_joint": 0.0}}
        assert g.tcp_link is None and not g.is_chain


def test_yumi_states_are_mirrored(yumi: RobotModel) -> None:
    flip = {"1", "7", "4", "6"}
    for state in ("home", "ready"):
        left = yumi.groups["left_arm"].states[state]
        right = yumi.groups["right_arm"].states[state]
        for k in ARM_ORDER:
            sign = -1.0 if k in flip else 1.0
            assert math.isclose(right[f"yumi_joint_{k}_r"], sign * left[f"yumi_joint_{k}_l"],
                                abs_tol=1e-9)


def test_yumi_end_effectors_collisions_virtual_joint(yumi: RobotModel) -> None:
    assert {(e.name, e.parent_link, e.group, e.parent_group) for e in yumi.end_effectors} == {
        ("left_hand", "yumi_tcp_l", "left_gripper", "left_arm"),
        ("right_hand", "yumi_tcp_r", "right_gripper", "right_arm"),
    }
    for joint in yumi.joints.values():  # every parent-child pair with shapes is disabled
        if joint.child_link.startswith("yumi_link") or joint.child_link.startswith("gripper"):
            assert frozenset((joint.parent_link, joint.child_link)) in yumi.disabled_collisions
    assert frozenset(("yumi_link_2_l", "yumi_link_2_r")) not in yumi.disabled_collisions
    (v,) = yumi.virtual_joints
    assert (v.parent_frame, v.child_link) == ("world", "yumi_body")
    assert yumi.passive_joints == frozenset()


def test_start_configuration_rule(yumi: RobotModel) -> None:
    home = yumi.start_configuration()
    assert set(home) == set(yumi.actuated_joints)
    assert len(home) == 16  # 14 arm joints and 2 finger joints; mimic fingers excluded
    assert home["yumi_joint_2_l"] == yumi.groups["left_arm"].states["home"]["yumi_joint_2_l"]
    assert home["gripper_l_joint"] == 0.0  # no gripper has `home`: 0 clamped into [0, 0.025]
    ready = yumi.start_configuration("ready")
    assert ready["yumi_joint_1_r"] == yumi.groups["right_arm"].states["ready"]["yumi_joint_1_r"]
    opened = yumi.start_configuration("open")
    assert opened["gripper_r_joint"] == 0.025 and opened["yumi_joint_2_l"] == 0.0
    try:
        yumi.start_configuration("hoem")
    except KeyError as exc:
        assert "hoem" in str(exc)
    else:
        raise AssertionError("an unknown state must not start silently at zero")


def test_zero_is_clamped_into_limits(panda: RobotModel) -> None:
    start = panda.start_configuration("open")  # the arm has no `open`: its joints start at 0
    # joint 4 of the Panda never reaches 0: Franka's upper limit is -4 degrees
    assert start["panda_joint4"] == panda.joints["panda_joint4"].upper == -0.0698
    assert start["panda_joint1"] == 0.0 and start["panda_finger_joint1"] == 0.04


def test_joints_overlap(yumi: RobotModel, panda: RobotModel) -> None:
    assert yumi.joints_overlap("both_arms", "left_arm")
    assert yumi.joints_overlap("right_arm", "both_arms")
    assert not yumi.joints_overlap("left_arm", "right_arm")
    assert not yumi.joints_overlap("left_arm", "left_gripper")
    assert panda.joints_overlap("panda_arm_hand", "panda_hand")
    assert not panda.joints_overlap("panda_arm", "panda_hand")


def test_panda_model(panda: RobotModel) -> None:
    assert list(panda.groups) == ["panda_arm", "panda_hand", "panda_arm_hand"]
    arm, hand, both = panda.groups.values()
    assert arm.joints == tuple(f"panda_joint{i}" for i in range(1, 8))
    assert hand.joints == ("panda_finger_joint1",)
    assert both.joints == arm.joints + hand.joints and both.subgroups == ("panda_arm", "panda_hand")
    assert arm.tcp_link == both.tcp_link == "panda_grasptarget"
    assert arm.is_chain and both.is_chain and not hand.is_chain
    assert set(arm.states) == {"ready", "extended"} and set(hand.states) == {"open", "close"}
    assert hand.states["open"] == {"panda_finger_joint1": 0.04}
    assert panda.default_start_state == "ready"
    assert panda.chain_groups() == ("panda_arm", "panda_arm_hand")
    assert panda.group_limits("panda_hand") == ((0.0, 0.04),)
