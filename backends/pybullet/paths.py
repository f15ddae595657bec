"""Timed joint paths: what the simulator tracks for a Part B motion (no IK while stepping).

The trace model's planner (rdsl/backends/planning: motions.py, paths.py) has already done the
geometry before a motion starts, as MoveIt's computeCartesianPath does: the TCP path is
sampled (at most 5 mm and 2 degrees apart, B3), inverse kinematics is solved at every sample
(each seeded by the previous, the `fraction` checked), a follower's samples are pose(M)·X at
the master's samples (B4), the `setTool` offset is in the TCP poses and the IK targets. Its
`PlannedMotion` carries the result: `joint_path` (SI joint samples, start to end),
`tcp_path` (the TCP poses there, tool included) and a moveVia's `via_poses`. This module
only times those joint paths for the simulation, as pure functions of plain data:

- `SampledPath` (moveLinear, moveArc, moveRelative, contactMove): the natural cubic spline
  through the samples, travelled with the time-optimal law of the trace model's `model`
  time model (`planning.paths.path_bounds`, `node_speeds`, `segment_time`: a TOPP
  forward-backward pass under per-segment path speed and acceleration bounds from the
  joint velocity and acceleration limits and the TCP speed limit), with what that law
  leaves out added: the joints' acceleration where the joint path turns, and a check of
  every joint's velocity and acceleration along the spline (bounds lowered where they are
  exceeded). The law is smoothed over `SMOOTHING_S` so that the arm does not ring when it
  stops. A simulated path motion so takes somewhat longer than the trace model planned.
- `timed_follow`: master and follower as one path of both chains' joints (their k-th
  samples belong together, pose(S_k) = pose(M_k)·X): one time law, so the follower stays
  on pose(M)·X at every instant and not only at the samples.
- `ViaPath` (moveVia): a joint-space path through the vias without stopping, near the
  planner's (the joint-space polyline through the vias' IK solutions): each corner is
  blended by a quadratic Bezier curve that passes its via within 0.5 mm and 0.5 degrees,
  the path is resampled evenly along its joint-space length and timed by the same
  time-optimal law, bounded also by the joints' acceleration where the path turns.
  (Ruckig from via to via with non-zero via velocities, the first version, passed the
  vias exactly but left the planned path by up to 20 cm between them.)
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
from collections.abc import Callable, Sequence
from typing import Protocol

import attrs
import numpy as np
import numpy.typing as npt

from rdsl.backends.planning.motions import travel
from rdsl.backends.planning.paths import PathBounds, node_speeds, path_bounds, segment_peak
from rdsl.ir.poses import Matrix, Pose6, angular_distance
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
TcpOf = Callable[[FloatArray], Matrix]
"""The TCP pose (4x4, m, the setTool offset included) of a chain at joints (SI)."""

CARTESIAN_KINDS = frozenset({"moveLinear", "moveArc", "moveRelative", "contactMove"})
"""Motions whose joint path samples a straight or arc TCP path (timed by `SampledPath`)."""
VIA_MATCH_M = 1e-3
"""A sample of a moveVia's path is its via when its TCP is within 1 mm of the via's position
(the IK puts it within 0.1 mm)."""
SMOOTHING_S = 0.03
"""The window (s) over which a `SampledPath` smooths its time law (chosen by measurement,
30 random YuMi lines tracked in PyBullet: without smoothing an arm settled up to 4 steps
after its path's end, with 0.03 s at most 1 step; longer windows, 0.05 and 0.1 s, made the
motions longer, since a mean over the window fills the dips the bounds ask for)."""
TURNING_SHARE = 0.5
"""The share of a joint's acceleration limit the turning of the path may take, the rest
being for the acceleration along it (measured as `SMOOTHING_S`: 0.5 gave the shortest
total time, 21.5 s for the 30 lines against 21.5 s for 0.75 and 22.1 s for 1.0; the trace
model planned 17.8 s)."""
REFINEMENTS = 6
"""How often a `SampledPath` tightens its bounds where its law exceeds the limits before it
slows the whole law down for the rest."""
STANDING_STILL = 1e-12
"""Samples closer than this (rad or m, every joint) are one (`SampledPath`)."""
GRID_STEP = 1.0 / 1200.0
"""Seconds between two tabulated values of a `SampledPath`'s law (a fifth of a step)."""
VIA_BLEND_POSITION_M = 0.5e-3
"""A moveVia's corner blend passes its via within 0.5 mm ..."""
VIA_BLEND_ANGLE_RAD = math.radians(0.5)
"""... and 0.5 degrees (of B3's 1 mm and 1 degree: the rest is for the spline through the
resampled blend and for tracking, which add up to about 0.3 mm)."""
VIA_BLEND_HALVINGS = 12
"""How often `blend_fraction` halves a blend before it takes the corner sharp."""
VIA_BLEND_SAMPLES = 16
"""Points of each half of a blend before resampling."""
VIA_SAMPLE_RAD = math.radians(0.5)
"""Joint-space arc length between two samples of a blended moveVia path (rad)."""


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
        """The joint limits with velocities scaled by `speed` (what ruckig is given for a
        joint motion)."""
        if self.speed == 1.0:
            return self.joints
        return tuple(attrs.evolve(j, velocity=j.velocity * self.speed) for j in self.joints)


