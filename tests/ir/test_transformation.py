"""The Transformation algebra of docs/language.md A5: laws (hypothesis) and hand-computed cases."""

from __future__ import annotations

import math

import attrs
import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st

from rdsl.ir import transformation as tf
from rdsl.ir.poses import angular_distance, cvector_to_matrix
from rdsl.ir.transformation import Transformation, apply_cvector, apply_pose, compose
from rdsl.ir.vectors import CVectorValue

degrees = st.floats(-720.0, 720.0, allow_nan=False)
coordinates = st.floats(-2.0, 2.0, allow_nan=False)


@st.composite
def constructors(draw: st.DrawFn) -> Transformation:
    kind = draw(st.sampled_from(["T", "S", "RX", "RY", "RZ", "MX", "MY", "MZ"]))
    if kind == "T":
        return tf.translate([draw(coordinates) for _ in range(3)] + [0.0, 0.0, 0.0])
    if kind == "S":
        return tf.scale(draw(st.floats(0.1, 10.0)))
    if kind.startswith("R"):
        return {"RX": tf.rotate_x, "RY": tf.rotate_y, "RZ": tf.rotate_z}[kind](draw(degrees))
    return {"MX": tf.mirror_x, "MY": tf.mirror_y, "MZ": tf.mirror_z}[kind]()


@st.composite
def transformations(draw: st.DrawFn) -> Transformation:
    """Any element of the group the constructors generate (1 to 4 factors)."""
    result = draw(constructors())
    for _ in range(draw(st.integers(0, 3))):
        result = result << draw(constructors())
    return result


@st.composite
def cvectors(draw: st.DrawFn) -> CVectorValue:
    return CVectorValue(
        (draw(coordinates), draw(coordinates), draw(coordinates),
         draw(st.floats(-180, 180)), draw(st.floats(-89, 89)), draw(st.floats(-180, 180)))
    )


def assert_same_pose(a: np.ndarray, b: np.ndarray) -> None:
    np.testing.assert_allclose(a[:3, 3], b[:3, 3], atol=1e-9)
    assert angular_distance(a[:3, :3], b[:3, :3]) < 1e-7


# --- laws ----------------------------------------------------------------------------------


@given(transformations(), transformations(), transformations())
def test_composition_is_associative(
    a: Transformation, b: Transformation, c: Transformation
) -> None:
    assert (a << b) << c == a << (b << c)


@given(transformations())
def test_identity_is_neutral_and_inverse_undoes(a: Transformation) -> None:
    assert tf.identity() << a == a
    assert a << tf.identity() == a
    assert (a << a.inverse()).is_identity()
    assert (a.inverse() << a).is_identity()


@pytest.mark.parametrize("mirror", [tf.mirror_x, tf.mirror_y, tf.mirror_z])
def test_mirror_twice_is_identity(mirror: object) -> None:
    m = mirror()  # type: ignore[operator]
    assert not m.is_identity()
    assert (m << m).is_identity()
    assert m << m == tf.identity()


@given(degrees, degrees)
def test_rotations_about_one_axis_add(a: float, b: float) -> None:
    assert tf.rotate_z(a) << tf.rotate_z(b) == tf.rotate_z(a + b)
    assert tf.rotate_x(a) << tf.rotate_x(b) == tf.rotate_x(a + b)
    assert tf.rotate_y(a) << tf.rotate_y(b) == tf.rotate_y(a + b)


@given(transformations(), cvectors())
def test_every_transformed_orientation_is_a_proper_rotation(
    a: Transformation, v: CVectorValue
) -> None:
    r = apply_pose(a, cvector_to_matrix(v.values))[:3, :3]
    np.testing.assert_allclose(r @ r.T, np.eye(3), atol=1e-9)
    assert math.isclose(float(np.linalg.det(r)), 1.0, abs_tol=1e-9)


@given(transformations(), transformations(), cvectors())
def test_applying_a_composition_is_applying_inner_then_outer(
    a: Transformation, b: Transformation, v: CVectorValue
) -> None:
    pose = cvector_to_matrix(v.values)
    assert_same_pose(apply_pose(a << b, pose), apply_pose(a, apply_pose(b, pose)))
    assert_same_pose(apply_pose(compose(a, b), pose), apply_pose(a, apply_pose(b, pose)))
    # the same through CVectors (canonical angles in between)
    via_cvectors = apply_cvector(a, apply_cvector(b, v))
    assert_same_pose(cvector_to_matrix(apply_cvector(a << b, v).values),
                     cvector_to_matrix(via_cvectors.values))


@given(transformations(), transformations())
def test_equal_values_hash_equal(a: Transformation, b: Transformation) -> None:
    c = (a << b) << tf.identity()
    assert c == a << b
    assert hash(c) == hash(a << b)
    assert len({c, a << b}) == 1


def test_composition_is_not_commutative() -> None:
    t = tf.translate([1.0, 0, 0, 0, 0, 0])
    assert tf.rotate_z(90) << t != t << tf.rotate_z(90)


# --- hand-computed cases -------------------------------------------------------------------


