"""The geometry of every motion kind (docs/language.md B3, B4): what both time models share.

`plan_path(solver, request)` turns a Part B motion ("moveLinear", "moveArc", "moveRelative",
"contactMove", "moveVia", and the derived "follow") into a `PathPlan`: the joint samples along
its path (paths.py: samples at most 5 mm and 2 degrees apart, each solved from the previous),
the TCP poses there, the end joints and pose, the contact of a contactMove and the vias of a
moveVia. `joint_motion` does the same for the joint-space motions ("moveTo", "state") from
their end joints. The time models (planner.py `unit`, model_planner.py `model`) add the
duration. Units: SI (metres, radians), poses 4x4; the TCP is the chain's link frame · the
`setTool` offset.

Errors (`PlanningError`, code):
- a straight or arc path the IK cannot follow (B3): `path-infeasible`, e.g. "moveLinear of
  left_arm: inverse kinematics follows only 37% of the straight path (...)"; for
  "moveRelative" and "contactMove", whose end the program does not write, `outside-workspace`;
- an arc through collinear points: `arc-collinear`;
- a via or the end of a moveVia the IK cannot reach: `unreachable-pose`;
- a follower that cannot follow its master's path: `follow-infeasible`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import attrs
import numpy as np

from rdsl.backends.planning.cartesian import (
    CartesianSolver,
    tool_inverse,
    tool_matrix,
)
from rdsl.backends.planning.paths import (
    MAX_ANGLE_RAD,
    MAX_STEP_M,
    CartesianPath,
    PathError,
    PathSolution,
    arc_path,
    follower_poses,
    joint_line,
    sample_fractions,
    solve_path,
    straight_path,
    via_joint_path,
)
from rdsl.backends.planning.planner import PlannedMotion, PlanningError, PlanRequest
from rdsl.backends.world.contact import ContactHit, first_contact
from rdsl.ir.poses import Matrix, Pose6, angular_distance, cvector_to_matrix, matrix_to_si
from rdsl.ir.transformation import Transformation, apply_pose, identity
from rdsl.ir.vectors import CVectorValue
from rdsl.robots.kinematics import ChainKinematics

PATH_KINDS = frozenset({"moveLinear", "moveArc", "moveRelative", "contactMove", "moveVia",
                        "follow"})
"""The kinds `plan_path` plans (the others are joint-space motions: `joint_motion`)."""
MAX_REFINEMENTS = 4
"""How often `joint_motion` doubles its samples to get the TCP within 5 mm / 2 degrees."""


@attrs.frozen(eq=False)
class PathPlan:
    """A motion's geometry: the end (`joints`, SI; `pose`, 4x4 TCP), the samples
    (`joint_path`, `tcp_path`), the TCP's travel `length` (m), the contactMove's `contact`
    (None: it travelled to its target), a moveVia's `via_poses` (SI), and whether the path is
    travelled at the approach speed (`approach`: a contactMove)."""

    joints: tuple[float, ...]
    pose: Matrix
    joint_path: tuple[tuple[float, ...], ...]
    tcp_path: tuple[Matrix, ...]
    length: float
    contact: ContactHit | None = None
    via_poses: tuple[Pose6, ...] = ()
    approach: bool = False

    def planned(self, duration: float) -> PlannedMotion:
        """The planner's answer for this geometry and a duration (s)."""
        return PlannedMotion(self.joints, matrix_to_si(self.pose), duration,
                             joint_path=self.joint_path, tcp_path=self.tcp_path,
                             contact=self.contact, via_poses=self.via_poses, fraction=1.0)


def tcp_pose(kin: ChainKinematics, q: Sequence[float], tool: Matrix) -> Matrix:
    """The TCP pose (4x4) at joints q: the chain's link frame · the tool offset."""
    pose: Matrix = kin.fk(q) @ tool
    return pose


