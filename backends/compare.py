"""Compare two traces: the trace back end is the oracle the other back ends are held to.

`trace_differences(expected, actual)` lists every difference as a readable line (empty: the
traces agree). Times and joint values agree within `time_tol` / `joint_tol`; the joint
targets of a Cartesian motion (one with a `target_pose`), which each back end solves by its
own inverse kinematics, within `ik_joint_tol` (`IK_JOINT_TOL`, 1e-6 rad or m: the C++ port
of the solver agrees with pinocchio's to rounding, not bit for bit); poses are compared as
poses (position within `position_tol` metres, orientation within `angle_tol` radians of
angular distance), so two spellings of one rotation in rpy are equal.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

from rdsl.backends.trace_format import Trace, TraceMotion
from rdsl.ir.poses import angular_distance, rpy_to_matrix

IK_JOINT_TOL = 1e-6
"""How far (rad or m) two back ends' IK solutions of one Cartesian target may differ."""


def _close(a: float, b: float, tol: float) -> bool:
    return math.isclose(a, b, rel_tol=0.0, abs_tol=tol)


def _values_differ(a: Sequence[float] | None, b: Sequence[float] | None, tol: float) -> bool:
    if a is None or b is None:
        return (a is None) != (b is None)
    return len(a) != len(b) or not all(_close(x, y, tol) for x, y in zip(a, b, strict=True))


def _poses_differ(a: Sequence[float] | None, b: Sequence[float] | None, position_tol: float,
                  angle_tol: float) -> bool:
    if a is None or b is None:
        return (a is None) != (b is None)
    if _values_differ(a[:3], b[:3], position_tol):
        return True
    ra, rb = rpy_to_matrix(*a[3:6]), rpy_to_matrix(*b[3:6])
    return not angular_distance(ra, rb) <= angle_tol


def _motion_differences(e: TraceMotion, a: TraceMotion, time_tol: float, joint_tol: float,
                        ik_joint_tol: float, position_tol: float,
                        angle_tol: float) -> list[str]:
    where = f"motion {e.id} ({e.component}, line {e.line})"
    out = [f"{where}: {name} {getattr(e, name)!r} != {getattr(a, name)!r}"
           for name in ("component", "kind", "line", "col", "joints", "after")
           if getattr(e, name) != getattr(a, name)]
    for name in ("start", "end"):
        if not _close(getattr(e, name), getattr(a, name), time_tol):
            out.append(f"{where}: {name} {getattr(e, name):g} != {getattr(a, name):g}")
    solved = e.target_pose is not None
    if _values_differ(e.target_joints, a.target_joints, ik_joint_tol if solved else joint_tol):
        out.append(f"{where}: target_joints {e.target_joints} != {a.target_joints}")
    if _poses_differ(e.target_pose, a.target_pose, position_tol, angle_tol):
        out.append(f"{where}: target_pose {e.target_pose} != {a.target_pose}")
    return out


def trace_differences(expected: Trace, actual: Trace, *, time_tol: float = 1e-9,
                      joint_tol: float = 1e-9, ik_joint_tol: float = IK_JOINT_TOL,
                      position_tol: float = 1e-9, angle_tol: float = 1e-9) -> list[str]:
    """Every difference between two traces (robot, makespan, motions, syncs); [] if none.

    `reached_pose`, `planned_*` and `events` are not compared: they are what a simulator
    measured, not what the program means.
    """
    out: list[str] = []
    if expected.robot != actual.robot:
        out.append(f"robot {expected.robot!r} != {actual.robot!r}")
    if not _close(expected.makespan, actual.makespan, time_tol):
        out.append(f"makespan {expected.makespan:g} != {actual.makespan:g}")
    if len(expected.motions) != len(actual.motions):
        out.append(f"{len(expected.motions)} motions != {len(actual.motions)}")
    for e, a in zip(expected.motions, actual.motions, strict=False):
        out.extend(_motion_differences(e, a, time_tol, joint_tol, ik_joint_tol, position_tol,
                                       angle_tol))
    if len(expected.syncs) != len(actual.syncs):
        out.append(f"{len(expected.syncs)} syncs != {len(actual.syncs)}")
    for i, (se, sa) in enumerate(zip(expected.syncs, actual.syncs, strict=False)):
        if (se.line, se.components) != (sa.line, sa.components) or not _close(
            se.time, sa.time, time_tol
        ):
            out.append(f"sync {i}: {se} != {sa}")
    return out
