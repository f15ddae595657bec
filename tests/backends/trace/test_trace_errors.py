"""Run-time errors stop the run with `FILE:LINE:COL: error: ...` and the trace so far."""

from __future__ import annotations

import pytest

from rdsl.ast_spec.source import Severity, render_text
from rdsl.backends.errors import RunError
from rdsl.backends.trace import run_trace
from rdsl.ir import program as ir
from rdsl.ir.program import Loc
from tests.backends.trace_builders import (
    FILE,
    assign,
    binary,
    call,
    cv,
    declare,
    function,
    jv,
    make_t,
    move,
    num,
    program,
    repeat,
    state,
    transform,
    unit_planner,
    var,
)

P = cv(0.4, 0.2, 0.25, 180, 0, 90)


def run_error(prog: ir.Program) -> RunError:
    with pytest.raises(RunError) as info:
        run_trace(prog, unit_planner())
    err = info.value
    assert err.diagnostic.severity is Severity.ERROR and err.diagnostic.span.file == FILE
    assert err.trace is not None
    return err


def test_jvector_outside_joint_limits_names_motion_component_joint_and_value() -> None:
    prog = program(state("left_gripper", "open", 1), move("right_arm", P, 2),
                   move("left_arm", jv(0, 50, 0, 0, 0, 0, 0), 3, col=5))
    err = run_error(prog)
    d = err.diagnostic
    assert (d.span.line, d.span.col, d.code) == (3, 5, "joint-limit")
    assert str(err) == (
        "test.rdsl:3:5: error: left_arm.moveTo(<0 50 0 0 0 0 0>): joint 2 of left_arm "
        "(yumi_joint_2_l) is 50 deg, outside its limits [-143.5, 43.5] deg [joint-limit]")
    assert err.trace is not None
    assert [m.line for m in err.trace.motions] == [1, 2]  # what ran before the error
    assert err.trace.makespan == 1.0


def test_prismatic_limits_are_in_metres() -> None:
    err = run_error(program(move("left_gripper", jv(0.03), 4)))
    assert err.diagnostic.message == ("left_gripper.moveTo(<0.03>): joint 1 of left_gripper "
                                      "(gripper_l_joint) is 0.03 m, outside its limits "
                                      "[0, 0.025] m")


def test_jvector_of_the_wrong_length() -> None:
    err = run_error(program(move("left_gripper", jv(0, 0), 2)))
    assert err.diagnostic.code == "jvector-length"
    assert err.diagnostic.message == ("left_gripper.moveTo(<0 0>): left_gripper has 1 joint, "
                                      "but the JVector has 2 values (joints: gripper_l_joint)")


def test_negative_repeat_count() -> None:
    count = binary("-", num(1), num(3), "int", line=5)
    err = run_error(program(move("left_arm", P, 4), repeat(count, move("left_arm", P, 6),
                                                            line=5)))
    assert (err.diagnostic.span.line, err.diagnostic.code) == (5, "negative-repeat-count")
    assert err.diagnostic.message == "the repeat count is -2; it must be >= 0"
    assert err.trace is not None and len(err.trace.motions) == 1


def test_variable_read_before_it_has_a_value() -> None:
    prog = program(declare("x", "CVector", None, 1), move("left_arm", var("x", "CVector", 1,
                                                                          line=2), 2))
    err = run_error(prog)
    assert err.diagnostic.message == "variable 'x' is read before it has a value"
    assert (err.diagnostic.span.line, err.diagnostic.code) == (2, "read-before-assignment")


def test_global_read_by_a_function_called_before_its_declaration_runs() -> None:
    f = function("go()", None, (), "void", move("left_arm", var("home", "CVector", 3, line=11),
                                               11), line=10)
    prog = program(call("go()", line=1), declare("home", "CVector", P, 3), functions=(f,))
    err = run_error(prog)
    assert (err.diagnostic.span.line, err.diagnostic.message) == (
        11, "variable 'home' is read before it has a value")


def test_division_by_zero() -> None:
    prog = program(declare("n", "int", num(2), 1),
                   declare("q", "float", binary("/", num(1), binary(
                       "-", var("n", "int", 1), var("n", "int", 1), "int"), "float", line=2), 2))
    err = run_error(prog)
    assert (err.diagnostic.span.line, err.diagnostic.code) == (2, "division-by-zero")
    assert err.diagnostic.message == "division by zero: 1 / 0"


