"""Small joint references the executor tracks besides the timed paths of `paths.py`.

`StartBlend` runs a timed path from where the joints measurably are: the planned path
starts where the previous motion was planned to end, the simulated joints where it
settled (within the settle tolerance, or elsewhere after a contactMove stopped on
contact); the difference is blended out linearly in time over the motion.
`HoldTrajectory` keeps joints where they are (a contactMove that stopped).

Both have the interface of `planning.trajectory.JointTrajectory` (`paths.TimedPath`):
`duration`, `target` and `sample(t) -> (positions, velocities)`.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from rdsl.backends.pybullet.paths import TimedPath


class StartBlend:
    """`path` started from `start` (the measured joints) instead of its first sample."""

    def __init__(self, path: TimedPath, start: Sequence[float]) -> None:
        self.path = path
        self.duration = path.duration
        self.target = path.target
        first, _ = path.sample(0.0)
        self.offset = np.asarray(start, dtype=float) - np.asarray(first, dtype=float)

    def sample(self, t: float) -> tuple[list[float], list[float]]:
        positions, velocities = self.path.sample(t)
        if self.duration <= 0 or t >= self.duration:
            return positions, velocities
        left = 1.0 - max(t, 0.0) / self.duration
        return ((np.asarray(positions) + self.offset * left).tolist(),
                (np.asarray(velocities) - self.offset / self.duration).tolist())


class HoldTrajectory:
    """Stay at `positions` (a contactMove that stopped on contact), ended at once."""

    def __init__(self, positions: Sequence[float]) -> None:
        self.target = tuple(float(v) for v in positions)
        self.duration = 0.0

    def sample(self, t: float) -> tuple[list[float], list[float]]:
        return list(self.target), [0.0] * len(self.target)
