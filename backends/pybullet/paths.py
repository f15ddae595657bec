"""Timed joint paths: what the simulator tracks for a Part B motion (no IK while stepping).

The trace model's planner (rdsl/backends/planning: motions.py, paths.py) has already done the
geometry before a motion starts, as MoveIt's computeCartesianPath does: the TCP path is
sampled (at most 5 mm and 2 degrees apart, B3), inverse kinematics is solved at every sample
(each seeded by the previous, the `fraction` checked), a follower's samples are pose(M)·X at
the master's samples (B4), the `setTool` offset is in the TCP poses and the IK targets. Its
`PlannedMotion` carries the result: `joint_path` (SI joint samples, start to end),
`tcp_path` (the TCP poses there, tool included) and a moveVia's `via_poses`. This module
only times those joint paths for the simulation, as pure functions of plain data:

- `SampledPath` (moveLinear, moveArc, moveRelative, contactMove, and master + follower of
  `follows`): the joint path is the polyline through the samples, travelled with the
  time-optimal law of the trace model's `model` time model (`planning.paths.path_bounds`,
  `node_speeds`, `segment_time`: a TOPP forward-backward pass under per-segment path speed
  and acceleration bounds from the joint velocity and acceleration limits and the TCP speed
  limit), so a path takes in the simulation exactly the duration the trace model planned.
  Jerk is not limited (the position controller absorbs it).
- `timed_follow`: master and follower along one time law (their k-th samples belong
  together, pose(S_k) = pose(M_k)·X), within the tighter bounds of the two, so the follower
  stays on pose(M)·X at every instant and not only at the samples.
- `ViaTrajectory` (moveVia): a joint-space trajectory through the via solutions without
  stopping: one time-synchronised ruckig trajectory per stretch between waypoints, with
  non-zero velocities at the vias (the rule in `via_velocities`); each via is passed
  exactly in joint space, so the TCP passes it within the IK's 0.1 mm.
- `scaled`/`together`: the motions of a `together` step (or any group that must start and
  end together) time-scaled to the longest: t -> t·k, velocities / k, accelerations / k²,
  so limits stay respected.
- `MotionLimits`/`motion_limits`: the limits a motion is timed within (rdsl/robots/limits:
  joint velocity and acceleration, the TCP speed limit, the contactMove approach speed),
  velocities scaled by the component's `setSpeed` factor, accelerations not (as the trace
  model and MoveIt's velocity scaling).

Every timed path answers `duration`, `target` and `sample(t) -> (positions, velocities)`
(the interface of `planning.trajectory.JointTrajectory`, which the executor already tracks
for moveTo), at rest before 0 and after `duration`. The path starts at its first sample, at
rest: the executor starts it once the previous motions of its joints have settled there.
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Sequence
from typing import Protocol

import attrs
import numpy as np
import numpy.typing as npt
from ruckig import InputParameter, Result, Ruckig, Synchronization, Trajectory

from rdsl.backends.planning.motions import travel
from rdsl.backends.planning.paths import PathBounds, node_speeds, path_bounds, segment_peak
from rdsl.ir.poses import Matrix, Pose6
from rdsl.robots.limits import (
    JointLimits,
    approach_speed,
    cartesian_speed_limit,
    joint_limits,
)
from rdsl.robots.model import RobotModel

FloatArray = npt.NDArray[np.float64]
JointPath = Sequence[Sequence[float]] | FloatArray
"""Joint samples, start to end (rows: samples, SI, the motion's joint order)."""

CARTESIAN_KINDS = frozenset({"moveLinear", "moveArc", "moveRelative", "contactMove"})
"""Motions whose joint path samples a straight or arc TCP path (timed by `SampledPath`)."""
VIA_MATCH_M = 1e-3
"""A sample of a moveVia's path is its via when its TCP is within 1 mm of the via's position
(the IK puts it within 0.1 mm)."""
GRID_STEP = 1.0 / 2400.0
"""Seconds between two tabulated values of a smoothed `SampledPath` (a tenth of a step)."""
VIA_VELOCITY_SCALES = (1.0, 0.75, 0.5, 0.25)
"""The factors of the via tangents `ViaTrajectory` tries (the fastest wins)."""


class TimedPath(Protocol):
    """A joint trajectory the executor tracks (SI, the motion's joint order)."""

    @property
    def duration(self) -> float:
        """Seconds from the start to the end (at rest at both)."""
        ...

    @property
    def target(self) -> tuple[float, ...]:
        """The joints at the end."""
        ...

    def sample(self, t: float) -> tuple[list[float], list[float]]:
        """(positions, velocities) at `t` seconds after the start (clamped to the ends)."""
        ...


@attrs.frozen
class MotionLimits:
    """What a motion is timed within: `joints`, each joint's limits (the motion's joint
    order); `speed`, the component's setSpeed factor in (0, 1] (scales the velocity limits
    and the TCP speed, not accelerations); `tcp_speed`, the TCP speed limit before `speed`
    scales it (m/s; inf: none); `smoothing`, the window (s) over which a `SampledPath`
    smooths its time law (0: none)."""

    joints: tuple[JointLimits, ...]
    speed: float = 1.0
    tcp_speed: float = math.inf
    smoothing: float = 0.0

    def scaled_joints(self) -> tuple[JointLimits, ...]:
        """The joint limits with velocities scaled by `speed` (what ruckig is given)."""
        if self.speed == 1.0:
            return self.joints
        return tuple(attrs.evolve(j, velocity=j.velocity * self.speed) for j in self.joints)


def motion_limits(model: RobotModel, joints: Sequence[str], kind: str,
                  speed: float = 1.0) -> MotionLimits:
    """The limits of a motion of `kind` of the named joints (as the `model` time model
    times it): a contactMove's TCP at the approach speed, the other path motions (every
    kind of `planning.motions.PATH_KINDS`) at the robot's TCP speed limit, joint motions
    without a TCP limit; the smoothing window is the longest time a joint takes to build
    up its acceleration limit at its jerk limit (`SampledPath`)."""
    limits = joint_limits(model)
    per_joint = tuple(limits[j] for j in joints)
    window = max((lim.acceleration / lim.jerk for lim in per_joint), default=0.0)
    if kind == "contactMove":
        return MotionLimits(per_joint, speed, approach_speed(model), window)
    if kind in CARTESIAN_KINDS or kind in ("moveVia", "follow"):
        return MotionLimits(per_joint, speed, cartesian_speed_limit(model), window)
    return MotionLimits(per_joint, speed, smoothing=window)


def _bounds(joint_path: JointPath, tcp_path: Sequence[Matrix] | None,
            limits: MotionLimits) -> PathBounds:
    length = travel(tcp_path) if tcp_path else 0.0
    return path_bounds(np.asarray(joint_path, dtype=float).tolist(), limits.joints, length,
                       limits.tcp_speed, limits.speed)


class SampledPath:
    """A sampled joint path (n >= 1 samples) travelled with the time-optimal law under
    `bounds` (module docstring), smoothed over `smoothing` seconds.

    The law: u(t), the segment index, accelerates, cruises and decelerates on each segment
    between the speeds `node_speeds` gives at the samples, in `optimal_duration` seconds.
    Its acceleration jumps (it is not jerk-limited), and a position-controlled arm stopped
    by a jump rings. With `smoothing` w > 0 the path follows instead the moving average
    U(t) = (1/w) of the integral of u over [t - w, t]: U' = (u(t) - u(t - w)) / w is the mean
    of u' (never above its largest), U'' the mean of u'' (the acceleration bounds hold where
    they are constant over the window) and the jerk is at most 2 a / w where the law changes
    between accelerating and braking, a / w at each other corner; it starts and ends at
    rest and lasts w longer. Where the mean over the window exceeds the bounds of the
    segment it is on (the bounds change along the path), the whole smoothed law is slowed
    by the `time_scale` that brings it back within them (a few per cent at most on the
    YuMi's lines). `motion_limits` picks w = max_j a_j / j_j, the time ruckig
    gives a joint to build up its acceleration (0.1 s for the YuMi's arms). U is tabulated
    every `GRID_STEP` (about; a whole number of steps per window) and interpolated.

    `parameter(t)` is (u, du/dt, d2u/dt2), u in [0, n - 1]; the joints are
    q(t) = q_k + (u - k)(q_{k+1} - q_k) on segment k, their velocity (q_{k+1} - q_k) du/dt.
    """

    def __init__(self, joint_path: JointPath, bounds: PathBounds,
                 smoothing: float = 0.0) -> None:
        q = np.asarray(joint_path, dtype=float)
        if q.ndim != 2 or len(q) == 0:
            raise ValueError("a sampled path needs at least one sample")
        self.samples: FloatArray = q
        self.steps: FloatArray = np.diff(q, axis=0)
        self.target = tuple(float(v) for v in q[-1])
        self.dofs = q.shape[1]
        self.bounds = bounds
        # per segment: entry speed, peak speed, exit speed, acceleration, the end times of
        # its accelerating and cruising phases (relative), its duration
        self._segments: list[tuple[float, float, float, float, float, float, float]] = []
        self._starts: list[float] = []
        total = 0.0
        if len(q) > 1:
            speeds = node_speeds(bounds)
            for k in range(len(q) - 1):
                segment = _segment(float(speeds[k]), float(speeds[k + 1]),
                                   float(bounds.v_max[k]), float(bounds.a_max[k]))
                self._starts.append(total)
                self._segments.append(segment)
                total += segment[6]
        self.optimal_duration = total
        self.smoothing = smoothing if smoothing > 0.0 and total > 0.0 else 0.0
        self.duration = total + self.smoothing
        self._grid: FloatArray | None = None
        self._grid_step = 0.0
        self.time_scale = 1.0
        if self.smoothing:
            self._tabulate()

    def _tabulate(self) -> None:
        """U, U', U'' every grid step from 0 to `duration` (see the class docstring), and
        the time scale that keeps them within the bounds of the segment they are on."""
        window = self.smoothing
        per_window = max(1, round(window / GRID_STEP))
        h = window / per_window
        count = math.ceil(self.duration / h - 1e-9) + 1
        times = -window + h * np.arange(count + per_window)
        law = np.array([self.optimal(float(t)) for t in times])
        integral = np.concatenate(([0.0], np.cumsum(0.5 * h * (law[1:, 0] + law[:-1, 0]))))
        grid = np.empty((count, 3))
        grid[:, 0] = (integral[per_window:] - integral[:-per_window]) / window
        grid[:, 1:] = (law[per_window:, :2] - law[:-per_window, :2]) / window
        grid[-1] = (float(len(self._segments)), 0.0, 0.0)
        # The mean over the window may exceed the bounds where they change along the
        # path: slow the whole law down until it does not (velocities scale with 1/k,
        # accelerations with 1/k^2).
        on = np.clip(grid[:, 0].astype(int), 0, len(self._segments) - 1)
        with np.errstate(divide="ignore", invalid="ignore"):
            speed = np.nan_to_num(np.abs(grid[:, 1]) / self.bounds.v_max[on])
            push = np.nan_to_num(np.abs(grid[:, 2]) / self.bounds.a_max[on])
        self.time_scale = max(1.0, float(speed.max(initial=0.0)),
                              math.sqrt(float(push.max(initial=0.0))))
        grid[:, 1] /= self.time_scale
        grid[:, 2] /= self.time_scale ** 2
        self.duration *= self.time_scale
        self._grid, self._grid_step = grid, h * self.time_scale

    def optimal(self, t: float) -> tuple[float, float, float]:
        """(u, du/dt, d2u/dt2) of the unsmoothed time-optimal law at `t` seconds."""
        if not self._segments or t <= 0.0:
            return 0.0, 0.0, 0.0
        if t >= self.optimal_duration:
            return float(len(self._segments)), 0.0, 0.0
        k = max(0, bisect.bisect_right(self._starts, t) - 1)
        u, du, ddu = _advance(self._segments[k], t - self._starts[k])
        return k + u, du, ddu

    def parameter(self, t: float) -> tuple[float, float, float]:
        """(u, du/dt, d2u/dt2) at `t` seconds: 0 before the start, n - 1 after the end."""
        grid = self._grid
        if grid is None:
            return self.optimal(t)
        if t <= 0.0:
            return 0.0, 0.0, 0.0
        if t >= self.duration:
            return float(len(self._segments)), 0.0, 0.0
        x = t / self._grid_step
        i = int(x)
        if i >= len(grid) - 1:
            return float(len(self._segments)), 0.0, 0.0
        f = x - i
        a, b = grid[i], grid[i + 1]
        return (float(a[0] + f * (b[0] - a[0])), float(a[1] + f * (b[1] - a[1])),
                float(a[2] + f * (b[2] - a[2])))

    def sample(self, t: float) -> tuple[list[float], list[float]]:
        """(positions, velocities) at `t` seconds after the start (TimedPath)."""
        u, du, _ = self.parameter(t)
        if u >= len(self._segments):
            return list(self.target), [0.0] * self.dofs
        k = min(int(u), len(self._segments) - 1)
        step = self.steps[k]
        position = self.samples[k] + (u - k) * step
        return position.tolist(), (du * step).tolist()


def _segment(v0: float, v1: float, v_max: float,
             a_max: float) -> tuple[float, float, float, float, float, float, float]:
    """A segment's phases (see `SampledPath._segments`), as `planning.paths.segment_time`
    times them."""
    if not math.isfinite(v_max):
        return 0.0, 0.0, 0.0, math.inf, 0.0, 0.0, 0.0  # nothing moves: no time
    if not math.isfinite(a_max):
        return v_max, v_max, v_max, math.inf, 0.0, 1.0 / v_max, 1.0 / v_max
    peak = segment_peak(v0, v1, v_max, a_max)
    accelerate = (peak * peak - v0 * v0) / (2.0 * a_max)
    decelerate = (peak * peak - v1 * v1) / (2.0 * a_max)
    cruise = max(0.0, 1.0 - accelerate - decelerate)
    t_accelerate = (peak - v0) / a_max
    t_cruise = cruise / peak if peak > 0 else 0.0
    t_decelerate = (peak - v1) / a_max
    return (v0, peak, v1, a_max, t_accelerate, t_accelerate + t_cruise,
            t_accelerate + t_cruise + t_decelerate)


def _advance(segment: tuple[float, float, float, float, float, float, float],
             tau: float) -> tuple[float, float, float]:
    """(distance in [0, 1], speed, acceleration) `tau` seconds into a segment."""
    v0, peak, _, a, t1, t2, t3 = segment
    if tau >= t3:
        return 1.0, segment[2], 0.0
    if tau < t1:
        return v0 * tau + 0.5 * a * tau * tau, v0 + a * tau, a
    d1 = v0 * t1 + 0.5 * a * t1 * t1
    if tau < t2:
        return d1 + peak * (tau - t1), peak, 0.0
    r = tau - t2
    d2 = d1 + peak * (t2 - t1)
    return min(1.0, d2 + peak * r - 0.5 * a * r * r), peak - a * r, -a


def timed_path(joint_path: JointPath, tcp_path: Sequence[Matrix] | None,
               limits: MotionLimits) -> SampledPath:
    """The time-optimal `SampledPath` of a planned path motion (moveLinear, moveArc,
    moveRelative, contactMove, or any joint path alone): `joint_path` and `tcp_path` as the
    planner gave them (`PlannedMotion`); the TCP's travel bounds its speed."""
    if len(joint_path) < 2:
        return SampledPath(joint_path, PathBounds(np.zeros(0), np.zeros(0)))
    return SampledPath(joint_path, _bounds(joint_path, tcp_path, limits), limits.smoothing)


def timed_follow(master_path: JointPath,
                 master_tcp: Sequence[Matrix] | None, master_limits: MotionLimits,
                 follower_path: JointPath,
                 follower_tcp: Sequence[Matrix] | None,
                 follower_limits: MotionLimits) -> tuple[SampledPath, SampledPath]:
    """A master's motion and its follower's derived motion along one time law (B4): both
    paths have a sample per master sample; each segment is bounded by the tighter of the
    two chains' bounds, so both respect their limits and arrive at sample k together."""
    if len(master_path) != len(follower_path):
        raise ValueError(f"the master's path has {len(master_path)} samples, the "
                         f"follower's {len(follower_path)}: they must correspond")
    if len(master_path) < 2:
        return (timed_path(master_path, master_tcp, master_limits),
                timed_path(follower_path, follower_tcp, follower_limits))
    bounds = _bounds(master_path, master_tcp, master_limits).tighter(
        _bounds(follower_path, follower_tcp, follower_limits))
    window = max(master_limits.smoothing, follower_limits.smoothing)
    return (SampledPath(master_path, bounds, window),
            SampledPath(follower_path, bounds, window))


def via_waypoints(joint_path: JointPath, tcp_path: Sequence[Matrix],
                  via_poses: Sequence[Pose6]) -> tuple[tuple[float, ...], ...]:
    """The start, the joint solution of every via and the end of a planned moveVia: the
    planner's path runs through each via's IK solution (`planning.paths.via_joint_path`);
    via i is the first sample after via i - 1 whose TCP is within `VIA_MATCH_M` of it."""
    waypoints = [tuple(float(v) for v in joint_path[0])]
    found = 0
    for number, via in enumerate(via_poses, 1):
        where = np.asarray(via[:3], dtype=float)
        for index in range(found + 1, len(tcp_path)):
            if float(np.linalg.norm(tcp_path[index][:3, 3] - where)) <= VIA_MATCH_M:
                waypoints.append(tuple(float(v) for v in joint_path[index]))
                found = index
                break
        else:
            raise ValueError(f"via {number} at {list(via[:3])} is not on the planned path")
    waypoints.append(tuple(float(v) for v in joint_path[-1]))
    return tuple(waypoints)


def via_velocities(waypoints: JointPath, limits: Sequence[JointLimits],
                   monotone: bool = True) -> FloatArray:
    """Candidate joint velocities for a `ViaTrajectory` at its waypoints (rows: waypoints).

    Zero at the start and end; at a via, per joint, the mean of its average velocities on
    the two stretches either side, each stretch timed as if the slowest joint crossed it at
    its velocity limit (a finite-difference tangent, Catmull-Rom in time), at most the
    joint's velocity limit; `monotone`: zero where the joint turns back (or stands) there,
    so that it does not overshoot the via (Fritsch-Carlson's rule for monotone splines)."""
    q = np.asarray(waypoints, dtype=float)
    velocity = np.zeros_like(q)
    if len(q) < 3:
        return velocity
    v_limit = np.array([lim.velocity for lim in limits])
    delta = np.diff(q, axis=0)
    times = np.maximum((np.abs(delta) / v_limit).max(axis=1), 1e-9)
    for i in range(1, len(q) - 1):
        before, after = delta[i - 1], delta[i]
        mean = np.clip(0.5 * (before / times[i - 1] + after / times[i]), -v_limit, v_limit)
        same_way = np.sign(before) * np.sign(after) > 0
        velocity[i] = np.where(same_way, mean, 0.0) if monotone else mean
    return velocity


class ViaTrajectory:
    """moveVia in the simulation: ruckig from waypoint to waypoint (module docstring), each
    stretch time-synchronised (every joint reaches the via at the same instant) and
    jerk-limited within the velocity (setSpeed-scaled), acceleration and jerk limits.

    The via velocities: the tangents of `via_velocities` (monotone and not) times each
    factor of `VIA_VELOCITY_SCALES`; the fastest trajectory wins (ruckig is exact and cheap, about
    0.1 ms a stretch, the tangent heuristic is not: at full length it often overshoots and
    comes back). The factor 0, stopping at every via, is only the last resort. `via_times`
    are when the vias are passed, `via_velocity` the velocities there (rows: waypoints)."""

    def __init__(self, waypoints: JointPath, limits: MotionLimits) -> None:
        if len(waypoints) < 2:
            raise ValueError("a via trajectory needs a start and an end")
        self.waypoints = tuple(tuple(float(v) for v in w) for w in waypoints)
        self.dofs = len(self.waypoints[0])
        self.target = self.waypoints[-1]
        joints = limits.scaled_joints()
        candidates = [via_velocities(self.waypoints, joints, monotone) * factor
                      for monotone in (True, False) for factor in VIA_VELOCITY_SCALES]
        best: tuple[float, list[Trajectory], FloatArray] | None = None
        for velocities in candidates:
            stretches = _stretches(self.waypoints, velocities, joints)
            if stretches is None:
                continue
            duration = sum(float(s.duration) for s in stretches)
            if best is None or duration < best[0] - 1e-9:
                best = (duration, stretches, velocities)
        if best is None:
            stopping = np.zeros_like(candidates[0])
            found = _stretches(self.waypoints, stopping, joints)
            if found is None:
                raise ValueError("ruckig found no trajectory through the vias")
            best = (sum(float(s.duration) for s in found), found, stopping)
        self.duration, self._stretches, self.via_velocity = best
        self._starts: list[float] = []
        total = 0.0
        for trajectory in self._stretches:
            self._starts.append(total)
            total += float(trajectory.duration)
        self.via_times = tuple(self._starts[1:])

    def sample(self, t: float) -> tuple[list[float], list[float]]:
        """(positions, velocities) at `t` seconds after the start (TimedPath)."""
        if t >= self.duration:
            return list(self.target), [0.0] * self.dofs
        if t <= 0.0:
            return list(self.waypoints[0]), [0.0] * self.dofs
        k = max(0, bisect.bisect_right(self._starts, t) - 1)
        position, velocity, _ = self._stretches[k].at_time(t - self._starts[k])
        return list(position), list(velocity)


def _stretches(waypoints: JointPath, velocities: FloatArray,
               limits: Sequence[JointLimits]) -> list[Trajectory] | None:
    """One ruckig trajectory per stretch, or None if ruckig finds none for one of them."""
    dofs = len(limits)
    found: list[Trajectory] = []
    for i in range(len(waypoints) - 1):
        inp = InputParameter(dofs)
        inp.current_position = list(waypoints[i])
        inp.current_velocity = velocities[i].tolist()
        inp.current_acceleration = [0.0] * dofs
        inp.target_position = list(waypoints[i + 1])
        inp.target_velocity = velocities[i + 1].tolist()
        inp.target_acceleration = [0.0] * dofs
        inp.max_velocity = [lim.velocity for lim in limits]
        inp.max_acceleration = [lim.acceleration for lim in limits]
        inp.max_jerk = [lim.jerk for lim in limits]
        inp.synchronization = Synchronization.Time
        trajectory = Trajectory(dofs)
        if Ruckig(dofs).calculate(inp, trajectory) not in (Result.Working, Result.Finished):
            return None
        found.append(trajectory)
    return found


def timed_via(joint_path: JointPath, tcp_path: Sequence[Matrix],
              via_poses: Sequence[Pose6], limits: MotionLimits) -> ViaTrajectory:
    """The `ViaTrajectory` of a planned moveVia (`PlannedMotion` fields)."""
    return ViaTrajectory(via_waypoints(joint_path, tcp_path, via_poses), limits)


@attrs.frozen
class ScaledPath:
    """`path` slowed to last `duration` seconds (>= its own; 0 for a path of none):
    position at t is the path's at t·path.duration/duration, velocity scaled alike."""

    path: TimedPath
    duration: float

    @property
    def target(self) -> tuple[float, ...]:
        return self.path.target

    def sample(self, t: float) -> tuple[list[float], list[float]]:
        """(positions, velocities) at `t` seconds after the start (TimedPath)."""
        inner = self.path.duration
        if inner <= 0.0 or self.duration <= 0.0:
            return self.path.sample(t)
        k = inner / self.duration
        position, velocity = self.path.sample(t * k)
        return position, [v * k for v in velocity]


def scaled(path: TimedPath, duration: float) -> TimedPath:
    """`path` slowed to `duration` seconds (itself when it already lasts that long)."""
    if duration <= path.duration + 1e-12:
        return path
    return ScaledPath(path, duration)


def together(paths: Sequence[TimedPath]) -> tuple[TimedPath, ...]:
    """The motions of one `together` step (B4), each slowed to the longest, so that started
    at one step they all end at the same instant."""
    longest = max((p.duration for p in paths), default=0.0)
    return tuple(scaled(p, longest) for p in paths)


__all__ = ["CARTESIAN_KINDS", "MotionLimits", "SampledPath", "ScaledPath", "TimedPath",
           "ViaTrajectory", "motion_limits", "scaled", "timed_follow", "timed_path",
           "timed_via", "together", "via_velocities", "via_waypoints"]
