"""The `model` time model: joint targets by inverse kinematics, durations by ruckig.

`model_planner_for(model)` is the planner the trace back end uses under `--time-model model`
and the PyBullet back end plans with before it simulates. For each motion, in program order:
- `moveTo(CVector)`: the target (already mapped by the current Transformation) is solved by
  this project's IK (`rdsl.robots.kinematics.ChainKinematics`, pinocchio), seeded with the
  request's start joints (the previous target of those joints, A9) and with the redundancy
  pulled toward the run's start state (so equal programs give equal joint vectors). A pose
  the IK cannot reach within 0.1 mm and 0.1 degree is a `PlanningError` that names it.
- `moveTo(JVector)`: converted and checked against the joint limits (`jvector_to_si`).
- a named state: the SRDF values; joints the state does not set keep their start value.
The duration is that of the time-optimal ruckig trajectory from the start joints at rest to
the target at rest (`trajectory.py`). Kinematics are built once per group and cached in
the planner (no global state).
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from rdsl.backends.planning.planner import (
    JointSpec,
    PlannedMotion,
    PlanningError,
    PlanRequest,
    cvector_pose_si,
    joint_specs,
    jvector_to_si,
)
from rdsl.backends.planning.trajectory import TrajectoryError, rest_to_rest_duration
from rdsl.ir.poses import cvector_to_matrix
from rdsl.ir.vectors import CVectorValue, JVectorValue
from rdsl.robots.errors import RobotLoadError
from rdsl.robots.kinematics import ChainKinematics, KinematicsError
from rdsl.robots.limits import JointLimits, joint_limits
from rdsl.robots.model import RobotModel


def describe_pose(values: tuple[float, ...]) -> str:
    """A CVector as the user writes it: `[x, y, z, roll, pitch, yaw]` in metres and degrees."""
    return "[" + ", ".join(f"{v:.4g}" for v in values) + "]"


class ModelPlanner:
    """The `model` time model for one robot (see the module docstring).

    `start` is the run's start configuration (every actuated joint, SI): the null-space rest
    of the IK, and the value of a joint the request does not know.
    """

    def __init__(self, model: RobotModel, start: Mapping[str, float]) -> None:
        self.model = model
        self.start = dict(start)
        self.specs: dict[str, JointSpec] = joint_specs(model)
        self.limits: dict[str, JointLimits] = joint_limits(model)
        self._kinematics: dict[str, ChainKinematics] = {}

    @property
    def time_model(self) -> str:
        return "model"

    def kinematics(self, group: str) -> ChainKinematics:
        """The FK/IK of a group's TCP, built on first use and kept for the planner's life.

        A group whose kinematics cannot be built (pinocchio rejects the URDF or models a
        joint otherwise than rdsl can) is a PlanningError that says why, not a traceback.
        """
        found = self._kinematics.get(group)
        if found is None:
            try:
                found = ChainKinematics(self.model, group)
            except KinematicsError as err:
                raise PlanningError(f"no kinematics for {group}: {err}") from None
            except RobotLoadError as err:
                raise PlanningError(f"no kinematics for {group}: {err}") from None
            self._kinematics[group] = found
        return found

    def _start_of(self, request: PlanRequest) -> tuple[float, ...]:
        return tuple(self.start.get(j, 0.0) if v is None else v
                     for j, v in zip(request.joints, request.start_joints, strict=True))

    def plan(self, request: PlanRequest) -> PlannedMotion:
        start = self._start_of(request)
        target = request.target
        pose = None
        if isinstance(target, CVectorValue):
            pose = cvector_pose_si(target)
            joints = self._solve(request, target, start)
        elif isinstance(target, JVectorValue):
            joints = jvector_to_si(target, request.joints, self.specs, request.component)
        else:
            joints = self._state(request, start)
        try:
            duration = rest_to_rest_duration(self.limits, request.joints, start, joints)
        except TrajectoryError as err:
            raise PlanningError(str(err)) from None
        return PlannedMotion(joints, pose, duration)

    def _solve(self, request: PlanRequest, target: CVectorValue,
               start: tuple[float, ...]) -> tuple[float, ...]:
        group = self.model.groups.get(request.component)
        if group is None or group.tcp_link is None:
            raise PlanningError(f"{request.component} has no tool centre point to place at "
                                f"{describe_pose(target.values)}", "unreachable-pose")
        kin = self.kinematics(request.component)
        if kin.joint_names != request.joints:
            raise PlanningError(f"the joints of {request.component} are {kin.joint_names}, "
                                f"the motion names {request.joints}")
        # The redundancy is pulled toward the start state, but only along the path to the
        # TCP: a joint that does not move the TCP (the Panda's finger in `panda_arm_hand`)
        # keeps its value, so that moving the arm does not open or close the hand.
        on_path = tcp_path_joints(self.model, group.tcp_link)
        rest = np.array([self.start.get(j, s) if j in on_path else s
                         for j, s in zip(request.joints, start, strict=True)])
        result = kin.ik(cvector_to_matrix(target.values), seed=np.array(start), rest=rest)
        if not result.ok:
            raise PlanningError(
                f"the pose {describe_pose(target.values)} (metres, degrees) is not reachable "
                f"by {request.component}: the closest configuration found is "
                f"{result.position_error_m * 1000:.1f} mm and "
                f"{math.degrees(result.orientation_error_rad):.1f} degrees away",
                "unreachable-pose")
        return tuple(float(v) for v in result.q)

    def _state(self, request: PlanRequest, start: tuple[float, ...]) -> tuple[float, ...]:
        group = self.model.groups.get(request.component)
        values = None if group is None else group.states.get(request.state or "")
        if values is None:
            raise PlanningError(f"{request.component} has no state '{request.state}'",
                                "planning-failed")
        return tuple(float(values.get(j, s)) for j, s in zip(request.joints, start,
                                                             strict=True))


def tcp_path_joints(model: RobotModel, link: str) -> frozenset[str]:
    """The joints on the URDF path from the root to `link` (those that can move it)."""
    parent_of = {j.child_link: j for j in model.joints.values()}
    found: set[str] = set()
    joint = parent_of.get(link)
    while joint is not None and joint.name not in found:
        found.add(joint.name)
        joint = parent_of.get(joint.parent_link)
    return frozenset(found)


def model_planner_for(model: RobotModel, start_state: str | None = None) -> ModelPlanner:
    """The `model` time model of a robot, starting from `start_state` (default: its home)."""
    return ModelPlanner(model, model.start_configuration(start_state))
