"""Motion planners: how the trace back end turns a motion request into targets and a duration.

A `MotionPlanner` is the time model of docs/design.md: `unit` (here: every motion takes 1 s)
or `model` (ruckig trajectories, model_planner.py). Both solve the inverse kinematics of
Cartesian targets with the same solver (cartesian.py), so both refuse an unreachable pose. The
runner asks it once per motion, in program order, with the joint values where the previous
motion of those joints ended; it answers with SI targets and a duration, or raises
`PlanningError` with a message that the runner turns into a `FILE:LINE:COL` diagnostic.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import TYPE_CHECKING, Literal, Protocol, cast

import attrs

from rdsl.ir.poses import Pose6, cvector_to_matrix, matrix_to_si
from rdsl.ir.program import MotionKind
from rdsl.ir.vectors import CVectorValue, JVectorValue

if TYPE_CHECKING:
    from rdsl.backends.planning.cartesian import CartesianSolver
    from rdsl.backends.world.contact import ContactHit
    from rdsl.backends.world.objects import WorldObject
    from rdsl.ir.poses import Matrix
    from rdsl.ir.transformation import Transformation
    from rdsl.robots.model import RobotModel

JointKind = Literal["revolute", "continuous", "prismatic"]
LIMIT_TOL = 1e-9
"""Slack (radians or metres) on joint limits, so a limit written in degrees is reachable."""


class PlanningError(Exception):
    """The motion cannot be planned (a value outside joint limits, an unreachable pose, ...).

    `code` is the diagnostic code; the message names the offending value, not the position.
    """

    def __init__(self, message: str, code: str = "planning-failed") -> None:
        super().__init__(message)
        self.message = message
        self.code = code


@attrs.frozen
class JointSpec:
    """What a planner needs to know of one joint: its kind and limits in SI (radians/metres)."""

    name: str
    kind: JointKind
    lower: float | None = None
    upper: float | None = None


RequestKind = MotionKind | Literal["follow"]
"""The kinds a planner plans: the motions of the program and the derived motion of a
`follows` block's follower ("follow", B4), which the program does not write."""


@attrs.frozen
class PlanRequest:
    """One motion to plan. `target` is a CVector already mapped by the current Transformation,
    a JVector (user units: degrees / metres per joint), or None for a named state; for
    "moveRelative" it is the tool-frame displacement d, not mapped (B3).

    Part B (every field defaulted so that Part A callers are unchanged; user units are metres
    and degrees, matrices 4x4 in metres):
    - `vias`: the via points of "moveVia" (v1..vn) and "moveArc" (one), mapped by E;
    - `tool`: the chain's `setTool` offset t (the TCP is the end-effector link's frame · t),
      None for none;
    - `speed`: the chain's `setSpeed` factor, 0 < f <= 1 (scales velocity limits);
    - `transformation`: the current E, for "moveRelative" (end = E(E⁻¹(T)·d), T the TCP pose
      at `start_joints`); None is the identity;
    - `obstacles`, `held`: for "contactMove", the objects of the world (at their current
      poses) and the objects the chain holds with their poses relative to its TCP;
    - for "follow": `master_path`, the master's TCP poses at the samples of its motion,
      `offset` X = pose(M)⁻¹·pose(S) fixed on entry, and `master_duration`, the master
      motion's planned duration (s).
    """

    component: str
    kind: RequestKind
    joints: tuple[str, ...]
    start_joints: tuple[float | None, ...]  # SI; None where unknown (after an unsolved move)
    target: CVectorValue | JVectorValue | None
    state: str | None = None
    vias: tuple[CVectorValue, ...] = ()
    tool: CVectorValue | None = None
    speed: float = 1.0
    transformation: Transformation | None = None
    obstacles: tuple[WorldObject, ...] = attrs.field(default=(), eq=False)
    held: tuple[tuple[WorldObject, Matrix], ...] = attrs.field(default=(), eq=False)
    master_path: tuple[Matrix, ...] | None = attrs.field(default=None, eq=False)
    offset: Matrix | None = attrs.field(default=None, eq=False)
    master_duration: float | None = None


