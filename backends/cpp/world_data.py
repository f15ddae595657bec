"""The part of a generated `robot_description()` only the MoveIt executor needs (B5): for
every gripper, the links that may touch what it holds.

The MoveIt executor attaches a grasped object to the chain's TCP link in MoveIt's planning
scene (`moveit_msgs/AttachedCollisionObject`); its `touch_links` are these links, so the
fingers closed on the object are not a collision.
"""

from __future__ import annotations

from rdsl.backends.cpp.literals import cpp_string
from rdsl.robots.model import RobotModel


def gripper_links(model: RobotModel) -> dict[str, tuple[str, ...]]:
    """Gripper group -> its links and the link it is attached at (MoveIt's touch_links)."""
    out: dict[str, tuple[str, ...]] = {}
    for ee in model.end_effectors:
        if ee.group in model.groups:
            links = model.groups[ee.group].links
            out[ee.group] = links + ((ee.parent_link,) if ee.parent_link not in links else ())
    return out


def world_source(model: RobotModel) -> list[str]:
    """The statements of `robot_description()` that fill `gripper_links`."""
    out: list[str] = []
    for gripper, links in gripper_links(model).items():
        names = ", ".join(cpp_string(link) for link in links)
        out.append(f"  robot.gripper_links[{cpp_string(gripper)}] = {{{names}}};")
    return out
