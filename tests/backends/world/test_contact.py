"""First contact along a straight path (B5): exact where the orientation is constant, bisection
otherwise; contact points never inside an object; the first touch is the first."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from rdsl.backends.planning.paths import CartesianPath, straight_path
from rdsl.backends.world.contact import CONTACT_TOLERANCE_M, ContactHit, first_contact, touches
from rdsl.backends.world.objects import WorldObject, half_extents, local_point
from rdsl.ir.poses import Matrix, cvector_to_matrix

TOL = CONTACT_TOLERANCE_M

centre = st.floats(-0.3, 0.3)
angle = st.floats(-180.0, 180.0)
cvector = st.tuples(centre, centre, centre, angle, angle, angle)
extent = st.floats(0.02, 0.3)
unit = st.tuples(*[st.floats(-1.0, 1.0)] * 3).filter(
    lambda v: 0.1 < math.sqrt(sum(x * x for x in v)))


def depth(obj: WorldObject, point: Matrix) -> float:
    """How deep (m) a point lies inside the object's box (0 outside or on the surface)."""
    local, half = np.abs(local_point(obj, point)), half_extents(obj)
    return float(max(0.0, (half - local).min()))


def box(pose: tuple[float, ...], size: tuple[float, ...], name: str = "obstacle",
        fixed: bool = True) -> WorldObject:
    return WorldObject(name, "box", size, fixed, cvector_to_matrix(pose))


def approach(obstacle: WorldObject, aim: tuple[float, ...], direction: tuple[float, ...],
             extra: float, start_rpy: tuple[float, ...], end_rpy: tuple[float, ...],
             lever: Matrix | None = None, clearance: float = 0.0) -> CartesianPath:
    """A straight TCP path that ends with a point of the body (the TCP, or the point `lever`
    in the TCP frame) inside the obstacle and starts clear of it."""
    inside = obstacle.pose[:3, :3] @ (0.5 * np.array(aim) * half_extents(obstacle)) + \
        obstacle.pose[:3, 3]
    end = cvector_to_matrix((0, 0, 0, *end_rpy))
    start = cvector_to_matrix((0, 0, 0, *start_rpy))
    offset = np.zeros(3) if lever is None else lever[:3, 3]
    end[:3, 3] = inside - end[:3, :3] @ offset
    d = np.array(direction) / np.linalg.norm(direction)
    radius = float(np.linalg.norm(half_extents(obstacle)))
    start[:3, 3] = end[:3, 3] + d * (2 * radius + clearance + extra)
    return straight_path(start, end)


def check_first(hit: ContactHit, path: CartesianPath, obstacle: WorldObject,
                held: tuple[WorldObject, Matrix] | None = None) -> None:
    """No sample of the path before the hit (by more than the tolerance) touches."""
    before = hit.fraction - TOL / max(path.length, 1e-12)
    for s in np.linspace(0.0, max(before, 0.0), 150):
        assert not touches(obstacle, path.pose_at(float(s)), held), s
    assert touches(obstacle, path.pose_at(hit.fraction + TOL / path.length), held)


@settings(max_examples=100, deadline=None)
@given(cvector, st.tuples(extent, extent, extent), unit, unit, st.floats(0.0, 0.1),
       st.tuples(angle, angle, angle), st.tuples(angle, angle, angle))
def test_the_tcp_point_stops_on_the_surface_exactly(
        pose: tuple[float, ...], size: tuple[float, ...], aim: tuple[float, ...],
        direction: tuple[float, ...], extra: float, start_rpy: tuple[float, ...],
        end_rpy: tuple[float, ...]) -> None:
    obstacle = box(pose, size)
    path = approach(obstacle, aim, direction, extra, start_rpy, end_rpy)
    hit = first_contact(path, [obstacle])
    assert hit is not None and hit.by == "tcp" and hit.object == "obstacle"
    assert depth(obstacle, hit.point) <= TOL
    assert np.linalg.norm(hit.point - path.position_at(hit.fraction)) < TOL
    check_first(hit, path, obstacle)
    sampled = first_contact(path, [obstacle], method="sampled")
    assert sampled is not None
    assert abs(sampled.fraction - hit.fraction) * path.length <= TOL


@settings(max_examples=100, deadline=None)
@given(cvector, st.tuples(extent, extent, extent), unit, unit, st.floats(0.0, 0.1),
       st.tuples(angle, angle, angle), st.tuples(st.floats(-0.05, 0.05), st.floats(-0.05, 0.05),
                                                 st.floats(-0.1, 0.1), angle, angle, angle),
       st.tuples(*[st.floats(0.01, 0.1)] * 3))
