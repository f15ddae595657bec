"""The world part of a generated `robot_description()` (LANGUAGE.md B5): the program's
objects, and for every gripper the chain that carries it (the SRDF end effector's
`parent_group`) and the links that may touch what it holds.

Both executors read it: the trace executor for its geometric world, the MoveIt executor for
the planning scene (objects, attach and detach on grasp and release: a held object is
attached to the chain's TCP link, the gripper's links allowed to touch it).
"""

from __future__ import annotations

from rdsl.backends.cpp.literals import cpp_double, cpp_string
from rdsl.ir import program as ir
from rdsl.ir.walk import bodies, statements
from rdsl.robots.model import RobotModel


def gripper_chains(model: RobotModel) -> dict[str, str]:
    """Gripper group -> the chain carrying it (SRDF end effectors with a parent group)."""
    return {ee.group: ee.parent_group for ee in model.end_effectors
            if ee.parent_group is not None and ee.group in model.groups}


def gripper_links(model: RobotModel) -> dict[str, tuple[str, ...]]:
    """Gripper group -> its links and the link it is attached at (MoveIt's touch_links)."""
    out: dict[str, tuple[str, ...]] = {}
    for ee in model.end_effectors:
        if ee.group in model.groups:
            links = model.groups[ee.group].links
            out[ee.group] = links + ((ee.parent_link,) if ee.parent_link not in links else ())
    return out


def chains_of_moved_grippers(program: ir.Program, model: RobotModel) -> frozenset[str]:
    """The chains carrying a gripper the program moves: grasping needs their TCP."""
    chains = gripper_chains(model)
    moved = {s.component for body in bodies(program) for s in statements(body)
             if isinstance(s, ir.Motion)}
    return frozenset(chains[g] for g in moved if g in chains)


def _doubles(values: tuple[float, ...]) -> str:
    return "{" + ", ".join(cpp_double(v) for v in values) + "}"


def world_source(program: ir.Program, model: RobotModel) -> list[str]:
    """The statements of `robot_description()` that fill objects, gripper_chains and
    gripper_links."""
    out: list[str] = []
    for gripper, chain in gripper_chains(model).items():
        out.append(f"  robot.gripper_chains[{cpp_string(gripper)}] = {cpp_string(chain)};")
    for gripper, links in gripper_links(model).items():
        names = ", ".join(cpp_string(link) for link in links)
        out.append(f"  robot.gripper_links[{cpp_string(gripper)}] = {{{names}}};")
    for o in program.objects:
        pose = "rdsl_rt::CVector{" + _doubles(o.pose) + "}"
        out.append(f"  robot.objects.push_back(rdsl_rt::ObjectSpec{{{cpp_string(o.name)}, "
                   f"{cpp_string(o.shape)}, {'true' if o.fixed else 'false'}, {pose}, "
                   f"{_doubles(o.size)}}});")
    return out
