"""The jogged robot: one joint configuration that the page's gizmos and sliders and the API's
`POST /api/jog` move, and that `GET /api/pose` reads.

Poses go through the project's kinematics (`rdsl.robots.kinematics.ChainKinematics`, the IK
every back end uses), so a pose copied here is one the program's `moveTo` reaches. Units at
this module's boundary are the program's (metres and degrees for CVectors; degrees or metres
per joint for JVectors); the configuration inside is SI. Thread-safe: the page's callbacks
and the API's threads share one instance behind a lock (the kinematics keep a workspace).
"""

from __future__ import annotations

import math
import threading
from collections.abc import Callable, Mapping, Sequence

import attrs
import numpy as np

from rdsl.ir.poses import Matrix, angular_distance, cvector_to_matrix, matrix_to_cvector
from rdsl.live.literals import cvector_text, jvector_text
from rdsl.robots.kinematics import ChainKinematics, KinematicsError
from rdsl.robots.model import RobotModel

LIMIT_SLACK = 1e-9
"""Joint values this far outside a limit (rounding of degrees) still count as inside."""


class UnknownComponent(KeyError):
    """The robot has no component (SRDF group) of that name: HTTP 404."""

    def __init__(self, name: str, known: Sequence[str]) -> None:
        super().__init__(name)
        self.message = f"the robot has no component {name!r}; its components: {', '.join(known)}"


class JogRefused(ValueError):
    """A jog the robot cannot do (an unreachable pose, joints out of limits, a pose for a
    component without a tool centre point): HTTP 422; the message says why."""


@attrs.frozen
class PoseReport:
    """Where a component is in the jogged configuration, in program units.

    `cvector`: its TCP pose `[x, y, z, roll, pitch, yaw]` (m, deg) or None for a component
    that is not a chain with a TCP; `jvector`: its joints (deg, m); `text`: the CVector
    literal (the JVector literal for a component without a TCP); `joints_text`: the JVector
    literal."""

    component: str
    cvector: tuple[float, ...] | None
    jvector: tuple[float, ...]
    text: str
    joints_text: str

    def to_json(self) -> dict[str, object]:
        return {"component": self.component,
                "cvector": None if self.cvector is None else list(self.cvector),
                "jvector": list(self.jvector), "text": self.text,
                "joints_text": self.joints_text}


Listener = Callable[[dict[str, float]], None]


