"""World objects as boxes (B5): declarations, containment and the grasp rule with its ties."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from rdsl.backends.world.objects import (
    WorldObject,
    contains_point,
    grasp_target,
    half_extents,
    object_from_decl,
)
from rdsl.ir.poses import cvector_to_matrix
from rdsl.ir.program import Loc, ObjectDecl


def test_a_declaration_becomes_an_object_in_si_units() -> None:
    decl = ObjectDecl("lego@3:1", "lego", "cylinder", False, (0.4, 0.2, 0.05, 0.0, 0.0, 90.0),
                      (0.01, 0.03), Loc(3, 1))
    obj = object_from_decl(decl)
    assert (obj.name, obj.shape, obj.size, obj.fixed) == ("lego", "cylinder", (0.01, 0.03), False)
    np.testing.assert_allclose(obj.pose, cvector_to_matrix(decl.pose))
    np.testing.assert_allclose(half_extents(obj), (0.01, 0.01, 0.015))  # 2r x 2r x h
    assert contains_point(obj, (0.4, 0.2, 0.064))
    assert not contains_point(obj, (0.4, 0.2, 0.066))
    assert contains_point(obj, (0.4, 0.2, 0.066), tolerance=0.002)
    # the cylinder's box, not the cylinder: its corner counts
    assert contains_point(obj, (0.409, 0.209, 0.05))


@settings(max_examples=100, deadline=None)
@given(st.tuples(*[st.floats(-1, 1)] * 3, *[st.floats(-180, 180)] * 3),
       st.tuples(*[st.floats(0.01, 0.5)] * 3), st.tuples(*[st.floats(-1.2, 1.2)] * 3))
def test_containment_is_the_box_in_its_own_frame(pose: tuple[float, ...],
                                                 size: tuple[float, ...],
                                                 local: tuple[float, ...]) -> None:
    obj = WorldObject("b", "box", size, True, cvector_to_matrix(pose))
    point = obj.pose[:3, :3] @ (np.array(local) * np.array(size) / 2) + obj.pose[:3, 3]
    inside = all(abs(v) <= 1.0 for v in local)
    margin = min(abs(abs(v) - 1.0) * s / 2 for v, s in zip(local, size, strict=True))
    if margin > 1e-9:
        assert contains_point(obj, point) == inside


def cube(name: str, centre: tuple[float, float, float], fixed: bool = False,
         side: float = 0.1) -> WorldObject:
    return WorldObject(name, "box", (side, side, side), fixed,
                       cvector_to_matrix((*centre, 0.0, 0.0, 0.0)))


def test_the_grasp_goes_to_the_box_holding_the_tcp() -> None:
    objects = [cube("table", (0.0, 0.0, 0.0), fixed=True, side=1.0), cube("a", (0.3, 0, 0)),
               cube("b", (0.0, 0.3, 0))]
    assert grasp_target(objects, (0.31, 0.0, 0.0)) == "a"
    assert grasp_target(objects, (0.0, 0.33, 0.02)) == "b"
    assert grasp_target(objects, (0.0, 0.0, 0.0)) is None  # only the fixed table: not movable
    assert grasp_target(objects, (0.6, 0.6, 0.6)) is None


def test_grasp_ties_go_to_the_nearest_centre_then_the_first_declared() -> None:
    near, far = cube("near", (0.30, 0.0, 0.0)), cube("far", (0.36, 0.0, 0.0))
    assert grasp_target([far, near], (0.32, 0.0, 0.0)) == "near"
    assert grasp_target([near, far], (0.34, 0.0, 0.0)) == "far"
    left, right = cube("left", (0.30, 0.0, 0.0)), cube("right", (0.36, 0.0, 0.0))
    assert grasp_target([left, right], (0.33, 0.0, 0.0)) == "left"  # equally near
    assert grasp_target([right, left], (0.33, 0.0, 0.0)) == "right"
    above = cube("above", (0.33, 0.0, 0.03))  # also 3 cm from the TCP, declared last
    assert grasp_target([right, left, above], (0.33, 0.0, 0.0)) == "right"
