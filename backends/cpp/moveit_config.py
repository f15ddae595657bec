"""`--moveit-config DIR`: map every rdsl component onto a MoveIt configuration package.

A MoveIt configuration package (`moveit_resources_panda_moveit_config`, or one made with the
Setup Assistant) has its own names: the planning groups of its SRDF, the links of its URDF,
the controllers of its `moveit_controllers.yaml` / `ros2_controllers.yaml`. The generated
program must use those names, not rdsl's robot model's: a MoveGroupInterface for a group the
SRDF lacks throws in its constructor, a pose target on a link the URDF lacks is refused.

`read_moveit_config(dir, program, model)` reads the package's `package.xml`, its SRDF (in
`config/`) and its controller files, takes the mapping shipped for that package
(`moveit_configs/<package>.json`: component -> group, TCP link and the TCP's offset from it)
or, for a package without one, maps every component onto the group of the same name, and
checks it: every component has a group with exactly its joints, its TCP link is a link of the
configuration, the named states the program uses exist, and a controller drives every joint
the program moves. Each mismatch is one line naming both sides; any mismatch is a
`MoveItConfigError` (a build error, exit 2). The result is plain data (`MoveItTarget`) that
the code generator writes into the program and the launch file.
"""

from __future__ import annotations

import json
import re
from importlib import resources
from pathlib import Path
from typing import Any

import attrs
import yaml

from rdsl.backends.registry import BuildRefused
from rdsl.ir import program as ir
from rdsl.ir.walk import bodies, statements
from rdsl.robots.errors import RobotLoadError
from rdsl.robots.model import RobotModel
from rdsl.robots.srdf import SrdfDocument, read_srdf

FOLLOW_JOINT_TRAJECTORY = "follow_joint_trajectory"
GRIPPER_COMMAND = "gripper_command"


class MoveItConfigError(BuildRefused):
    """The MoveIt configuration does not fit the program (one line per mismatch)."""


@attrs.frozen
class TargetController:
    """A controller of the configuration: its action, the kind of that action, its joints."""

    name: str
    action: str
    kind: str  # FOLLOW_JOINT_TRAJECTORY | GRIPPER_COMMAND
    joints: tuple[str, ...]


@attrs.frozen
class ComponentTarget:
    """Where one rdsl component goes: its planning group and the link its pose targets are
    set on, with the pose of rdsl's TCP in that link's frame (x y z metres, roll pitch yaw
    radians; zero when the link is rdsl's TCP)."""

    component: str
    group: str
    tcp_link: str | None
    tcp_offset: tuple[float, float, float, float, float, float] = (0.0,) * 6
    joint_value_states: tuple[str, ...] = ()
    """rdsl states the configuration's group lacks: sent as joint targets with rdsl's values."""


@attrs.frozen
class MoveItTarget:
    """The configuration package and the mapping of the program onto it."""

    package: str
    builder_name: str  # MoveItConfigsBuilder's robot name
    srdf_file: str  # relative to the package
    robot_description: str | None  # the URDF or xacro, relative to the package
    trajectory_execution: str | None  # the moveit_controllers file, relative
    has_kinematics: bool
    has_joint_limits: bool
    components: dict[str, ComponentTarget]
    controllers: tuple[TargetController, ...]


def shipped_mapping(package: str) -> dict[str, Any] | None:
    """The mapping shipped for `package` (moveit_configs/<package>.json), or None."""
    entry = resources.files("rdsl.backends.cpp") / "moveit_configs" / f"{package}.json"
    if not entry.is_file():
        return None
    data: dict[str, Any] = json.loads(entry.read_text(encoding="utf-8"))
    return data


def _package_name(directory: Path) -> str:
    manifest = directory / "package.xml"
    try:
        text = manifest.read_text(encoding="utf-8")
    except OSError as err:
        raise MoveItConfigError(f"--moveit-config {directory}: no package.xml "
                                f"({err.strerror})") from None
    found = re.search(r"<name>\s*([^<\s]+)\s*</name>", text)
    if not found:
        raise MoveItConfigError(f"{manifest}: no <name>")
    return found.group(1)


def _srdf(directory: Path, robot: str) -> tuple[str, SrdfDocument]:
    config = directory / "config"
    found = sorted(config.glob("*.srdf"))
    if not found:
        raise MoveItConfigError(f"--moveit-config {directory}: no config/*.srdf")
    preferred = [p for p in found if p.stem == robot]
    path = (preferred or found)[0]
    try:
        return str(path.relative_to(directory)), read_srdf(path)
    except RobotLoadError as err:
        raise MoveItConfigError(f"{path}: cannot be read: {err}") from None


