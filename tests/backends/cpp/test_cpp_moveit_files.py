"""The MoveIt configuration a package brings without --moveit-config (the YuMi's, run with
mock_components hardware): a URDF with ros2_control tags for every actuated joint, the SRDF,
kinematics, planning limits, controllers for both arms and both grippers, and a launch file
that starts all of it."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from pathlib import Path

import yaml

from rdsl.backends.cpp import build_cpp
from rdsl.robots.limits import joint_limits
from rdsl.robots.model import RobotModel
from rdsl.running import compile_program

HANDOVER = Path(__file__).resolve().parents[3] / "examples" / "handover.rdsl"


def test_the_yumi_package_is_a_moveit_configuration(yumi: RobotModel, tmp_path: Path) -> None:
    _, program = compile_program(HANDOVER, yumi)
    assert program is not None
    out = tmp_path / "pkg"
    build_cpp(program, yumi, out)
    config = out / "config"
    urdf = ET.parse(config / "yumi.urdf").getroot()
    control = urdf.find("ros2_control")
    assert control is not None
    assert control.findtext("hardware/plugin") == "mock_components/GenericSystem"
    actuated = {j.name for j in yumi.joints.values()
                if j.type != "fixed" and j.mimic is None and j.name not in yumi.passive_joints}
    tagged = {j.get("name") for j in control.findall("joint")}
    assert tagged == actuated and "gripper_l_joint" in tagged and "yumi_joint_7_r" in tagged
    start = yumi.start_configuration()
    for joint in control.findall("joint"):
        assert joint.find("command_interface").get("name") == "position"
        initial = float(joint.findtext("state_interface/param"))
        assert initial == start.get(joint.get("name"), 0.0)
    assert (config / "yumi.srdf").read_text() == Path(yumi.srdf_path).read_text()

    kinematics = yaml.safe_load((config / "kinematics.yaml").read_text())
    assert set(kinematics) == set(yumi.chain_groups()) >= {"left_arm", "right_arm"}
    limits = yaml.safe_load((config / "joint_limits.yaml").read_text())
    assert limits["default_velocity_scaling_factor"] == 1.0
    expected = joint_limits(yumi)
    for name in actuated:
        assert limits["joint_limits"][name]["max_velocity"] == expected[name].velocity
        assert limits["joint_limits"][name]["max_acceleration"] == expected[name].acceleration

    ros2 = yaml.safe_load((config / "ros2_controllers.yaml").read_text())
    manager = ros2["controller_manager"]["ros__parameters"]
    trajectory = {n for n, spec in manager.items() if isinstance(spec, dict)
                  and spec["type"] == "joint_trajectory_controller/JointTrajectoryController"}
    assert trajectory == {"left_arm_controller", "right_arm_controller",
                          "left_gripper_controller", "right_gripper_controller"}
    driven = [j for n in trajectory for j in ros2[n]["ros__parameters"]["joints"]]
    assert sorted(driven) == sorted(actuated)  # every joint exactly once
    moveit = yaml.safe_load((config / "moveit_controllers.yaml").read_text())
    simple = moveit["moveit_simple_controller_manager"]
    assert set(simple["controller_names"]) == trajectory
    program_side = yaml.safe_load((config / "controllers.yaml").read_text())
    assert set(program_side["rdsl_program"]["ros__parameters"]["controller_names"]) == trajectory

    launch = (out / "launch" / "rdsl.launch.py").read_text()
    compile(launch, "rdsl.launch.py", "exec")
    for needed in ('executable="ros2_control_node"', 'executable="move_group"',
                   'executable="robot_state_publisher"', "'left_gripper_controller'",
                   '.robot_description(file_path="config/yumi.urdf")',
                   '.trajectory_execution(file_path="config/moveit_controllers.yaml")'):
        assert needed in launch, needed
    cmake = (out / "CMakeLists.txt").read_text()
    assert "install(DIRECTORY config launch DESTINATION share/${PROJECT_NAME})" in cmake
