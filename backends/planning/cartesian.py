"""Joint targets of Cartesian motions by inverse kinematics: what every time model shares.

`CartesianSolver(model, start)` answers `moveTo(CVector)` for the planners of both time
models (`unit` in planner.py, `model` in model_planner.py), so that they find the same joint
targets and refuse the same poses. The target (already mapped by the current
Transformation) is solved by this project's IK (`rdsl.robots.kinematics.ChainKinematics`,
pinocchio), seeded with the request's start joints (where the previous motion of those joints
ended, A9) and with the redundancy pulled toward the run's start state `start` (so equal
programs give equal joint vectors); a joint that does not move the TCP keeps its start value.
A pose the IK cannot reach within 0.1 mm and 0.1 degree is a `PlanningError`
(`unreachable-pose`) that names it and says how close the IK came. Kinematics are built once
per group and kept in the solver (no global state).

The C++ trace executor ports this solver (backends/cpp/runtime/rdsl_runtime/kinematics.hpp):
a change here is a change there.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from rdsl.backends.planning.planner import PlanningError, PlanRequest
from rdsl.ir.poses import Matrix, cvector_to_matrix
from rdsl.ir.vectors import CVectorValue
from rdsl.robots.errors import RobotLoadError
from rdsl.robots.kinematics import ChainKinematics, KinematicsError
from rdsl.robots.model import RobotModel


def describe_pose(values: tuple[float, ...]) -> str:
    """A CVector as the user writes it: `[x, y, z, roll, pitch, yaw]` in metres and degrees."""
    return "[" + ", ".join(f"{v:.4g}" for v in values) + "]"


def tcp_path_joints(model: RobotModel, link: str) -> frozenset[str]:
    """The joints on the URDF path from the root to `link` (those that can move it)."""
    parent_of = {j.child_link: j for j in model.joints.values()}
    found: set[str] = set()
    joint = parent_of.get(link)
    while joint is not None and joint.name not in found:
        found.add(joint.name)
        joint = parent_of.get(joint.parent_link)
    return frozenset(found)


class CartesianSolver:
    """The IK of one robot's Cartesian motions (see the module docstring).

    `start` is the run's start configuration (every actuated joint, SI): the null-space rest
    of the IK, and the value of a joint the request does not know.
    """

    def __init__(self, model: RobotModel, start: Mapping[str, float]) -> None:
        self.model = model
        self.start = dict(start)
        self._kinematics: dict[str, ChainKinematics] = {}

    def kinematics(self, group: str) -> ChainKinematics:
        """The FK/IK of a group's TCP, built on first use and kept for the solver's life.

        A group whose kinematics cannot be built (pinocchio rejects the URDF or models a
        joint otherwise than rdsl can) is a PlanningError that says why, not a traceback.
        """
        found = self._kinematics.get(group)
        if found is None:
            try:
                found = ChainKinematics(self.model, group)
            except (KinematicsError, RobotLoadError) as err:
                raise PlanningError(f"no kinematics for {group}: {err}") from None
            self._kinematics[group] = found
        return found

    def start_of(self, request: PlanRequest) -> tuple[float, ...]:
        """The request's start joints, a joint it does not know at the run's start value."""
        return tuple(self.start.get(j, 0.0) if v is None else v
                     for j, v in zip(request.joints, request.start_joints, strict=True))

    def rest(self, component: str, joints: tuple[str, ...],
             start: tuple[float, ...]) -> tuple[float, ...]:
        """Where the IK pulls the redundancy: the run's start state, but only along the path
        to the TCP; a joint that does not move the TCP (the Panda's finger in
        `panda_arm_hand`) keeps its value, so that moving the arm does not open the hand."""
        group = self.model.groups[component]
        assert group.tcp_link is not None
        on_path = tcp_path_joints(self.model, group.tcp_link)
        return tuple(self.start.get(j, s) if j in on_path else s
                     for j, s in zip(joints, start, strict=True))

    def tcp_pose(self, component: str, joints: tuple[float, ...],
                 tool: CVectorValue | None = None) -> Matrix | None:
        """The TCP pose (4x4, metres) of a chain at its joints (SI, JVector order): the
        end-effector link's frame · the `setTool` offset; None for a group without a TCP
        or whose kinematics cannot be built."""
        group = self.model.groups.get(component)
        if group is None or group.tcp_link is None:
            return None
        try:
            kin = self.kinematics(component)
        except PlanningError:
            return None
        pose: Matrix = kin.fk(joints) @ tool_matrix(tool)
        return pose

    def chain(self, request: PlanRequest) -> ChainKinematics:
        """The kinematics of the request's chain, checked against the request's joints."""
        group = self.model.groups.get(request.component)
        if group is None or group.tcp_link is None:
            raise PlanningError(f"{request.component} has no tool centre point to move",
                                "unreachable-pose")
        kin = self.kinematics(request.component)
        if kin.joint_names != request.joints:
            raise PlanningError(f"the joints of {request.component} are {kin.joint_names}, "
                                f"the motion names {request.joints}")
        return kin

    def solve(self, request: PlanRequest, target: CVectorValue,
              start: tuple[float, ...]) -> tuple[float, ...]:
        """The SI joint targets that put the TCP of `request.component` (its `setTool`
        offset included) at `target`."""
        group = self.model.groups.get(request.component)
        if group is None or group.tcp_link is None:
            raise PlanningError(f"{request.component} has no tool centre point to place at "
                                f"{describe_pose(target.values)}", "unreachable-pose")
        kin = self.chain(request)
        rest = np.array(self.rest(request.component, request.joints, start))
        link_target = cvector_to_matrix(target.values) @ tool_inverse(request.tool)
        result = kin.ik(link_target, seed=np.array(start), rest=rest)
        if not result.ok:
            raise PlanningError(
                f"the pose {describe_pose(target.values)} (metres, degrees) is not reachable "
                f"by {request.component}: the closest configuration found is "
                f"{result.position_error_m * 1000:.1f} mm and "
                f"{math.degrees(result.orientation_error_rad):.1f} degrees away",
                "unreachable-pose")
        return tuple(float(v) for v in result.q)


def tool_matrix(tool: CVectorValue | None) -> Matrix:
    """The `setTool` offset t as a 4x4 matrix (metres): TCP = end-effector link frame · t."""
    return np.eye(4) if tool is None else cvector_to_matrix(tool.values)


def tool_inverse(tool: CVectorValue | None) -> Matrix:
    """t⁻¹: the link frame of a TCP pose P is P · t⁻¹."""
    if tool is None:
        return np.eye(4)
    t = cvector_to_matrix(tool.values)
    inverse = np.eye(4)
    inverse[:3, :3] = t[:3, :3].T
    inverse[:3, 3] = -t[:3, :3].T @ t[:3, 3]
    return inverse