def _yaml(path: Path) -> dict[str, Any]:
    if not path.is_file():
        return {}
    try:
        data = yaml.safe_load(path.read_text(encoding="utf-8"))
    except yaml.YAMLError as err:
        raise MoveItConfigError(f"{path}: not YAML: {err}") from None
    return data if isinstance(data, dict) else {}


def controllers_of(directory: Path, trajectory_execution: str | None) -> list[TargetController]:
    """The controllers of the configuration: `ros2_controllers.yaml` gives each controller's
    type (a JointTrajectoryController takes FollowJointTrajectory goals at
    `<name>/follow_joint_trajectory`, a GripperActionController GripperCommand goals at
    `<name>/gripper_cmd`) and joints; the moveit_controllers file adds the controllers it
    lists with their `action_ns` and `type`."""
    config = directory / "config"
    found: dict[str, TargetController] = {}
    ros2 = _yaml(config / "ros2_controllers.yaml")
    manager = ros2.get("controller_manager", {}).get("ros__parameters", {}) or {}
    for name, spec in manager.items():
        kind_name = str(spec.get("type", "")) if isinstance(spec, dict) else ""
        params = (ros2.get(name) or {}).get("ros__parameters", {}) or {}
        if kind_name.endswith("/JointTrajectoryController"):
            joints = tuple(str(j) for j in params.get("joints", []) or [])
            found[name] = TargetController(name, f"{name}/follow_joint_trajectory",
                                           FOLLOW_JOINT_TRAJECTORY, joints)
        elif kind_name.endswith("/GripperActionController"):
            joint = params.get("joint")
            found[name] = TargetController(name, f"{name}/gripper_cmd", GRIPPER_COMMAND,
                                           (str(joint),) if joint else ())
    files = [trajectory_execution] if trajectory_execution else ["config/moveit_controllers.yaml"]
    for relative in files:
        simple = _yaml(directory / relative).get("moveit_simple_controller_manager", {}) or {}
        for name in simple.get("controller_names", []) or []:
            spec = simple.get(name) or {}
            kind = GRIPPER_COMMAND if spec.get("type") == "GripperCommand" \
                else FOLLOW_JOINT_TRAJECTORY
            action = f"{name}/{spec.get('action_ns', 'follow_joint_trajectory')}"
            joints = tuple(str(j) for j in spec.get("joints", []) or [])
            found.setdefault(name, TargetController(name, action, kind, joints))
    return list(found.values())


def _chain_joints(model: RobotModel, base: str, tip: str) -> tuple[str, ...] | None:
    """The moving joints from `base` to `tip` in the model's URDF (None: no such chain)."""
    by_child = {j.child_link: j for j in model.joints.values()}
    out: list[str] = []
    link = tip
    while link != base:
        joint = by_child.get(link)
        if joint is None:
            return None
        if joint.type != "fixed":
            out.append(joint.name)
        link = joint.parent_link
    return tuple(reversed(out))


def group_joints(srdf: SrdfDocument, model: RobotModel, name: str) -> tuple[str, ...] | None:
    """The actuated joints of the configuration's group `name`, as MoveIt expands it on
    rdsl's kinematics (chains walked in the model's URDF; mimic and passive joints left out)."""
    groups = {g.name: g for g in srdf.groups}
    group = groups.get(name)
    if group is None:
        return None
    passive = {p.name for p in srdf.passive_joints}
    joints: list[str] = []
    for base, tip in group.chains:
        chain = _chain_joints(model, base.name, tip.name)
        joints.extend(chain or ())
    joints.extend(j.name for j in group.joints)
    for link in group.links:
        parent = next((j for j in model.joints.values() if j.child_link == link.name), None)
        if parent is not None:
            joints.append(parent.name)
    for sub in group.subgroups:
        joints.extend(group_joints(srdf, model, sub.name) or ())
    moving = [j for j in dict.fromkeys(joints)
              if j in model.joints and model.joints[j].type != "fixed"
              and model.joints[j].mimic is None and j not in passive]
    return tuple(moving)


def srdf_links(srdf: SrdfDocument) -> set[str]:
    """Every link the configuration's SRDF names (groups, chains, end effectors, collision
    pairs, virtual joints): the links a TCP may be checked against without the URDF."""
    links: set[str] = set()
    for g in srdf.groups:
        links.update(link.name for link in g.links)
        for base, tip in g.chains:
            links.update((base.name, tip.name))
    links.update(e.parent_link for e in srdf.end_effectors)
    for pair in srdf.disabled_collisions:
        links.update((pair.link1, pair.link2))
    links.update(v.child_link for v in srdf.virtual_joints)
    return links


