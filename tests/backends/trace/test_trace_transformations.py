"""Target poses under (nested, dynamically inherited) transformations, computed by hand."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rdsl.backends.trace import run_trace
from rdsl.backends.trace_format import TraceMotion
from rdsl.ir import program as ir
from rdsl.ir import transformation as tf
from rdsl.ir.poses import angular_distance, rpy_to_matrix
from rdsl.ir.program import Function
from tests.backends.trace_builders import (
    FILE,
    KINDS,
    binary,
    call,
    const_t,
    cv,
    declare,
    function,
    jv,
    make_t,
    move,
    num,
    program,
    transform,
    unit_planner,
    var,
)

PI = math.pi
P = cv(0.4, 0.2, 0.25, 180, 0, 90)  # the YuMi left arm above the table


def assert_pose(m: TraceMotion, xyz: tuple[float, float, float],
                rpy: tuple[float, float, float]) -> None:
    assert m.target_pose is not None and m.target_joints is None
    np.testing.assert_allclose(m.target_pose[:3], xyz, atol=1e-12)
    got, want = rpy_to_matrix(*m.target_pose[3:]), rpy_to_matrix(*rpy)
    assert angular_distance(got, want) < 1e-9


def test_untransformed_target_is_the_written_pose_in_si() -> None:
    (m,) = run_trace(program(move("left_arm", P, 1)), unit_planner()).trace.motions
    assert_pose(m, (0.4, 0.2, 0.25), (PI, 0, PI / 2))
    assert m.target_pose is not None
    np.testing.assert_allclose(m.target_pose[3:], (PI, 0, PI / 2), atol=1e-12)


def reach(arm: str) -> Function:
    """`void Arm.reach(CVector at)` (above: +0.1 z, then at), monomorphised for `arm`."""
    at = var("at", "CVector", declared_line=10, line=11)
    above = binary("+", at, cv(0, 0, 0.1, 0, 0, 0), "CVector", line=11)
    return function(f"reach@{arm}(CVector)", arm, (("at", "CVector"),), "void",
                    move(arm, above, 11), move(arm, at, 12), line=10)


def test_function_called_under_mirror_y_gives_the_mirrored_right_arm_motion() -> None:
    # left_arm.reach(table); MirrorY: right_arm.reach(table)
    table = cv(0.4, 0.2, 0.1, 180, 0, 90)
    prog = program(
        call("reach@left_arm(CVector)", table, line=20),
        transform(make_t("MirrorY", line=21), call("reach@right_arm(CVector)", table, line=22),
                  line=21),
        functions=(reach("left_arm"), reach("right_arm")),
    )
    left_above, left_at, right_above, right_at = run_trace(prog, unit_planner()).trace.motions
    assert_pose(left_above, (0.4, 0.2, 0.2), (PI, 0, PI / 2))
    assert_pose(left_at, (0.4, 0.2, 0.1), (PI, 0, PI / 2))
    # MirrorY: y -> -y; roll and yaw change sign (M Rz(y) Ry(p) Rx(r) M = Rz(-y) Ry(p) Rx(-r))
    assert_pose(right_above, (0.4, -0.2, 0.2), (-PI, 0, -PI / 2))
    assert_pose(right_at, (0.4, -0.2, 0.1), (-PI, 0, -PI / 2))
    assert [(m.line, m.start, m.end) for m in (right_above, right_at)] == [(11, 0, 1), (12, 1, 2)]


def test_nested_blocks_apply_the_innermost_first() -> None:
    shift_x = const_t(tf.translate([0.1, 0, 0]))
    rot = make_t("RotateZ", num(90))
    outer_shift = transform(shift_x, transform(rot, move("left_arm", P, 3), line=2), line=1)
    outer_rot = transform(rot, transform(shift_x, move("right_arm", P, 6), line=5), line=4)
    a, b = run_trace(program(outer_shift, outer_rot), unit_planner()).trace.motions
    # RotateZ 90 then +0.1 x: (0.4, 0.2) -> (-0.2, 0.4) -> (-0.1, 0.4); yaw 90 + 90 = 180
    assert_pose(a, (-0.1, 0.4, 0.25), (PI, 0, PI))
    # +0.1 x then RotateZ 90: (0.5, 0.2) -> (-0.2, 0.5)
    assert_pose(b, (-0.2, 0.5, 0.25), (PI, 0, PI))


def test_transform_e_equals_nested_blocks() -> None:
    composed = binary("<<", make_t("MirrorY"), make_t("RotateZ", num(90)), "Transformation")
    single = transform(composed, move("left_arm", P, 2), line=1)
    nested = transform(make_t("MirrorY"), transform(make_t("RotateZ", num(90)),
                                                     move("left_arm", P, 5), line=4), line=3)
    a, b = run_trace(program(single, nested), unit_planner()).trace.motions
    assert a.target_pose == b.target_pose


def test_called_function_inherits_the_dynamic_transformation_and_nests_its_own() -> None:
    # void turn(): RotateZ 90: left_arm.moveTo(P). Called plainly, then under MirrorY.
    turn = function("turn()", None, (), "void",
                    transform(make_t("RotateZ", num(90), line=31), move("left_arm", P, 32),
                              line=31), line=30)
    prog = program(call("turn()", line=1),
                   transform(make_t("MirrorY"), call("turn()", line=3), line=2),
                   functions=(turn,))
    plain, mirrored = run_trace(prog, unit_planner()).trace.motions
    # RotateZ 90: (-0.2, 0.4, 0.25), R = Rz(180) Rx(180) = diag(-1, 1, -1)
    assert_pose(plain, (-0.2, 0.4, 0.25), (PI, 0, PI))
    # then MirrorY (outer): y -> -y, M diag(-1,1,-1) M = diag(-1,1,-1)
    assert_pose(mirrored, (-0.2, -0.4, 0.25), (PI, 0, PI))
    assert mirrored.line == 32


def test_scale_and_a_transformation_variable() -> None:
    # Transformation t = Translate [0 0 0.05 0 0 0] << Scale 0.5 ; transform t: moveTo(...)
    t_init = binary("<<", make_t("Translate", cv(0, 0, 0.05, 0, 0, 0)),
                    make_t("Scale", num(0.5)), "Transformation")
    prog = program(declare("t", "Transformation", t_init, 1),
                   transform(var("t", "Transformation", 1), move("left_arm",
                             cv(0.4, 0.2, 0.2, 0, 90, 0), 3), line=2))
    (m,) = run_trace(prog, unit_planner()).trace.motions
    assert_pose(m, (0.2, 0.1, 0.15), (0, PI / 2, 0))


def test_joint_targets_and_states_are_not_transformed() -> None:
    target = jv(10, -20, 30, 0, 40, 0, 50)
    prog = program(move("left_arm", target, 1),
                   transform(make_t("MirrorY"), move("left_arm", target, 3), line=2))
    a, b = run_trace(prog, unit_planner()).trace.motions
    assert a.target_joints == b.target_joints and a.target_pose is None


def test_translate_with_angles_warns_at_run_time() -> None:
    angled = binary("+", cv(0.1, 0, 0, 0, 0, 0), cv(0, 0, 0, 0, 0, 10), "CVector", line=1)
    prog = program(transform(make_t("Translate", angled, line=1), move("left_arm", P, 2),
                             line=1))
    result = run_trace(prog, unit_planner())
    assert_pose(result.trace.motions[0], (0.5, 0.2, 0.25), (PI, 0, PI / 2))
    (w,) = result.warnings
    assert (w.span.file, w.span.line, w.code) == (FILE, 1, "translate-angles")
    assert "ignored" in w.message


kinds = st.sampled_from(KINDS)


@st.composite
def literals(draw: st.DrawFn) -> ir.MakeTransformation:
    """A transformation literal with a random argument, as the front end lowers it."""
    kind = draw(kinds)
    if kind.startswith("Mirror"):
        return make_t(kind)
    if kind == "Translate":
        xyz = [draw(st.floats(-1, 1)) for _ in range(3)]
        return make_t(kind, cv(*xyz, 0, 0, 0))
    if kind == "Scale":
        return make_t(kind, num(draw(st.floats(0.2, 5))))
    return make_t(kind, num(draw(st.floats(-360, 360))))


@settings(max_examples=60, deadline=None)
@given(literals(), literals(), literals())
def test_transform_of_a_composition_equals_nested_blocks(
    a: ir.MakeTransformation, b: ir.MakeTransformation, c: ir.MakeTransformation
) -> None:
    composed = binary("<<", binary("<<", a, b, "Transformation"), c, "Transformation")
    single = transform(composed, move("left_arm", P, 2), line=1)
    nested = transform(a, transform(b, transform(c, move("left_arm", P, 6), line=5), line=4),
                       line=3)
    x, y = run_trace(program(single, nested), unit_planner()).trace.motions
    assert x.target_pose is not None and y.target_pose is not None
    np.testing.assert_allclose(x.target_pose[:3], y.target_pose[:3], atol=1e-9)
    rx, ry = rpy_to_matrix(*x.target_pose[3:]), rpy_to_matrix(*y.target_pose[3:])
    assert angular_distance(rx, ry) < 1e-7
    np.testing.assert_allclose(rx @ rx.T, np.eye(3), atol=1e-9)  # a proper rotation
    assert np.linalg.det(rx) == pytest.approx(1.0)