class JoggedRobot:
    """The jogged configuration of a robot (every actuated joint, SI), starting at the robot's
    start state, and the operations that move it."""

    def __init__(self, model: RobotModel) -> None:
        self.model = model
        self._lock = threading.RLock()
        self._joints: dict[str, float] = dict(model.start_configuration())
        self._kinematics: dict[str, ChainKinematics] = {}
        self._listeners: list[Listener] = []

    @property
    def components(self) -> tuple[str, ...]:
        """Every component (SRDF group) of the robot, in SRDF order."""
        return tuple(self.model.groups)

    @property
    def chains(self) -> tuple[str, ...]:
        """The components with a tool centre point (those with a CVector pose)."""
        return self.model.chain_groups()

    def on_change(self, listener: Listener) -> None:
        """Call `listener(configuration)` after every change (outside the lock)."""
        self._listeners.append(listener)

    def configuration(self) -> dict[str, float]:
        """A copy of every actuated joint's value (SI)."""
        with self._lock:
            return dict(self._joints)

    def is_prismatic(self, component: str) -> tuple[bool, ...]:
        """Per joint of the component's JVector: whether it is prismatic (metres)."""
        return tuple(t == "prismatic" for t in self.model.group_joint_types(component))

    def _group(self, component: str) -> tuple[str, ...]:
        group = self.model.groups.get(component)
        if group is None:
            raise UnknownComponent(component, self.components)
        return group.joints

    def _chain(self, component: str) -> ChainKinematics | None:
        if component not in self.chains:
            return None
        found = self._kinematics.get(component)
        if found is None:
            try:
                found = ChainKinematics(self.model, component)
            except KinematicsError:
                return None
            self._kinematics[component] = found
        return found

    def tcp_matrix(self, component: str,
                   configuration: Mapping[str, float] | None = None) -> Matrix | None:
        """The component's TCP pose (4x4, base frame) in `configuration` (default: the jogged
        one), or None if it has no TCP."""
        joints = self._group(component)
        with self._lock:
            chain = self._chain(component)
            if chain is None:
                return None
            values = self._joints if configuration is None else configuration
            return chain.fk([values[j] for j in joints])

    def pose(self, component: str) -> PoseReport:
        """The component's pose and joints in the jogged configuration."""
        joints = self._group(component)
        with self._lock:
            si = [self._joints[j] for j in joints]
            tcp = self.tcp_matrix(component)
        prismatic = self.is_prismatic(component)
        jvector = tuple(v if p else math.degrees(v) for v, p in zip(si, prismatic, strict=True))
        joints_text = jvector_text(jvector, prismatic)
        if tcp is None:
            return PoseReport(component, None, jvector, joints_text, joints_text)
        cvector = matrix_to_cvector(tcp)
        return PoseReport(component, cvector, jvector, cvector_text(cvector), joints_text)

    def jog_joints(self, component: str, jvector: Sequence[float]) -> PoseReport:
        """Set the component's joints to `jvector` (deg, m). JogRefused for a wrong length or a
        value outside the joint's limits; nothing moves then."""
        joints = self._group(component)
        if len(jvector) != len(joints):
            raise JogRefused(f"{component} has {len(joints)} joints; {len(jvector)} values "
                             "were given")
        prismatic = self.is_prismatic(component)
        si = [v if p else math.radians(v) for v, p in zip(jvector, prismatic, strict=True)]
        for name, value, p in zip(joints, si, prismatic, strict=True):
            joint = self.model.joints[name]
            if not joint.lower - LIMIT_SLACK <= value <= joint.upper + LIMIT_SLACK:
                unit = (lambda v: f"{v:g} m") if p else (lambda v: f"{math.degrees(v):.2f} deg")
                raise JogRefused(f"joint {name} of {component}: {unit(value)} is outside its "
                                 f"limits [{unit(joint.lower)}, {unit(joint.upper)}]")
        self._set({n: min(max(v, self.model.joints[n].lower), self.model.joints[n].upper)
                   for n, v in zip(joints, si, strict=True)})
        return self.pose(component)

    def jog_pose(self, component: str, cvector: Sequence[float]) -> PoseReport:
        """Move the component's TCP to `cvector` (m, deg) by inverse kinematics from its
        current joints. JogRefused if it has no TCP or no joint values within the limits
        reach the pose (within 0.1 mm and 0.1 degree); nothing moves then."""
        joints = self._group(component)
        target = cvector_to_matrix(cvector)
        with self._lock:
            chain = self._chain(component)
            if chain is None:
                raise JogRefused(f"{component} has no tool centre point (it is not a single "
                                 "chain): jog its joints instead")
            seed = np.array([self._joints[j] for j in joints])
            result = chain.ik(target, seed)
            if not result.ok:
                reached = chain.fk(result.q)
                off_mm = 1000.0 * float(np.linalg.norm(reached[:3, 3] - target[:3, 3]))
                off_deg = math.degrees(angular_distance(reached[:3, :3], target[:3, :3]))
                raise JogRefused(f"{component} cannot reach {cvector_text(cvector)}: the "
                                 f"closest pose found is {off_mm:.1f} mm and {off_deg:.1f} deg "
                                 "away")
            self._set(dict(zip(joints, (float(v) for v in result.q), strict=True)))
        return self.pose(component)

    def set_configuration(self, values: Mapping[str, float]) -> None:
        """Set the given joints (SI; e.g. a trace's configuration at some time), clamped into
        their limits; unknown names are ignored."""
        known = {n: self.model.joints[n].clamp(float(v)) for n, v in values.items()
                 if n in self._joints}
        self._set(known)

    def _set(self, values: Mapping[str, float]) -> None:
        with self._lock:
            self._joints.update(values)
            now = dict(self._joints)
        for listener in self._listeners:
            listener(now)