def used_states(program: ir.Program) -> dict[str, set[str]]:
    """The named states the program moves each component to."""
    used: dict[str, set[str]] = {}
    for body in bodies(program):
        for s in statements(body):
            if isinstance(s, ir.Motion) and s.kind == "state" and s.state:
                used.setdefault(s.component, set()).add(s.state)
    return used


def _offset(value: Any) -> tuple[float, float, float, float, float, float]:
    numbers = tuple(float(v) for v in (value or (0.0,) * 6))
    if len(numbers) != 6:
        raise MoveItConfigError(f"a tcp_offset has 6 numbers (x y z roll pitch yaw), "
                                f"got {list(numbers)}")
    return (numbers[0], numbers[1], numbers[2], numbers[3], numbers[4], numbers[5])


def read_moveit_config(directory: Path, program: ir.Program, model: RobotModel) -> MoveItTarget:
    """The mapping of `program`'s components onto the configuration in `directory`."""
    directory = Path(directory)
    if not directory.is_dir():
        raise MoveItConfigError(f"--moveit-config {directory}: not a directory")
    package = _package_name(directory)
    mapping = shipped_mapping(package) or {}
    srdf_file, srdf = _srdf(directory, str(mapping.get("robot", model.name)))
    where = f"{package} ({srdf_file})"
    problems: list[str] = []
    if mapping and mapping.get("robot") != program.robot:
        problems.append(f"the mapping shipped for {package} is for the robot "
                        f"{mapping.get('robot')!r}, the program is for {program.robot!r}")
    given = mapping.get("components", {})
    components: dict[str, ComponentTarget] = {}
    groups = [g.name for g in srdf.groups]
    links = srdf_links(srdf)
    states = {(s.group, s.name) for s in srdf.group_states}
    moved = {c for c in program.components if _moves(program, c)}
    for component in program.components:
        spec = given.get(component, {})
        group = str(spec.get("group", component))
        own_tcp = model.groups[component].tcp_link if component in model.groups else None
        tcp = spec.get("tcp_link", own_tcp)
        by_value = tuple(str(v) for v in spec.get("joint_value_states", ()))
        target = ComponentTarget(component, group, tcp, _offset(spec.get("tcp_offset")), by_value)
        components[component] = target
        if component not in moved:
            continue  # mapped, but nothing of the program needs it to fit
        joints = group_joints(srdf, model, group)
        mine = tuple(program.component_joints.get(component, ()))
        if joints is None:
            problems.append(f"rdsl component {component!r} has no planning group {group!r} in "
                            f"{where}; its groups: {', '.join(groups)}")
            continue
        if set(joints) != set(mine):
            problems.append(f"rdsl component {component!r} has the joints {', '.join(mine)}; "
                            f"group {group!r} of {where} has {', '.join(joints) or 'none'}")
        if tcp is not None and own_tcp is not None and tcp not in links:
            problems.append(f"rdsl component {component!r} has its tool centre point at "
                            f"{own_tcp!r}; {where} names no link {tcp!r}")
        for state in sorted(used_states(program).get(component, ())):
            if (group, state) not in states and state not in by_value:
                problems.append(f"rdsl component {component!r} moves to the state {state!r}; "
                                f"group {group!r} of {where} has no such state")
    controllers = controllers_of(directory, mapping.get("trajectory_execution"))
    covered = {j for c in controllers for j in c.joints}
    for component in sorted(moved):
        missing = [j for j in program.component_joints.get(component, ()) if j not in covered]
        if missing:
            problems.append(f"rdsl component {component!r} moves {', '.join(missing)}; no "
                            f"controller of {package} (config/ros2_controllers.yaml, "
                            f"moveit_controllers.yaml) drives "
                            f"{'it' if len(missing) == 1 else 'them'}")
    if problems:
        raise MoveItConfigError(f"the program does not fit the MoveIt configuration "
                                f"{directory}:\n  " + "\n  ".join(problems))
    description = mapping.get("robot_description")
    if description is None:
        found = sorted((directory / "config").glob("*.urdf.xacro")) or \
            sorted((directory / "config").glob("*.urdf"))
        description = str(found[0].relative_to(directory)) if found else None
    builder = str(mapping.get("moveit_configs_builder",
                              package.removesuffix("_moveit_config")))
    return MoveItTarget(
        package=package, builder_name=builder, srdf_file=srdf_file,
        robot_description=description,
        trajectory_execution=mapping.get("trajectory_execution"),
        has_kinematics=(directory / "config" / "kinematics.yaml").is_file(),
        has_joint_limits=(directory / "config" / "joint_limits.yaml").is_file(),
        components=components, controllers=tuple(controllers))


def _moves(program: ir.Program, component: str) -> bool:
    return any(isinstance(s, ir.Motion) and s.component == component
               for body in bodies(program) for s in statements(body))
