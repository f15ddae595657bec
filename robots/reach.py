"""How far a component's tool centre point can get: a sphere around the chain's first joint.

`chain_reach(model, group)` is, for a group with a tool centre point (docs/language.md A4), a
`Reach`: the origin of the first movable joint on the URDF path from the root link to the
TCP (`centre`, metres in the base frame) and an upper bound on the distance of the TCP from
it in every configuration (`radius`, metres): the sum of the distances between the successive
joint origins along that path and from the last one to the TCP, plus the largest travel
(max |lower|, |upper|) of every prismatic joint on it. Every point the TCP can reach lies in
that sphere, so a target farther away is unreachable, with no inverse kinematics (this is how
`rdsl check` reports `unreachable-pose`, analysis/reach.py).

Why it is an upper bound: the frame of joint i is the frame of joint i-1 times a fixed
placement times the joint's motion. A rotation about an axis through the joint's origin keeps
the distance from that origin to the next joint's origin (the length of the fixed
placement's translation); a prismatic joint adds at most its travel. The triangle inequality
sums the segments. Fixed joints are merged into the placements (pinocchio does this).

Every movable joint on the path counts, the group's or not (a torso joint of another group,
a passive or mimic joint): the centre is then fixed in the base frame whatever the other
components do. A joint with unbounded travel on the path (an unlimited prismatic joint, a
planar or floating joint) makes the reach infinite: nothing is ruled out.

Computed from the URDF's joint origins (read from the XML: the fixed transforms composed
in plain floats, as pinocchio merges fixed joints into the placements), once per robot model
(every chain group at once) and memoised on the model. No kinematics library is loaded:
`rdsl check` of a program with Cartesian targets stays light (pinocchio and numpy are
a quarter of a second of imports). tests/robots/test_reach.py holds the figures equal to
those pinocchio's model gives, and the bound against random forward kinematics.
"""

from __future__ import annotations

import math
import weakref
from pathlib import Path

import attrs

from rdsl.robots.model import RobotModel
from rdsl.robots.xmltree import XmlElement, parse_xml_file

Vec3 = tuple[float, float, float]
Rot3 = tuple[Vec3, Vec3, Vec3]
_IDENTITY: tuple[Rot3, Vec3] = (((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0)),
                                (0.0, 0.0, 0.0))
_ROTATING = frozenset({"revolute", "continuous"})


@attrs.frozen
class Reach:
    """The sphere a group's TCP stays in: `centre` (m, base frame) is the origin of
    `first_joint`, the first movable joint on the path to the TCP; `radius` (m) bounds the
    TCP's distance from it (`math.inf`: unbounded)."""

    group: str
    first_joint: str
    centre: tuple[float, float, float]
    radius: float

    def distance(self, point: tuple[float, float, float]) -> float:
        """The distance (m) of a point of the base frame from the centre."""
        return math.dist(self.centre, point)

    def rules_out(self, point: tuple[float, float, float]) -> bool:
        """Whether the TCP can never be at `point` (it lies outside the sphere)."""
        return self.distance(point) > self.radius


_CACHE: weakref.WeakKeyDictionary[RobotModel, dict[str, Reach]] = weakref.WeakKeyDictionary()


def chain_reach(model: RobotModel, group: str) -> Reach | None:
    """The reach of `group`'s TCP, or None for a group without one (or an unknown group).

    The first call for a model computes every group's (a millisecond); later calls look it
    up. Raises `RobotLoadError` if the URDF cannot be read again.
    """
    found = _CACHE.get(model)
    if found is None:
        found = _CACHE[model] = compute_reaches(model)
    return found.get(group)


@attrs.frozen
class _UrdfJoint:
    """What the bound needs of a URDF joint: its kind, parent link, origin (rotation and
    translation in the parent link's frame) and, for a prismatic joint, its travel."""

    name: str
    kind: str
    parent: str
    child: str
    origin: tuple[Rot3, Vec3]
    travel: float


