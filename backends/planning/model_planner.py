"""The `model` time model: joint targets by inverse kinematics, durations by ruckig.

`model_planner_for(model)` is the planner the trace back end uses under `--time-model model`
and the PyBullet back end plans with before it simulates. For each motion, in program order:
- `moveTo(CVector)`: solved by inverse kinematics (`cartesian.CartesianSolver`, the solver
  the `unit` time model uses too): seeded with the request's start joints (the previous
  target of those joints, A9), the redundancy pulled toward the run's start state. A pose
  the IK cannot reach within 0.1 mm and 0.1 degree is a `PlanningError` that names it.
- `moveTo(JVector)`: converted and checked against the joint limits (`jvector_to_si`).
- a named state: the SRDF values; joints the state does not set keep their start value.
The duration is that of the time-optimal ruckig trajectory from the start joints at rest to
the target at rest (`trajectory.py`), within velocity limits scaled by `setSpeed`.
Part B's path motions (moveLinear, moveArc, moveRelative, contactMove, moveVia, follow) get
their geometry from motions.py and the time-optimal duration of their sampled joint path
within the joint velocity and acceleration limits and the robot's TCP speed limit
(`rdsl.robots.limits`; a contactMove at the approach speed), `paths.path_duration`; a follow
lasts at least as long as its master's motion. Kinematics are built once per group and cached in
the planner's solver (no global state).
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import attrs

from rdsl.backends.planning.cartesian import CartesianSolver, describe_pose, tcp_path_joints
from rdsl.backends.planning.motions import PATH_KINDS, joint_motion, plan_path
from rdsl.backends.planning.paths import path_duration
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
from rdsl.ir.poses import Matrix
from rdsl.ir.vectors import CVectorValue, JVectorValue
from rdsl.robots.kinematics import ChainKinematics
from rdsl.robots.limits import (
    JointLimits,
    approach_speed,
    cartesian_speed_limit,
    joint_limits,
)
from rdsl.robots.model import RobotModel

__all__ = ["ModelPlanner", "describe_pose", "model_planner_for", "tcp_path_joints"]


class ModelPlanner:
    """The `model` time model for one robot (see the module docstring).

    `start` is the run's start configuration (every actuated joint, SI): the null-space rest
    of the IK, and the value of a joint the request does not know.
    """

    def __init__(self, model: RobotModel, start: Mapping[str, float]) -> None:
        self.model = model
        self.solver = CartesianSolver(model, start)
        self.start = self.solver.start
        self.specs: dict[str, JointSpec] = joint_specs(model)
        self.limits: dict[str, JointLimits] = joint_limits(model)

    @property
    def time_model(self) -> str:
        return "model"

    def kinematics(self, group: str) -> ChainKinematics:
        """The FK/IK of a group's TCP, built on first use and kept for the planner's life."""
        return self.solver.kinematics(group)

    def tcp_pose(self, component: str, joints: tuple[float, ...],
                 tool: CVectorValue | None = None) -> Matrix | None:
        """The TCP pose of a chain at its joints (MotionPlanner; `CartesianSolver.tcp_pose`)."""
        return self.solver.tcp_pose(component, joints, tool)

    def plan(self, request: PlanRequest) -> PlannedMotion:
        if not (math.isfinite(request.speed) and 0.0 < request.speed <= 1.0):
            raise PlanningError(f"the speed factor of {request.component} is "
                                f"{request.speed:g}, not in (0, 1]", "planning-failed")
        if request.kind in PATH_KINDS:
            return self._plan_path(request)
        start = self.solver.start_of(request)
        target = request.target
        pose = None
        if isinstance(target, CVectorValue):
            pose = cvector_pose_si(target)
            joints = self.solver.solve(request, target, start)
        elif isinstance(target, JVectorValue):
            joints = jvector_to_si(target, request.joints, self.specs, request.component)
        else:
            joints = self._state(request, start)
        limits = self.limits if request.speed == 1.0 else {
            name: attrs.evolve(lim, velocity=lim.velocity * request.speed)
            for name, lim in self.limits.items()}
        try:
            duration = rest_to_rest_duration(limits, request.joints, start, joints)
        except TrajectoryError as err:
            raise PlanningError(str(err)) from None
        joint_path, tcp_path = joint_motion(self.solver, request, start, joints)
        return PlannedMotion(joints, pose, duration, joint_path=joint_path, tcp_path=tcp_path)

    def _plan_path(self, request: PlanRequest) -> PlannedMotion:
        """A Cartesian, via or follow motion: its geometry (motions.py) and the time-optimal
        duration of its sampled joint path (paths.path_duration) within the joint limits and
        the TCP speed limit (a contactMove: the approach speed), scaled by setSpeed."""
        plan = plan_path(self.solver, request)
        specs = [self.limits[j] for j in request.joints]
        limit = (approach_speed(self.model) if plan.approach
                 else cartesian_speed_limit(self.model))
        duration = path_duration(plan.joint_path, specs, plan.length, limit, request.speed)
        if request.kind == "follow":
            duration = max(duration, request.master_duration or 0.0)
        return plan.planned(duration)

    def _state(self, request: PlanRequest, start: tuple[float, ...]) -> tuple[float, ...]:
        group = self.model.groups.get(request.component)
        values = None if group is None else group.states.get(request.state or "")
        if values is None:
            raise PlanningError(f"{request.component} has no state '{request.state}'",
                                "planning-failed")
        return tuple(float(values.get(j, s)) for j, s in zip(request.joints, start,
                                                             strict=True))


def model_planner_for(model: RobotModel, start_state: str | None = None) -> ModelPlanner:
    """The `model` time model of a robot, starting from `start_state` (default: its home)."""
    return ModelPlanner(model, model.start_configuration(start_state))