def test_mirror_y_maps_yumi_left_arm_pose_to_right_arm() -> None:
    # p = (0.4, 0.2, 0.25) -> (0.4, -0.2, 0.25). R = Rz(90) Rx(180) = [[0,1,0],[1,0,0],[0,0,-1]];
    # M R M with M = diag(1,-1,1) flips the signs of entries (i, j) with exactly one index 1:
    # [[0,-1,0],[-1,0,0],[0,0,-1]] = Rz(-90) Rx(180), i.e. [0.4, -0.2, 0.25, 180, 0, -90].
    left = CVectorValue((0.4, 0.2, 0.25, 180.0, 0.0, 90.0))
    right = apply_cvector(tf.mirror_y(), left)
    np.testing.assert_allclose(right.values, (0.4, -0.2, 0.25, 180.0, 0.0, -90.0), atol=1e-9)
    np.testing.assert_allclose(
        cvector_to_matrix(right.values)[:3, :3], [[0, -1, 0], [-1, 0, 0], [0, 0, -1]], atol=1e-12
    )


def test_rotate_z_90_of_a_pose() -> None:
    # position (0.4, 0.2) turns to (-0.2, 0.4); yaw 90 + 90 = 180
    out = apply_cvector(tf.rotate_z(90), CVectorValue((0.4, 0.2, 0.25, 180.0, 0.0, 90.0)))
    np.testing.assert_allclose(out.values, (-0.2, 0.4, 0.25, 180.0, 0.0, 180.0), atol=1e-9)


def test_scale_then_translate_and_back() -> None:
    v = CVectorValue((0.1, 0.2, 0.3, 0.0, 0.0, 0.0))
    move = tf.translate(CVectorValue((0.0, 0.0, 0.1, 0.0, 0.0, 0.0)))
    # translate first, then scale: 2 * (p + 0.1 z)
    np.testing.assert_allclose(apply_cvector(tf.scale(2) << move, v).values[:3], (0.2, 0.4, 0.8))
    # scale first, then translate: 2 p + 0.1 z
    np.testing.assert_allclose(apply_cvector(move << tf.scale(2), v).values[:3], (0.2, 0.4, 0.7))


def test_rotate_x_and_y_directions() -> None:
    p = (0.0, 1.0, 0.0)
    np.testing.assert_allclose(tf.rotate_x(90).apply_position(p), (0, 0, 1), atol=1e-15)
    np.testing.assert_allclose(tf.rotate_y(90).apply_position((0, 0, 1)), (1, 0, 0), atol=1e-15)
    np.testing.assert_allclose(tf.rotate_z(90).apply_position((1, 0, 0)), (0, 1, 0), atol=1e-15)


def test_mirror_orientation_is_conjugated() -> None:
    # MirrorZ of a pose pointing the tool along +x keeps x; a pose rolled 30 deg rolls -30
    out = apply_cvector(tf.mirror_z(), CVectorValue((0.1, 0.2, 0.3, 30.0, 20.0, 10.0)))
    np.testing.assert_allclose(out.values, (0.1, 0.2, -0.3, -30.0, -20.0, 10.0), atol=1e-9)


def test_translate_ignores_angles_and_reports_them() -> None:
    with_angles = CVectorValue((0.1, 0.0, 0.0, 0.0, 0.0, 45.0))
    assert tf.translate_has_angles(with_angles)
    assert not tf.translate_has_angles(CVectorValue((0.1, 0.0, 0.0, 0.0, 0.0, 0.0)))
    assert tf.translate(with_angles) == tf.translate([0.1, 0.0, 0.0])


@pytest.mark.parametrize("bad", [0.0, -1.0, math.nan, math.inf])
def test_scale_must_be_positive(bad: float) -> None:
    with pytest.raises(ValueError, match="Scale needs a factor greater than 0"):
        tf.scale(bad)
    with pytest.raises(ValueError, match="greater than 0, found"):
        tf.construct("Scale", bad)


def test_construct_dispatches_on_the_keyword() -> None:
    assert tf.construct("RotateY", 30) == tf.rotate_y(30)
    assert tf.construct("MirrorX", None) == tf.mirror_x()
    assert tf.construct("Translate", CVectorValue((1, 2, 3, 0, 0, 0))) == tf.translate([1, 2, 3])
    with pytest.raises(ValueError, match="needs a CVector"):
        tf.construct("Translate", 1.0)


def test_invariants_are_checked() -> None:
    with pytest.raises(ValueError, match="orthogonal"):
        Transformation(1.0, [[2, 0, 0], [0, 1, 0], [0, 0, 1]], [0, 0, 0], np.eye(3))
    with pytest.raises(ValueError, match="det"):
        Transformation(1.0, np.diag([1.0, -1.0, 1.0]), [0, 0, 0], np.eye(3))


def test_values_are_immutable_plain_tuples_with_readable_repr() -> None:
    t = tf.scale(0.75) << tf.mirror_y()
    assert isinstance(t.orthogonal, tuple) and isinstance(t.orthogonal[0][0], float)
    with pytest.raises(attrs.exceptions.FrozenInstanceError):
        t.__setattr__("scale", 2.0)
    assert repr(t) == (
        "Transformation(scale=0.75, orthogonal=[[1, 0, 0], [0, -1, 0], [0, 0, 1]], "
        "translation=[0, 0, 0], right=[[1, 0, 0], [0, -1, 0], [0, 0, 1]])"
    )


def test_equality_is_within_a_tolerance() -> None:
    t = tf.rotate_z(30) << tf.translate([0.1, 0.2, 0.3])
    nudged = Transformation(t.scale * (1 + 1e-12), t.orthogonal,
                            [v + 1e-12 for v in t.translation], t.right)
    assert nudged == t and hash(nudged) == hash(t)
    moved = Transformation(t.scale, t.orthogonal, [v + 1e-6 for v in t.translation], t.right)
    assert moved != t
    assert tf.mirror_x() != tf.identity() and hash(tf.mirror_x()) != hash(tf.identity())
