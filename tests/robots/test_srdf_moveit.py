"""SRDFs as MoveIt reads them, on a small hand-written robot: virtual and passive joints
named by groups and states, groups listed joint by joint that form a chain, groups that
cannot move, and the hints for SRDFs written for pinocchio."""

from __future__ import annotations

from pathlib import Path

import pytest

from rdsl.api import check_source
from rdsl.backends.planning.model_planner import model_planner_for
from rdsl.backends.planning.planner import PlanningError
from rdsl.robots.errors import RobotLoadError
from rdsl.robots.library import load_robot_files
from rdsl.robots.model import RobotModel

LIMIT = '<limit lower="-2" upper="2" effort="1" velocity="1"/>'
URDF = f"""<?xml version="1.0"?>
<robot name="rover">
  <link name="base"/><link name="l1"/><link name="l2"/><link name="l3"/><link name="tool"/>
  <link name="head"/><link name="finger1"/><link name="finger2"/><link name="wheel"/>
  <joint name="j1" type="revolute"><parent link="base"/><child link="l1"/>{LIMIT}</joint>
  <joint name="j2" type="revolute"><parent link="l1"/><child link="l2"/>{LIMIT}</joint>
  <joint name="j3" type="continuous"><parent link="l2"/><child link="l3"/>
    <axis xyz="0 0 1"/></joint>
  <joint name="tool_joint" type="fixed"><parent link="l3"/><child link="tool"/>
    <origin xyz="0 0 0.1"/></joint>
  <joint name="pan" type="revolute"><parent link="base"/><child link="head"/>{LIMIT}</joint>
  <joint name="f1" type="prismatic"><parent link="tool"/><child link="finger1"/>
    <limit lower="0" upper="0.04" effort="1" velocity="1"/></joint>
  <joint name="f2" type="prismatic"><parent link="tool"/><child link="finger2"/>
    <limit lower="0" upper="0.04" effort="1" velocity="1"/><mimic joint="f1"/></joint>
  <joint name="wheel_joint" type="continuous"><parent link="base"/><child link="wheel"/>
  </joint>
</robot>
"""
SRDF = """<?xml version="1.0"?>
<robot name="rover">
  <virtual_joint name="world_joint" type="planar" parent_frame="odom" child_link="base"/>
  <passive_joint name="world_joint"/>
  <passive_joint name="wheel_joint"/>
  <group name="base"><joint name="world_joint"/></group>
  <group name="wheels"><joint name="wheel_joint"/></group>
  <group name="arm"><joint name="j1"/><joint name="j3"/><joint name="j2"/>
    <joint name="tool_joint"/></group>
  <group name="pan_and_arm"><joint name="pan"/><joint name="j1"/></group>
  <group name="hand"><joint name="f1"/><joint name="f2"/></group>
  <group name="finger"><link name="finger1"/></group>
  <group name="everything"><group name="base"/><group name="arm"/></group>
  <group_state name="up" group="arm">
    <joint name="j1" value="0.5"/><joint name="j2" value="-0.5"/><joint name="j3" value="7"/>
  </group_state>
  <group_state name="parked" group="everything">
    <joint name="world_joint" value="1 2 0.5"/>
    <joint name="j1" value="0"/><joint name="j2" value="0"/><joint name="j3" value="0"/>
  </group_state>
  <group_state name="open" group="hand">
    <joint name="f1" value="0.04"/><joint name="f2" value="0.04"/>
  </group_state>
  <group_state name="free" group="wheels"><joint name="wheel_joint" value="0"/></group_state>
</robot>
"""


def write(folder: Path, urdf: str = URDF, srdf: str = SRDF) -> tuple[Path, Path]:
    (folder / "rover.urdf").write_text(urdf)
    (folder / "rover.srdf").write_text(srdf)
    return folder / "rover.urdf", folder / "rover.srdf"


@pytest.fixture(scope="module")
def rover(tmp_path_factory: pytest.TempPathFactory) -> RobotModel:
    return load_robot_files(*write(tmp_path_factory.mktemp("rover")))


def test_groups_and_passive_joints_may_name_the_virtual_joint(rover: RobotModel) -> None:
    assert rover.passive_joints == frozenset({"world_joint", "wheel_joint"})
    base = rover.groups["base"]
    assert base.joints == () and not base.can_move
    assert base.other_joints == ("world_joint",) and base.links == ("base",)
    assert "wheel_joint" not in rover.actuated_joints  # passive: never in a JVector
    assert rover.groups["wheels"].other_joints == ("wheel_joint",)


def test_states_may_set_virtual_passive_and_mimic_joints_which_are_ignored(
        rover: RobotModel) -> None:
    assert rover.groups["everything"].states["parked"] == {"j1": 0.0, "j2": 0.0, "j3": 0.0}
    assert rover.groups["hand"].states["open"] == {"f1": 0.04}
    assert rover.groups["wheels"].states["free"] == {}


def test_a_joint_list_on_one_path_is_a_chain_with_a_tcp(rover: RobotModel) -> None:
    arm = rover.groups["arm"]
    assert arm.joints == ("j1", "j2", "j3")  # tree order, whatever the SRDF's order
    assert arm.is_chain and arm.chains == (("base", "tool"),) and arm.tcp_link == "tool"
    assert "arm" in rover.chain_groups()
    finger = rover.groups["finger"]  # a link adds its parent joint: one prismatic joint
    assert finger.is_chain and finger.tcp_link == "finger1"


def test_joints_that_branch_or_do_not_move_are_no_chain(rover: RobotModel) -> None:
    for name in ("pan_and_arm", "hand", "base", "wheels"):
        group = rover.groups[name]
        assert not group.is_chain and group.tcp_link is None, name


