"""Deep expressions run: the trace interpreter evaluates expressions with an explicit stack.

Only calls (at most 100 deep) and blocks recurse in Python, so a 3,000-term sum from source,
a 5,000-deep negation or a deep expression in every level of a recursion is evaluated, and
the order of operands, events and errors is that of evaluating the tree recursively (a
recursive reference evaluator in this file is the oracle for random trees).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rdsl.backends.errors import RunError
from rdsl.backends.planning.planner import unit_planner_for
from rdsl.backends.trace import run_trace
from rdsl.backends.trace.interpreter import MotionEvent, program_events
from rdsl.ir import program as ir
from rdsl.ir.program import Loc
from rdsl.ir.values import EvaluationError, Value, binary, negate
from rdsl.ir.vectors import JVectorValue
from rdsl.robots.model import RobotModel
from rdsl.running import compile_program
from tests.backends.trace_builders import binary as binary_expr
from tests.backends.trace_builders import (
    cv,
    declare,
    function,
    jv,
    move,
    num,
    program,
    unit_planner,
    var,
)


def test_a_3000_term_sum_from_source_runs(yumi: RobotModel, tmp_path: Path) -> None:
    source = tmp_path / "deep.rdsl"
    source.write_text("void f(float a)\n    left_arm.moveTo(<(a" + " + a" * 3000
                      + "), -130, 135, 30, 0, 40, 0>)\nf(0.001)\n")
    _, lowered = compile_program(source, yumi)
    assert lowered is not None
    result = run_trace(lowered, unit_planner_for(yumi), start_joints=yumi.start_configuration())
    (motion,) = result.trace.motions
    assert motion.target_joints is not None
    assert motion.target_joints[0] == pytest.approx(math.radians(3001 * 0.001), abs=1e-12)
    assert motion.target_joints[1] == pytest.approx(math.radians(-130))
    assert (motion.line, motion.col) == (2, 5)


def test_a_5000_deep_negation_and_a_right_deep_difference() -> None:
    negated: ir.Expr = num(7)
    for _ in range(5001):  # odd: the value is -7
        negated = ir.Unary("-", negated, "int", Loc(2, 1))
    right_deep: ir.Expr = num(1)
    for k in range(2, 4002):  # k - (k-1 - (... - 1)): 2000 for 4001 terms
        right_deep = binary_expr("-", num(k), right_deep, "int", line=3)
    target = ir.MakeJVector((negated, right_deep), Loc(4, 1))
    (event,) = [e for e in program_events(program(move("left_gripper", target, 4)))
                if isinstance(e, MotionEvent)]
    assert event.target == JVectorValue((-7.0, 2001.0))


def test_calls_inside_a_deep_expression_issue_their_motions_in_operand_order() -> None:
    # g(k) moves the left gripper to k mm and returns k; the sum calls g(1) ... g(2000)
    g = function("g(int)", None, (("k", "int"),), "int",
                 move("left_gripper", ir.MakeJVector(
                     (binary_expr("/", var("k", "float", 20), num(100000.0), "float"),),
                     Loc(21, 5)), 21),
                 ir.Return(var("k", "int", 20), Loc(22, 5)), line=20)
    total: ir.Expr = num(0)
    for k in range(1, 2001):
        total = binary_expr("+", total, ir.CallValue("g(int)", (num(k),), "int", Loc(2, k)),
                            "int", line=2)
    prog = program(declare("total", "int", total, 2),
                   move("right_gripper", ir.MakeJVector(
                       (binary_expr("/", var("total", "int", 2), num(1e8), "float"),),
                       Loc(3, 1)), 3),
                   functions=(g,))
    events = [e for e in program_events(prog) if isinstance(e, MotionEvent)]
    assert [e.target for e in events[:-1]] == [JVectorValue((k / 100000,))
                                               for k in range(1, 2001)]
    assert events[-1].target == JVectorValue((2001000 / 1e8,))


def test_deep_expressions_in_every_level_of_a_recursion_still_end_in_call_depth() -> None:
    # f() returns 1 + 1 + ... + f(): 800 Python levels per call would overflow the stack
    body: ir.Expr = ir.CallValue("f()", (), "int", Loc(11, 20))
    for _ in range(800):
        body = binary_expr("+", num(1), body, "int", line=11)
    f = function("f()", None, (), "int", ir.Return(body, Loc(11, 5)), line=10)
    with pytest.raises(RunError) as caught:
        run_trace(program(declare("x", "int", ir.CallValue("f()", (), "int", Loc(1, 9)), 1),
                          functions=(f,)), unit_planner())
    d = caught.value.diagnostic
    assert (d.code, d.span.line, d.span.col) == ("call-depth", 11, 20)


def test_an_error_at_the_bottom_of_a_deep_expression_is_placed_there() -> None:
    deep: ir.Expr = binary_expr("/", num(1), num(0), "int", line=5)
    for _ in range(3000):
        deep = binary_expr("+", deep, num(1), "int", line=6)
    with pytest.raises(RunError) as caught:
        run_trace(program(declare("x", "int", deep, 6)), unit_planner())
    d = caught.value.diagnostic
    assert (d.code, d.span.line, d.message) == ("division-by-zero", 5, "division by zero: 1 / 0")


def test_a_bad_vector_element_stops_before_the_next_element_runs() -> None:
    # element 1 is a CVector (a lowering that let a type error through): its type-mismatch
    # comes before element 2's call issues its motion or element 3 divides by zero
    g = function("g()", None, (), "float", move("left_gripper", jv(0.01), 21),
                 ir.Return(num(0.0), Loc(22, 5)), line=20)
    target = ir.MakeJVector((cv(0, 0, 0, 0, 0, 0, line=7),
                             ir.CallValue("g()", (), "float", Loc(8, 1)),
                             binary_expr("/", num(1), num(0), "int", line=9)), Loc(6, 1))
    events = program_events(program(move("left_arm", target, 6), functions=(g,)))
    with pytest.raises(RunError) as caught:
        list(events)
    d = caught.value.diagnostic
    assert (d.code, d.span.line) == ("type-mismatch", 7)
    assert d.message == "a JVector element must be a number, got [0 0 0 0 0 0]"


# --- random trees against a recursive reference evaluator --------------------------------

_Leaf = st.integers(-5, 5)
_Ops = st.sampled_from(["+", "-", "*", "/"])


def _trees() -> st.SearchStrategy[ir.Expr]:
    """Random int expression trees; every node on its own line, so positions tell them apart."""
    counter = iter(range(10**9))

    def at() -> Loc:
        return Loc(next(counter) + 1, 1)

    def leaf(v: int) -> ir.Expr:
        return ir.Const(v, "int", at())

    def extend(children: st.SearchStrategy[ir.Expr]) -> st.SearchStrategy[ir.Expr]:
        unary = children.map(lambda c: ir.Unary("-", c, "int", at()))
        pair = st.tuples(_Ops, children, children).map(
            lambda t: ir.Binary(t[0], t[1], t[2], "int", at()))
        return unary | pair

    return st.recursive(_Leaf.map(leaf), extend, max_leaves=40)


def _reference(e: ir.Expr) -> Value:
    """The value of an int tree by plain recursion; EvaluationError carries the node's loc."""
    def located(f: Callable[[], Value]) -> Value:
        try:
            return f()
        except EvaluationError as err:
            raise _Located(e.loc, err.code, err.message) from None

    match e:
        case ir.Const(value=int() as value):
            return value
        case ir.Unary(operand=operand):
            v = _reference(operand)
            return located(lambda: negate(v))
        case ir.Binary(op=op, left=left, right=right):
            a = _reference(left)
            b = _reference(right)
            return located(lambda: binary(op, a, b))
    raise AssertionError(e)


class _Located(Exception):
    def __init__(self, loc: Loc, code: str, message: str) -> None:
        super().__init__(message)
        self.outcome = (loc.line, code, message)


@settings(max_examples=150, deadline=None)
@given(_trees())
def test_random_trees_evaluate_as_the_recursive_reference(tree: ir.Expr) -> None:
    try:
        expected: object = float(_reference(tree))
    except _Located as err:
        expected = err.outcome
    target = ir.MakeJVector((tree,), Loc(10**6, 1))
    prog = program(move("left_gripper", target, 10**6))
    try:
        (event,) = [e for e in program_events(prog) if isinstance(e, MotionEvent)]
        actual: object = event.target.values[0] if event.target is not None else None
    except RunError as err:
        d = err.diagnostic
        actual = (d.span.line, d.code, d.message)
    assert actual == expected