def test_a_translating_held_box_exact_and_bisection_agree(
        pose: tuple[float, ...], size: tuple[float, ...], aim: tuple[float, ...],
        direction: tuple[float, ...], extra: float, rpy: tuple[float, ...],
        relative: tuple[float, ...], held_size: tuple[float, ...]) -> None:
    obstacle = box(pose, size)
    cargo = box((0, 0, 0, 0, 0, 0), held_size, "cargo", fixed=False)
    lever = cvector_to_matrix(relative)
    clearance = float(np.linalg.norm(lever[:3, 3]) + np.linalg.norm(half_extents(cargo)))
    path = approach(obstacle, aim, direction, extra, rpy, rpy, lever, clearance)
    held = ((cargo, lever),)
    exact = first_contact(path, [obstacle, cargo], held, method="exact")
    assert exact is not None and exact.object == "obstacle"  # never the held object itself
    sampled = first_contact(path, [obstacle], held, method="sampled")
    assert sampled is not None and sampled.by == exact.by
    assert abs(sampled.fraction - exact.fraction) * path.length <= TOL
    for hit in (exact, sampled):
        assert depth(obstacle, hit.point) <= TOL
    by = None if exact.by == "tcp" else (cargo, lever)
    check_first(exact, path, obstacle, by)


@settings(max_examples=60, deadline=None)
@given(cvector, st.tuples(extent, extent, extent), unit, unit, st.floats(0.0, 0.1),
       st.tuples(angle, angle, angle), st.tuples(angle, angle, angle),
       st.tuples(*[st.floats(0.01, 0.08)] * 3))
def test_a_turning_held_box_is_found_by_bisection(
        pose: tuple[float, ...], size: tuple[float, ...], aim: tuple[float, ...],
        direction: tuple[float, ...], extra: float, start_rpy: tuple[float, ...],
        end_rpy: tuple[float, ...], held_size: tuple[float, ...]) -> None:
    obstacle = box(pose, size)
    cargo = box((0, 0, 0, 0, 0, 0), held_size, "cargo", fixed=False)
    lever = cvector_to_matrix((0.0, 0.0, 0.05, 0.0, 0.0, 0.0))
    clearance = float(np.linalg.norm(lever[:3, 3]) + np.linalg.norm(half_extents(cargo)))
    path = approach(obstacle, aim, direction, extra, start_rpy, end_rpy, lever, clearance)
    assume(path.rotation > 1e-6)
    hit = first_contact(path, [obstacle], ((cargo, lever),))
    assert hit is not None
    assert depth(obstacle, hit.point) <= TOL
    by = None if hit.by == "tcp" else (cargo, lever)
    before = hit.fraction - TOL / (path.length + path.rotation * 0.2)
    after = hit.fraction + TOL / (path.length + path.rotation * 0.2)
    assert not touches(obstacle, path.pose_at(before), by)
    assert touches(obstacle, path.pose_at(after), by)
    with pytest.raises(ValueError):
        first_contact(path, [obstacle], ((cargo, lever),), method="exact")


def test_a_touch_at_the_start_does_not_count() -> None:
    table = box((0.0, 0.0, -0.05, 0, 0, 0), (1.0, 1.0, 0.1))
    wall = box((0.3, 0.0, 0.2, 0, 0, 0), (0.1, 1.0, 0.4), "wall")
    on_table = cvector_to_matrix((0.0, 0.0, 0.0, 0, 0, 0))
    up = straight_path(on_table, cvector_to_matrix((0.0, 0.0, 0.2, 0, 0, 0)))
    assert first_contact(up, [table]) is None
    into = straight_path(on_table, cvector_to_matrix((0.0, 0.0, -0.05, 0, 0, 0)))
    assert first_contact(into, [table]) is None
    along = straight_path(on_table, cvector_to_matrix((0.5, 0.0, 0.0, 0, 0, 0)))
    hit = first_contact(along, [table, wall])
    assert hit is not None and hit.object == "wall"
    assert hit.fraction == pytest.approx(0.25 / 0.5, abs=TOL)
    # a held box resting on the table at the start: lifted and carried to the wall
    cargo = box((0, 0, 0, 0, 0, 0), (0.04, 0.04, 0.04), "cargo", fixed=False)
    below = cvector_to_matrix((0.0, 0.0, -0.02, 0, 0, 0))
    carry = straight_path(cvector_to_matrix((0.0, 0.0, 0.04, 0, 0, 0)),
                          cvector_to_matrix((0.5, 0.0, 0.04, 0, 0, 0)))
    hit = first_contact(carry, [table, wall], ((cargo, below),))
    assert hit is not None and (hit.object, hit.by) == ("wall", "cargo")
    assert hit.fraction == pytest.approx(0.23 / 0.5, abs=TOL)
    assert hit.point[0] == pytest.approx(0.25, abs=TOL)


def test_nothing_in_the_way() -> None:
    path = straight_path(np.eye(4), cvector_to_matrix((0.2, 0.0, 0.0, 0, 0, 0)))
    assert first_contact(path, [box((0.5, 0.0, 0.0, 0, 0, 0), (0.1, 0.1, 0.1))]) is None
    assert first_contact(path, []) is None