def motion_limits(model: RobotModel, joints: Sequence[str], kind: str,
                  speed: float = 1.0) -> MotionLimits:
    """The limits of a motion of `kind` of the named joints (as the `model` time model
    times it): a contactMove's TCP at the approach speed, the other path motions (every
    kind of `planning.motions.PATH_KINDS`) at the robot's TCP speed limit, joint motions
    without a TCP limit; all smoothed over `SMOOTHING_S` (`SampledPath`)."""
    limits = joint_limits(model)
    per_joint = tuple(limits[j] for j in joints)
    window = SMOOTHING_S
    if kind == "contactMove":
        return MotionLimits(per_joint, speed, approach_speed(model), window)
    if kind in CARTESIAN_KINDS or kind in ("moveVia", "follow"):
        return MotionLimits(per_joint, speed, cartesian_speed_limit(model), window)
    return MotionLimits(per_joint, speed, smoothing=window)


def _bounds(joint_path: JointPath, tcp_path: Sequence[Matrix] | None,
            limits: MotionLimits) -> PathBounds:
    """The trace model's bounds (`planning.paths.path_bounds`) and the turning bounds."""
    length = travel(tcp_path) if tcp_path else 0.0
    q = np.asarray(joint_path, dtype=float)
    bounds = path_bounds(q.tolist(), limits.joints, length, limits.tcp_speed, limits.speed)
    return attrs.evolve(bounds, node_max=turning_bounds(q, limits.joints))


def turning_bounds(samples: FloatArray, limits: Sequence[JointLimits]) -> FloatArray:
    """The highest path speed du/dt at each sample where the path turns: a joint's
    acceleration there is about its second difference |q[k+1] - 2 q[k] + q[k-1]| times
    (du/dt)^2 (the centripetal part, which `planning.paths.path_duration` leaves out), at
    most `TURNING_SHARE` of its limit a_j (the rest is for speeding up and slowing down
    along the path; `SampledPath.time_scale` catches what the two together exceed).
    Joint paths of straight TCP lines curve too: on the YuMi the trace model's time law
    asks up to 3 times the acceleration limits of some of them."""
    turn = np.zeros_like(samples)
    if len(samples) > 2:
        turn[1:-1] = np.abs(samples[2:] - 2.0 * samples[1:-1] + samples[:-2])
    acceleration = TURNING_SHARE * np.array([lim.acceleration for lim in limits])
    with np.errstate(divide="ignore"):
        bound: FloatArray = np.sqrt(np.where(turn > 1e-15, acceleration / np.where(
            turn > 1e-15, turn, 1.0), np.inf).min(axis=1, initial=np.inf))
    return bound


