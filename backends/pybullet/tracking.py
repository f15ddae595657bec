"""Joint-space references the executor tracks for Part B motions (no IK while stepping).

A Cartesian, via or follow motion comes from the planner as a sampled joint path (IK solved
at samples at most 5 mm and 2 degrees apart along the TCP path, before the motion starts,
as MoveIt's computeCartesianPath does). `PathTrajectory` runs along that polyline in joint
space with a trapezoidal speed profile over the motion's duration (the placed one: a
`together` step or a master with its follower share it, so they start and end together);
the difference between the measured start and the path's first sample is blended out
along the way. `HoldTrajectory` keeps joints where they are (a contactMove that stopped).

Both have the interface of `planning.trajectory.JointTrajectory`: `duration`, `target` and
`sample(t) -> (positions, velocities)`.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

RAMP_SHARE = 0.25
"""The share of a path motion's duration spent accelerating (and as much decelerating)."""


class PathTrajectory:
    """Along a sampled joint path, rest to rest, in `duration` s (module docstring).

    `ramp` s of constant acceleration at each end (default RAMP_SHARE of the duration),
    constant path speed in between; `start` the measured joints (None: the first sample)."""

    def __init__(self, path: Sequence[Sequence[float]], duration: float,
                 start: Sequence[float] | None = None, ramp: float | None = None) -> None:
        q = np.asarray(path, dtype=float)
        if q.ndim != 2 or len(q) == 0:
            raise ValueError("a path needs at least one sample")
        if len(q) == 1:
            q = np.vstack((q, q))
        self.path = q
        self.duration = max(float(duration), 0.0)
        self.target = tuple(float(v) for v in q[-1])
        self.offset = np.zeros(q.shape[1]) if start is None else \
            np.asarray(start, dtype=float) - q[0]
        lengths = np.linalg.norm(np.diff(q, axis=0), axis=1)
        self.cumulative = np.concatenate(([0.0], np.cumsum(lengths)))
        self.length = float(self.cumulative[-1])
        self.ramp = min(self.duration / 2, RAMP_SHARE * self.duration if ramp is None
                        else max(ramp, 0.0))
        # cruise speed v with ramps r: v (D - r) = 1 (the path fraction travelled)
        cruise = self.duration - self.ramp
        self._speed = 1.0 / cruise if cruise > 0 else 0.0

    def fraction(self, t: float) -> tuple[float, float]:
        """(s, ds/dt): the path fraction at time t and its rate."""
        d, r, v = self.duration, self.ramp, self._speed
        if d <= 0 or t >= d:
            return 1.0, 0.0
        if t <= 0:
            return 0.0, 0.0
        if r > 0 and t < r:
            return 0.5 * v / r * t * t, v * t / r
        if r > 0 and t > d - r:
            left = d - t
            return 1.0 - 0.5 * v / r * left * left, v * left / r
        return v * (t - 0.5 * r), v

    def sample(self, t: float) -> tuple[list[float], list[float]]:
        s, rate = self.fraction(t)
        if self.length <= 0:
            position = self.path[-1] + self.offset * (1.0 - s)
            return position.tolist(), (-self.offset * rate).tolist()
        u = s * self.length
        k = int(np.clip(np.searchsorted(self.cumulative, u, side="right") - 1, 0,
                        len(self.path) - 2))
        span = self.cumulative[k + 1] - self.cumulative[k]
        f = 0.0 if span <= 0 else (u - self.cumulative[k]) / span
        direction = self.path[k + 1] - self.path[k]
        position = self.path[k] + f * direction + self.offset * (1.0 - s)
        velocity = (direction / span * self.length if span > 0 else 0.0 * direction) * rate \
            - self.offset * rate
        return position.tolist(), velocity.tolist()


class HoldTrajectory:
    """Stay at `positions` (a contactMove stopped on contact), ended at once."""

    def __init__(self, positions: Sequence[float]) -> None:
        self.target = tuple(float(v) for v in positions)
        self.duration = 0.0

    def sample(self, t: float) -> tuple[list[float], list[float]]:
        return list(self.target), [0.0] * len(self.target)
