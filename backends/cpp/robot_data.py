"""What the generated program knows of its robot, taken from the robot model at generation time.

The C++ program does not read URDF or SRDF files: the joints of every component (in JVector
order), the joint kinds and limits, the SRDF states, the default start state, the tool centre
points, the kinematic chain of every chain group and the controllers are written into it as
data (`RobotDescription`), so the trace executor computes the same targets as
`rdsl.backends.trace.unit_planner_for(model)`. A chain is what the Python IK computes with
(`rdsl.robots.kinematics.KinematicChain`: pinocchio's reduced model of the group, the joint
placements as exact doubles, the restart seeds, the tuning) plus which joints the IK pulls
toward the start state (`rdsl.backends.planning.cartesian`): the C++ port (kinematics.hpp)
then repeats the Python iteration on the same numbers.

Controllers (MoveIt executor): with `--moveit-config`, those of the configuration
(`moveit_config.py`: FollowJointTrajectory or GripperCommand); else one FollowJointTrajectory
controller per SRDF group without subgroups, named `<group>_controller`. A group made of
subgroups (the YuMi's `both_arms`) is executed by splitting its trajectory over the
controllers of its joints. `config/controllers.yaml` lists them and can be edited.
"""

from __future__ import annotations

import json
import math

import attrs

from rdsl.backends.cpp.literals import cpp_double, cpp_string
from rdsl.backends.cpp.moveit_config import FOLLOW_JOINT_TRAJECTORY, MoveItTarget
from rdsl.backends.cpp.world_data import world_source
from rdsl.backends.planning.cartesian import tcp_path_joints
from rdsl.backends.planning.planner import joint_specs
from rdsl.ir import program as ir
from rdsl.ir.walk import bodies, first_part_b, statements
from rdsl.robots.kinematics import ChainKinematics, KinematicChain
from rdsl.robots.model import RobotModel


@attrs.frozen
class Controller:
    """A controller: its name, its action, the joints it drives and the action's kind
    (`follow_joint_trajectory`, or `gripper_command` for a GripperActionController)."""

    name: str
    action: str
    joints: tuple[str, ...]
    kind: str = FOLLOW_JOINT_TRAJECTORY


def component_joints(program: ir.Program) -> dict[str, tuple[str, ...]]:
    """The joints of every component the program knows (its motions' joints win)."""
    joints = {c: tuple(js) for c, js in program.component_joints.items()}
    for body in bodies(program):
        for s in statements(body):
            if isinstance(s, ir.Motion):
                joints.setdefault(s.component, s.joints)
    return joints


def moved_components(program: ir.Program) -> frozenset[str]:
    """The components whose chain the trace executor may need: those a `moveTo` of a Part A
    program moves; every component of a Part B program (its TCP is read by getters,
    grasping, `follows` and the Part B motions). The chain data is left out for the others,
    to keep the program small."""
    if first_part_b(program) is not None:
        return frozenset(program.components)
    return frozenset(s.component for body in bodies(program) for s in statements(body)
                     if isinstance(s, ir.Motion) and s.kind == "moveTo")


def controllers_for(model: RobotModel, joints: dict[str, tuple[str, ...]]) -> list[Controller]:
    """Default controllers: each SRDF group without subgroups; uncovered joints get their own."""
    result: list[Controller] = []
    covered: set[str] = set()
    groups = [g for g in model.groups.values() if not g.subgroups and g.joints]
    for group in groups:
        own = tuple(j for j in group.joints if j not in covered)
        if own:
            result.append(Controller(f"{group.name}_controller",
                                     f"{group.name}_controller/follow_joint_trajectory", own))
            covered.update(own)
    for component, names in joints.items():
        rest = tuple(j for j in names if j not in covered)
        if rest:
            result.append(Controller(f"{component}_controller",
                                     f"{component}_controller/follow_joint_trajectory", rest))
            covered.update(rest)
    return result


def program_controllers(model: RobotModel, program: ir.Program,
                        target: MoveItTarget | None) -> list[Controller]:
    """The controllers of the MoveIt configuration, else the default ones."""
    if target is None:
        return controllers_for(model, component_joints(program))
    return [Controller(c.name, c.action, c.joints, c.kind) for c in target.controllers]