class SampledPath:
    """A sampled joint path (n >= 1 samples) travelled with the time-optimal law under
    `bounds` (module docstring), smoothed over `smoothing` seconds.

    The geometry: the natural cubic spline through the samples in u, the sample index
    (q(k) is sample k; C2, so the joints' velocity does not jump at a sample as along the
    polyline, and between two samples it follows the IK solutions' curve to third order
    rather than their chord: a follower and its master, each between its samples, stay
    rigid). A path with two samples is the line between them; a repeated sample (within
    `STANDING_STILL`) is dropped.

    The law: u(t) accelerates, cruises and decelerates on each segment between the speeds
    `node_speeds` gives at the samples, in `optimal_duration` seconds (the trace model's
    `path_duration` under `bounds`). Its acceleration jumps (it is not jerk-limited), and a
    position-controlled arm stopped by a jump rings. With `smoothing` w > 0 the path follows
    instead the moving average U(t) = (1/w) of the integral of u over [t - w, t]:
    U' = (u(t) - u(t - w)) / w is the mean of u', U'' the mean of u'', the jerk is at most
    2 a / w where the law changes between accelerating and braking, a / w at each other
    corner (the joints' jerk limits are not applied: `SMOOTHING_S` explains the window);
    it starts and ends at rest and lasts w longer. U is tabulated every `GRID_STEP`
    (about; a whole number of steps per window) and interpolated.

    Limits: the law's bounds come from the chords; the spline's tangent is not the chord
    and a mean over the window may exceed the bounds where they change along the path. At
    every tabulated instant the path speed must be within the segment's speed bound (the
    TCP's) and, given `joint_limits`, every joint's velocity q'(U) U' (`speed` scaling the
    limit) and acceleration q''(U) U'^2 + q'(U) U'' within its limits (without them: the
    path acceleration within the segment's bound): where the law exceeds them by a
    factor e, the bounds of those segments are lowered (speed by e, acceleration by e^2)
    and the law computed again
    (`REFINEMENTS` times at most); what is left slows the whole law by `time_scale`
    (velocities scale with 1/k, accelerations with 1/k^2; at least `at_least`).

    `parameter(t)` is (u, du/dt, d2u/dt2), u in [0, n - 1]; `joints_at(u)` the joints and
    their first two derivatives in u.
    """

    def __init__(self, joint_path: JointPath, bounds: PathBounds, smoothing: float = 0.0,
                 joint_limits: Sequence[JointLimits] | None = None, speed: float = 1.0,
                 at_least: float = 1.0) -> None:
        q = np.asarray(joint_path, dtype=float)
        if q.ndim != 2 or len(q) == 0:
            raise ValueError("a sampled path needs at least one sample")
        moving = np.flatnonzero(np.abs(np.diff(q, axis=0)).max(axis=1, initial=0.0)
                                > STANDING_STILL)
        if len(q) > 1 and len(moving) < len(q) - 1:
            # a sample repeated (the path stands still there): one of them is enough, and a
            # segment of no length would make the law jump across it in no time
            q = q[np.concatenate(([0], moving + 1))]
            bounds = PathBounds(bounds.v_max[moving], bounds.a_max[moving],
                                None if bounds.node_max is None
                                else bounds.node_max[np.concatenate(([0], moving + 1))])
        self.samples: FloatArray = q
        self.target = tuple(float(v) for v in q[-1])
        self.dofs = q.shape[1]
        self.bounds = bounds
        self._spline = _natural_spline(q)
        self.smoothing = smoothing
        self.time_scale = 1.0
        self._grid: FloatArray = np.zeros((1, 3))
        self._grid_step = 1.0
        self._law(bounds)
        if self.optimal_duration <= 0.0:
            self.smoothing = 0.0
            self.duration = 0.0
            return
        # Tighten the bounds where the unsmoothed law exceeds the limits (the class
        # docstring), then where the smoothed one does, then slow the whole law down for
        # what is left.
        window, self.smoothing = self.smoothing, 0.0
        worst = math.inf
        for _ in range(REFINEMENTS):
            self.duration = self.optimal_duration
            excess = self._tabulate(joint_limits, speed)
            if excess.max(initial=1.0) <= 1.0 + 1e-3 or excess.max() > 0.99 * worst:
                break  # within the limits, or no longer getting closer
            worst = float(excess.max())
            self._law(attrs.evolve(self.bounds, v_max=self.bounds.v_max / excess,
                                   a_max=self.bounds.a_max / excess ** 2))
        self.smoothing = window
        self.duration = self.optimal_duration + window
        excess = self._tabulate(joint_limits, speed)
        self.time_scale = max(1.0, at_least, float(excess.max(initial=1.0)))
        self._grid[:, 1] /= self.time_scale
        self._grid[:, 2] /= self.time_scale ** 2
        self.duration *= self.time_scale
        self._grid_step *= self.time_scale

    def _law(self, bounds: PathBounds) -> None:
        """The time-optimal law under `bounds`: its segments and `optimal_duration`."""
        self.bounds = bounds
        # per segment: entry speed, peak speed, exit speed, acceleration, the end times of
        # its accelerating and cruising phases (relative), its duration
        self._segments: list[tuple[float, float, float, float, float, float, float]] = []
        self._starts: list[float] = []
        total = 0.0
        if len(self.samples) > 1:
            speeds = node_speeds(bounds)
            for k in range(len(self.samples) - 1):
                segment = _segment(float(speeds[k]), float(speeds[k + 1]),
                                   float(bounds.v_max[k]), float(bounds.a_max[k]))
                self._starts.append(total)
                self._segments.append(segment)
                total += segment[6]
        self.optimal_duration = total
        self.duration = total + self.smoothing
        self._table = np.array(self._segments, dtype=float).reshape(-1, 7)
        self._start_times = np.array(self._starts, dtype=float)

    def _tabulate(self, joint_limits: Sequence[JointLimits] | None,
                  speed: float) -> FloatArray:
        """Tabulate U, U', U'' every grid step from 0 to `duration` (the class docstring);
        return per segment the factor by which the law exceeds its limits there (>= 1: the
        ratio of speeds, the square root of that of accelerations)."""
        window = self.smoothing
        per_window = max(1, round(window / GRID_STEP)) if window else 0
        h = window / per_window if window else GRID_STEP
        count = math.ceil(self.duration / h - 1e-9) + 1
        times = -window + h * np.arange(count + per_window, dtype=float)
        law = self._optimal_at(times)
        grid = np.empty((count, 3))
        if per_window:
            integral = np.concatenate(([0.0], np.cumsum(0.5 * h * (law[1:, 0] + law[:-1, 0]))))
            grid[:, 0] = (integral[per_window:] - integral[:-per_window]) / window
            grid[:, 1:] = (law[per_window:, :2] - law[:-per_window, :2]) / window
        else:
            grid[:] = law
        grid[-1] = (float(len(self._segments)), 0.0, 0.0)
        self._grid, self._grid_step = grid, h
        on = np.clip(grid[:, 0].astype(int), 0, len(self._segments) - 1)
        with np.errstate(divide="ignore", invalid="ignore"):
            ratio = np.nan_to_num(np.abs(grid[:, 1]) / self.bounds.v_max[on])  # TCP speed
            if joint_limits is None:  # the chords' bound on the path acceleration
                ratio = np.maximum(ratio, np.sqrt(np.nan_to_num(
                    np.abs(grid[:, 2]) / self.bounds.a_max[on])))
        if joint_limits is not None:  # the joints' own limits, exactly (replace the chords')
            _, d1, d2 = self._joints(grid[:, 0])
            velocity = np.array([lim.velocity for lim in joint_limits]) * speed
            acceleration = np.array([lim.acceleration for lim in joint_limits])
            fast = (np.abs(d1 * grid[:, 1:2]) / velocity).max(axis=1)
            pushed = (np.abs(d2 * grid[:, 1:2] ** 2 + d1 * grid[:, 2:3])
                      / acceleration).max(axis=1)
            ratio = np.maximum(ratio, np.maximum(fast, np.sqrt(pushed)))
        excess = np.ones(len(self._segments))
        np.maximum.at(excess, on, ratio)
        return excess

    def optimal(self, t: float) -> tuple[float, float, float]:
        """(u, du/dt, d2u/dt2) of the unsmoothed time-optimal law at `t` seconds."""
        if not self._segments or t <= 0.0:
            return 0.0, 0.0, 0.0
        if t >= self.optimal_duration:
            return float(len(self._segments)), 0.0, 0.0
        k = max(0, bisect.bisect_right(self._starts, t) - 1)
        u, du, ddu = _advance(self._segments[k], t - self._starts[k])
        return k + u, du, ddu

    def _optimal_at(self, times: FloatArray) -> FloatArray:
        """`optimal` at an array of times (rows: u, du/dt, d2u/dt2), vectorised."""
        table, starts = self._table, self._start_times
        t = np.clip(times, 0.0, self.optimal_duration)
        k = np.clip(np.searchsorted(starts, t, side="right") - 1, 0, len(starts) - 1)
        v0, peak, v1, a, t1, t2, t3 = (table[k, i] for i in range(7))
        tau = t - starts[k]
        a = np.where(np.isfinite(a), a, 0.0)
        d1 = v0 * t1 + 0.5 * a * t1 * t1
        d2 = d1 + peak * (t2 - t1)
        r = tau - t2
        accelerating, cruising, done = tau < t1, tau < t2, tau >= t3
        u = np.where(accelerating, v0 * tau + 0.5 * a * tau * tau,
                     np.where(cruising, d1 + peak * (tau - t1),
                              np.minimum(1.0, d2 + peak * r - 0.5 * a * r * r)))
        du = np.where(accelerating, v0 + a * tau, np.where(cruising, peak, peak - a * r))
        ddu = np.where(accelerating, a, np.where(cruising, 0.0, -a))
        u, du, ddu = (np.where(done, 1.0, u), np.where(done, v1, du),
                      np.where(done, 0.0, ddu))
        law = np.stack([k + u, du, ddu], axis=1)
        law[times <= 0.0] = 0.0
        law[times >= self.optimal_duration] = (float(len(self._segments)), 0.0, 0.0)
        return law

    def parameter(self, t: float) -> tuple[float, float, float]:
        """(u, du/dt, d2u/dt2) at `t` seconds: 0 before the start, n - 1 after the end."""
        if t <= 0.0 or not self._segments:
            return 0.0, 0.0, 0.0
        if t >= self.duration:
            return float(len(self._segments)), 0.0, 0.0
        grid = self._grid
        x = t / self._grid_step
        i = int(x)
        if i >= len(grid) - 1:
            return float(len(self._segments)), 0.0, 0.0
        f = x - i
        a, b = grid[i], grid[i + 1]
        return (float(a[0] + f * (b[0] - a[0])), float(a[1] + f * (b[1] - a[1])),
                float(a[2] + f * (b[2] - a[2])))

    def _joints(self, u: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray]:
        """q(u), q'(u), q''(u) for an array of path parameters (rows: u values)."""
        k = np.clip(u.astype(int), 0, len(self._segments) - 1)
        f = (u - k)[:, None]
        c = self._spline[k]  # len(u) x 4 x dofs
        c0, c1, c2, c3 = c[:, 0], c[:, 1], c[:, 2], c[:, 3]
        return (c0 + f * (c1 + f * (c2 + f * c3)), c1 + f * (2.0 * c2 + 3.0 * f * c3),
                2.0 * c2 + 6.0 * f * c3)

    def joints_at(self, u: float) -> tuple[FloatArray, FloatArray, FloatArray]:
        """The joints q(u) and their derivatives q'(u), q''(u) in the path parameter."""
        q, d1, d2 = self._joints(np.array([min(max(u, 0.0), float(len(self._segments)))]))
        return q[0], d1[0], d2[0]

    def sample(self, t: float) -> tuple[list[float], list[float]]:
        """(positions, velocities) at `t` seconds after the start (TimedPath)."""
        u, du, _ = self.parameter(t)
        if u >= len(self._segments):
            return list(self.target), [0.0] * self.dofs
        k = int(u)
        f = u - k
        ff = f * f
        rows = (np.array(((1.0, f, ff, ff * f), (0.0, du, 2.0 * f * du, 3.0 * ff * du)))
                @ self._spline[k]).tolist()
        return rows[0], rows[1]


