"""Denser samples where a planned joint path moves fast: before a motion, not while stepping.

The trace model samples a Cartesian path every 5 mm and 2 degrees of the TCP (B3) and solves
the IK there. Near a singularity a joint can still move up to 10 degrees between two samples
(the jump threshold), and between them no interpolation of the joints (the polyline or the
spline of `paths.SampledPath`) stays on the TCP path: a random YuMi follower strayed 1.4 mm
from pose(M)·X there, its master being 8.5 degrees a step near a wrist singularity.

`refine_path` inserts samples where a joint moves more than `MAX_JOINT_STEP_RAD` between two:
the TCP pose halfway (position halfway, orientation by slerp: consecutive samples are 5 mm
apart, so this is within 0.1 mm of a straight or arc path), solved by IK seeded halfway
in joint space, halving again where needed (at most `MAX_HALVINGS` times). `refine_follow`
does the same for a master and its follower together, the follower's pose being the
master's · X, so that their samples still correspond one to one. A sample the IK cannot
solve within its tolerance is not inserted (the segment stays as planned).
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np
import numpy.typing as npt
import pinocchio as pin

from rdsl.ir.poses import Matrix
from rdsl.robots.kinematics import ChainKinematics

FloatArray = npt.NDArray[np.float64]

MAX_JOINT_STEP_RAD = math.radians(2.0)
"""The largest joint motion between two samples after refinement (rad; m for a prismatic
joint, which no library arm has)."""
MAX_HALVINGS = 4
"""How often a segment is halved at most (16 samples for one of the planner's)."""


def halfway(a: Matrix, b: Matrix) -> Matrix:
    """The pose halfway from a to b: position halfway, orientation by slerp."""
    pose = np.eye(4)
    pose[:3, 3] = 0.5 * (a[:3, 3] + b[:3, 3])
    pose[:3, :3] = a[:3, :3] @ pin.exp3(0.5 * pin.log3(np.ascontiguousarray(a[:3, :3].T
                                                                            @ b[:3, :3])))
    return pose


def _inverse(tool: Matrix) -> Matrix:
    inverse = np.eye(4)
    inverse[:3, :3] = tool[:3, :3].T
    inverse[:3, 3] = -tool[:3, :3].T @ tool[:3, 3]
    return inverse


def _solve(kin: ChainKinematics, pose: Matrix, tool_inverse: Matrix, a: FloatArray,
           b: FloatArray) -> FloatArray | None:
    seed = 0.5 * (a + b)
    result = kin.ik(pose @ tool_inverse, seed=seed, rest=seed)
    return result.q if result.ok else None


def refine_path(kin: ChainKinematics, joint_path: Sequence[Sequence[float]],
                tcp_path: Sequence[Matrix], tool: Matrix | None = None,
                max_step: float = MAX_JOINT_STEP_RAD
                ) -> tuple[tuple[tuple[float, ...], ...], tuple[Matrix, ...]]:
    """The planned path with samples inserted where a joint moves more than `max_step`
    (module docstring); `tool` the setTool offset (the TCP is the link frame · tool)."""
    inverse = _inverse(np.eye(4) if tool is None else np.asarray(tool, dtype=float))
    joints = [np.asarray(q, dtype=float) for q in joint_path]
    poses = [np.asarray(p, dtype=float) for p in tcp_path]
    out_q, out_p = [joints[0]], [poses[0]]

    def split(qa: FloatArray, pa: Matrix, qb: FloatArray, pb: Matrix, depth: int) -> None:
        if depth < MAX_HALVINGS and float(np.abs(qb - qa).max()) > max_step:
            middle = halfway(pa, pb)
            q = _solve(kin, middle, inverse, qa, qb)
            if q is not None:
                split(qa, pa, q, middle, depth + 1)
                split(q, middle, qb, pb, depth + 1)
                return
        out_q.append(qb)
        out_p.append(pb)

    for k in range(len(joints) - 1):
        split(joints[k], poses[k], joints[k + 1], poses[k + 1], 0)
    return tuple(tuple(float(v) for v in q) for q in out_q), tuple(out_p)


def refine_follow(master: ChainKinematics, master_path: Sequence[Sequence[float]],
                  master_tcp: Sequence[Matrix], follower: ChainKinematics,
                  follower_path: Sequence[Sequence[float]], offset: Matrix,
                  master_tool: Matrix | None = None, follower_tool: Matrix | None = None,
                  max_step: float = MAX_JOINT_STEP_RAD
                  ) -> tuple[tuple[tuple[float, ...], ...], tuple[Matrix, ...],
                             tuple[tuple[float, ...], ...], tuple[Matrix, ...]]:
    """A master's planned path and its follower's (one sample each per master sample, the
    follower's TCP at the master's · `offset`) with samples inserted in both where a joint
    of either moves more than `max_step`: (master joints, master TCP, follower joints,
    follower TCP)."""
    if len(master_path) != len(follower_path):
        raise ValueError("the master's and the follower's paths must correspond")
    x = np.asarray(offset, dtype=float)
    inverse_m = _inverse(np.eye(4) if master_tool is None else np.asarray(master_tool))
    inverse_s = _inverse(np.eye(4) if follower_tool is None else np.asarray(follower_tool))
    qm = [np.asarray(q, dtype=float) for q in master_path]
    qs = [np.asarray(q, dtype=float) for q in follower_path]
    pm = [np.asarray(p, dtype=float) for p in master_tcp]
    out: list[tuple[FloatArray, Matrix, FloatArray]] = [(qm[0], pm[0], qs[0])]

    def split(a: tuple[FloatArray, Matrix, FloatArray], b: tuple[FloatArray, Matrix, FloatArray],
              depth: int) -> None:
        step = max(float(np.abs(b[0] - a[0]).max()), float(np.abs(b[2] - a[2]).max()))
        if depth < MAX_HALVINGS and step > max_step:
            middle = halfway(a[1], b[1])
            m = _solve(master, middle, inverse_m, a[0], b[0])
            s = _solve(follower, middle @ x, inverse_s, a[2], b[2])
            if m is not None and s is not None:
                split(a, (m, middle, s), depth + 1)
                split((m, middle, s), b, depth + 1)
                return
        out.append(b)

    for k in range(len(qm) - 1):
        split((qm[k], pm[k], qs[k]), (qm[k + 1], pm[k + 1], qs[k + 1]), 0)

    master_joints = tuple(tuple(float(v) for v in m) for m, _, _ in out)
    follower_joints = tuple(tuple(float(v) for v in s) for _, _, s in out)
    return (master_joints, tuple(p for _, p, _ in out), follower_joints,
            tuple(p @ x for _, p, _ in out))


__all__ = ["MAX_HALVINGS", "MAX_JOINT_STEP_RAD", "halfway", "refine_follow", "refine_path"]