def _strings(values: tuple[str, ...] | list[str]) -> str:
    return "{" + ", ".join(cpp_string(v) for v in values) + "}"


def _limit(x: float | None) -> str:
    return "std::numeric_limits<double>::quiet_NaN()" if x is None or not math.isfinite(x) \
        else cpp_double(x)


def _doubles(values: tuple[float, ...] | list[float]) -> str:
    return "{" + ", ".join(cpp_double(v) for v in values) + "}"


def chain_source(model: RobotModel, chain: KinematicChain) -> list[str]:
    """The statements that fill `robot.chains[group]` (inside `robot_description()`)."""
    group = model.groups[chain.group]
    on_path = tcp_path_joints(model, chain.tcp_link)
    out = ["  {",
           f"    rdsl_rt::Chain& chain = robot.chains[{cpp_string(chain.group)}];",
           f"    chain.tcp_link = {cpp_string(chain.tcp_link)};"]
    for j in chain.joints:
        out.append(f"    chain.joints.push_back(rdsl_rt::ChainJoint{{{cpp_string(j.name)}, "
                   f"{j.parent}, {'true' if j.kind == 'prismatic' else 'false'}, "
                   f"{_doubles(j.axis)}, {_doubles(j.rotation)}, {_doubles(j.translation)}}});")
    order = ", ".join(str(i) for i in chain.jvector_to_model)
    out += [f"    chain.jvector_to_model = {{{order}}};",
            f"    chain.tcp_joint = {chain.tcp_joint};",
            f"    chain.tcp_rotation = {_doubles(chain.tcp_rotation)};",
            f"    chain.tcp_translation = {_doubles(chain.tcp_translation)};",
            f"    chain.lower = {_doubles(chain.lower)};",
            f"    chain.upper = {_doubles(chain.upper)};",
            "    chain.continuous = {" + ", ".join(
                "true" if c else "false" for c in chain.continuous) + "};",
            "    chain.rest_on_path = {" + ", ".join(
                "true" if j in on_path else "false" for j in group.joints) + "};",
            f"    chain.max_iterations = {chain.max_iterations};",
            f"    chain.pull_gain = {cpp_double(chain.pull_gain)};",
            f"    chain.damping_gain = {cpp_double(chain.damping_gain)};",
            f"    chain.max_step = {cpp_double(chain.max_step)};",
            "    static const double seeds[] = {"]
    out += [f"        {', '.join(cpp_double(v) for v in seed)}," for seed in chain.restart_seeds]
    out += ["    };",
            f"    chain.restart_seeds = rdsl_rt::rows_of(seeds, {len(chain.restart_seeds)}, "
            f"{len(chain.jvector_to_model)});",
            "  }"]
    return out