def _natural_spline(q: FloatArray) -> FloatArray:
    """Per segment k (u in [k, k + 1], f = u - k), the coefficients c0..c3 (segments x 4 x
    dofs) of q(u) = c0 + c1 f + c2 f^2 + c3 f^3: the natural cubic spline through the
    samples at u = 0, 1, ... (second derivatives M solve M[k-1] + 4 M[k] + M[k+1] =
    6 (q[k+1] - 2 q[k] + q[k-1]), M = 0 at both ends; Thomas' algorithm). The polyline
    where there are two samples or a segment does not move."""
    n = len(q)
    step = np.diff(q, axis=0)
    coefficients = np.zeros((max(n - 1, 0), 4, q.shape[1]))
    if n < 2:
        return np.zeros((1, 4, q.shape[1])) + np.concatenate([q[:1], np.zeros((3, q.shape[1]))])
    coefficients[:, 0] = q[:-1]
    coefficients[:, 1] = step
    if n < 3 or not np.abs(step).max(axis=1).min() > 0.0:
        return coefficients
    rhs = 6.0 * (q[2:] - 2.0 * q[1:-1] + q[:-2])  # rows for M[1] .. M[n-2]
    m = len(rhs)
    c_prime = np.empty(m)
    d_prime = np.empty_like(rhs)
    c_prime[0] = 1.0 / 4.0
    d_prime[0] = rhs[0] / 4.0
    for i in range(1, m):
        denominator = 4.0 - c_prime[i - 1]
        c_prime[i] = 1.0 / denominator
        d_prime[i] = (rhs[i] - d_prime[i - 1]) / denominator
    second = np.zeros_like(q)
    second[m] = d_prime[m - 1]
    for i in range(m - 2, -1, -1):
        second[i + 1] = d_prime[i] - c_prime[i] * second[i + 2]
    coefficients[:, 1] = step - (2.0 * second[:-1] + second[1:]) / 6.0
    coefficients[:, 2] = second[:-1] / 2.0
    coefficients[:, 3] = (second[1:] - second[:-1]) / 6.0
    return coefficients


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
    return SampledPath(joint_path, _bounds(joint_path, tcp_path, limits), limits.smoothing,
                       limits.joints, limits.speed)


