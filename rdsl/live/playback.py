"""A trace played back: every joint's value and every object's pose at a time t.

A trace (docs/design.md, trace JSON) says for each motion which joints move, when it starts
and ends, and where they end; not the path in between. The page shows a joint moving from
where its previous motion left it to its target with a smooth-step profile (zero speed at
both ends, as a planned trajectory has), so a straight-line motion is drawn as a joint-space
one in between: close enough to see what the program does, and the ends are exact.
Objects start at their declared pose; a `grasp` event attaches one to the gripper's chain
(its pose relative to the chain's TCP is fixed at that instant), a `release` lets it go to
the remaining holder or leaves it where it is (B5: the first holder carries it).
"""

from __future__ import annotations

import bisect
from collections.abc import Callable, Mapping

import attrs
import numpy as np

from rdsl.backends.trace_format import Trace
from rdsl.ir.poses import Matrix, rpy_to_matrix

TcpOf = Callable[[str, Mapping[str, float]], Matrix | None]
"""The TCP pose (4x4, base frame) of a chain in a configuration, None without a TCP."""


@attrs.frozen
class _Segment:
    start: float
    end: float
    origin: float
    target: float


@attrs.frozen
class _Attachment:
    """From `time` on, until the next attachment: held by `chain` at `relative` (TCP frame),
    or free at `pose` (`chain` None)."""

    time: float
    chain: str | None
    relative: Matrix | None
    pose: Matrix | None


def si_pose_matrix(pose: tuple[float, ...]) -> Matrix:
    """A trace's SI pose `[x, y, z, roll, pitch, yaw]` (m, rad) as a 4x4 matrix."""
    out = np.eye(4)
    out[:3, :3] = rpy_to_matrix(pose[3], pose[4], pose[5])
    out[:3, 3] = pose[:3]
    return out


def _smooth(u: float) -> float:
    return u * u * (3.0 - 2.0 * u)


class Playback:
    """The configurations and object poses of one trace over time."""

    def __init__(self, trace: Trace, start: Mapping[str, float], tcp: TcpOf,
                 carrier: Mapping[str, str]) -> None:
        """`start`: every joint's value at time 0 (SI); `carrier`: gripper -> the chain that
        carries it (SRDF end effectors)."""
        self.trace = trace
        self.start = dict(start)
        self.makespan = trace.makespan
        self._tcp = tcp
        self._segments: dict[str, list[_Segment]] = {}
        now = dict(start)
        for motion in sorted(trace.motions, key=lambda m: (m.start, m.id)):
            if motion.target_joints is None:
                continue
            for joint, target in zip(motion.joints, motion.target_joints, strict=False):
                origin = now.get(joint, target)
                self._segments.setdefault(joint, []).append(
                    _Segment(motion.start, max(motion.end, motion.start), origin, target))
                now[joint] = target
        self._starts = {j: [s.start for s in segs] for j, segs in self._segments.items()}
        self._attachments = self._attach(carrier)

    def joints_at(self, t: float) -> dict[str, float]:
        """Every joint's value at time `t` (SI)."""
        values = dict(self.start)
        for joint, segments in self._segments.items():
            k = bisect.bisect_right(self._starts[joint], t) - 1
            if k < 0:
                continue
            s = segments[k]
            if t >= s.end or s.end <= s.start:
                values[joint] = s.target
            else:
                u = _smooth((t - s.start) / (s.end - s.start))
                values[joint] = s.origin + (s.target - s.origin) * u
        return values

    def objects_at(self, t: float, joints: Mapping[str, float] | None = None
                   ) -> dict[str, Matrix]:
        """Every object's pose (4x4, base frame) at time `t`; `joints` is `joints_at(t)` if
        the caller has it already."""
        configuration = self.joints_at(t) if joints is None else joints
        poses: dict[str, Matrix] = {}
        for name, attachments in self._attachments.items():
            times = [a.time for a in attachments]
            a = attachments[max(bisect.bisect_right(times, t) - 1, 0)]
            poses[name] = self._placed(a, configuration)
        return poses

    def _placed(self, a: _Attachment, configuration: Mapping[str, float]) -> Matrix:
        if a.chain is None or a.relative is None:
            assert a.pose is not None
            return a.pose
        tcp = self._tcp(a.chain, configuration)
        return a.pose if tcp is None else tcp @ a.relative  # type: ignore[return-value]

    def _attach(self, carrier: Mapping[str, str]) -> dict[str, list[_Attachment]]:
        """The attachment history of every object, from the grasp and release events."""
        history = {o.name: [_Attachment(0.0, None, None, si_pose_matrix(o.initial_pose))]
                   for o in self.trace.objects}
        holders: dict[str, list[str]] = {name: [] for name in history}
        events = sorted((e for e in self.trace.events if e.kind in ("grasp", "release")
                         and e.object in history and e.component is not None),
                        key=lambda e: e.time)
        for event in events:
            assert event.object is not None and event.component is not None
            chain = carrier.get(event.component, event.component)
            held = holders[event.object]
            before = held[0] if held else None
            if event.kind == "grasp" and chain not in held:
                held.append(chain)
            elif event.kind == "release" and chain in held:
                held.remove(chain)
            after = held[0] if held else None
            if after == before:
                continue
            configuration = self.joints_at(event.time)
            pose = self._placed(history[event.object][-1], configuration)
            tcp = None if after is None else self._tcp(after, configuration)
            relative = None if tcp is None else np.linalg.inv(tcp) @ pose
            history[event.object].append(_Attachment(
                event.time, after if tcp is not None else None, relative, pose))
        return history
