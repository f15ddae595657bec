"""The MoveIt files of a generated package: its launch file and, without `--moveit-config`,
a MoveIt configuration of its own.

`launch/rdsl.launch.py` gives the node what MoveGroupInterface needs (robot description,
semantic description, kinematics, the planning joint limits) and `config/controllers.yaml`.
- With `--moveit-config` (a `MoveItTarget`) it loads them from that package with
  `MoveItConfigsBuilder` and starts only the program; the configuration's own demo launch
  runs move_group and the controllers.
- Without it the package is a MoveIt configuration itself (`config/<robot>.urdf` with
  `ros2_control` tags for `mock_components/GenericSystem`, the SRDF, `kinematics.yaml`,
  `joint_limits.yaml`, `ros2_controllers.yaml`, `moveit_controllers.yaml`), and the launch
  file starts the whole system: robot_state_publisher, ros2_control_node, the controller
  spawners, move_group and the program. With mock hardware, that runs with nothing else.

Controllers of the package's own configuration: one JointTrajectoryController per SRDF group
without subgroups (`robot_data.controllers_for`), position command interface, position and
velocity state interfaces; a gripper gets a JointTrajectoryController too, so the program
sends every component joint trajectories.
"""

from __future__ import annotations

from pathlib import Path

from rdsl.backends.cpp.moveit_config import MoveItTarget
from rdsl.backends.cpp.robot_data import Controller
from rdsl.robots.limits import joint_limits
from rdsl.robots.model import RobotModel


def _py(text: str) -> str:
    return repr(text)


def _number(x: float) -> str:
    return repr(float(x))


def ros2_control_tags(model: RobotModel, initial: dict[str, float]) -> str:
    """The `<ros2_control>` element of the model's actuated joints on mock hardware."""
    lines = ['  <ros2_control name="RdslMockSystem" type="system">',
             "    <hardware>",
             "      <plugin>mock_components/GenericSystem</plugin>",
             "    </hardware>"]
    for joint in model.joints.values():
        if joint.type == "fixed" or joint.mimic is not None or joint.name in model.passive_joints:
            continue
        start = initial.get(joint.name, 0.0)
        lines += [f'    <joint name="{joint.name}">',
                  '      <command_interface name="position"/>',
                  '      <state_interface name="position">',
                  f'        <param name="initial_value">{_number(start)}</param>',
                  "      </state_interface>",
                  '      <state_interface name="velocity"/>',
                  "    </joint>"]
    lines.append("  </ros2_control>")
    return "\n".join(lines)


def urdf_with_ros2_control(model: RobotModel) -> str:
    """The model's URDF with the ros2_control tags inserted before `</robot>`."""
    text = Path(model.urdf_path).read_text(encoding="utf-8")
    tags = ros2_control_tags(model, model.start_configuration())
    end = text.rfind("</robot>")
    return text[:end] + tags + "\n" + text[end:]


def kinematics_yaml(model: RobotModel) -> str:
    lines = ["# KDL for every chain group (moveit_kinematics)."]
    for name in model.chain_groups():
        lines += [f"{name}:",
                  "  kinematics_solver: kdl_kinematics_plugin/KDLKinematicsPlugin",
                  "  kinematics_solver_search_resolution: 0.005",
                  "  kinematics_solver_timeout: 0.05"]
    return "\n".join(lines) + "\n"


def joint_limits_yaml(model: RobotModel) -> str:
    """Planning limits: the velocities and accelerations rdsl plans with (robots/limits.py),
    and scaling factors of 1 so `setSpeed` sets the real fraction (MoveIt's default is 0.1)."""
    lines = ["# The joint limits rdsl plans with (rdsl/robots/limits.py).",
             "default_velocity_scaling_factor: 1.0",
             "default_acceleration_scaling_factor: 1.0",
             "joint_limits:"]
    for name, limit in joint_limits(model).items():
        joint = model.joints.get(name)
        if joint is None or joint.type == "fixed":
            continue
        lines += [f"  {name}:",
                  "    has_velocity_limits: true",
                  f"    max_velocity: {_number(limit.velocity)}",
                  "    has_acceleration_limits: true",
                  f"    max_acceleration: {_number(limit.acceleration)}"]
    return "\n".join(lines) + "\n"


def ros2_controllers_yaml(controllers: list[Controller]) -> str:
    lines = ["controller_manager:", "  ros__parameters:", "    update_rate: 100",
             "    joint_state_broadcaster:",
             "      type: joint_state_broadcaster/JointStateBroadcaster"]
    for c in controllers:
        lines += [f"    {c.name}:",
                  "      type: joint_trajectory_controller/JointTrajectoryController"]
    for c in controllers:
        lines += [f"{c.name}:", "  ros__parameters:",
                  "    joints: [" + ", ".join(c.joints) + "]",
                  "    command_interfaces: [position]",
                  "    state_interfaces: [position, velocity]",
                  "    allow_nonzero_velocity_at_trajectory_end: true"]
    return "\n".join(lines) + "\n"