def timed_follow(master_path: JointPath, master_tcp: Sequence[Matrix] | None,
                 master_limits: MotionLimits, follower_path: JointPath,
                 follower_tcp: Sequence[Matrix] | None,
                 follower_limits: MotionLimits) -> tuple[JointsOf, JointsOf]:
    """A master's motion and its follower's derived motion along one time law (B4): both
    paths have a sample per master sample; they are timed as one `SampledPath` of both
    chains' joints (each segment bounded by the tighter of the two chains' bounds, every
    joint within its own limits), so both arrive at sample k together, and between
    samples too each is where the other's spline puts it."""
    if len(master_path) != len(follower_path):
        raise ValueError(f"the master's path has {len(master_path)} samples, the "
                         f"follower's {len(follower_path)}: they must correspond")
    m, f = np.asarray(master_path, dtype=float), np.asarray(follower_path, dtype=float)
    both = np.concatenate([m.reshape(len(m), -1), f.reshape(len(f), -1)], axis=1)
    if len(both) < 2:
        path = SampledPath(both, PathBounds(np.zeros(0), np.zeros(0)))
    else:
        bounds = _bounds(m, master_tcp, master_limits).tighter(
            _bounds(f, follower_tcp, follower_limits))
        limits = [*master_limits.scaled_joints(), *follower_limits.scaled_joints()]
        path = SampledPath(both, bounds, max(master_limits.smoothing,
                                             follower_limits.smoothing), limits)
    dofs = m.shape[1] if m.ndim == 2 else 0
    return JointsOf(path, 0, dofs), JointsOf(path, dofs, both.shape[1])


