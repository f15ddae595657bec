"""The reach sphere of a chain (robots/reach.py) holds every pose forward kinematics gives,
and counts every movable joint on the path: a torso joint of another group, prismatic travel,
continuous joints; an unbounded joint makes the reach infinite."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from rdsl.robots.errors import RobotLoadError
from rdsl.robots.kinematics import ChainKinematics
from rdsl.robots.library import load_robot_files
from rdsl.robots.model import RobotModel
from rdsl.robots.reach import chain_reach, compute_reaches
from tests.robot_models import model

SAMPLES = 3000


@pytest.mark.parametrize(("robot", "group"), [("yumi", "left_arm"), ("yumi", "right_arm"),
                                              ("panda", "panda_arm"),
                                              ("panda", "panda_arm_hand")])
def test_random_forward_kinematics_stays_inside_the_sphere(robot: str, group: str) -> None:
    m = model(robot)
    reach = chain_reach(m, group)
    assert reach is not None
    kin = ChainKinematics(m, group)
    rng = np.random.default_rng(7)
    distances = [reach.distance(tuple(kin.fk(rng.uniform(kin.lower, kin.upper))[:3, 3]))
                 for _ in range(SAMPLES)]
    assert max(distances) <= reach.radius + 1e-12
    # The bound is not vacuous: random configurations come within 25 % of it.
    assert max(distances) >= 0.75 * reach.radius


def test_library_figures() -> None:
    yumi, panda = model("yumi"), model("panda")
    left = chain_reach(yumi, "left_arm")
    assert left is not None and left.first_joint == "yumi_joint_1_l"
    assert left.centre == pytest.approx((0.05355, 0.0725, 0.41492))
    # seven segments of the published kinematics and the 0.137 m TCP offset
    assert left.radius == pytest.approx(0.8191, abs=1e-4)
    arm = chain_reach(panda, "panda_arm")
    assert arm is not None and arm.first_joint == "panda_joint1"
    assert arm.centre == pytest.approx((0.0, 0.0, 0.333))
    assert arm.radius == pytest.approx(0.316 + 0.0825 + math.hypot(0.0825, 0.384) + 0.088
                                       + 0.212, abs=1e-9)
    assert chain_reach(yumi, "left_gripper") is None  # no TCP
    assert chain_reach(yumi, "both_arms") is None
    hand = chain_reach(panda, "panda_arm_hand")  # the finger is not on the path to the TCP
    assert hand is not None and (hand.centre, hand.radius) == (arm.centre, arm.radius)


def test_reach_is_memoised_per_model() -> None:
    yumi = model("yumi")
    assert chain_reach(yumi, "left_arm") is chain_reach(yumi, "left_arm")


LIMIT = '<limit lower="-1" upper="1" effort="1" velocity="1"/>'
URDF = f"""<?xml version="1.0"?>
<robot name="slider">
  <link name="base"/><link name="torso"/><link name="carriage"/><link name="forearm"/>
  <link name="wrist"/><link name="tool"/><link name="rail"/><link name="far"/>
  <joint name="waist" type="revolute"><parent link="base"/><child link="torso"/>
    <origin xyz="0 0 0.5"/><axis xyz="0 0 1"/>{LIMIT}</joint>
  <joint name="slide" type="prismatic"><parent link="torso"/><child link="carriage"/>
    <origin xyz="0.1 0 0"/><axis xyz="1 0 0"/>
    <limit lower="-0.2" upper="0.3" effort="1" velocity="1"/></joint>
  <joint name="elbow" type="revolute"><parent link="carriage"/><child link="forearm"/>
    <origin xyz="0.3 0 0" rpy="0 0.3 0"/><axis xyz="0 1 0"/>{LIMIT}</joint>
  <joint name="roll" type="continuous"><parent link="forearm"/><child link="wrist"/>
    <origin xyz="0 0.1 0.2"/><axis xyz="1 0 0"/></joint>
  <joint name="tool_joint" type="fixed"><parent link="wrist"/><child link="tool"/>
    <origin xyz="0.2 0 0"/></joint>
  <joint name="rail_joint" type="fixed"><parent link="base"/><child link="rail"/>
    <origin xyz="1 0 0"/></joint>
  <joint name="far_joint" type="planar"><parent link="rail"/><child link="far"/>
    <axis xyz="0 0 1"/></joint>
</robot>
"""
SRDF = """<?xml version="1.0"?>
<robot name="slider">
  <group name="arm"><chain base_link="torso" tip_link="tool"/></group>
  <group name="body"><joint name="waist"/></group>
  <group name="lift"><chain base_link="rail" tip_link="far"/></group>
  <group_state name="home" group="arm">
    <joint name="slide" value="0"/><joint name="elbow" value="0"/><joint name="roll" value="0"/>
  </group_state>
