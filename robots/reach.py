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

Computed with pinocchio, once per robot model (every chain group at once) and memoised on
the model; tests/robots/test_reach.py holds the bound against random forward kinematics.
"""

from __future__ import annotations

import math
import weakref
from pathlib import Path

import attrs

from rdsl.robots.errors import RobotLoadError, robot_error
from rdsl.robots.model import RobotModel
from rdsl.robots.xmltree import parse_xml_file

_REVOLUTE = ("JointModelRX", "JointModelRY", "JointModelRZ", "JointModelRevoluteUnaligned",
             "JointModelRUBX", "JointModelRUBY", "JointModelRUBZ",
             "JointModelRevoluteUnboundedUnaligned")
_PRISMATIC = ("JointModelPX", "JointModelPY", "JointModelPZ", "JointModelPrismaticUnaligned")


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

    The first call for a model computes every group's (pinocchio, a few tens of ms); later
    calls look it up. Raises `RobotLoadError` if pinocchio rejects the URDF.
    """
    found = _CACHE.get(model)
    if found is None:
        found = _CACHE[model] = compute_reaches(model)
    return found.get(group)


def compute_reaches(model: RobotModel) -> dict[str, Reach]:
    """The reach of every group with a tool centre point (pure; see the module docs)."""
    import pinocchio as pin  # only when a target is checked: `rdsl check` stays light

    data, root = parse_xml_file(Path(model.urdf_path))  # safe parse before pinocchio
    try:
        full = pin.buildModelFromXML(data.decode("utf-8", errors="replace"))
    except (RuntimeError, ValueError) as exc:
        message = f"pinocchio cannot build a model from it: {exc}"
        raise RobotLoadError(
            [robot_error(model.urdf_path, root.line, root.col, "robot-urdf", message)]
        ) from None
    reaches: dict[str, Reach] = {}
    for name, group in model.groups.items():
        if group.tcp_link is None or not full.existFrame(group.tcp_link):
            continue
        frame = full.frames[full.getFrameId(group.tcp_link)]
        path = []  # joint ids from the TCP's joint up to (not including) the universe
        joint = frame.parentJoint
        while joint != 0:
            path.append(joint)
            joint = full.parents[joint]
        if not path:  # the TCP is fixed to the root: it stays where it is
            where = frame.placement.translation
            reaches[name] = Reach(name, model.base_link, _vec(where), 0.0)
            continue
        first = path[-1]
        radius = float(_norm(frame.placement.translation))
        for j in path:
            kind = full.joints[j].shortname()
            if j != first:
                radius += _norm(full.jointPlacements[j].translation)
            if kind in _PRISMATIC:
                q = full.joints[j].idx_q
                travel = max(abs(full.lowerPositionLimit[q]), abs(full.upperPositionLimit[q]))
                radius += float(travel) if math.isfinite(travel) else math.inf
            elif kind not in _REVOLUTE:
                radius = math.inf  # planar, floating, spherical, ...: not bounded here
        # Every joint above `first` is the universe: its placement is its origin.
        centre = _vec(full.jointPlacements[first].translation)
        reaches[name] = Reach(name, full.names[first], centre, radius)
    return reaches


def _vec(v: object) -> tuple[float, float, float]:
    x, y, z = (float(c) for c in v)  # type: ignore[attr-defined]
    return (x, y, z)


def _norm(v: object) -> float:
    return math.hypot(*_vec(v))