@attrs.frozen(eq=False)
class JointsOf:
    """Some of the joints of a timed path (columns `start` to `stop`): a master's or a
    follower's part of their common `timed_follow` path."""

    path: SampledPath
    start: int
    stop: int

    @property
    def duration(self) -> float:
        return self.path.duration

    @property
    def target(self) -> tuple[float, ...]:
        return self.path.target[self.start:self.stop]

    @property
    def samples(self) -> FloatArray:
        samples: FloatArray = self.path.samples[:, self.start:self.stop]
        return samples

    def sample(self, t: float) -> tuple[list[float], list[float]]:
        """(positions, velocities) at `t` seconds after the start (TimedPath)."""
        position, velocity = self.path.sample(t)
        return position[self.start:self.stop], velocity[self.start:self.stop]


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


def blend_fraction(before: FloatArray, via: FloatArray, after: FloatArray, tcp: TcpOf) -> float:
    """How much of the two stretches next to `via` (joint vectors) its corner blend takes:
    the largest b = 1/2, 1/4, ... (of each stretch, so neighbouring blends never overlap)
    whose blend midpoint, the point of the blend nearest the via, puts the TCP within
    `VIA_BLEND_POSITION_M` and `VIA_BLEND_ANGLE_RAD` of the via's; 0 (a sharp corner)
    if none of `VIA_BLEND_HALVINGS` does."""
    target = tcp(via)
    b = 0.5
    for _ in range(VIA_BLEND_HALVINGS):
        middle = via + 0.25 * b * ((after - via) - (via - before))
        pose = tcp(middle)
        if (float(np.linalg.norm(pose[:3, 3] - target[:3, 3])) <= VIA_BLEND_POSITION_M
                and angular_distance(pose[:3, :3], target[:3, :3]) <= VIA_BLEND_ANGLE_RAD):
            return b
        b *= 0.5
    return 0.0


