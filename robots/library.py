"""The robot library: `load_robot("yumi" | "panda")` and `load_robot_files(urdf, srdf)`.

Both return a resolved `RobotModel` or raise `RobotLoadError` whose diagnostics name the file
and line of every problem (codes: see `rdsl.robots.errors` and docs/diagnostics.md, "Robot
descriptions"). SRDF elements that name what the robot lacks are skipped, as MoveIt skips
them; the model's `warnings` say which, with their file and line.

- yumi: `robots/yumi/yumi.urdf` and `yumi.srdf`, written in this project; start state `home`.
- panda: PyBullet's `pybullet_data/franka_panda/panda.urdf` (found at run time, meshes not
  copied) with `robots/panda/panda.srdf`; start state `ready`. Its kinematics are Franka's,
  but its position limits are about 4 degrees wider than Franka's published ones, so the
  model's limits of joints 1..7 are replaced by `PANDA_POSITION_LIMITS` (Franka's figures)
  before the SRDF is resolved: every check, the IK, the simulator (which sets them in
  PyBullet) and the generated code see only Franka's limits.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from pathlib import Path

import attrs

from rdsl.robots.errors import RobotLoadError, robot_error
from rdsl.robots.model import RobotModel
from rdsl.robots.resolve import resolve_model
from rdsl.robots.srdf import read_srdf
from rdsl.robots.urdf import UrdfDocument, read_urdf

ROBOT_NAMES: tuple[str, ...] = ("yumi", "panda")
"""The robots `--robot` accepts; the first is the default."""

_HERE = Path(__file__).resolve().parent
_START_STATES = {"yumi": "home", "panda": "ready"}

PANDA_POSITION_LIMITS: dict[str, tuple[float, float]] = {
    "panda_joint1": (-2.8973, 2.8973),
    "panda_joint2": (-1.7628, 1.7628),
    "panda_joint3": (-2.8973, 2.8973),
    "panda_joint4": (-3.0718, -0.0698),
    "panda_joint5": (-2.8973, 2.8973),
    "panda_joint6": (-0.0175, 3.7525),
    "panda_joint7": (-2.8973, 2.8973),
}
"""Franka's published position limits of the Panda's joints 1..7 (radians): the datasheet's
[-166, 166], [-101, 101], [-166, 166], [-176, -4], [-166, 166], [-1, 215], [-166, 166]
degrees, in the radians of Franka's own description (franka_description, and
example-robot-data's `panda_description/urdf/panda.urdf`, which a test compares). PyBullet's
panda.urdf has [-170, 170], [-105, 105], [-170, 170], [-180, 0], [-170, 170], [-5, 219],
[-170, 170]: a program within those but outside these would be refused by the real robot."""
_POSITION_LIMITS: dict[str, Mapping[str, tuple[float, float]]] = {"panda": PANDA_POSITION_LIMITS}


def robot_files(name: str) -> tuple[Path, Path]:
    """The (URDF, SRDF) paths of a library robot; `RobotLoadError` for an unknown name."""
    if name == "yumi":
        return _HERE / "yumi" / "yumi.urdf", _HERE / "yumi" / "yumi.srdf"
    if name == "panda":
        try:
            import pybullet_data
        except ImportError:
            raise RobotLoadError([robot_error(
                name, 1, 1, "robot-file",
                "the Panda URDF comes with pybullet (pybullet_data), which is not installed",
            )]) from None
        urdf = Path(pybullet_data.getDataPath()) / "franka_panda" / "panda.urdf"
        return urdf, _HERE / "panda" / "panda.srdf"
    raise RobotLoadError([robot_error(
        name, 1, 1, "robot-unknown",
        f"unknown robot {name!r}; the library has {', '.join(ROBOT_NAMES)} "
        "(use --urdf and --srdf for any other robot)",
    )])


def load_robot(name: str) -> RobotModel:
    """A robot of the library by name ("yumi" or "panda")."""
    urdf, srdf = robot_files(name)
    return load_robot_files(urdf, srdf, default_start_state=_START_STATES[name],
                            position_limits=_POSITION_LIMITS.get(name))


def load_robot_files(
    urdf: Path,
    srdf: Path,
    default_start_state: str | None = None,
    position_limits: Mapping[str, tuple[float, float]] | None = None,
) -> RobotModel:
    """Any robot from a URDF and an SRDF file.

    `default_start_state` defaults to `home` if the SRDF has such a state, else its first
    group_state. `position_limits` (joint -> (lower, upper), SI) replace the URDF's limits
    of those joints (the library's Panda). URDF problems are reported before SRDF ones, and
    URDF and SRDF are both read so that both files' problems appear in one error when both
    are broken.
    """
    problems = []
    urdf_doc = srdf_doc = None
    try:
        urdf_doc = read_urdf(Path(urdf))
    except RobotLoadError as exc:
        problems.extend(exc.diagnostics)
    try:
        srdf_doc = read_srdf(Path(srdf))
    except RobotLoadError as exc:
        problems.extend(exc.diagnostics)
    if urdf_doc is None or srdf_doc is None:
        raise RobotLoadError([*problems, *(urdf_doc.warnings if urdf_doc else ())])
    if position_limits:
        urdf_doc = _with_limits(urdf_doc, position_limits)
    return resolve_model(urdf_doc, srdf_doc, default_start_state)


def _with_limits(urdf: UrdfDocument, limits: Mapping[str, tuple[float, float]]) -> UrdfDocument:
    """The URDF document with the position limits of some joints replaced (SI)."""
    joints = dict(urdf.joints)
    for name, (lower, upper) in limits.items():
        joint = joints.get(name)
        if joint is None or not (math.isfinite(lower) and math.isfinite(upper)):
            continue
        joints[name] = attrs.evolve(joint, lower=lower, upper=upper)
    return attrs.evolve(urdf, joints=joints)


def library_robot_of_component(name: str, exclude: str | None = None) -> str | None:
    """The library robot (other than `exclude`) that has a component called `name`, if any.

    For a diagnostic on an unknown component: `panda_arm` checked against the YuMi most
    likely means the program was written for the Panda. Reads only the SRDFs.
    """
    from rdsl.robots.srdf import read_srdf

    for robot in ROBOT_NAMES:
        if robot == exclude:
            continue
        try:
            document = read_srdf(robot_files(robot)[1])
        except RobotLoadError:
            continue
        if any(group.name == name for group in document.groups):
            return robot
    return None