def travel(poses: Sequence[Matrix]) -> float:
    """The length of the TCP's polyline through the poses, metres."""
    return float(sum(np.linalg.norm(b[:3, 3] - a[:3, 3]) for a, b in zip(poses, poses[1:],
                                                                         strict=False)))


def _target(request: PlanRequest) -> Matrix:
    if not isinstance(request.target, CVectorValue):
        raise PlanningError(f"{request.kind} of {request.component} needs a CVector target",
                            "missing-target")
    values = request.target.values
    if not all(math.isfinite(v) for v in values):
        raise PlanningError(f"the pose {list(values)} is not finite", "unreachable-pose")
    return cvector_to_matrix(values)


def relative_end(start: Matrix, displacement: CVectorValue,
                 transformation: Transformation | None) -> Matrix:
    """The end of `moveRelative(d)` from the TCP pose T under E (B3): E(E⁻¹(T)·d)."""
    e = identity() if transformation is None else transformation
    unmapped = apply_pose(e.inverse(), start)
    return apply_pose(e, unmapped @ cvector_to_matrix(displacement.values))


def _percent(fraction: float) -> str:
    """A fraction as a percentage that never rounds a failure up to 100% or down to 0%."""
    value = 100.0 * fraction
    if 0.0 < value < 1.0:
        return "less than 1%"
    return f"{min(math.floor(value), 99)}%" if value < 100.0 else "100%"


def _follow_cartesian(kin: ChainKinematics, request: PlanRequest, start: tuple[float, ...],
                      path: CartesianPath, message: str, code: str) -> PathPlan:
    """Solve a straight or arc TCP path from `start`; where it fails, raise `code` with
    `message` (what moves) and how much of the path was feasible."""
    fractions = sample_fractions(path)
    tcp = tuple(path.pose_at(s) for s in fractions)
    inverse = tool_inverse(request.tool)
    solution = solve_path(kin, [p @ inverse for p in tcp], start, fractions)
    if not solution.ok:
        raise PlanningError(
            f"{message}: inverse kinematics follows only {_percent(solution.fraction)} of the "
            f"{'circle arc' if path.kind == 'arc' else 'straight path'} ({solution.reason})",
            code)
    return PathPlan(solution.joints[-1], tcp[-1], solution.joints, tcp, path.length)


def plan_path(solver: CartesianSolver, request: PlanRequest) -> PathPlan:
    """The geometry of a motion of `PATH_KINDS` (module docstring), or PlanningError."""
    kin = solver.chain(request)
    start = solver.start_of(request)
    tool = tool_matrix(request.tool)
    here = tcp_pose(kin, start, tool)
    what = f"{request.kind} of {request.component}"
    if request.kind == "moveLinear":
        return _follow_cartesian(kin, request, start, straight_path(here, _target(request)),
                                 what, code="path-infeasible")
    if request.kind == "moveArc":
        if len(request.vias) != 1:
            raise PlanningError(f"{what} needs one via point, got {len(request.vias)}",
                                "missing-target")
        try:
            arc = arc_path(here, request.vias[0].values[:3], _target(request))
        except PathError as err:
            raise PlanningError(f"{what}: {err.message}", err.code) from None
        return _follow_cartesian(kin, request, start, arc, what, code="path-infeasible")
    if request.kind == "moveRelative":
        if not isinstance(request.target, CVectorValue):
            raise PlanningError(f"{what} needs a CVector displacement", "missing-target")
        end = relative_end(here, request.target, request.transformation)
        return _follow_cartesian(kin, request, start, straight_path(here, end),
                                 f"{what} leaves the workspace", code="outside-workspace")
    if request.kind == "contactMove":
        return _contact(kin, request, start, here, what)
    if request.kind == "moveVia":
        return _via(solver, kin, request, start, tool, what)
    if request.kind == "follow":
        return _follow(kin, request, start, tool)
    raise PlanningError(f"{request.kind} is not a path motion", "internal")