def blended_via_path(waypoints: JointPath, tcp: TcpOf) -> tuple[FloatArray, tuple[float, ...]]:
    """moveVia's joint path: the joint-space polyline start, vias, end (the planner's path)
    with each via's corner replaced by a quadratic Bezier blend (control point: the via,
    ends a fraction `blend_fraction` along each stretch; tangent to both stretches), then
    resampled every `VIA_SAMPLE_RAD` of joint-space arc length, so that the path's turning
    between samples is its curvature (the node bounds of `ViaPath`). Returns the samples
    and, per via, the path parameter u (fractional sample index) of its blend's midpoint."""
    w = np.asarray(waypoints, dtype=float)
    pieces: list[FloatArray] = [w[:1]]
    middles: list[int] = []  # per via, the index in the dense path of its blend midpoint
    count = 1
    begin = w[0]
    for i in range(1, len(w) - 1):
        b = blend_fraction(w[i - 1], w[i], w[i + 1], tcp)
        p0, p2 = w[i] - b * (w[i] - w[i - 1]), w[i] + b * (w[i + 1] - w[i])
        line = np.linspace(begin, p0, max(2, math.ceil(_length(p0 - begin) / VIA_SAMPLE_RAD) + 1))
        s = np.linspace(0.0, 1.0, 2 * VIA_BLEND_SAMPLES + 1)[:, None]
        curve = (1 - s) ** 2 * p0 + 2 * s * (1 - s) * w[i] + s ** 2 * p2
        pieces += [line[1:], curve[1:]]
        middles.append(count + len(line) - 1 + VIA_BLEND_SAMPLES - 1)
        count += len(line) - 1 + len(curve) - 1
        begin = p2
    last = np.linspace(begin, w[-1], max(2, math.ceil(_length(w[-1] - begin) / VIA_SAMPLE_RAD)
                                         + 1))
    dense = np.concatenate([*pieces, last[1:]])
    # resample evenly along the joint-space arc length
    arc = np.concatenate(([0.0], np.cumsum(np.linalg.norm(np.diff(dense, axis=0), axis=1))))
    n = max(1, math.ceil(arc[-1] / VIA_SAMPLE_RAD))
    at = np.linspace(0.0, arc[-1], n + 1)
    samples = np.stack([np.interp(at, arc, dense[:, j]) for j in range(dense.shape[1])], axis=1)
    samples[0], samples[-1] = w[0], w[-1]
    spacing = arc[-1] / n if arc[-1] > 0 else 1.0
    return samples, tuple(float(arc[m] / spacing) for m in middles)


