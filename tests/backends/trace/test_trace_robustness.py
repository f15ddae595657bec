"""Any lowered program, even an ill-typed one, ends in a trace or a RunError (A10: never a
Python traceback). Hypothesis builds random statements over random values and expressions."""

from __future__ import annotations

import math
from typing import Literal, cast

from hypothesis import given, settings
from hypothesis import strategies as st

from rdsl.backends.errors import RunError
from rdsl.backends.trace import run_trace
from rdsl.backends.trace_format import dumps as trace_dumps
from rdsl.backends.trace_format import loads
from rdsl.ir import program as ir
from rdsl.ir import transformation as tf
from rdsl.ir.program import Loc, TypeName
from tests.backends.trace_builders import (
    COMPONENT_JOINTS,
    COMPONENTS,
    KINDS,
    BinaryOp,
    cv,
    jv,
    make_t,
    num,
    program,
    unit_planner,
)

VARS = ("a@1", "b@2", "c@3")
TYPES = ("int", "float", "CVector", "JVector", "Transformation")
numbers = st.one_of(st.integers(-5, 5), st.integers(-2**63, 2**63 - 1),
                    st.floats(-1e3, 1e3), st.sampled_from([0.0, math.inf, -1e308, 1e308]))

constants = st.one_of(
    numbers.map(lambda v: num(v)),
    st.tuples(*[st.floats(-2, 2)] * 6).map(lambda v: cv(*v)),
    st.lists(st.floats(-200, 200), min_size=1, max_size=14).map(lambda v: jv(*v)),
    st.sampled_from([tf.mirror_y(), tf.rotate_z(30), tf.scale(2)]).map(
        lambda t: ir.Const(t, "Transformation", Loc(1, 1))),
)


def _compound(children: st.SearchStrategy[ir.Expr]) -> st.SearchStrategy[ir.Expr]:
    loc = Loc(2, 3)
    return st.one_of(
        st.tuples(st.sampled_from(["+", "-", "*", "/", "<<"]), children, children).map(
            lambda t: ir.Binary(cast(BinaryOp, t[0]), t[1], t[2], "float", loc)),
        children.map(lambda e: ir.Unary("-", e, "float", loc)),
        st.lists(children, min_size=5, max_size=7).map(lambda es: ir.MakeCVector(tuple(es), loc)),
        st.lists(children, min_size=1, max_size=3).map(lambda es: ir.MakeJVector(tuple(es), loc)),
        st.tuples(st.sampled_from(KINDS), st.none() | children).map(
            lambda t: make_t(t[0], t[1], line=2)),
        children.map(lambda e: ir.Length(e, loc)),
    )


expressions = st.recursive(
    constants | st.sampled_from(VARS).map(lambda v: ir.VarRef(v, v[0], "int", Loc(3, 1))),
    _compound, max_leaves=6)


def _not_int(e: ir.Const) -> bool:
    """Counts are small ints or a wrong type: a huge count would just run for a long time."""
    return not isinstance(e.value, int)


def _statements(children: st.SearchStrategy[ir.Stmt]) -> st.SearchStrategy[ir.Stmt]:
    body = st.lists(children, max_size=3).map(tuple)
    return st.one_of(
        st.tuples(st.integers(-1, 3).map(lambda n: num(n)) | constants.filter(_not_int), body).map(
            lambda t: ir.Repeat(t[0], t[1], Loc(4, 1))),
        st.tuples(expressions, body).map(lambda t: ir.Transform(t[0], t[1], Loc(5, 1))),
    )


def _motion(component: str, target: ir.Expr | None) -> ir.Motion:
    kind: Literal["moveTo", "state"] = "moveTo" if target is not None else "state"
    return ir.Motion(component, kind, target, None if target else "open",
                     COMPONENT_JOINTS[component], Loc(6, 1))


simple = st.one_of(
    st.tuples(st.sampled_from(VARS), st.sampled_from(TYPES), st.none() | expressions).map(
        lambda t: ir.Declare(t[0], t[0][0], cast(TypeName, t[1]), t[2], Loc(7, 1))),
    st.tuples(st.sampled_from(VARS), expressions).map(
        lambda t: ir.Assign(t[0], t[0][0], t[1], Loc(8, 1))),
    st.tuples(st.sampled_from(COMPONENTS), st.none() | expressions).map(lambda t: _motion(*t)),
    st.lists(st.sampled_from(COMPONENTS), min_size=1, max_size=3).map(
        lambda cs: ir.Sync(tuple(cs), Loc(9, 1))),
)
statements = st.recursive(simple, _statements, max_leaves=8)


@settings(max_examples=300, deadline=None)
@given(st.lists(statements, max_size=6))
def test_random_programs_end_in_a_trace_or_a_run_error(body: list[ir.Stmt]) -> None:
    try:
        trace = run_trace(program(*body), unit_planner()).trace
    except RunError as err:
        assert err.diagnostic.span.line >= 1 and err.diagnostic.message
        assert err.trace is not None
        trace = err.trace
    assert loads(trace_dumps(trace)) == trace  # whatever ran is a valid trace
