"""Measuring timed paths: how far a TCP strays from its ideal path, and tracking in PyBullet.

What the tests and `bench/motion_bench.py` use to check the promises of the Part B motions
(LANGUAGE.md B3, B4; issue 12): straight and arc TCP paths within 1 mm of the ideal path, a
follower within 1 mm and 0.5 degrees of pose(M)·X, vias passed within 1 mm, the motions of
a `together` step ending together.

- `distance_from_path`: the distance of a TCP position from a `CartesianPath` (the nearest
  point of the segment or the arc).
- `closest_approach`: how close a polyline of measured TCP positions comes to a point.
- `pose_error`: (metres, radians) between two poses.
- `track`: the simulator stepping timed paths in joint space from one step on (the
  executor's loop without its scheduling), optionally recording the measured joints after
  every step.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import attrs
import numpy as np
import numpy.typing as npt

from rdsl.backends.planning.paths import CartesianPath
from rdsl.backends.pybullet.paths import TimedPath
from rdsl.backends.pybullet.simulator import Simulation, pybullet
from rdsl.ir.poses import Matrix, angular_distance

FloatArray = npt.NDArray[np.float64]


def distance_from_path(path: CartesianPath, position: Sequence[float] | FloatArray) -> float:
    """The distance (m) of `position` from the path's curve: the segment from start to end,
    or the circle arc (the nearest point of the arc: its foot on the circle when that lies
    within the sweep, else the nearer end)."""
    p = np.asarray(position, dtype=float).reshape(3)
    if path.kind == "arc":
        assert path.centre is not None and path.u is not None and path.v is not None
        r = p - path.centre
        angle = math.atan2(float(r @ path.v), float(r @ path.u)) % (2.0 * math.pi)
        if angle <= path.sweep:
            return float(np.linalg.norm(p - path.position_at(angle / path.sweep)))
        return min(float(np.linalg.norm(p - path.position_at(0.0))),
                   float(np.linalg.norm(p - path.position_at(1.0))))
    a, b = path.start[:3, 3], path.end[:3, 3]
    d = b - a
    length2 = float(d @ d)
    s = 0.0 if length2 == 0.0 else min(1.0, max(0.0, float((p - a) @ d) / length2))
    return float(np.linalg.norm(p - (a + s * d)))


def closest_approach(points: FloatArray, target: Sequence[float] | FloatArray) -> float:
    """How close (m) the polyline through `points` (n x 3, e.g. the TCP after every step)
    comes to `target`: a via is passed between two steps, not at one."""
    p = np.asarray(points, dtype=float)
    x = np.asarray(target, dtype=float).reshape(3)
    if len(p) == 1:
        return float(np.linalg.norm(p[0] - x))
    a, d = p[:-1], np.diff(p, axis=0)
    length2 = np.einsum("ij,ij->i", d, d)
    with np.errstate(divide="ignore", invalid="ignore"):
        s = np.clip(np.nan_to_num(np.einsum("ij,ij->i", x - a, d) / length2), 0.0, 1.0)
    return float(np.linalg.norm(a + s[:, None] * d - x, axis=1).min())


def pose_error(actual: Matrix, expected: Matrix) -> tuple[float, float]:
    """(position error in metres, orientation error in radians) of `actual` from `expected`."""
    return (float(np.linalg.norm(actual[:3, 3] - expected[:3, 3])),
            angular_distance(actual[:3, :3], expected[:3, :3]))


@attrs.frozen
class Motion:
    """A timed path of some joints (SI, the path's joint order) to track."""

    joints: tuple[str, ...]
    path: TimedPath


@attrs.frozen(eq=False)
class Tracking:
    """What `track` measured: `times` (s after the start, one per step) and, per motion,
    the measured joints and their velocities after each step (`positions[i]`,
    `velocities[i]`: steps x joints; empty unless recorded); `steps`, the steps taken;
    `wall`, the wall-clock seconds of the loop; `commanding`, the part of them spent
    sampling the paths and setting the commands (the rest is the simulator's step)."""

    times: FloatArray
    positions: tuple[FloatArray, ...]
    velocities: tuple[FloatArray, ...]
    steps: int
    wall: float
    commanding: float = 0.0


def track(sim: Simulation, motions: Sequence[Motion], extra: float = 0.0,
          record: bool = True) -> Tracking:
    """Step `sim` while every motion follows its timed path from the current step on: each
    step commands every path's position and velocity at the end of the step, as the
    executor does, then steps; it runs until the longest path has ended and `extra` seconds
    more (for settling). The motions' joints are released from their brakes first.

    `record`: read the measured joints after every step (costs a `getJointStates` a step;
    off when timing the loop)."""
    import time as wallclock

    slots = [sim.slots(m.joints) for m in motions]
    for s in slots:
        sim.release(sim.branches(s))
    mimicked = [sim.drives_mimics(s) for s in slots]
    dt = sim.config.time_step
    longest = max((m.path.duration for m in motions), default=0.0)
    steps = max(0, math.ceil((longest + extra) / dt - 1e-9))
    indices = [[sim.joint_index[j] for j in m.joints] for m in motions]
    measured: list[list[list[float]]] = [[] for _ in motions]
    speeds: list[list[list[float]]] = [[] for _ in motions]
    begin = wallclock.perf_counter()
    commanding = 0.0
    for step in range(1, steps + 1):
        t = step * dt
        before = wallclock.perf_counter()
        for motion, slot, mimic in zip(motions, slots, mimicked, strict=True):
            position, velocity = motion.path.sample(t)
            sim.command_slots(slot, position, velocity, mimic)
        commanding += wallclock.perf_counter() - before
        sim.step()
        if record:
            for index, sink, speed in zip(indices, measured, speeds, strict=True):
                states = pybullet.getJointStates(sim.body, index, physicsClientId=sim.client)
                sink.append([float(s[0]) for s in states])
                speed.append([float(s[1]) for s in states])
    wall = wallclock.perf_counter() - begin
    times = np.arange(1, steps + 1, dtype=float) * dt
    def table(rows: list[list[float]], motion: Motion) -> FloatArray:
        return np.asarray(rows, dtype=float).reshape(len(rows), len(motion.joints))

    return Tracking(times, tuple(table(m, motion) for m, motion in zip(measured, motions,
                                                                        strict=True)),
                    tuple(table(v, motion) for v, motion in zip(speeds, motions, strict=True)),
                    steps, wall, commanding)


SETTLE_POSITION = 1e-4
"""A joint within 1e-4 rad (or m) of its target has arrived (the executor's default) ..."""
SETTLE_VELOCITY = 1e-2
"""... and slower than 0.01 rad/s (or m/s)."""


def finished_step(positions: FloatArray, velocities: FloatArray, target: Sequence[float],
                  end_step: int, velocity: float = SETTLE_VELOCITY) -> int:
    """The step at which the executor takes a motion as finished (its rule): the first
    recorded step (index from 0, step i + 1 of the tracking) at or after the one at which
    its timed path ends (`end_step`, an index) with every joint within `SETTLE_POSITION` of
    `target` and slower than `velocity` (inf: positions only); len(positions) if none."""
    near = np.abs(np.asarray(positions) - np.asarray(target, dtype=float)).max(axis=1) \
        <= SETTLE_POSITION
    slow = np.abs(np.asarray(velocities)).max(axis=1) <= velocity
    done = np.flatnonzero(near & slow)
    done = done[done >= end_step]
    return int(done[0]) if len(done) else len(positions)


__all__ = ["SETTLE_POSITION", "SETTLE_VELOCITY", "Motion", "Tracking", "closest_approach",
           "distance_from_path",
           "finished_step", "pose_error", "track"]