</robot>
"""


@pytest.fixture(scope="module")
def slider(tmp_path_factory: pytest.TempPathFactory) -> RobotModel:
    folder: Path = tmp_path_factory.mktemp("slider")
    (folder / "slider.urdf").write_text(URDF)
    (folder / "slider.srdf").write_text(SRDF)
    return load_robot_files(folder / "slider.urdf", folder / "slider.srdf")


def test_every_movable_joint_on_the_path_counts(slider: RobotModel) -> None:
    reach = compute_reaches(slider)["arm"]
    # The waist is another group's joint, but it moves the arm's base: the sphere is
    # centred on it, whatever the body does.
    assert reach.first_joint == "waist"
    assert reach.centre == pytest.approx((0.0, 0.0, 0.5))
    # 0.1 to the slide, its 0.3 m travel, 0.3 to the elbow, |(0, 0.1, 0.2)| to the
    # continuous roll joint, 0.2 to the tool.
    assert reach.radius == pytest.approx(0.1 + 0.3 + 0.3 + math.hypot(0.1, 0.2) + 0.2)


def test_the_bound_holds_over_every_joint_of_the_path(slider: RobotModel) -> None:
    reach = compute_reaches(slider)["arm"]
    full = pin.buildModelFromXML(URDF)
    data = full.createData()
    frame = full.getFrameId("tool")
    pin.seed(3)  # randomConfiguration draws from pinocchio's own generator
    lower = np.maximum(full.lowerPositionLimit, -math.pi)
    upper = np.minimum(full.upperPositionLimit, math.pi)
    farthest = 0.0
    for _ in range(SAMPLES):
        q = pin.randomConfiguration(full, lower, upper)
        pin.framesForwardKinematics(full, data, q)
        farthest = max(farthest, reach.distance(tuple(data.oMf[frame].translation)))
    assert farthest <= reach.radius + 1e-12
    assert farthest >= 0.8 * reach.radius


def test_an_unbounded_joint_makes_the_reach_infinite(slider: RobotModel) -> None:
    lift = compute_reaches(slider)["lift"]
    assert lift.first_joint == "far_joint" and lift.centre == pytest.approx((1.0, 0.0, 0.0))
    assert lift.radius == math.inf
    assert not lift.rules_out((1e9, 0.0, 0.0))


def pinocchio_reaches(m: RobotModel) -> dict[str, tuple[str, tuple[float, ...], float]]:
    """The reach figures from pinocchio's model of the URDF (the oracle of the XML
    computation): per group with a TCP, the first movable joint on the path to it, that
    joint's placement in the base frame, and the sum of the placements' lengths along the
    path (fixed joints merged, as pinocchio does) plus the prismatic joints' travel."""
    revolute = ("JointModelRX", "JointModelRY", "JointModelRZ", "JointModelRevoluteUnaligned",
                "JointModelRUBX", "JointModelRUBY", "JointModelRUBZ",
                "JointModelRevoluteUnboundedUnaligned")
    prismatic = ("JointModelPX", "JointModelPY", "JointModelPZ",
                 "JointModelPrismaticUnaligned")
    full = pin.buildModelFromXML(Path(m.urdf_path).read_text(encoding="utf-8"))
    found = {}
    for name, group in m.groups.items():
        if group.tcp_link is None or not full.existFrame(group.tcp_link):
            continue
        frame = full.frames[full.getFrameId(group.tcp_link)]
        path, joint = [], frame.parentJoint
        while joint != 0:
            path.append(joint)
            joint = full.parents[joint]
        if not path:
            found[name] = (m.base_link, tuple(frame.placement.translation), 0.0)
            continue
        first = path[-1]
        radius = float(np.linalg.norm(frame.placement.translation))
        for j in path:
            kind = full.joints[j].shortname()
            if j != first:
                radius += float(np.linalg.norm(full.jointPlacements[j].translation))
            if kind in prismatic:
                q = full.joints[j].idx_q
                radius += max(abs(full.lowerPositionLimit[q]), abs(full.upperPositionLimit[q]))
            elif kind not in revolute:
                radius = math.inf
        found[name] = (full.names[first], tuple(full.jointPlacements[first].translation),
                       radius)
    return found


def _robots_for_the_oracle() -> list[RobotModel]:
    from tests.robots.example_robot_data import srdf_files, urdf_of

    robots = [model("yumi"), model("panda")]
    for srdf in srdf_files():
        urdf = urdf_of(srdf)
        if urdf is None:
            continue
        try:
            robots.append(load_robot_files(urdf, srdf))
        except RobotLoadError:
            continue
    return robots


def test_the_xml_figures_equal_pinocchios_on_every_robot(slider: RobotModel) -> None:
    compared = 0
    for m in [slider, *_robots_for_the_oracle()]:
        expected = pinocchio_reaches(m)
        reaches = compute_reaches(m)
        assert set(reaches) == set(expected), m.name
        for group, (first, centre, radius) in expected.items():
            reach = reaches[group]
            assert reach.first_joint == first, (m.name, group)
            assert reach.centre == pytest.approx(centre, abs=1e-9), (m.name, group)
            assert reach.radius == pytest.approx(radius, rel=1e-9), (m.name, group)
            compared += 1
    assert compared >= 20, compared
