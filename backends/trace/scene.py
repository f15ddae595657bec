"""The trace model's world during a run (docs/language.md B5): object poses and who holds what.

One `Scene` per run, mutated only by the runner, in the order the runner places motions.
- Every object is treated as its bounding box (B5, `rdsl.backends.world`); a grasp takes the
  object `world.grasp_target` picks (its tie rule: the nearest centre, then declaration
  order) among those the gripper does not hold yet.
- A grasp attaches an object to the gripper that closed on it; a second gripper closing on
  a held object also holds it (a hand-over), but the object stays attached to the first.
  When a holder lets go, the object is attached to the remaining holder, if any, with its
  pose relative to that holder's TCP taken at that moment; else it is free and stays where
  it is (no gravity in the trace model).
- An attached object keeps its pose relative to its holder's TCP: `carry` sets it from the
  holder's TCP at the end of every motion that moves the holder's chain.
"""

from __future__ import annotations

from collections.abc import Iterable

import attrs
import numpy as np

from rdsl.backends.trace_format import TraceObject
from rdsl.backends.world.objects import WorldObject, grasp_target, object_from_decl
from rdsl.ir.poses import Matrix, cvector_to_matrix, matrix_to_si
from rdsl.ir.program import ObjectDecl


@attrs.define
class SceneObject:
    decl: ObjectDecl
    pose: Matrix
    initial: Matrix
    holders: list[str] = attrs.field(factory=list)  # grippers, the attached one first
    offset: Matrix | None = None  # the pose relative to the attached holder's TCP


@attrs.define
class Scene:
    objects: dict[str, SceneObject]

    @classmethod
    def of(cls, decls: Iterable[ObjectDecl]) -> Scene:
        objects = {}
        for d in decls:
            pose = cvector_to_matrix(d.pose)
            objects[d.name] = SceneObject(d, pose, pose.copy())
        return cls(objects)

    def pose(self, name: str) -> Matrix | None:
        found = self.objects.get(name)
        return None if found is None else found.pose

    def world_object(self, name: str) -> WorldObject:
        """The object as the world module sees it, at its current pose."""
        o = self.objects[name]
        return object_from_decl(o.decl).moved_to(o.pose)

    def grasp_target(self, point: Matrix, gripper: str) -> str | None:
        """The movable object a closing `gripper` with its TCP at `point` grasps (B5), among
        those it does not hold yet; None if there is none."""
        candidates = [self.world_object(n) for n, o in self.objects.items()
                      if gripper not in o.holders]
        return grasp_target(candidates, point)

    def obstacles_and_held(self, gripper: str | None, tcp: Matrix | None
                           ) -> tuple[tuple[WorldObject, ...],
                                      tuple[tuple[WorldObject, Matrix], ...]]:
        """For a contactMove of the chain carrying `gripper` with its TCP at `tcp`: every
        object it does not hold (obstacles), and those it holds with their poses relative
        to the TCP (B5)."""
        held_names = [] if gripper is None or tcp is None else self.held_by(gripper)
        obstacles = tuple(self.world_object(n) for n in self.objects if n not in held_names)
        assert tcp is not None or not held_names
        held = tuple((self.world_object(n), np.linalg.inv(tcp) @ self.objects[n].pose)
                     for n in held_names) if tcp is not None else ()
        return obstacles, held

    def held_by(self, gripper: str) -> list[str]:
        return [n for n, o in self.objects.items() if gripper in o.holders]

    def attached_to(self, gripper: str) -> list[str]:
        return [n for n, o in self.objects.items() if o.holders and o.holders[0] == gripper]

    def grasp(self, gripper: str, name: str, tcp: Matrix) -> None:
        o = self.objects[name]
        o.holders.append(gripper)
        if len(o.holders) == 1:
            o.offset = np.linalg.inv(tcp) @ o.pose

    def release(self, gripper: str, tcp_of: dict[str, Matrix]) -> list[tuple[str, str | None]]:
        """`gripper` lets go of everything it holds: (object, the holder it is attached to
        now, or None when free). `tcp_of` gives the TCP of each remaining holder."""
        released = []
        for name in self.held_by(gripper):
            o = self.objects[name]
            o.holders.remove(gripper)
            new = o.holders[0] if o.holders else None
            o.offset = None if new is None else np.linalg.inv(tcp_of[new]) @ o.pose
            released.append((name, new))
        return released

    def carry(self, gripper: str, tcp: Matrix) -> list[str]:
        """Move every object attached to `gripper` with its TCP; the names moved."""
        moved = []
        for name in self.attached_to(gripper):
            o = self.objects[name]
            assert o.offset is not None
            o.pose = tcp @ o.offset
            moved.append(name)
        return moved

    def trace_objects(self) -> tuple[TraceObject, ...]:
        return tuple(
            TraceObject(n, o.decl.shape, tuple(o.decl.size), o.decl.fixed,
                        matrix_to_si(o.initial), matrix_to_si(o.pose))
            for n, o in self.objects.items())