@attrs.frozen
class PlannedMotion:
    """A planner's answer: SI joint targets (or None), the SI target pose (or None), seconds.

    Part B: `joint_path`, the SI joint samples from the start to the end (None without
    kinematics); `tcp_path`, the TCP poses (4x4, m) at those samples (what a follower
    follows; None for a group without a TCP); `contact`, where a contactMove stopped (its
    fraction is of the whole straight path; None: no contact); `via_poses`, the SI poses of
    a moveVia's vias; `fraction`, the feasible part of the path (1.0: all of it; a planner
    raises before returning less). For a "follow", `duration` is the longer of the master's
    and the follower's own minimum duration: the runner slows the master to it.
    """

    target_joints: tuple[float, ...] | None
    target_pose: Pose6 | None
    duration: float
    joint_path: tuple[tuple[float, ...], ...] | None = None
    tcp_path: tuple[Matrix, ...] | None = attrs.field(default=None, eq=False)
    contact: ContactHit | None = attrs.field(default=None, eq=False)
    via_poses: tuple[Pose6, ...] = ()
    fraction: float = 1.0


class MotionPlanner(Protocol):
    """The time model the runner consults; `time_model` is written to the trace."""

    @property
    def time_model(self) -> str: ...

    def plan(self, request: PlanRequest) -> PlannedMotion:
        """Plan one motion, or raise PlanningError."""
        ...

    def tcp_pose(self, component: str, joints: tuple[float, ...],
                 tool: CVectorValue | None = None) -> Matrix | None:
        """The TCP pose (4x4, metres; the `setTool` offset included) of a chain at its SI
        joints, for getPosition, grasping, held objects and `follows`; None where the
        planner has no kinematics for it."""
        ...


def _user_value(spec: JointSpec, si: float) -> float:
    """An SI joint value in the language's units: metres, or degrees for rotations."""
    return si if spec.kind == "prismatic" else math.degrees(si)


def _plural(n: int, word: str) -> str:
    return f"{n} {word}" + ("" if n == 1 else "s")


def jvector_to_si(value: JVectorValue, joints: tuple[str, ...],
                  specs: Mapping[str, JointSpec],
                  component: str = "the component") -> tuple[float, ...]:
    """A JVector (degrees for revolute, metres for prismatic joints) to SI joint values.

    Raises PlanningError for a length mismatch, an unknown joint, a non-finite value or a value
    outside the joint's limits (A9: a run-time error naming the value). The messages and codes
    are those of the static check (`analysis.joint_targets`), so that a limit reads the same
    whether it is found before or during the run.
    """
    if len(value.values) != len(joints):
        raise PlanningError(
            f"{component} has {_plural(len(joints), 'joint')}, but the JVector has "
            f"{_plural(len(value.values), 'value')} (joints: {', '.join(joints)})",
            "jvector-length")
    result: list[float] = []
    for index, (joint, user_value) in enumerate(zip(joints, value.values, strict=True), 1):
        spec = specs.get(joint)
        if spec is None:
            raise PlanningError(f"no joint type is known for joint '{joint}'", "unknown-joint")
        unit = "m" if spec.kind == "prismatic" else "deg"
        where = f"joint {index} of {component} ({joint})"
        if not math.isfinite(user_value):
            raise PlanningError(f"{where} is {user_value}, not a finite value", "joint-limit")
        si = float(user_value) if spec.kind == "prismatic" else math.radians(user_value)
        if spec.kind != "continuous" and (
            (spec.lower is not None and si < spec.lower - LIMIT_TOL)
            or (spec.upper is not None and si > spec.upper + LIMIT_TOL)
        ):
            low = "-inf" if spec.lower is None else f"{_user_value(spec, spec.lower):g}"
            high = "inf" if spec.upper is None else f"{_user_value(spec, spec.upper):g}"
            raise PlanningError(
                f"{where} is {user_value:g} {unit}, outside its limits [{low}, {high}] {unit}",
                "joint-limit")
        result.append(si)
    return tuple(result)


def cvector_pose_si(value: CVectorValue) -> Pose6:
    """A (transformed) CVector as the trace writes it: metres and canonical radians."""
    if not all(math.isfinite(v) for v in value.values):
        raise PlanningError(f"the pose {list(value.values)} is not finite", "unreachable-pose")
    return matrix_to_si(cvector_to_matrix(value.values))


