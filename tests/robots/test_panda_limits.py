"""The built-in Panda has Franka's published joint limits, not the ~4 degrees wider ones of
PyBullet's panda.urdf: in the model, the static check, the run-time check, the IK, the
simulation and the generated C++."""

from __future__ import annotations

import math

import numpy as np
import pytest

from rdsl.api import check_source
from rdsl.backends.cpp.literals import cpp_double
from rdsl.backends.cpp.robot_data import description_source
from rdsl.backends.planning.planner import PlanningError, joint_specs, jvector_to_si
from rdsl.backends.pybullet.simulator import Simulation
from rdsl.ir import program as ir
from rdsl.ir.vectors import JVectorValue
from rdsl.robots.kinematics import ChainKinematics
from rdsl.robots.library import robot_files
from rdsl.robots.model import RobotModel
from rdsl.robots.urdf import read_urdf
from tests.robots.example_robot_data import robots_folder

FRANKA_DEGREES = {
    "panda_joint1": (-166, 166), "panda_joint2": (-101, 101), "panda_joint3": (-166, 166),
    "panda_joint4": (-176, -4), "panda_joint5": (-166, 166), "panda_joint6": (-1, 215),
    "panda_joint7": (-166, 166),
}
"""Franka's datasheet ("Robot and interface specifications"), degrees."""
ARM = tuple(FRANKA_DEGREES)


def test_the_model_has_the_datasheet_limits(panda: RobotModel) -> None:
    for name, (lower, upper) in FRANKA_DEGREES.items():
        joint = panda.joints[name]
        assert math.degrees(joint.lower) == pytest.approx(lower, abs=0.01), name
        assert math.degrees(joint.upper) == pytest.approx(upper, abs=0.01), name
    assert (panda.joints["panda_finger_joint1"].lower,
            panda.joints["panda_finger_joint1"].upper) == (0.0, 0.04)


def test_they_are_those_of_example_robot_data_and_narrower_than_pybullets(
        panda: RobotModel) -> None:
    franka = read_urdf(robots_folder() / "panda_description" / "urdf" / "panda.urdf").joints
    pybullet = read_urdf(robot_files("panda")[0]).joints
    for name in ARM:
        ours = (panda.joints[name].lower, panda.joints[name].upper)
        assert ours == (franka[name].lower, franka[name].upper), name
        wider = (pybullet[name].lower, pybullet[name].upper)
        assert wider[0] < ours[0] - math.radians(3) and wider[1] > ours[1] + math.radians(3)


def test_the_static_check_uses_them(panda: RobotModel) -> None:
    source = ("panda_arm.moveTo(<166, 0, 0, -90, 0, 90, 45>)\n"
              "panda_arm.moveTo(<168, 0, 0, -90, 0, 90, 45>)\n"
              "panda_arm.moveTo(<0, 0, 0, -2, 0, 90, 45>)\n"
              "panda_arm.moveTo(<0, 0, 0, -90, 0, 217, 45>)\n")
    found = check_source(source, panda, "p.rdsl").diagnostics
    assert [(d.span.line, d.code, d.message) for d in found] == [
        (2, "joint-limit", "joint 1 of panda_arm (panda_joint1) is 168 deg, outside its limits "
                           "[-166, 166] deg"),
        (3, "joint-limit", "joint 4 of panda_arm (panda_joint4) is -2 deg, outside its limits "
                           "[-176, -4] deg"),
        (4, "joint-limit", "joint 6 of panda_arm (panda_joint6) is 217 deg, outside its limits "
                           "[-1, 215] deg"),
    ]


def test_the_run_time_check_uses_them(panda: RobotModel) -> None:
    specs = joint_specs(panda)
    joints = panda.groups["panda_arm"].joints
    with pytest.raises(PlanningError, match=r"is 102 deg, outside its limits \[-101.001, "):
        jvector_to_si(JVectorValue((0.0, 102.0, 0.0, -90.0, 0.0, 90.0, 45.0)), joints, specs,
                      "panda_arm")


def test_ik_stays_within_them(panda_arm: ChainKinematics, panda: RobotModel) -> None:
    np.testing.assert_array_equal(panda_arm.lower, [panda.joints[j].lower for j in ARM])
    np.testing.assert_array_equal(panda_arm.upper, [panda.joints[j].upper for j in ARM])
    # poses PyBullet's wider limits reach with joints 1, 4 or 6 beyond Franka's
    for q in ([168, 0, 0, -90, 0, 90, 45], [0, 0, 0, -2, 0, 90, 45], [0, 0, 0, -90, 0, 217, 45]):
        result = panda_arm.ik(panda_arm.fk(np.radians(q)), seed=np.radians([0, 0, 0, -90, 0, 90,
                                                                             45]))
        assert np.all(result.q >= panda_arm.lower) and np.all(result.q <= panda_arm.upper)


def test_the_simulated_joint_stops_at_them(panda: RobotModel) -> None:
    with Simulation(panda) as sim:
        sim.reset(panda.start_configuration())
        sim.command(["panda_joint1", "panda_joint6"], [math.radians(169), math.radians(218)],
                    [0.0, 0.0])
        for _ in range(480):  # 2 s: long enough to arrive anywhere within PyBullet's limits
            sim.step()
        positions, _ = sim.joint_state()
    assert math.degrees(positions["panda_joint1"]) == pytest.approx(166.0, abs=0.05)
    assert math.degrees(positions["panda_joint6"]) == pytest.approx(215.0, abs=0.05)


def test_the_generated_cpp_uses_them(panda: RobotModel) -> None:
    program = ir.Program(file="p.rdsl", robot="panda", components=tuple(panda.groups),
                         component_joints={}, functions={}, body=())
    text = "\n".join(description_source(program, panda, has_forever_repeat=False))
    for name in ARM:
        joint = panda.joints[name]
        assert (f'robot.joints["{name}"] = rdsl_rt::JointSpec{{"revolute", '
                f"{cpp_double(joint.lower)}, {cpp_double(joint.upper)}}};") in text
    assert "-2.9671" not in text and "2.9671" not in text
