"""Time-optimal joint trajectories with ruckig: all joints of a motion finish together.

A motion goes from the joints' current state (positions, velocities) to its target at rest.
ruckig computes the time-optimal jerk-limited trajectory within per-joint velocity,
acceleration and jerk limits, with time synchronisation (`Synchronization.Time`): every joint
arrives at the same instant, the slowest joint setting the pace, so the tool moves as one.

The limits per joint are the robot's (`rdsl.robots.limits`).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

from ruckig import InputParameter, Result, Ruckig, Synchronization, Trajectory

from rdsl.robots.limits import JointLimits


class TrajectoryError(Exception):
    """ruckig found no trajectory (an input outside its limits); the message says why."""


class JointTrajectory:
    """A time-optimal, synchronised trajectory of some joints, sampled by time.

    Built from the start positions (and velocities, default at rest) to the targets at rest.
    `duration` is when every joint has arrived; `sample(t)` gives positions and velocities
    at time `t` after the start (clamped to [0, duration]).
    """

    def __init__(
        self,
        limits: Sequence[JointLimits],
        start: Sequence[float],
        target: Sequence[float],
        start_velocity: Sequence[float] | None = None,
    ) -> None:
        dofs = len(limits)
        if len(start) != dofs or len(target) != dofs:
            raise ValueError(f"{dofs} limits, {len(start)} start and {len(target)} target values")
        self.dofs = dofs
        self.target = tuple(float(v) for v in target)
        self._trajectory: Trajectory | None = None
        self.duration = 0.0
        if dofs == 0:
            return
        velocity = [0.0] * dofs if start_velocity is None else [
            max(-lim.velocity, min(lim.velocity, float(v)))
            for lim, v in zip(limits, start_velocity, strict=True)]
        if all(abs(a - b) < 1e-12 for a, b in zip(start, target, strict=True)) and not any(
                velocity):
            return
        inp = InputParameter(dofs)
        inp.current_position = [float(v) for v in start]
        inp.current_velocity = velocity
        inp.current_acceleration = [0.0] * dofs
        inp.target_position = list(self.target)
        inp.target_velocity = [0.0] * dofs
        inp.target_acceleration = [0.0] * dofs
        inp.max_velocity = [lim.velocity for lim in limits]
        inp.max_acceleration = [lim.acceleration for lim in limits]
        inp.max_jerk = [lim.jerk for lim in limits]
        inp.synchronization = Synchronization.Time
        trajectory = Trajectory(dofs)
        result = Ruckig(dofs).calculate(inp, trajectory)
        if result not in (Result.Working, Result.Finished):
            raise TrajectoryError(f"ruckig found no trajectory ({result.name}) from "
                                  f"{list(start)} to {list(target)}")
        self._trajectory = trajectory
        self.duration = float(trajectory.duration)

    def sample(self, t: float) -> tuple[list[float], list[float]]:
        """(positions, velocities) at `t` seconds after the start; the target after the end."""
        if self._trajectory is None or t >= self.duration:
            return list(self.target), [0.0] * self.dofs
        position, velocity, _ = self._trajectory.at_time(max(t, 0.0))
        return list(position), list(velocity)


def trajectory_for(
    limits: Mapping[str, JointLimits],
    joints: Sequence[str],
    start: Sequence[float],
    target: Sequence[float],
    start_velocity: Sequence[float] | None = None,
) -> JointTrajectory:
    """The trajectory of the named joints (limits looked up by name) from start to target."""
    return JointTrajectory([limits[j] for j in joints], start, target, start_velocity)


def rest_to_rest_duration(
    limits: Mapping[str, JointLimits],
    joints: Sequence[str],
    start: Sequence[float],
    target: Sequence[float],
) -> float:
    """Seconds of the time-optimal trajectory from `start` at rest to `target` at rest."""
    return trajectory_for(limits, joints, start, target).duration