def _length(v: FloatArray) -> float:
    return float(np.linalg.norm(v))


class ViaPath(SampledPath):
    """moveVia in the simulation (module docstring): the `blended_via_path` through the vias
    travelled with the time-optimal law of `SampledPath` (smoothed), its bounds per segment
    from the joint velocity and acceleration limits and the TCP speed limit (the TCP's
    travel between samples by `tcp`), and per sample the turning bound
    |q_{k+1} - 2 q_k + q_{k-1}|_j (du/dt)^2 <= a_j (the joints' centripetal acceleration,
    so a blend is taken at the speed its curvature allows, a sharp corner almost stopped).
    `waypoints`: start, the vias' solutions, end; `via_times`: when it is nearest each
    via (its blend's midpoint)."""

    def __init__(self, waypoints: JointPath, limits: MotionLimits, tcp: TcpOf) -> None:
        self.waypoints = tuple(tuple(float(v) for v in w) for w in waypoints)
        samples, self.via_samples = blended_via_path(waypoints, tcp)
        if len(samples) < 2:
            super().__init__(samples, PathBounds(np.zeros(0), np.zeros(0)))
            self.via_times: tuple[float, ...] = tuple(0.0 for _ in self.via_samples)
            return
        bounds = path_bounds(samples.tolist(), limits.joints, 0.0, math.inf, limits.speed)
        positions = np.array([tcp(q)[:3, 3] for q in samples])
        travelled = np.linalg.norm(np.diff(positions, axis=0), axis=1)
        v_max = bounds.v_max
        if math.isfinite(limits.tcp_speed):
            with np.errstate(divide="ignore"):
                v_max = np.minimum(v_max, np.where(
                    travelled > 0, limits.speed * limits.tcp_speed
                    / np.where(travelled > 0, travelled, 1.0), np.inf))
        node_max = turning_bounds(samples, limits.joints)
        super().__init__(samples, PathBounds(v_max, bounds.a_max, node_max), limits.smoothing,
                         limits.joints, limits.speed)
        self.via_times = tuple(self.time_at(u) for u in self.via_samples)

    def time_at(self, u: float) -> float:
        """The first time (s) at which the path parameter reaches `u` (bisection)."""
        low, high = 0.0, self.duration
        for _ in range(60):
            middle = 0.5 * (low + high)
            if self.parameter(middle)[0] < u:
                low = middle
            else:
                high = middle
        return high


def timed_via(joint_path: JointPath, tcp_path: Sequence[Matrix], via_poses: Sequence[Pose6],
              limits: MotionLimits, tcp: TcpOf) -> ViaPath:
    """The `ViaPath` of a planned moveVia (`PlannedMotion` fields); `tcp` gives the TCP pose
    (4x4, the setTool offset included) at joints (e.g. `ModelPlanner.tcp_pose` for the
    component and its tool)."""
    return ViaPath(via_waypoints(joint_path, tcp_path, via_poses), limits, tcp)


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


__all__ = ["CARTESIAN_KINDS", "JointsOf", "MotionLimits", "SampledPath", "ScaledPath", "TcpOf",
           "TimedPath", "ViaPath", "blend_fraction", "blended_via_path", "motion_limits", "scaled",
           "timed_follow", "timed_path", "timed_via", "together", "via_waypoints"]