def description_source(program: ir.Program, model: RobotModel, has_forever_repeat: bool,
                       target: MoveItTarget | None = None) -> list[str]:
    """A C++ function `robot_description()` returning the program's RobotDescription."""
    joints = component_joints(program)
    out = ["/// The robot this program was generated for (from its URDF and SRDF).",
           "rdsl_rt::RobotDescription robot_description() {",
           "  rdsl_rt::RobotDescription robot;",
           f"  robot.file = {cpp_string(program.file)};",
           f"  robot.robot = {cpp_string(program.robot)};",
           f"  robot.base_link = {cpp_string(model.base_link)};",
           f"  robot.components = {_strings(list(program.components))};"]
    for component, names in joints.items():
        out.append(f"  robot.component_joints[{cpp_string(component)}] = {_strings(names)};")
    for name, group in model.groups.items():
        if group.tcp_link:
            out.append(f"  robot.tcp_links[{cpp_string(name)}] = {cpp_string(group.tcp_link)};")
    if target is not None:
        out.append(f"  // MoveIt configuration {target.package}: groups, TCP links, controllers")
        for component, t in target.components.items():
            out.append(f"  robot.planning_groups[{cpp_string(component)}] = "
                       f"{cpp_string(t.group)};")
            for state in t.joint_value_states:
                out.append(f"  robot.joint_value_states[{cpp_string(component)}].insert("
                           f"{cpp_string(state)});")
            if t.tcp_link is not None:
                out.append(f"  robot.moveit_tcp_links[{cpp_string(component)}] = "
                           f"{cpp_string(t.tcp_link)};")
                out.append(f"  robot.tcp_offsets[{cpp_string(component)}] = "
                           f"{_doubles(t.tcp_offset)};")
    for e in model.end_effectors:
        out.append(f"  robot.end_effectors.push_back(rdsl_rt::EndEffector{{{cpp_string(e.group)}, "
                   f"{cpp_string(e.parent_group or '')}}});")
    moved = moved_components(program)
    for name in model.chain_groups():
        if name in moved:
            out += chain_source(model, ChainKinematics(model, name).chain_description())
    for name, spec in joint_specs(model).items():
        out.append(f"  robot.joints[{cpp_string(name)}] = rdsl_rt::JointSpec{{"
                   f"{cpp_string(spec.kind)}, {_limit(spec.lower)}, {_limit(spec.upper)}}};")
    for name, group in model.groups.items():
        for state, values in group.states.items():
            pairs = ", ".join(f"{{{cpp_string(j)}, {cpp_double(v)}}}" for j, v in values.items())
            out.append(f"  robot.states[{cpp_string(name)}][{cpp_string(state)}] = {{{pairs}}};")
    for joint, value in model.start_configuration().items():
        out.append(f"  robot.start_joints[{cpp_string(joint)}] = {cpp_double(value)};")
    for state in model.state_names():
        pairs = ", ".join(f"{{{cpp_string(j)}, {cpp_double(v)}}}"
                          for j, v in model.start_configuration(state).items())
        out.append(f"  robot.start_states[{cpp_string(state)}] = {{{pairs}}};")
    for c in program_controllers(model, program, target):
        out.append(f"  robot.controllers.push_back(rdsl_rt::ControllerSpec{{{cpp_string(c.name)}, "
                   f"{cpp_string(c.action)}, {_strings(c.joints)}, {cpp_string(c.kind)}}});")
    out += world_source(model)
    out.append(f"  robot.has_forever_repeat = {'true' if has_forever_repeat else 'false'};")
    out += ["  return robot;", "}", ""]
    return out


def _yaml(text: str) -> str:
    """A YAML scalar: plain when it is a simple name, else double-quoted (JSON is YAML)."""
    if text and all(c.isascii() and (c.isalnum() or c in "_/") for c in text):
        return text
    return json.dumps(text)


def controllers_yaml(model: RobotModel, program: ir.Program, node: str,
                     target: MoveItTarget | None = None) -> str:
    """`config/controllers.yaml`: ROS parameters of the program's node, one block per
    controller (its action, the action's kind and joints). Edit names to match your setup."""
    controllers = program_controllers(model, program, target)
    source = f"the MoveIt configuration {target.package}" if target else "the default names"
    lines = [
        f"# The controllers the rdsl program executes its motions on (from {source}).",
        "# kind follow_joint_trajectory: control_msgs/action/FollowJointTrajectory;",
        "# kind gripper_command: control_msgs/action/GripperCommand (a GripperActionController,",
        "# sent the trajectory's last position).",
        "# Each component's trajectory is sent to the controllers that drive its joints, so",
        "# components move at the same time (one move_group executes one trajectory at a time:",
        "# moveit#3637, moveit2#3037). Edit the action names and joints to match your",
        "# ros2_control setup; pass this file with --ros-args --params-file.",
        f"{node}:",
        "  ros__parameters:",
        "    controller_names: [" + ", ".join(_yaml(c.name) for c in controllers) + "]",
    ]
    for c in controllers:
        lines += [f"    {_yaml(c.name)}:",
                  f"      action: {_yaml(c.action)}",
                  f"      kind: {_yaml(c.kind)}",
                  "      joints: [" + ", ".join(_yaml(j) for j in c.joints) + "]"]
    return "\n".join(lines) + "\n"