def compute_reaches(model: RobotModel) -> dict[str, Reach]:
    """The reach of every group with a tool centre point (pure; see the module docs).
    Raises `RobotLoadError` if the URDF cannot be read again."""
    _, root = parse_xml_file(Path(model.urdf_path))
    into = {joint.child: joint for joint in _joints(root)}  # child link -> its joint
    reaches: dict[str, Reach] = {}
    for name, group in model.groups.items():
        if group.tcp_link is None:
            continue
        path: list[_UrdfJoint] = []  # the joints from the root link down to the TCP
        link = group.tcp_link
        while link in into:
            path.append(into[link])
            link = into[link].parent
        path.reverse()
        # Placements as pinocchio forms them: each movable joint's origin relative to the
        # previous movable joint's frame (fixed joints merged), and the TCP's relative to
        # the last one.
        placements: list[tuple[_UrdfJoint, Vec3]] = []
        since = _IDENTITY
        for joint in path:
            since = _compose(since, joint.origin)
            if joint.kind != "fixed":
                placements.append((joint, since[1]))
                since = _IDENTITY
        tcp = since[1]
        if not placements:  # the TCP is fixed to the root: it stays where it is
            reaches[name] = Reach(name, model.base_link, tcp, 0.0)
            continue
        radius = math.hypot(*tcp)
        for k, (joint, offset) in enumerate(placements):
            if k:
                radius += math.hypot(*offset)
            if joint.kind == "prismatic":
                radius += joint.travel
            elif joint.kind not in _ROTATING:
                radius = math.inf  # planar, floating: not bounded here
        first, centre = placements[0]
        reaches[name] = Reach(name, first.name, centre, radius)
    return reaches


def _joints(root: XmlElement) -> list[_UrdfJoint]:
    """The joints of a checked URDF (`rdsl.robots.urdf` refused bad numbers already)."""
    found = []
    for e in root.iter("joint"):
        parent, child = e.first("parent"), e.first("child")
        if parent is None or child is None:
            continue
        origin = e.first("origin")
        xyz = _numbers(origin.attrib.get("xyz") if origin is not None else None)
        rpy = _numbers(origin.attrib.get("rpy") if origin is not None else None)
        limit = e.first("limit")
        travel = math.inf  # a prismatic joint without limits: unbounded
        if limit is not None:
            travel = max(abs(float(limit.attrib.get(k, "0"))) for k in ("lower", "upper"))
        found.append(_UrdfJoint(e.attrib.get("name", "").strip(), e.attrib.get("type", ""),
                                parent.attrib.get("link", "").strip(),
                                child.attrib.get("link", "").strip(), (_rpy(rpy), xyz),
                                travel if math.isfinite(travel) else math.inf))
    return found


def _numbers(text: str | None) -> Vec3:
    if not text:
        return (0.0, 0.0, 0.0)
    x, y, z = (float(v) for v in text.split())
    return (x, y, z)


def _rpy(angles: Vec3) -> Rot3:
    """R = Rz(yaw)·Ry(pitch)·Rx(roll), the URDF convention (radians)."""
    roll, pitch, yaw = angles
    cr, sr = math.cos(roll), math.sin(roll)
    cp, sp = math.cos(pitch), math.sin(pitch)
    cy, sy = math.cos(yaw), math.sin(yaw)
    return ((cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr),
            (sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr),
            (-sp, cp * sr, cp * cr))


def _compose(a: tuple[Rot3, Vec3], b: tuple[Rot3, Vec3]) -> tuple[Rot3, Vec3]:
    """The rigid transform `a·b` (b in a's frame): rotation Ra·Rb, translation Ra·tb + ta."""
    (ra, ta), (rb, tb) = a, b
    rot = tuple(tuple(sum(ra[i][k] * rb[k][j] for k in range(3)) for j in range(3))
                for i in range(3))
    moved = tuple(sum(ra[i][k] * tb[k] for k in range(3)) + ta[i] for i in range(3))
    return rot, moved  # type: ignore[return-value]
