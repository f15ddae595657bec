"""The program's objects as PyBullet bodies (docs/language.md B5), in the robot's client.

`SimWorld(sim, objects)` creates one body per declared object before the program starts:
a box (full extents) or a cylinder (radius, height, its axis z) at the declared pose, at
rest. Fixed objects have mass 0 (PyBullet never moves them); movable ones get
`DEFAULT_MASS_KG` and every object `DEFAULT_FRICTION` (lateral friction; the robot links
keep PyBullet's default). The simulation runs without gravity for the position-controlled
robot (simulator.py); gravity acts on the movable objects alone: `apply_gravity` adds m·g
to each one before every step.

Objects start at rest exactly where declared (B5) and stay there, held by a constraint
("asleep"), until the robot, an object it holds or an object moving faster than
`WAKE_SPEED` touches them, or a gripper grasps them: a card standing on its edge (the
Stenmark parcels' flaps) would otherwise topple under gravity before anything touched it,
and a stack would settle by a millimetre or so. Gravity acts only on awake objects.

Grasping (B5, the same decision as the trace model, `rdsl.backends.world.grasp_target` at
the measured TCP and the bodies' poses): a grasp makes a fixed constraint between the link
of the gripper's chain that carries the TCP and the object, keeping their relative pose at
that instant; a release removes it (the object is then attached to its remaining holder,
as in `trace.scene`, or falls and settles). Links beyond the chain's last arm joint do not
push the object they close on or hold: their collisions with it are off from the start of
the closing motion (for the movable objects their boxes, grown by `NEAR_M`, overlap) until
the fingers are clear of it again after the release (or the close grasped nothing).

Fixed objects (a table) are the scene, not things to push: the robot's links pass through
them, as its links pass through each other (simulator.py), so a "warn" run goes on along
its plan while the executor reports every such contact as a collision (found by PyBullet's
closest points, which ignore the collision filters). Only the links beyond a chain's last
arm joint are stopped by fixed objects, during that chain's contactMove (`push_fixed`), so
that its contact force is measured. Movable objects and the robot push each other.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence

import attrs
import numpy as np

from rdsl.backends.pybullet.simulator import Simulation, pybullet
from rdsl.backends.trace_format import TraceObject
from rdsl.backends.world.objects import WorldObject, grasp_target, object_from_decl
from rdsl.ir.poses import Matrix, matrix_to_si
from rdsl.ir.program import ObjectDecl

DEFAULT_MASS_KG = 0.1
"""The mass of a movable object (a Lego brick is 2-10 g, a parcel flap some 20 g: light
enough that a gripper's constraint carries it without sagging, heavy enough to settle)."""
DEFAULT_FRICTION = 0.8
"""Lateral (Coulomb) friction of every object (card and plastic on wood: 0.3-0.6; a bit
more so that a released object does not slide off what it is put on)."""
GRAVITY = 9.81
WAKE_SPEED = 0.01
"""m/s: a free object moving faster than this wakes a sleeping object it touches."""
NEAR_M = 0.01
"""Objects whose box is within this of a closing hand's box are not pushed by its links."""
FIXED_COLOUR = (0.62, 0.60, 0.56, 1.0)
MOVABLE_COLOUR = (0.90, 0.55, 0.20, 1.0)


def _quaternion(rotation: Matrix) -> tuple[float, float, float, float]:
    """(x, y, z, w) of a rotation matrix (PyBullet's order)."""
    m = np.asarray(rotation, dtype=float)
    w = np.sqrt(max(0.0, 1.0 + m[0, 0] + m[1, 1] + m[2, 2])) / 2.0
    x = np.sqrt(max(0.0, 1.0 + m[0, 0] - m[1, 1] - m[2, 2])) / 2.0
    y = np.sqrt(max(0.0, 1.0 - m[0, 0] + m[1, 1] - m[2, 2])) / 2.0
    z = np.sqrt(max(0.0, 1.0 - m[0, 0] - m[1, 1] + m[2, 2])) / 2.0
    x = float(np.copysign(x, m[2, 1] - m[1, 2]))
    y = float(np.copysign(y, m[0, 2] - m[2, 0]))
    z = float(np.copysign(z, m[1, 0] - m[0, 1]))
    return (x, y, z, float(w))


def _matrix(position: Sequence[float], orientation: Sequence[float]) -> Matrix:
    pose = np.eye(4)
    pose[:3, :3] = np.array(pybullet.getMatrixFromQuaternion(orientation)).reshape(3, 3)
    pose[:3, 3] = position
    return pose


@attrs.define
class Body:
    """One object in the simulation: its declaration, PyBullet body, initial pose (4x4),
    the grippers holding it (the attached one first) and its constraint (-1: none)."""

    decl: ObjectDecl
    body: int
    initial: Matrix
    holders: list[str] = attrs.field(factory=list)
    constraint: int = -1
    asleep: int = -1  # the constraint holding a movable object where declared (-1: awake)


class SimWorld:
    """The objects of one run in `sim`'s client (module docstring)."""

    def __init__(self, sim: Simulation, objects: Iterable[ObjectDecl]) -> None:
        self.sim = sim
        self.client = sim.client
        self.bodies: dict[str, Body] = {}
        for decl in objects:
            self.bodies[decl.name] = self._create(decl)
        self.by_body = {b.body: name for name, b in self.bodies.items()}
        self._movable = [(n, b.body) for n, b in self.bodies.items() if not b.decl.fixed]
        self._weight = [0.0, 0.0, -DEFAULT_MASS_KG * GRAVITY]
        self.unfiltered: dict[tuple[int, int], None] = {}  # (link, body) pairs filtered off
        self.keep: dict[int, set[str]] = {}  # body -> the closing grippers near it
        self._robot_links = sorted(sim.link_names)
        self._fixed = [b.body for b in self.bodies.values() if b.decl.fixed]
        moved = set(sim.links_moved_by(sim.driven))
        self._static_links = {link for link in sim.link_names if link not in moved}
        self.push_fixed(self._robot_links, False)  # the robot passes through the fixed scene

    def _create(self, decl: ObjectDecl) -> Body:
        c = self.client
        obj = object_from_decl(decl)
        if decl.shape == "cylinder":
            radius, height = (float(v) for v in decl.size)
            shape = pybullet.createCollisionShape(pybullet.GEOM_CYLINDER, radius=radius,
                                                  height=height, physicsClientId=c)
            visual = pybullet.createVisualShape(pybullet.GEOM_CYLINDER, radius=radius,
                                                length=height, rgbaColor=self._colour(decl),
                                                physicsClientId=c)
        else:
            half = [0.5 * float(v) for v in decl.size]
            shape = pybullet.createCollisionShape(pybullet.GEOM_BOX, halfExtents=half,
                                                  physicsClientId=c)
            visual = pybullet.createVisualShape(pybullet.GEOM_BOX, halfExtents=half,
                                                rgbaColor=self._colour(decl),
                                                physicsClientId=c)
        mass = 0.0 if decl.fixed else DEFAULT_MASS_KG
        body = pybullet.createMultiBody(mass, shape, visual, obj.pose[:3, 3].tolist(),
                                        _quaternion(obj.pose[:3, :3]), physicsClientId=c)
        pybullet.changeDynamics(body, -1, lateralFriction=DEFAULT_FRICTION,
                                physicsClientId=c)
        found = Body(decl, int(body), obj.pose.copy())
        if not decl.fixed:  # at rest where declared until something touches it
            found.asleep = int(pybullet.createConstraint(
                body, -1, -1, -1, pybullet.JOINT_FIXED, [0.0, 0.0, 0.0], [0.0, 0.0, 0.0],
                obj.pose[:3, 3].tolist(), [0.0, 0.0, 0.0, 1.0],
                _quaternion(obj.pose[:3, :3]), physicsClientId=c))
        return found

    def wake(self, name: str) -> None:
        """The object is free to move (and falls) from now on."""
        b = self.bodies[name]
        if b.asleep >= 0:
            pybullet.removeConstraint(b.asleep, physicsClientId=self.client)
            b.asleep = -1

    def wake_touched(self) -> list[str]:
        """Wake every sleeping object the robot, a held object or a moving object touches;
        the names woken."""
        c = self.client
        asleep = {b.body: name for name, b in self.bodies.items() if b.asleep >= 0}
        if not asleep:
            return []
        touched: set[int] = set()
        movers = [self.sim.body] + [b.body for b in self.bodies.values() if b.holders]
        for b in self.bodies.values():
            if b.asleep < 0 and not b.holders and b.body not in movers:
                (vx, vy, vz), _ = pybullet.getBaseVelocity(b.body, physicsClientId=c)
                if math.sqrt(vx * vx + vy * vy + vz * vz) > WAKE_SPEED:  # not np.linalg.norm:
                    # every collision check asks, for every free object; numpy's call
                    # overhead on three numbers was a tenth of the object checks
                    movers.append(b.body)
        for mover in movers:  # one query per mover: what it touches
            touched |= {int(p[2]) for p in pybullet.getContactPoints(bodyA=mover,
                                                                    physicsClientId=c)}
        woken = [asleep[body] for body in sorted(touched & set(asleep))]
        for name in woken:
            self.wake(name)
        return woken

    @staticmethod
    def _colour(decl: ObjectDecl) -> tuple[float, float, float, float]:
        return FIXED_COLOUR if decl.fixed else MOVABLE_COLOUR

    # --- state ---------------------------------------------------------------------------

    def pose(self, name: str) -> Matrix:
        """The object's pose now (4x4, base frame = PyBullet's world frame)."""
        position, orientation = pybullet.getBasePositionAndOrientation(
            self.bodies[name].body, physicsClientId=self.client)
        return _matrix(position, orientation)

    def world_object(self, name: str) -> WorldObject:
        return object_from_decl(self.bodies[name].decl).moved_to(self.pose(name))

    def apply_gravity(self) -> None:
        """m·g on every movable object for the coming step (PyBullet clears it after)."""
        c = self.client
        for name, body in self._movable:  # in the world frame, at the centre of mass
            if self.bodies[name].asleep >= 0:
                continue
            centre = pybullet.getBasePositionAndOrientation(body, physicsClientId=c)[0]
            pybullet.applyExternalForce(body, -1, self._weight, centre, pybullet.WORLD_FRAME,
                                        physicsClientId=c)

    def trace_objects(self) -> tuple[TraceObject, ...]:
        return tuple(TraceObject(n, b.decl.shape, tuple(b.decl.size), b.decl.fixed,
                                 matrix_to_si(b.initial), matrix_to_si(self.pose(n)))
                     for n, b in self.bodies.items())

    def moving(self, speed: float = 1e-3) -> bool:
        """Whether a free movable object moves faster than `speed` (m/s or rad/s)."""
        for b in self.bodies.values():
            if b.decl.fixed or b.holders:
                continue
            linear, angular = pybullet.getBaseVelocity(b.body, physicsClientId=self.client)
            if max(float(np.linalg.norm(linear)), float(np.linalg.norm(angular))) > speed:
                return True
        return False

    # --- grasping ------------------------------------------------------------------------

    def held_by(self, gripper: str) -> list[str]:
        return [n for n, b in self.bodies.items() if gripper in b.holders]

    def holder_of(self, name: str) -> str | None:
        holders = self.bodies[name].holders
        return holders[0] if holders else None

    def grasp_target(self, gripper: str, tcp: Matrix) -> str | None:
        """The object a closing `gripper` with its TCP at `tcp` grasps (B5), among those it
        does not hold yet."""
        candidates = [self.world_object(n) for n, b in self.bodies.items()
                      if gripper not in b.holders]
        return grasp_target(candidates, tcp[:3, 3])

    def near(self, links: Sequence[int]) -> list[str]:
        """The movable objects whose box is within NEAR_M of the box around all of the
        robot's `links` (a hand: what lies between its fingers is near it)."""
        c, found = self.client, list[str]()
        corners = np.array([pybullet.getAABB(self.sim.body, link, physicsClientId=c)
                            for link in links], dtype=float).reshape(-1, 3)
        if not len(corners):
            return found
        hand_low, hand_high = corners.min(axis=0) - NEAR_M, corners.max(axis=0) + NEAR_M
        for name, b in self.bodies.items():
            if b.decl.fixed:
                continue
            low, high = (np.asarray(v) for v in pybullet.getAABB(b.body, physicsClientId=c))
            if np.all(hand_low <= high) and np.all(low <= hand_high):
                found.append(name)
        return found

    def ignore(self, links: Sequence[int], name: str) -> None:
        """The links stop pushing the object (and touching it)."""
        body = self.bodies[name].body
        for link in links:
            pybullet.setCollisionFilterPair(self.sim.body, body, link, -1, 0,
                                            physicsClientId=self.client)
            self.unfiltered[(link, body)] = None

    def restore_clear(self) -> None:
        """Let links collide again with the objects they were kept from, where they are apart
        now and the object is not held."""
        held = {b.body for b in self.bodies.values() if b.holders}
        for link, body in list(self.unfiltered):
            if body in held or self.keep.get(body):
                continue
            close = pybullet.getClosestPoints(self.sim.body, body, 0.0, linkIndexA=link,
                                              linkIndexB=-1, physicsClientId=self.client)
            if not close:
                pybullet.setCollisionFilterPair(self.sim.body, body, link, -1, 1,
                                                physicsClientId=self.client)
                del self.unfiltered[(link, body)]

    def push_fixed(self, links: Sequence[int], on: bool) -> None:
        """Whether these robot links are stopped by (and push against) the fixed objects:
        only the links beyond a chain's last arm joint, during its contactMove."""
        for body in self._fixed:
            for link in links:
                pybullet.setCollisionFilterPair(self.sim.body, body, link, -1, int(on),
                                                physicsClientId=self.client)

    def overlaps(self, depth: float, moving: set[int] | None = None
                 ) -> list[tuple[int, int, float]]:
        """(robot link, object body, distance) of every robot link penetrating an object
        deeper than `depth` (m; a negative depth: nearer than -depth), whether their
        collisions are on or not (broad phase by bounding boxes, then PyBullet's closest
        points). `moving`: the robot links that move now (None: any may); the others cannot
        start touching a fixed object and are not looked at for them."""
        c, robot, found = self.client, self.sim.body, []
        for body in self.by_body:
            low, high = pybullet.getAABB(body, physicsClientId=c)
            near = pybullet.getOverlappingObjects(low, high, physicsClientId=c) or ()
            links = {int(li) for b, li in near if b == robot}
            if body in self._fixed:  # a link at rest cannot start touching the scene
                links = links - self._static_links if moving is None else links & moving
            for link in sorted(links):
                for p in pybullet.getClosestPoints(robot, body, max(0.0, -depth),
                                                   linkIndexA=link, linkIndexB=-1,
                                                   physicsClientId=c):
                    if p[8] < -depth:
                        found.append((link, body, float(p[8])))
                        break
        return found

    def within(self, body_a: int, link: int, body_b: int, distance: float) -> bool:
        """Whether body A (its link `link`; -1: the base) is within `distance` (m) of B."""
        return bool(pybullet.getClosestPoints(body_a, body_b, distance, linkIndexA=link,
                                              linkIndexB=-1, physicsClientId=self.client))

    def nearby(self, name: str, distance: float) -> set[int]:
        """The object bodies within `distance` (m) of the object `name`."""
        c, body = self.client, self.bodies[name].body
        low, high = pybullet.getAABB(body, physicsClientId=c)
        low = [v - distance for v in low]
        high = [v + distance for v in high]
        near = {int(b) for b, _ in pybullet.getOverlappingObjects(low, high,
                                                                  physicsClientId=c) or ()}
        return {other for other in near & set(self.by_body) - {body}
                if pybullet.getClosestPoints(body, other, distance, physicsClientId=c)}

    def object_overlaps(self, name: str, depth: float) -> list[int]:
        """The object bodies the object `name` penetrates deeper than `depth` (m)."""
        c, body = self.client, self.bodies[name].body
        low, high = pybullet.getAABB(body, physicsClientId=c)
        near = {int(b) for b, _ in pybullet.getOverlappingObjects(low, high,
                                                                  physicsClientId=c) or ()}
        found = []
        for other in sorted(near & set(self.by_body) - {body}):
            points = pybullet.getClosestPoints(body, other, 0.0, physicsClientId=c)
            if any(p[8] < -depth for p in points):
                found.append(other)
        return found

    def ignored(self, link: int, body: int) -> bool:
        return (link, body) in self.unfiltered

    def grasp(self, gripper: str, name: str, link: int) -> None:
        """`gripper` holds the object; the first holder attaches it to `link` (the link of
        its chain carrying the TCP) with a fixed constraint at their current relative pose."""
        b = self.bodies[name]
        self.wake(name)
        b.holders.append(gripper)
        if len(b.holders) == 1:
            self._attach(b, link)

    def _attach(self, b: Body, link: int) -> None:
        c = self.client
        state = pybullet.getLinkState(self.sim.body, link, computeForwardKinematics=True,
                                      physicsClientId=c)
        inertial = _matrix(state[0], state[1])  # constraint frames are in the link's CoM frame
        relative = np.linalg.inv(inertial) @ self.pose(self.by_body[b.body])
        b.constraint = int(pybullet.createConstraint(
            self.sim.body, link, b.body, -1, pybullet.JOINT_FIXED, [0.0, 0.0, 0.0],
            relative[:3, 3].tolist(), [0.0, 0.0, 0.0], _quaternion(relative[:3, :3]),
            [0.0, 0.0, 0.0, 1.0], physicsClientId=c))

    def release(self, gripper: str, link_of: dict[str, int]) -> list[tuple[str, str | None]]:
        """`gripper` lets go of all it holds: (object, the holder it is attached to now or
        None). `link_of` gives the TCP link of each gripper's chain."""
        released = []
        for name in self.held_by(gripper):
            b = self.bodies[name]
            was_attached = b.holders[0] == gripper
            b.holders.remove(gripper)
            if was_attached:
                if b.constraint >= 0:
                    pybullet.removeConstraint(b.constraint, physicsClientId=self.client)
                    b.constraint = -1
                if b.holders:
                    self._attach(b, link_of[b.holders[0]])
            released.append((name, b.holders[0] if b.holders else None))
        return released

    # --- contact -------------------------------------------------------------------------

    def touching(self, body: int, link: int | None = None
                 ) -> list[tuple[int, float, tuple[float, float, float]]]:
        """The contact points of a body (a robot link when `link` is given) with other
        bodies than the robot: (other body, normal force N, point on the other body)."""
        c = self.client
        if link is None:
            points = pybullet.getContactPoints(bodyA=body, physicsClientId=c)
        else:
            points = pybullet.getContactPoints(bodyA=body, linkIndexA=link, physicsClientId=c)
        return [(int(p[2]), float(p[9]), tuple(p[6])) for p in points
                if p[2] != self.sim.body and p[2] != body]