def moveit_controllers_yaml(controllers: list[Controller]) -> str:
    manager = "moveit_simple_controller_manager/MoveItSimpleControllerManager"
    lines = [f"moveit_controller_manager: {manager}",
             "moveit_simple_controller_manager:",
             "  controller_names: [" + ", ".join(c.name for c in controllers) + "]"]
    for c in controllers:
        lines += [f"  {c.name}:", "    type: FollowJointTrajectory",
                  "    action_ns: follow_joint_trajectory", "    default: true",
                  "    joints: [" + ", ".join(c.joints) + "]"]
    return "\n".join(lines) + "\n"


def own_config_files(model: RobotModel, controllers: list[Controller]) -> dict[str, str]:
    """The package's own MoveIt configuration (without --moveit-config)."""
    srdf = Path(model.srdf_path).read_text(encoding="utf-8")
    return {
        f"config/{model.name}.urdf": urdf_with_ros2_control(model),
        f"config/{model.name}.srdf": srdf,
        "config/kinematics.yaml": kinematics_yaml(model),
        "config/joint_limits.yaml": joint_limits_yaml(model),
        "config/ros2_controllers.yaml": ros2_controllers_yaml(controllers),
        "config/moveit_controllers.yaml": moveit_controllers_yaml(controllers),
    }


_HEAD = '''"""Generated by rdsl: run the rdsl program {what}.

    ros2 launch {package} rdsl.launch.py
"""
import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch_ros.actions import Node
from moveit_configs_utils import MoveItConfigsBuilder

PACKAGE = {package_literal}


def generate_launch_description():
    controllers = os.path.join(get_package_share_directory(PACKAGE), "config", "controllers.yaml")
'''


def launch_file(package: str, model: RobotModel, target: MoveItTarget | None,
                controllers: list[Controller]) -> str:
    """`launch/rdsl.launch.py`."""
    if target is not None:
        builder = [f"MoveItConfigsBuilder({_py(target.builder_name)}, "
                   f"package_name={_py(target.package)})"]
        if target.robot_description:
            builder.append(f".robot_description(file_path={_py(target.robot_description)})")
        builder.append(f".robot_description_semantic(file_path={_py(target.srdf_file)})")
        if target.has_kinematics:
            builder.append('.robot_description_kinematics(file_path="config/kinematics.yaml")')
        if target.has_joint_limits:
            builder.append('.joint_limits(file_path="config/joint_limits.yaml")')
        what = (f"on the MoveIt configuration {target.package} (start its move_group and "
                f"controllers first, e.g. ros2 launch {target.package} demo.launch.py)")
    else:
        builder = [f"MoveItConfigsBuilder({_py(model.name)}, package_name=PACKAGE)",
                   f'.robot_description(file_path="config/{model.name}.urdf")',
                   f'.robot_description_semantic(file_path="config/{model.name}.srdf")',
                   '.robot_description_kinematics(file_path="config/kinematics.yaml")',
                   '.joint_limits(file_path="config/joint_limits.yaml")',
                   '.trajectory_execution(file_path="config/moveit_controllers.yaml")']
        what = ("with its own MoveIt configuration on mock_components hardware: "
                "robot_state_publisher, ros2_control, the controllers, move_group, the program")
    chained = "\n        ".join(builder)
    out = [_HEAD.format(what=what, package=package, package_literal=_py(package)),
           "    moveit = (",
           f"        {chained}",
           "        .to_moveit_configs()",
           "    )",
           "    program = Node(",
           "        package=PACKAGE, executable=\"rdsl_program\", output=\"screen\",",
           "        parameters=[moveit.robot_description, moveit.robot_description_semantic,",
           "                    moveit.robot_description_kinematics, moveit.joint_limits,",
           "                    controllers],",
           "    )"]
    if target is not None:
        out.append("    return LaunchDescription([program])")
        return "\n".join(out) + "\n"
    spawned = ["joint_state_broadcaster", *(c.name for c in controllers)]
    out += [
        '    ros2_controllers = os.path.join(get_package_share_directory(PACKAGE), "config",',
        '                                    "ros2_controllers.yaml")',
        "    nodes = [",
        '        Node(package="robot_state_publisher", executable="robot_state_publisher",',
        "             parameters=[moveit.robot_description]),",
        '        Node(package="controller_manager", executable="ros2_control_node",',
        "             parameters=[ros2_controllers],",
        '             remappings=[("/controller_manager/robot_description",',
        '                         "/robot_description")]),',
        '        Node(package="moveit_ros_move_group", executable="move_group", output="screen",',
        "             parameters=[moveit.to_dict()]),",
        "    ]",
        f"    for name in {spawned!r}:",
        '        nodes.append(Node(package="controller_manager", executable="spawner",',
        '                          arguments=[name, "--controller-manager",',
        '                                     "/controller_manager"]))',
        "    return LaunchDescription([*nodes, program])",
    ]
    return "\n".join(out) + "\n"