def test_a_chain_of_joints_offers_cartesian_motions(rover: RobotModel) -> None:
    # within the arm's reach (0.1 m around j1): the check does not refuse the target
    result = check_source("arm.moveTo([0.05, 0, 0.05, 0, 0, 0])\narm.moveTo(<10, 20, 400>)\n"
                          "hand.moveTo([0.05, 0, 0.05, 0, 0, 0])\n", rover, "p.rdsl")
    assert [(d.span.line, d.code) for d in result.diagnostics] == [(3, "no-matching-overload")]
    far = check_source("arm.moveTo([0.1, 0, 0.2, 0, 0, 0])\n", rover, "p.rdsl")
    assert [d.code for d in far.diagnostics] == ["unreachable-pose"]  # a chain, so checked


def test_a_motion_of_a_group_that_cannot_move_is_reported_at_the_call(
        rover: RobotModel) -> None:
    result = check_source("arm.up()\nbase.moveTo(<1>)\nwheels.free()\n"
                          "finger is Part\nbase is Part\nvoid Part.go()\n"
                          "    Part.moveTo(<0.01>)\n",
                          rover, "p.rdsl")
    found = [(d.span.line, d.span.col, d.code, d.message) for d in result.diagnostics]
    assert found == [
        (2, 1, "component-cannot-move",
         "base cannot move: its SRDF group has no actuated joint (world_joint is a virtual "
         "joint of the SRDF, and rdsl never moves the robot's base)"),
        (3, 1, "component-cannot-move",
         "wheels cannot move: its SRDF group has no actuated joint (wheel_joint is passive)"),
        (7, 5, "component-cannot-move",
         "base (a member of Part) cannot move: its SRDF group has no actuated joint "
         "(world_joint is a virtual joint of the SRDF, and rdsl never moves the robot's "
         "base)"),
    ]


def diagnostics(folder: Path, srdf: str) -> list[tuple[int, str, str]]:
    with pytest.raises(RobotLoadError) as caught:
        load_robot_files(*write(folder, srdf=srdf))
    return [(d.span.line, d.code, d.message) for d in caught.value.diagnostics]


def test_a_virtual_joint_of_an_unknown_type_or_with_a_urdf_name_is_an_error(
        tmp_path: Path) -> None:
    srdf = SRDF.replace('type="planar"', 'type="wobbly"').replace(
        '<passive_joint name="wheel_joint"/>',
        '<virtual_joint name="j1" type="fixed" parent_frame="w" child_link="base"/>')
    assert [(line, code) for line, code, _ in diagnostics(tmp_path, srdf)] == [
        (3, "robot-srdf"), (5, "robot-srdf")]
    messages = [m for _, _, m in diagnostics(tmp_path, srdf)]
    assert "type 'wobbly'; MoveIt knows fixed, floating, planar" in messages[0]
    assert "virtual_joint 'j1' has the name of a joint of the URDF" in messages[1]


def warnings(folder: Path, srdf: str) -> list[tuple[int, str, str]]:
    """The warnings of a robot that loads (what it names wrong is skipped)."""
    model = load_robot_files(*write(folder, srdf=srdf))
    return [(d.span.line, d.code, d.message) for d in model.warnings]


def test_a_state_value_for_a_fixed_joint_is_skipped(tmp_path: Path) -> None:
    srdf = SRDF.replace('<joint name="j3" value="7"/>',
                        '<joint name="j3" value="7"/><joint name="tool_joint" value="0"/>', 1)
    ((line, code, message),) = warnings(tmp_path, srdf)
    assert (line, code) == (15, "robot-state-other-joint") and "sets tool_joint," in message


def test_root_joint_written_for_pinocchio_gets_a_hint(tmp_path: Path) -> None:
    srdf = SRDF.replace('<joint name="world_joint"/></group>',
                        '<joint name="root_joint"/></group>')
    (line, code, message), state = warnings(tmp_path, srdf)
    assert state[:2] == (18, "robot-state-other-joint")  # world_joint: no longer in `base`
    assert (line, code) == (6, "robot-unknown-joint")
    assert message == (
        "group 'base' names joint 'root_joint', which the URDF does not have; 'root_joint' is "
        "the name pinocchio gives the free-flyer joint it adds to a floating base: a MoveIt "
        "SRDF declares it as a <virtual_joint>; it is skipped, as MoveIt skips it")


def test_the_library_robots_keep_their_components(yumi: RobotModel, panda: RobotModel) -> None:
    """The new chain rule adds no Cartesian motions to the grippers and hands."""
    assert yumi.chain_groups() == ("left_arm", "right_arm")
    assert panda.chain_groups() == ("panda_arm", "panda_arm_hand")
    assert all(g.can_move for g in (*yumi.groups.values(), *panda.groups.values()))


def test_a_group_without_kinematics_is_a_planning_error_not_a_traceback(
        rover: RobotModel) -> None:
    planner = model_planner_for(rover)
    with pytest.raises(PlanningError) as caught:
        planner.kinematics("hand")
    assert caught.value.message == ("no kinematics for hand: group 'hand' has no tool centre "
                                    "point (it is not a single chain)")
    arm = planner.kinematics("arm")  # a continuous joint in a joint-list chain
    assert arm.continuous.tolist() == [False, False, True]
    result = arm.ik(arm.fk([0.3, -0.2, 5.0]), seed=[0.25, -0.25, 4.5])
    assert result.ok and abs(result.q[2] - 4.5) <= 3.1416
