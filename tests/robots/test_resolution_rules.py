"""Group resolution rules on a small hand-written robot (every SRDF member kind)."""

from __future__ import annotations

import math
from pathlib import Path

import pytest

from rdsl.robots.library import load_robot_files
from rdsl.robots.model import RobotModel

LIMIT = '<limit lower="-1" upper="1" effort="1" velocity="1"/>'
URDF = f"""<?xml version="1.0"?>
<robot name="toy">
  <link name="base"/><link name="l1"/><link name="l2"/><link name="l3"/><link name="tool"/>
  <link name="caster"/><link name="finger1"/><link name="finger2"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>{LIMIT}</joint>
  <joint name="j2" type="continuous"><parent link="l1"/><child link="l2"/></joint>
  <joint name="j3" type="prismatic"><parent link="l2"/><child link="l3"/>{LIMIT}</joint>
  <joint name="tool_joint" type="fixed"><parent link="l3"/><child link="tool"/></joint>
  <joint name="caster_joint" type="continuous"><parent link="base"/><child link="caster"/></joint>
  <joint name="f1" type="prismatic"><parent link="l3"/><child link="finger1"/>
    <limit lower="0" upper="0.04" effort="1" velocity="1"/></joint>
  <joint name="f2" type="prismatic"><parent link="l3"/><child link="finger2"/>
    <limit lower="0" upper="0.04" effort="1" velocity="1"/><mimic joint="f1" multiplier="-1"/>
  </joint>
</robot>
"""
SRDF = """<?xml version="1.0"?>
<robot name="toy">
  <group name="everything"><group name="hand"/><group name="arm"/></group>
  <group name="arm"><chain base_link="base" tip_link="tool"/></group>
  <group name="hand"><link name="finger2"/><link name="finger1"/></group>
  <group name="listed"><joint name="j3"/><joint name="j1"/><joint name="caster_joint"/></group>
  <group_state name="up" group="arm">
    <joint name="j1" value="0.5"/><joint name="j2" value="7"/><joint name="j3" value="0.1"/>
  </group_state>
  <group_state name="open" group="hand"><joint name="f1" value="0.04"/></group_state>
  <end_effector name="gripper" parent_link="l3" group="hand"/>
  <passive_joint name="caster_joint"/>
</robot>
"""


@pytest.fixture(scope="module")
def toy(tmp_path_factory: pytest.TempPathFactory) -> RobotModel:
    folder: Path = tmp_path_factory.mktemp("toy")
    (folder / "toy.urdf").write_text(URDF)
    (folder / "toy.srdf").write_text(SRDF)
    return load_robot_files(folder / "toy.urdf", folder / "toy.srdf")


def test_chain_order_and_joint_kinds(toy: RobotModel) -> None:
    arm = toy.groups["arm"]
    assert arm.joints == ("j1", "j2", "j3")  # the fixed tool joint is not actuated
    assert toy.group_joint_types("arm") == ("revolute", "continuous", "prismatic")
    assert arm.tcp_link == "tool"  # no end effector names `arm` as parent_group: chain tip
    assert toy.joints["j2"].lower == -math.inf and toy.joints["j2"].upper == math.inf


def test_links_add_their_parent_joint_and_mimics_are_excluded(toy: RobotModel) -> None:
    hand = toy.groups["hand"]
    assert hand.joints == ("f1",)
    assert hand.links == ("finger1", "finger2")  # tree order, not SRDF order
    assert toy.joints["f2"].mimic == "f1" and toy.joints["f2"].mimic_multiplier == -1.0


def test_joint_lists_are_in_tree_order_and_passive_joints_excluded(toy: RobotModel) -> None:
    assert toy.groups["listed"].joints == ("j1", "j3")
    assert "caster_joint" not in toy.actuated_joints
    assert toy.passive_joints == frozenset({"caster_joint"})
    assert not toy.groups["listed"].is_chain and toy.groups["listed"].tcp_link is None


def test_subgroups_declared_later_and_in_listed_order(toy: RobotModel) -> None:
    everything = toy.groups["everything"]
    assert everything.subgroups == ("hand", "arm")
    assert everything.joints == ("f1", "j1", "j2", "j3")
    assert everything.is_chain and everything.tcp_link == "tool"  # exactly one chain


def test_default_start_state_without_home(toy: RobotModel) -> None:
    assert toy.default_start_state == "up"  # no `home`: the first group_state
    start = toy.start_configuration()
    assert start == {"j1": 0.5, "j2": 7.0, "j3": 0.1, "f1": 0.0}
    assert (toy.end_effectors[0].name, toy.end_effectors[0].parent_group) == ("gripper", None)
