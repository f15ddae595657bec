"""Variables, frames, calls, returns and arithmetic of the interpreter (A3, A7, A8, A9)."""

from __future__ import annotations

import itertools
import math

import numpy as np

from rdsl.backends.trace import run_trace
from rdsl.backends.trace.interpreter import (
    IterationEvent,
    MotionEvent,
    SyncEvent,
    WarningEvent,
    program_events,
)
from rdsl.ir import program as ir
from rdsl.ir.program import Loc
from rdsl.ir.vectors import CVectorValue, JVectorValue
from tests.backends.trace_builders import (
    assign,
    binary,
    call,
    cv,
    declare,
    function,
    jv,
    move,
    num,
    program,
    repeat,
    sync,
    unit_planner,
    var,
)


def targets(prog: ir.Program) -> list[object]:
    """The (transformed) target of every motion, in program order, from the event stream."""
    return [e.target for e in program_events(prog) if isinstance(e, MotionEvent)]


def test_events_come_in_program_order() -> None:
    prog = program(move("left_arm", cv(0.4, 0.2, 0.2, 0, 0, 0), 1), sync("left_arm", line=2),
                   repeat(num(2), move("right_arm", jv(*[0] * 7), 4), line=3))
    kinds = [(type(e).__name__, e.loc.line) for e in program_events(prog)
             if not isinstance(e, WarningEvent)]
    assert kinds == [("MotionEvent", 1), ("SyncEvent", 2), ("IterationEvent", 3),
                     ("MotionEvent", 4), ("IterationEvent", 3), ("MotionEvent", 4)]


def test_repeat_forever_is_a_lazy_stream_the_consumer_can_close() -> None:
    events = program_events(program(repeat(None, move("left_arm", jv(*[0] * 7), 2), line=1)))
    first = list(itertools.islice(events, 6))
    events.close()
    assert [type(e) for e in first] == [IterationEvent, MotionEvent] * 3
    assert all(isinstance(e, IterationEvent) and e.forever for e in first[::2])


def test_variables_arithmetic_and_widening() -> None:
    # float f = 1 ; float g = 7 / 2 (int / int is a float: 3.5) ; f = f + 2 * 3 (7.0) ...
    prog = program(
        declare("f", "float", num(1), 1),
        declare("g", "float", binary("/", num(7), num(2), "float"), 2),
        assign("f", 1, binary("+", var("f", "float", 1), binary("*", num(2), num(3), "int"),
                              "float")),
        declare("v", "JVector", binary("*", var("g", "float", 2), jv(1, 2, 0, 0, 0, 0, -2),
                                       "JVector"), 4),
        move("left_arm", binary("-", var("v", "JVector", 4), jv(*[1] * 7), "JVector"), 5),
        move("left_arm", cv(0.1, 0, 0, 0, 0, 0), 6),
        declare("c", "CVector", binary("/", cv(0.8, 0.4, 0.5, 180, 0, 90), num(2), "CVector"), 7),
        move("left_arm", ir.Unary("-", var("c", "CVector", 7), "CVector", Loc(8, 1)), 8),
        move("left_arm", ir.MakeJVector((var("f", "float", 1), ir.Length(var("c", "CVector", 7),
                                                                          Loc(9, 1)),
                                         num(0), num(0), num(0), num(0), num(0)), Loc(9, 1)), 9),
    )
    t = targets(prog)
    assert t[0] == JVectorValue((2.5, 6.0, -1.0, -1.0, -1.0, -1.0, -8.0))
    assert isinstance(t[2], CVectorValue)  # -([0.8 0.4 0.5 180 0 90] / 2), element-wise
    np.testing.assert_allclose(t[2].values, (-0.4, -0.2, -0.25, -90.0, 0.0, -45.0), atol=1e-12)
    assert isinstance(t[3], JVectorValue) and t[3].values[0] == 7.0
    assert abs(t[3].values[1] - (0.4**2 + 0.2**2 + 0.25**2) ** 0.5) < 1e-15


def test_block_scope_resets_a_declaration_without_initialiser_each_iteration() -> None:
    # repeat (2): int k ; k = 5 ; ...: a second iteration reads k only after assigning it
    prog = program(repeat(num(2), declare("k", "int", None, 2), assign("k", 2, num(5)),
                          move("left_gripper", ir.MakeJVector((var("k", "int", 2),), Loc(4, 1)), 4),
                          line=1))
    assert targets(prog) == [JVectorValue((5.0,))] * 2


def test_functions_get_fresh_frames_read_and_write_globals_and_return_values() -> None:
    # int count = 0 ; float next(float step): count = count + 1 ; float d = step * count ;
    # left_arm.moveTo(<d ...>) ; return d
    nxt = function(
        "next(float)", None, (("step", "float"),), "float",
        assign("count", 1, binary("+", var("count", "int", 1), num(1), "int")),
        declare("d", "float", binary("*", var("step", "float", 10), var("count", "int", 1),
                                     "float"), 12),
        move("left_arm", ir.MakeJVector((var("d", "float", 12),) + (num(0),) * 6, Loc(13, 1)),
             13),
        ir.Return(var("d", "float", 12), Loc(14, 1)),
        line=10,
    )
    got = ir.CallValue("next(float)", (num(2),), "float", Loc(3, 1))
    prog = program(
        declare("count", "int", num(0), 1),
        call("next(float)", num(10), line=2),                 # count 1: moves to 10
        declare("r", "float", got, 3),                        # count 2: moves to 4, r = 4
        move("right_arm", ir.MakeJVector((var("r", "float", 3),) + (num(0),) * 6, Loc(4, 1)), 4),
        functions=(nxt,),
    )
    result = run_trace(prog, unit_planner()).trace
    firsts = [(m.component, round(math.degrees((m.target_joints or (math.nan,))[0]), 9))
              for m in result.motions]
    assert firsts == [("left_arm", 10.0), ("left_arm", 4.0), ("right_arm", 4.0)]
    assert [m.line for m in result.motions] == [13, 13, 4]


def test_return_inside_a_repeat_ends_the_function() -> None:
    f = function("first()", None, (), "int",
                 repeat(num(5), move("left_arm", jv(*[0] * 7), 11),
                        ir.Return(num(3), Loc(12, 1)), line=10), line=9)
    prog = program(declare("n", "int", ir.CallValue("first()", (), "int", Loc(1, 1)), 1),
                   repeat(var("n", "int", 1), move("right_arm", jv(*[0] * 7), 3), line=2),
                   functions=(f,))
    motions = run_trace(prog, unit_planner()).trace.motions
    assert [m.component for m in motions] == ["left_arm"] + ["right_arm"] * 3


def test_sync_events_carry_their_components() -> None:
    (e,) = list(program_events(program(sync("left_arm", "right_gripper", line=7))))
    assert isinstance(e, SyncEvent) and e.components == ("left_arm", "right_gripper")