def _contact(kin: ChainKinematics, request: PlanRequest, start: tuple[float, ...],
             here: Matrix, what: str) -> PathPlan:
    """contactMove: the straight path toward the target, cut at the first touch (B5)."""
    full = straight_path(here, _target(request))
    hit = first_contact(full, request.obstacles, request.held)
    path = full if hit is None else straight_path(here, full.pose_at(hit.fraction))
    plan = _follow_cartesian(kin, request, start, path, f"{what} leaves the workspace",
                             code="outside-workspace")
    return attrs.evolve(plan, contact=hit, approach=True)


def _via(solver: CartesianSolver, kin: ChainKinematics, request: PlanRequest,
         start: tuple[float, ...], tool: Matrix, what: str) -> PathPlan:
    """moveVia: joint space through the IK solution of every via, without stopping."""
    if not request.vias:
        raise PlanningError(f"{what} needs at least one via point", "missing-target")
    vias = [cvector_to_matrix(v.values) for v in request.vias]
    inverse = tool_inverse(request.tool)
    rest = solver.rest(request.component, request.joints, start)
    solution: PathSolution = via_joint_path(kin, [v @ inverse for v in vias],
                                            _target(request) @ inverse, start, rest)
    if not solution.ok:
        raise PlanningError(f"{what}: {solution.reason}", "unreachable-pose")
    tcp = tuple(tcp_pose(kin, q, tool) for q in solution.joints)
    return PathPlan(solution.joints[-1], tcp[-1], solution.joints, tcp, travel(tcp),
                    via_poses=tuple(matrix_to_si(v) for v in vias))


def _follow(kin: ChainKinematics, request: PlanRequest, start: tuple[float, ...],
            tool: Matrix) -> PathPlan:
    """The derived motion of a follower (B4): pose(S) = pose(M)·X at every master sample."""
    if not request.master_path or request.offset is None:
        raise PlanningError(f"the follow motion of {request.component} has no master path",
                            "internal")
    tcp = follower_poses(request.master_path, request.offset)
    inverse = tool_inverse(request.tool)
    solution = solve_path(kin, [p @ inverse for p in tcp], start)
    if not solution.ok:
        raise PlanningError(
            f"inverse kinematics follows only {_percent(solution.fraction)} of the master's "
            f"path ({solution.reason})",
            "follow-infeasible")
    return PathPlan(solution.joints[-1], tcp[-1], solution.joints, tcp, travel(tcp))


def joint_motion(solver: CartesianSolver, request: PlanRequest, start: tuple[float, ...],
                 end: tuple[float, ...]) -> tuple[tuple[tuple[float, ...], ...],
                                                  tuple[Matrix, ...] | None]:
    """(joint_path, tcp_path) of a joint-space motion ("moveTo", "state") from start to end:
    the joint-space straight line, sampled so that no joint moves more than 2 degrees and
    (for a chain) the TCP no more than 5 mm and 2 degrees between samples. A group without
    a TCP (a gripper), or whose kinematics cannot be built, has no `tcp_path`."""
    group = solver.model.groups.get(request.component)
    if group is None or group.tcp_link is None:
        return joint_line(start, end), None
    try:
        kin = solver.chain(request)
    except PlanningError:  # no kinematics for this chain: a joint motion needs none
        return joint_line(start, end), None
    tool = tool_matrix(request.tool)
    step = MAX_ANGLE_RAD
    for _ in range(MAX_REFINEMENTS):
        joints = joint_line(start, end, step)
        tcp = tuple(tcp_pose(kin, q, tool) for q in joints)
        worst = max((max(float(np.linalg.norm(b[:3, 3] - a[:3, 3])) / MAX_STEP_M,
                         angular_distance(a[:3, :3], b[:3, :3]) / MAX_ANGLE_RAD)
                     for a, b in zip(tcp, tcp[1:], strict=False)), default=0.0)
        if worst <= 1.0:
            break
        step /= math.ceil(worst * 1.05)
    return joints, tcp


__all__ = ["PATH_KINDS", "PathPlan", "joint_motion", "plan_path",
           "relative_end", "tcp_pose", "travel"]