def test_scale_must_be_positive_at_run_time() -> None:
    prog = program(declare("s", "float", num(0.0), 1),
                   transform(make_t("Scale", var("s", "float", 1), line=2),
                             move("left_arm", P, 3), line=2))
    err = run_error(prog)
    assert (err.diagnostic.span.line, err.diagnostic.code) == (2, "scale-not-positive")
    assert "Scale needs a factor greater than 0, found 0" in err.diagnostic.message


def test_unbounded_recursion_is_a_diagnostic_not_a_python_error() -> None:
    f = function("f()", None, (), "void", move("left_gripper", jv(0.01), 11),
                 call("f()", line=12), line=10)
    err = run_error(program(call("f()", line=1), functions=(f,)))
    assert err.diagnostic.code == "call-depth" and err.diagnostic.span.line == 12
    assert err.trace is not None and len(err.trace.motions) == 100


def test_int_overflow() -> None:
    big = num(2**62)
    prog = program(declare("x", "int", binary("*", big, num(4), "int", line=1), 1))
    assert run_error(prog).diagnostic.code == "int-overflow"


def test_diagnostic_renders_with_the_source_line_and_a_caret() -> None:
    source = "left_gripper.open()\nleft_arm.moveTo(<0, 50, 0, 0, 0, 0, 0>)\n"
    prog = program(state("left_gripper", "open", 1),
                   ir.Motion("left_arm", "moveTo", jv(0, 50, 0, 0, 0, 0, 0), None,
                             tuple(f"yumi_joint_{i}_l" for i in range(1, 8)),
                             Loc(2, 1, 2, 40)))
    text = render_text(run_error(prog).diagnostic, {FILE: source})
    assert text.splitlines()[1:] == ["    left_arm.moveTo(<0, 50, 0, 0, 0, 0, 0>)",
                                     "    " + "^" + "~" * 38]


def test_a_forever_loop_without_motions_stops_instead_of_hanging() -> None:
    # a forever loop with no motion at all stops (idle) instead of hanging
    prog = program(declare("k", "int", num(0), 1),
                   repeat(None, assign("k", 1, binary("+", var("k", "int", 1), num(1), "int")),
                          line=2))
    trace = run_trace(prog, unit_planner()).trace
    assert [e.kind for e in trace.events] == ["idle-loop"]


def test_recursion_through_nested_blocks_is_a_diagnostic_too() -> None:
    body: ir.Stmt = call("f()", line=14)
    for _ in range(6):  # each level: repeat (1) + MirrorY block around the recursive call
        body = repeat(num(1), transform(make_t("MirrorY"), body, line=13), line=12)
    f = function("f()", None, (), "void", move("left_gripper", jv(0.01), 11), body, line=10)
    err = run_error(program(call("f()", line=1), functions=(f,)))
    assert err.diagnostic.code in ("nesting-too-deep", "call-depth")
    assert err.trace is not None and len(err.trace.motions) > 10


def test_a_very_deep_expression_runs() -> None:
    # expressions are evaluated with an explicit stack (more in test_trace_deep.py)
    deep: ir.Expr = num(0)
    for _ in range(3000):
        deep = binary("+", deep, num(1), "int", line=2)
    assert run_trace(program(declare("x", "int", deep, 2)), unit_planner()).trace.events == ()


def test_a_transformation_that_overflows_is_a_diagnostic() -> None:
    # repeat (400): Scale 10 blocks nested by recursion would overflow; here composed directly
    huge = make_t("Scale", num(1e200))
    prog = program(transform(huge, transform(huge, move("left_arm", P, 3), line=2), line=1))
    err = run_error(prog)
    assert (err.diagnostic.code, err.diagnostic.span.line) == ("bad-transformation", 2)
    assert "scale of a Transformation must be > 0, got inf" in err.diagnostic.message
    twice = binary("<<", huge, huge, "Transformation", line=5)
    assert run_error(program(declare("t", "Transformation", twice, 5))).diagnostic.code \
        == "bad-transformation"