@attrs.frozen
class UnitPlanner:
    """The `unit` time model: every motion takes exactly `duration` (1 s).

    JVector targets are converted with the given joint kinds and checked against their limits;
    CVector targets give `target_pose` and the joint targets the `solver` finds by inverse
    kinematics, exactly as under the `model` time model (an unreachable pose is the same
    `unreachable-pose` error); named states give the SRDF joint values when
    `states[component][state]` is known (joints the state omits keep their start value),
    else no `target_joints`. Without a solver (a planner built from joint specs alone, for
    the interpreter's tests, with no robot to solve for) CVector targets get no
    `target_joints`; `unit_planner_for` always gives one.
    """

    joints: Mapping[str, JointSpec] = attrs.field(factory=dict)
    states: Mapping[str, Mapping[str, Mapping[str, float]]] = attrs.field(factory=dict)
    duration: float = 1.0
    solver: CartesianSolver | None = None

    @property
    def time_model(self) -> str:
        return "unit"

    def plan(self, request: PlanRequest) -> PlannedMotion:
        from rdsl.backends.planning import motions  # pinocchio: on demand

        target = request.target
        if request.kind in motions.PATH_KINDS:
            if self.solver is not None:
                return motions.plan_path(self.solver, request).planned(self.duration)
            pose = (cvector_pose_si(target) if isinstance(target, CVectorValue)
                    and request.kind != "moveRelative" else None)
            return PlannedMotion(None, pose, self.duration)
        if isinstance(target, JVectorValue):
            values = jvector_to_si(target, request.joints, self.joints, request.component)
            return self._with_path(request, PlannedMotion(values, None, self.duration))
        if isinstance(target, CVectorValue):
            pose = cvector_pose_si(target)
            if self.solver is None:
                return PlannedMotion(None, pose, self.duration)
            start = self.solver.start_of(request)
            return self._with_path(request, PlannedMotion(
                self.solver.solve(request, target, start), pose, self.duration))
        return self._with_path(request, PlannedMotion(self._state_joints(request), None,
                                                      self.duration))

    def tcp_pose(self, component: str, joints: tuple[float, ...],
                 tool: CVectorValue | None = None) -> Matrix | None:
        """The TCP pose of a chain at its joints (MotionPlanner); None without a solver."""
        return None if self.solver is None else self.solver.tcp_pose(component, joints, tool)

    def _with_path(self, request: PlanRequest, planned: PlannedMotion) -> PlannedMotion:
        """A joint-space motion with its sampled joint and TCP paths (when a solver knows
        the robot and the start and end joints are known)."""
        if self.solver is None or planned.target_joints is None:
            return planned
        from rdsl.backends.planning.motions import joint_motion

        start = self.solver.start_of(request)
        joint_path, tcp_path = joint_motion(self.solver, request, start, planned.target_joints)
        return attrs.evolve(planned, joint_path=joint_path, tcp_path=tcp_path)

    def _state_joints(self, request: PlanRequest) -> tuple[float, ...] | None:
        state = self.states.get(request.component, {}).get(request.state or "")
        if state is None:
            return None
        values: list[float] = []
        for joint, start in zip(request.joints, request.start_joints, strict=True):
            value = state.get(joint, start)
            if value is None:
                return None
            values.append(float(value))
        return tuple(values)


def joint_specs(model: RobotModel) -> dict[str, JointSpec]:
    """The JointSpec of every actuated joint of a robot model (infinite limits become None)."""
    specs: dict[str, JointSpec] = {}
    for name, joint in model.joints.items():
        if joint.is_actuated:
            kind = cast(JointKind, joint.type)
            lower = joint.lower if math.isfinite(joint.lower) else None
            upper = joint.upper if math.isfinite(joint.upper) else None
            specs[name] = JointSpec(name, kind, lower, upper)
    return specs


def unit_planner_for(model: RobotModel, start_state: str | None = None) -> UnitPlanner:
    """The `unit` time model for a robot: its joint kinds and limits, its SRDF states, and
    inverse kinematics with the redundancy pulled toward `start_state` (default: the
    robot's), as `model_planner_for` does."""
    from rdsl.backends.planning.cartesian import CartesianSolver  # pinocchio: on demand

    states = {name: group.states for name, group in model.groups.items()}
    solver = CartesianSolver(model, model.start_configuration(start_state))
    return UnitPlanner(joint_specs(model), states, solver=solver)
