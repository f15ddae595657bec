"""Cartesian paths of the Part B motions (docs/language.md B3, B4) and how a chain follows them.

Units: metres and radians inside; poses are 4x4 homogeneous matrices in the robot's base
frame; joint vectors are in the group's JVector order (radians, metres for prismatic joints).

- `CartesianPath`: the TCP's path of `moveLinear`, `moveRelative`, `contactMove`
  (`straight_path`: position linear, orientation by slerp) and `moveArc` (`arc_path`: the
  circle through three positions, orientation by slerp start -> end), as `pose_at(s)` for the
  path fraction s in [0, 1], uniform in arc length and in rotation angle.
- `sample_fractions`: where a path is checked: consecutive samples at most 5 mm and 2 degrees
  apart (B3).
- `solve_path`: inverse kinematics at every sample, each seeded by the previous solution;
  a sample solved within 1 mm and 1 degree is feasible, a joint that moves more than 10
  degrees (10 mm for a prismatic joint) between two samples is a jump. The answer's
  `fraction` is MoveIt's computeCartesianPath fraction: the part of the path feasible before
  the first failure.
- `follower_poses`: the derived path of `S follows M` (B4), pose(S) = pose(M)·X.
- `via_joint_path`: `moveVia` in joint space through the solution of every via.
- `joint_line`: the joint-space straight line of `moveTo`, sampled.
- `path_duration`: the `model` time model's duration of a sampled joint path (see there).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Literal

import attrs
import numpy as np
import numpy.typing as npt
import pinocchio as pin

from rdsl.ir.poses import Matrix, angular_distance
from rdsl.robots.kinematics import ChainKinematics
from rdsl.robots.limits import JointLimits

MAX_STEP_M = 0.005
"""Largest TCP translation between two checked samples of a path (B3): 5 mm."""
MAX_ANGLE_RAD = math.radians(2.0)
"""Largest TCP rotation between two checked samples of a path (B3): 2 degrees."""
PATH_POSITION_TOLERANCE_M = 1e-3
"""A sample is feasible when the IK puts the TCP within 1 mm of it ..."""
PATH_ORIENTATION_TOLERANCE_RAD = math.radians(1.0)
"""... and within 1 degree (B3)."""
JUMP_REVOLUTE_RAD = math.radians(10.0)
"""A revolute joint moving more than 10 degrees between two samples is a jump (B3)."""
JUMP_PRISMATIC_M = 0.010
"""A prismatic joint moving more than 10 mm between two samples is a jump."""
ARC_TOLERANCE_M = 1e-4
"""Arc points within 0.1 mm (the IK's tolerance: a motion's start is known only that well)
coincide, and three points are collinear when one lies within it of the line through the
other two (the triangle's height on its longest side, metres)."""


class PathError(ValueError):
    """A path that cannot be built (collinear arc points); `code` is the diagnostic code."""

    def __init__(self, message: str, code: str = "arc-collinear") -> None:
        super().__init__(message)
        self.message = message
        self.code = code


def _slerp(r0: Matrix, r1: Matrix, s: float) -> Matrix:
    """The rotation a fraction s of the way from r0 to r1 along the shortest great arc."""
    omega = pin.log3(np.ascontiguousarray(r0.T @ r1))
    rotation: Matrix = r0 @ pin.exp3(s * omega)
    return rotation


@attrs.frozen(eq=False)
class CartesianPath:
    """A TCP path from `start` to `end` (4x4 poses, metres), straight or a circle arc.

    For an arc, `centre` (m), `radius` (m), the unit vectors `u` (centre -> start) and `v`
    (in the plane, 90 degrees ahead) and `sweep` (rad, in (0, 2 pi)) place the circle; the
    position at s is centre + radius (cos(s sweep) u + sin(s sweep) v). The orientation is
    the slerp from start to end in both kinds.
    """

    start: Matrix
    end: Matrix
    kind: Literal["straight", "arc"] = "straight"
    centre: Matrix | None = None
    radius: float = 0.0
    u: Matrix | None = None
    v: Matrix | None = None
    sweep: float = 0.0

    def position_at(self, s: float) -> Matrix:
        """The TCP position (m) at path fraction s (clamped into [0, 1])."""
        s = min(1.0, max(0.0, float(s)))
        if self.kind == "arc":
            assert self.centre is not None and self.u is not None and self.v is not None
            angle = s * self.sweep
            position: Matrix = self.centre + self.radius * (
                math.cos(angle) * self.u + math.sin(angle) * self.v)
            return position
        p0, p1 = self.start[:3, 3], self.end[:3, 3]
        straight: Matrix = p0 + s * (p1 - p0)
        return straight

    def pose_at(self, s: float) -> Matrix:
        """The TCP pose (4x4) at path fraction s in [0, 1]: s = 0 is `start`, 1 is `end`."""
        s = min(1.0, max(0.0, float(s)))
        pose = np.eye(4)
        pose[:3, :3] = _slerp(self.start[:3, :3], self.end[:3, :3], s)
        pose[:3, 3] = self.position_at(s)
        if s == 1.0 and self.kind == "straight":
            pose[:3, 3] = self.end[:3, 3]  # exactly the target, not p0 + (p1 - p0)
        return pose

    @property
    def length(self) -> float:
        """The length of the TCP's path, metres."""
        if self.kind == "arc":
            return self.radius * self.sweep
        return float(np.linalg.norm(self.end[:3, 3] - self.start[:3, 3]))

    @property
    def rotation(self) -> float:
        """The angle the TCP turns along the path, radians (in [0, pi])."""
        return angular_distance(self.start[:3, :3], self.end[:3, :3])

    @property
    def constant_orientation(self) -> bool:
        """Whether the TCP keeps its orientation along the path (within 1e-12 rad)."""
        return self.rotation < 1e-12


def straight_path(start: Matrix, end: Matrix) -> CartesianPath:
    """The straight path from `start` to `end` (4x4): position linear, orientation slerp."""
    return CartesianPath(np.array(start, dtype=float), np.array(end, dtype=float))


def _describe(point: Matrix) -> str:
    return "[" + ", ".join(f"{float(v):.4g}" for v in point) + "]"


def arc_path(start: Matrix, via_position: Sequence[float] | Matrix, end: Matrix) -> CartesianPath:
    """The circle arc from `start` through `via_position` (m) to `end` (4x4 poses).

    Raises PathError (`arc-collinear`) when the three positions are collinear or two of them
    coincide: no circle passes through them. The message names the points (metres).
    """
    p0 = np.asarray(start, dtype=float)[:3, 3]
    pv = np.asarray(via_position, dtype=float).reshape(3)
    p1 = np.asarray(end, dtype=float)[:3, 3]
    a, b = pv - p0, p1 - p0
    normal = np.cross(a, b)
    area = float(np.linalg.norm(normal))  # twice the triangle's area, m^2
    sides = [float(np.linalg.norm(a)), float(np.linalg.norm(b)), float(np.linalg.norm(p1 - pv))]
    if min(sides) < ARC_TOLERANCE_M or area / max(sides) < ARC_TOLERANCE_M:
        raise PathError(
            f"no circle arc passes through the start {_describe(p0)}, the via "
            f"{_describe(pv)} and the end {_describe(p1)} (metres): the points are "
            "collinear or two of them coincide", "arc-collinear")
    offset = np.cross(float(a @ a) * b - float(b @ b) * a, normal) / (2.0 * area * area)
    centre = p0 + offset
    radius = float(np.linalg.norm(offset))
    u = -offset / radius
    w = normal / area
    v = np.cross(w, u)
    # With the normal a x b, the turn from the start through the via to the end is positive.
    end_angle = math.atan2(float((p1 - centre) @ v), float((p1 - centre) @ u)) % (2 * math.pi)
    return CartesianPath(np.array(start, dtype=float), np.array(end, dtype=float), "arc",
                         centre, radius, u, v, end_angle)


def sample_fractions(path: CartesianPath, max_step: float = MAX_STEP_M,
                     max_angle: float = MAX_ANGLE_RAD) -> tuple[float, ...]:
    """Path fractions from 0 to 1 (both included), evenly spaced so that consecutive samples
    are at most `max_step` metres (along the path, so also in a straight line) and
    `max_angle` radians apart."""
    n = max(1, math.ceil(path.length / max_step - 1e-9), math.ceil(path.rotation / max_angle
                                                                    - 1e-9))
    return tuple(i / n for i in range(n)) + (1.0,)


@attrs.frozen
class PathSolution:
    """Joint values along a path. `joints`: the solution at each feasible sample from the
    start, in order (SI, JVector order); `fraction`: the path fraction feasible before the
    first failure (1.0 when `ok`); `reason`: why it stopped ("" when ok)."""

    joints: tuple[tuple[float, ...], ...]
    fraction: float
    ok: bool
    reason: str = ""


def prismatic_joints(kin: ChainKinematics) -> tuple[bool, ...]:
    """Per joint of the chain (JVector order): whether it is prismatic (pinocchio's model)."""
    model = kin.model
    return tuple(model.joints[model.getJointId(name)].shortname().startswith("JointModelP")
                 for name in kin.joint_names)


def _jump(kin: ChainKinematics, prismatic: Sequence[bool], a: np.ndarray,
          b: np.ndarray) -> str:
    """The description of the first joint that jumps from a to b, or ""."""
    for name, is_prismatic, x, y in zip(kin.joint_names, prismatic, a, b, strict=True):
        delta = abs(float(y) - float(x))
        if is_prismatic and delta > JUMP_PRISMATIC_M:
            return f"joint {name} jumps {delta * 1000:.1f} mm"
        if not is_prismatic and delta > JUMP_REVOLUTE_RAD:
            return f"joint {name} jumps {math.degrees(delta):.1f} degrees"
    return ""


def solve_path(kin: ChainKinematics, poses: Sequence[Matrix], seed: Sequence[float] | Matrix,
               fractions: Sequence[float] | None = None,
               rest: Sequence[float] | Matrix | None = None) -> PathSolution:
    """Inverse kinematics of `kin` at every pose (4x4, of the chain's TCP link), in order,
    each solved from the previous solution (the first from `seed`).

    `fractions` are the poses' path fractions (default: evenly spaced from 0 to 1), `rest`
    where the redundancy is pulled (default: the previous solution, so the redundant joints
    do not drift). The answer stops at the first sample solved worse than 1 mm / 1 degree
    or reached by a jump (module docstring); its `fraction` is the fraction of the last
    feasible sample.
    """
    count = len(poses)
    if count == 0:
        return PathSolution((), 1.0, True)
    s_of = list(fractions) if fractions is not None else (
        [0.0] if count == 1 else [i / (count - 1) for i in range(count)])
    prismatic = prismatic_joints(kin)
    previous = np.asarray(seed, dtype=float)
    solved: list[tuple[float, ...]] = []
    fraction = 0.0
    for index, pose in enumerate(poses):
        result = kin.ik(pose, seed=previous, rest=previous if rest is None else rest)
        where = f"{100 * s_of[index]:.0f}% of the path"
        if (result.position_error_m > PATH_POSITION_TOLERANCE_M
                or result.orientation_error_rad > PATH_ORIENTATION_TOLERANCE_RAD):
            return PathSolution(tuple(solved), fraction, False, (
                f"at {where} the closest configuration found is "
                f"{result.position_error_m * 1000:.1f} mm and "
                f"{math.degrees(result.orientation_error_rad):.1f} degrees away"))
        jump = _jump(kin, prismatic, previous, result.q)
        if jump:
            return PathSolution(tuple(solved), fraction, False, f"{jump} at {where}")
        previous = result.q
        solved.append(tuple(float(v) for v in result.q))
        fraction = s_of[index]
    return PathSolution(tuple(solved), 1.0, True)


def follower_poses(master_poses: Sequence[Matrix], offset: Matrix) -> tuple[Matrix, ...]:
    """The follower's TCP poses along the master's (B4): pose(S) = pose(M) · X, X = `offset`
    (4x4, the follower's TCP in the master's TCP frame, fixed on entry to `follows`)."""
    x = np.asarray(offset, dtype=float)
    return tuple(np.asarray(m, dtype=float) @ x for m in master_poses)


def joint_line(start: Sequence[float] | Matrix, end: Sequence[float] | Matrix,
               max_step: float = MAX_ANGLE_RAD) -> tuple[tuple[float, ...], ...]:
    """The joint-space straight line from start to end, sampled so that no joint moves more
    than `max_step` (rad or m) between samples; both ends included."""
    a, b = np.asarray(start, dtype=float), np.asarray(end, dtype=float)
    span = float(np.abs(b - a).max()) if len(a) else 0.0
    n = max(1, math.ceil(span / max_step - 1e-9))
    return tuple(tuple(float(v) for v in a + (b - a) * (i / n)) for i in range(n)) + (
        tuple(float(v) for v in b),)


def via_joint_path(kin: ChainKinematics, via_poses: Sequence[Matrix], end_pose: Matrix,
                   seed: Sequence[float] | Matrix,
                   rest: Sequence[float] | Matrix | None = None) -> PathSolution:
    """`moveVia` (B3): the joint-space path from `seed` through the IK solution of each via
    (4x4 poses of the TCP link) to that of `end_pose`, each solved from the previous.

    `joints` are the joint-space straight lines between consecutive solutions, sampled at
    most 2 degrees apart, so the path passes each via exactly where the IK put it (within
    0.1 mm and 0.1 degree); `fraction` counts the targets reached (k of n+1 vias and end).
    A target the IK cannot reach stops the path (`ok` False).
    """
    targets = [*via_poses, end_pose]
    previous = np.asarray(seed, dtype=float)
    joints: list[tuple[float, ...]] = [tuple(float(v) for v in previous)]
    for index, pose in enumerate(targets):
        result = kin.ik(pose, seed=previous, rest=previous if rest is None else rest)
        if not result.ok:
            what = "the end" if index == len(targets) - 1 else f"via {index + 1}"
            return PathSolution(tuple(joints), index / len(targets), False, (
                f"{what} is not reachable: the closest configuration found is "
                f"{result.position_error_m * 1000:.1f} mm and "
                f"{math.degrees(result.orientation_error_rad):.1f} degrees away"))
        joints.extend(joint_line(previous, result.q)[1:])
        previous = result.q
    return PathSolution(tuple(joints), 1.0, True)


@attrs.frozen(eq=False)
class PathBounds:
    """The bounds of a sampled joint path's time law, per segment (segment k joins samples k
    and k+1; u, the segment index, is the path parameter): `v_max[k]`, the highest du/dt,
    and `a_max[k]`, the highest |d2u/dt2| (numpy arrays; inf where nothing bounds them);
    optionally `node_max[k]`, the highest du/dt at sample k (where the path turns: the
    PyBullet back end's blended moveVia corners; None: no such bound)."""

    v_max: npt.NDArray[np.float64]
    a_max: npt.NDArray[np.float64]
    node_max: npt.NDArray[np.float64] | None = None

    def tighter(self, other: PathBounds) -> PathBounds:
        """The bounds of two paths travelled with one time law (a master and its follower:
        sample k of one is sample k of the other), the lower of both per segment."""
        nodes = [n for n in (self.node_max, other.node_max) if n is not None]
        return PathBounds(np.minimum(self.v_max, other.v_max),
                          np.minimum(self.a_max, other.a_max),
                          None if not nodes else np.minimum.reduce(nodes))


def path_bounds(joint_path: Sequence[Sequence[float]], specs: Sequence[JointLimits],
                cartesian_length: float = 0.0, speed_limit: float = math.inf,
                speed_scale: float = 1.0) -> PathBounds:
    """The per-segment bounds of `path_duration` (see there) of a path of two samples or more."""
    q = np.asarray(joint_path, dtype=float)
    delta = np.abs(np.diff(q, axis=0))  # segments x joints
    velocity = np.array([lim.velocity for lim in specs]) * speed_scale
    acceleration = np.array([lim.acceleration for lim in specs])
    segments = len(delta)
    step_length = cartesian_length / segments
    with np.errstate(divide="ignore"):
        v_joint = np.where(delta > 0, velocity / np.where(delta > 0, delta, 1.0), np.inf)
        a_joint = np.where(delta > 0, acceleration / np.where(delta > 0, delta, 1.0), np.inf)
    v_max = v_joint.min(axis=1) if delta.shape[1] else np.full(segments, np.inf)
    a_max = a_joint.min(axis=1) if delta.shape[1] else np.full(segments, np.inf)
    if step_length > 0 and math.isfinite(speed_limit):
        v_max = np.minimum(v_max, speed_scale * speed_limit / step_length)
    return PathBounds(v_max, a_max)


def node_speeds(bounds: PathBounds) -> npt.NDArray[np.float64]:
    """The time-optimal path speed du/dt at every sample under `bounds`, at rest at both ends
    (the forward-backward pass of `path_duration`)."""
    v_max, a_max = bounds.v_max, bounds.a_max
    segments = len(v_max)
    node = np.empty(segments + 1)  # squared path speed at each sample
    node[0] = node[-1] = 0.0
    node[1:-1] = np.minimum(v_max[:-1], v_max[1:]) ** 2
    if bounds.node_max is not None:
        node = np.minimum(node, bounds.node_max ** 2)
    for k in range(segments):  # forward: reachable by accelerating from the start
        node[k + 1] = min(node[k + 1], node[k] + 2.0 * a_max[k])
    for k in range(segments - 1, -1, -1):  # backward: able to stop at the end
        node[k] = min(node[k], node[k + 1] + 2.0 * a_max[k])
    speeds: npt.NDArray[np.float64] = np.sqrt(node)
    return speeds


def path_duration(joint_path: Sequence[Sequence[float]], specs: Sequence[JointLimits],
                  cartesian_length: float = 0.0, speed_limit: float = math.inf,
                  speed_scale: float = 1.0) -> float:
    """Seconds to travel a sampled joint path from rest to rest, time-optimally.

    Method: the path is the polyline through the samples; let u be the segment index (segment
    k is u in [k, k+1], travelled linearly in joint space). On segment k the path speed
    du/dt is at most min over joints j of `speed_scale` v_j / |dq_kj| and, for the TCP,
    `speed_scale` `speed_limit` / dL (dL = `cartesian_length` / segments: the samples of a
    Cartesian path are evenly spaced along it); the path acceleration is at most
    min_j a_j / |dq_kj| (`specs` in the path's joint order: velocity, acceleration limits;
    setSpeed scales velocities only, as MoveIt's velocity scaling). The time-optimal speed
    profile under these piecewise-constant bounds (`path_bounds`), at rest at both ends, is
    found exactly by the forward-backward pass of time-optimal path parameterisation
    (`node_speeds`: each node's speed is the lowest of its two segments' limits, of what
    acceleration from the start allows and of what deceleration to the end allows), then
    each segment's time from its entry and exit speeds (`segment_time`: accelerate, cruise,
    decelerate). Jerk limits and the acceleration of turning at a sample are not modelled:
    ruckig times point-to-point motions, this the sampled paths. The PyBullet back end
    tracks this same time law (rdsl/backends/pybullet/paths.py).
    """
    if len(joint_path) < 2:
        return 0.0
    return bounded_duration(path_bounds(joint_path, specs, cartesian_length, speed_limit,
                                        speed_scale))


def bounded_duration(bounds: PathBounds) -> float:
    """Seconds of the time-optimal rest-to-rest time law under `bounds`."""
    speeds = node_speeds(bounds)
    return float(sum(segment_time(float(speeds[k]), float(speeds[k + 1]),
                                  float(bounds.v_max[k]), float(bounds.a_max[k]))
                     for k in range(len(bounds.v_max))))


def segment_peak(v0: float, v1: float, v_max: float, a_max: float) -> float:
    """The highest path speed on a segment entered at v0 and left at v1 (finite bounds)."""
    peak = min(v_max, math.sqrt(a_max + 0.5 * (v0 * v0 + v1 * v1)))
    return max(peak, v0, v1)  # rounding: never below the ends the bounds allow


def segment_time(v0: float, v1: float, v_max: float, a_max: float) -> float:
    """Time to travel a unit of path parameter from speed v0 to v1, within v_max and a_max."""
    if not math.isfinite(v_max):
        return 0.0  # nothing moves on this segment
    if not math.isfinite(a_max):
        return 1.0 / v_max
    peak = segment_peak(v0, v1, v_max, a_max)
    accelerate = (peak * peak - v0 * v0) / (2.0 * a_max)
    decelerate = (peak * peak - v1 * v1) / (2.0 * a_max)
    cruise = max(0.0, 1.0 - accelerate - decelerate)
    return (peak - v0) / a_max + (peak - v1) / a_max + (cruise / peak if peak > 0 else 0.0)
