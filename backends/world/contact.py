"""Where a TCP path first touches an object (docs/language.md B5, the trace model's contact).

A `contactMove` stops at the first point of its straight path at which the TCP point, or the
box of an object the chain holds, touches another object's box. Units: metres; poses 4x4.

Exact where it can be: the TCP point moves on a straight line, so where it enters a box is
the slab method (the point in the obstacle's frame, one interval of the path fraction per
axis); a held box whose orientation is constant along the path translates, so where it first
touches an obstacle is the separating-axis theorem over time (on each of the 15 axes of two
boxes the projected centre distance is linear in the path fraction, so the boxes overlap on
an interval of it; the touch is where the last axis starts to overlap). Otherwise (an arc, a
held box that turns) the path is tested at samples at most 1 mm and 0.5 degree apart and the
first touching sample is found by bisection until the bracket is shorter than 1e-6 m of any
body's travel; a touch shorter than a sample step may be missed there.

A touch that exists at the start of the path (s = 0, or within `AT_START_M` of travel of it:
a held box resting exactly on a surface touches at 0 or at 1e-17 by rounding, and must be
the same case in every implementation) does not count (B5): that body and that obstacle are
ignored for the rest of the motion. For the exact cases this is the same as
"until they separate": the fractions at which a translating convex body touches a convex
obstacle form one interval, so once they part they do not touch again (docs/decisions.md).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Literal

import attrs
import numpy as np

from rdsl.backends.planning.paths import CartesianPath, sample_fractions
from rdsl.backends.world.objects import WorldObject, half_extents
from rdsl.ir.poses import Matrix

CONTACT_TOLERANCE_M = 1e-5
"""Contact is found to within 0.01 mm along the path (B5)."""
BISECTION_PRECISION_M = 1e-6
#: a touch this near the start of a straight path (m of travel) is a touch at its start
AT_START_M = 1e-9
"""The sampled test bisects until no body moves more than this within the bracket."""
SAMPLED_STEP_M = 1e-3
SAMPLED_ANGLE_RAD = math.radians(0.5)
_PARALLEL = 1e-9  # a cross-product axis shorter than this: the edges are parallel, skip it


@attrs.frozen(eq=False)
class ContactHit:
    """The first touch along a path: its path `fraction`, the contact `point` (3,), metres,
    on the obstacle's surface), the `object` touched, and what touched it: `by` is "tcp" or
    the name of the held object."""

    fraction: float
    point: Matrix
    object: str
    by: str


@attrs.frozen(eq=False)
class _Body:
    """What moves with the TCP: the TCP point (`relative` None) or a held object's box at
    `relative` (4x4, in the TCP frame) with half extents `half`."""

    name: str
    relative: Matrix | None
    half: Matrix


def _box_at(body: _Body, tcp: Matrix) -> tuple[Matrix, Matrix]:
    """(rotation 3x3, centre (3,)) of a body at the TCP pose `tcp`."""
    if body.relative is None:
        return np.eye(3), tcp[:3, 3]
    pose = tcp @ body.relative
    return pose[:3, :3], pose[:3, 3]


def _axes(a: Matrix, b: Matrix, point: bool) -> Matrix:
    """The separating axes of two boxes (columns of the rotations a, b), one per row: the
    faces of b only for a point, else the 15 of the separating-axis theorem (the cross axes
    of parallel edges skipped)."""
    if point:
        faces: Matrix = b.T
        return faces
    cross = np.cross(a.T[:, None, :], b.T[None, :, :]).reshape(9, 3)
    norms = np.linalg.norm(cross, axis=1)
    keep = norms > _PARALLEL
    axes: Matrix = np.vstack((b.T, a.T, cross[keep] / norms[keep, None]))
    return axes


def _reaches(body: _Body, a: Matrix, b: Matrix, hb: Matrix, axes: Matrix) -> Matrix:
    """Per axis: the sum of the two boxes' half widths along it (m)."""
    reach: Matrix = np.abs(axes @ b) @ hb
    if body.relative is not None:
        reach = reach + np.abs(axes @ a) @ body.half
    return reach


def _overlaps(body: _Body, tcp: Matrix, obstacle: WorldObject) -> bool:
    """Whether the body at TCP pose `tcp` touches the obstacle's box (surfaces touching too)."""
    a, ca = _box_at(body, tcp)
    b, cb = obstacle.pose[:3, :3], obstacle.pose[:3, 3]
    hb = half_extents(obstacle)
    if float(np.linalg.norm(ca - cb)) > float(np.linalg.norm(hb) + np.linalg.norm(body.half)):
        return False  # the bounding spheres are apart: a quick answer for most samples
    axes = _axes(a, b, body.relative is None)
    return bool(np.all(np.abs(axes @ (ca - cb)) <= _reaches(body, a, b, hb, axes)))


