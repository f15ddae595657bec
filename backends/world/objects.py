"""World objects of the trace model (docs/language.md B5), every one treated as its bounding box.

Units: metres; a pose is a 4x4 homogeneous matrix in the robot's base frame that places the
object's centre and axes.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Literal

import attrs
import numpy as np

from rdsl.ir.poses import Matrix, cvector_to_matrix
from rdsl.ir.program import ObjectDecl

TIE_M = 1e-9
"""Centres whose distances from the TCP differ by less than this (m) are equally near."""


@attrs.frozen(eq=False)
class WorldObject:
    """One object of the world: `name` (its variable's name), `shape` ("box" or "cylinder"),
    `size` ((sx, sy, sz) full extents of a box, (radius, height) of a cylinder; metres),
    `fixed` (a part of the scene that never moves), `pose` (4x4, metres: centre and axes)."""

    name: str
    shape: Literal["box", "cylinder"]
    size: tuple[float, ...]
    fixed: bool
    pose: Matrix

    def moved_to(self, pose: Matrix) -> WorldObject:
        """The same object at another pose (4x4)."""
        return attrs.evolve(self, pose=np.array(pose, dtype=float))


def object_from_decl(decl: ObjectDecl) -> WorldObject:
    """The object a declaration places, at its declared pose (metres, degrees -> 4x4)."""
    return WorldObject(decl.name, decl.shape, tuple(float(v) for v in decl.size), decl.fixed,
                       cvector_to_matrix(decl.pose))


def half_extents(obj: WorldObject) -> Matrix:
    """Half the extents of the object's bounding box along its own axes (3,), metres: a
    cylinder of radius r and height h (its axis is z) has the box 2r x 2r x h."""
    if obj.shape == "cylinder":
        radius, height = obj.size
        return np.array([radius, radius, 0.5 * height])
    return 0.5 * np.array(obj.size, dtype=float)


def local_point(obj: WorldObject, point: Sequence[float] | Matrix) -> Matrix:
    """A base-frame point (m) in the object's frame (centre at the origin)."""
    pose = obj.pose
    local: Matrix = pose[:3, :3].T @ (np.asarray(point, dtype=float).reshape(3) - pose[:3, 3])
    return local


def contains_point(obj: WorldObject, point: Sequence[float] | Matrix,
                   tolerance: float = 0.0) -> bool:
    """Whether the point (m) lies in the object's bounding box grown by `tolerance` (m);
    points on the surface are inside."""
    return bool(np.all(np.abs(local_point(obj, point)) <= half_extents(obj) + tolerance))


def grasp_target(objects: Sequence[WorldObject],
                 tcp_point: Sequence[float] | Matrix) -> str | None:
    """The name of the movable object a closing gripper with its TCP at `tcp_point` (m)
    grasps, or None (B5: the TCP must lie inside the object's box).

    Tie rule (docs/decisions.md) where several boxes contain the point: the one whose centre
    is nearest the TCP; of centres equally near (within `TIE_M`), the first in `objects`
    (declaration order).
    """
    point = np.asarray(tcp_point, dtype=float).reshape(3)
    candidates = [(float(np.linalg.norm(obj.pose[:3, 3] - point)), obj.name)
                  for obj in objects if not obj.fixed and contains_point(obj, point)]
    if not candidates:
        return None
    nearest = min(distance for distance, _ in candidates)
    return next(name for distance, name in candidates if distance <= nearest + TIE_M)