def _exact(body: _Body, path: CartesianPath, obstacle: WorldObject) -> tuple[float, float] | None:
    """The interval of path fractions (within [0, 1]) where the body touches the obstacle,
    for a straight path with constant orientation (or the TCP point on any straight path)."""
    a, c0 = _box_at(body, path.pose_at(0.0))
    _, c1 = _box_at(body, path.pose_at(1.0))
    b, cb = obstacle.pose[:3, :3], obstacle.pose[:3, 3]
    axes = _axes(a, b, body.relative is None)
    reach = _reaches(body, a, b, half_extents(obstacle), axes)
    f0, fd = axes @ (c0 - cb), axes @ (c1 - c0)  # projected distance: f0 + s fd
    lo, hi = 0.0, 1.0
    for r, f, d in zip(reach, f0, fd, strict=True):
        if abs(d) < 1e-15:
            if abs(f) > r:
                return None
            continue
        t1, t2 = sorted(((-r - f) / d, (r - f) / d))
        lo, hi = max(lo, float(t1)), min(hi, float(t2))
        if lo > hi:
            return None
    return lo, hi


def _project(point: Matrix, rotation: Matrix, centre: Matrix, half: Matrix) -> Matrix:
    """The point of a box nearest `point` (m)."""
    local = np.clip(rotation.T @ (point - centre), -half, half)
    projected: Matrix = centre + rotation @ local
    return projected


def _contact_point(body: _Body, tcp: Matrix, obstacle: WorldObject) -> Matrix:
    """A point where the body at `tcp` touches the obstacle: on the obstacle's box, and (as
    nearly as alternating projections between the two boxes find) on the body."""
    b, cb, hb = obstacle.pose[:3, :3], obstacle.pose[:3, 3], half_extents(obstacle)
    a, ca = _box_at(body, tcp)
    if body.relative is None:
        return _project(ca, b, cb, hb)
    x = ca.copy()
    for _ in range(64):
        x = _project(_project(x, b, cb, hb), a, ca, body.half)
    return _project(x, b, cb, hb)


def _reach(body: _Body) -> float:
    """How far a point of the body lies from the TCP at most (m): its turning radius."""
    if body.relative is None:
        return 0.0
    return float(np.linalg.norm(body.relative[:3, 3]) + np.linalg.norm(body.half))


def _sampled(body: _Body, path: CartesianPath, obstacle: WorldObject,
             fractions: Sequence[float]) -> float | None:
    """The first fraction where the body touches the obstacle, by samples and bisection; None
    when it touches at the start (ignored) or at no sample."""
    if _overlaps(body, path.pose_at(fractions[0]), obstacle):
        return None
    travel = path.length + path.rotation * _reach(body)  # metres per unit fraction, at most
    for before, after in zip(fractions, fractions[1:], strict=False):
        if not _overlaps(body, path.pose_at(after), obstacle):
            continue
        lo, hi = before, after
        while (hi - lo) * travel > BISECTION_PRECISION_M and hi - lo > 1e-15:
            mid = 0.5 * (lo + hi)
            if _overlaps(body, path.pose_at(mid), obstacle):
                hi = mid
            else:
                lo = mid
        return hi
    return None


def touches(obstacle: WorldObject, tcp: Matrix,
            held: tuple[WorldObject, Matrix] | None = None) -> bool:
    """Whether, with the TCP at pose `tcp` (4x4), the TCP point (`held` None) or the held
    object's box (`held`: the object and its pose relative to the TCP) touches the
    obstacle's box (touching surfaces included)."""
    body = _Body("tcp", None, np.zeros(3)) if held is None else _Body(
        held[0].name, np.asarray(held[1], dtype=float), half_extents(held[0]))
    return _overlaps(body, np.asarray(tcp, dtype=float), obstacle)


def first_contact(
    path: CartesianPath,
    obstacles: Sequence[WorldObject],
    held: Sequence[tuple[WorldObject, Matrix]] = (),
    fractions: Sequence[float] | None = None,
    method: Literal["auto", "exact", "sampled"] = "auto",
) -> ContactHit | None:
    """The first touch along the TCP `path` of the TCP point or a held object's box with an
    obstacle's box, or None (see the module docstring).

    `held` pairs each held object with its pose relative to the TCP (4x4); held objects are
    never obstacles. `fractions` are the samples of the sampled test (default: 1 mm and 0.5
    degree apart). `method` "auto" is exact where the module docstring says it can be;
    "sampled" forces the sampled test; "exact" raises ValueError where it cannot be exact.
    Ties go to the first obstacle in `obstacles`, the TCP point before held objects.
    """
    held_names = {obj.name for obj, _ in held}
    bodies = [_Body("tcp", None, np.zeros(3))] + [
        _Body(obj.name, np.asarray(rel, dtype=float), half_extents(obj)) for obj, rel in held]
    straight = path.kind == "straight"
    samples = tuple(fractions) if fractions is not None else sample_fractions(
        path, SAMPLED_STEP_M, SAMPLED_ANGLE_RAD)
    best: tuple[float, Matrix, str, str] | None = None
    for obstacle in obstacles:
        if obstacle.name in held_names:
            continue
        for body in bodies:
            exact = straight and (body.relative is None or path.constant_orientation)
            if method == "exact" and not exact:
                raise ValueError("the exact contact test needs a straight path whose "
                                 "orientation is constant (or the TCP point alone)")
            s: float | None
            if exact and method != "sampled":
                interval = _exact(body, path, obstacle)
                s = None if interval is None or interval[0] * path.length <= AT_START_M \
                    else interval[0]
            else:
                s = _sampled(body, path, obstacle, samples)
            if s is not None and (best is None or s < best[0]):
                point = _contact_point(body, path.pose_at(s), obstacle)
                best = (s, point, obstacle.name, body.name)
    return None if best is None else ContactHit(*best)
