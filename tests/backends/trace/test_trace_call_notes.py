"""A run-time error inside a function names the chain of calls, innermost first, as notes.

The diagnostic itself (span, code, message) is the one without notes; each call the error
left adds `in NAME (on COMPONENT), called at line L:C`; recursion is one note per repeated
call site and a long chain is cut to MAX_CALL_NOTES notes. Errors the planner raises (thrown
back into the interpreter by the runner) get the same notes as the interpreter's own.
"""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from rdsl.ast_spec.source import render_text
from rdsl.backends.errors import MAX_CALL_NOTES, RunError, call_note, compress_call_notes
from rdsl.backends.planning.planner import unit_planner_for
from rdsl.backends.trace import run_trace
from rdsl.ir import program as ir
from rdsl.ir.program import Loc
from rdsl.robots.model import RobotModel
from rdsl.running import compile_program
from tests.backends.trace_builders import binary as binary_expr
from tests.backends.trace_builders import (
    call,
    declare,
    function,
    jv,
    move,
    num,
    program,
    unit_planner,
    var,
)

SOURCE = """\
left_arm is Arm
right_arm is Arm

void Arm.reach(JVector at)
    Arm.moveTo(at)
    Arm.moveTo(at * 2)

void Arm.twice(JVector at)
    Arm.reach(at)
    Arm.reach(at * 2)

left_arm.reach(<0, -60, 30, 0, 40, 0, 30>)
right_arm.twice(<20, -10, 0, 0, 0, 0, 0>)
"""


def _run_source(text: str, model: RobotModel, tmp_path: Path) -> RunError:
    path = tmp_path / "notes.rdsl"
    path.write_text(text)
    result, lowered = compile_program(path, model)
    assert lowered is not None, result.diagnostics
    with pytest.raises(RunError) as caught:
        run_trace(lowered, unit_planner_for(model), start_joints=model.start_configuration())
    return caught.value


def test_a_planner_error_in_the_second_call_names_that_call(yumi: RobotModel,
                                                            tmp_path: Path) -> None:
    # joint 1 of the right arm: 45 * 2 * 2 = 180 deg is outside +-168.5 only in the 2nd reach
    text = SOURCE.replace("<20, -10, 0, 0, 0, 0, 0>", "<45, -10, 0, 0, 0, 0, 0>")
    err = _run_source(text, yumi, tmp_path)
    d = err.diagnostic
    assert (d.span.line, d.span.col, d.code) == (6, 5, "joint-limit")
    assert d.message.startswith("right_arm.moveTo(<180 -40 0 0 0 0 0>): joint 1 of right_arm")
    assert d.notes == ("in reach (on right_arm), called at line 10:5",
                       "in twice (on right_arm), called at line 13:1")
    assert err.trace is not None and len(err.trace.motions) == 5  # all motions before it
    text_lines = render_text(d, {d.span.file: text}).splitlines()
    assert text_lines[-2:] == ["    note: in reach (on right_arm), called at line 10:5",
                               "    note: in twice (on right_arm), called at line 13:1"]


def test_the_same_error_at_the_top_level_has_no_notes(yumi: RobotModel,
                                                      tmp_path: Path) -> None:
    text = "JVector at = <45, -10, 0, 0, 0, 0, 0>\nrepeat (3)\n    right_arm.moveTo(at)\n" \
           "    at = at * 2\n"
    err = _run_source(text, yumi, tmp_path)
    assert (err.diagnostic.span.line, err.diagnostic.span.col) == (3, 5)
    assert err.diagnostic.code == "joint-limit" and err.diagnostic.notes == ()


def test_an_interpreter_error_inside_a_called_value_names_the_call() -> None:
    # float h(int k) returns 1 / k; h(0) is called inside g at line 31, g from line 2
    h = function("h(int)", None, (("k", "int"),), "int",
                 ir.Return(binary_expr("/", num(1), var("k", "int", 40), "int", line=41),
                           Loc(41, 5)), line=40)
    g = function("g()", "left_arm", (), "void",
                 declare("y", "int", ir.CallValue("h(int)", (num(0),), "int", Loc(31, 13)), 31),
                 line=30)
    prog = program(declare("ok", "int", ir.CallValue("h(int)", (num(1),), "int", Loc(1, 10)), 1),
                   call("g()", line=2), functions=(h, g))
    with pytest.raises(RunError) as caught:
        run_trace(prog, unit_planner())
    d = caught.value.diagnostic
    assert (d.span.line, d.code, d.message) == (41, "division-by-zero", "division by zero: 1 / 0")
    assert d.notes == ("in h, called at line 31:13", "in g (on left_arm), called at line 2:1")


def test_errors_in_the_callers_part_of_a_call_name_only_the_outer_calls() -> None:
    # the argument 1 / 0 is evaluated by the caller; a missing return is reported at the call
    f = function("f(int)", None, (("k", "int"),), "void", line=20)
    value = function("v()", None, (), "int", line=25)
    outer = function("outer()", "right_arm", (), "void",
                     call("f(int)", binary_expr("/", num(1), num(0), "int", line=31), line=31),
                     line=30)
    prog = program(call("outer()", line=3), functions=(f, outer, value))
    with pytest.raises(RunError) as caught:
        run_trace(prog, unit_planner())
    assert caught.value.diagnostic.span.line == 31
    assert caught.value.diagnostic.notes == ("in outer (on right_arm), called at line 3:1",)
    with pytest.raises(RunError) as caught:
        run_trace(program(declare("x", "int", ir.CallValue("v()", (), "int", Loc(4, 9)), 4),
                          functions=(value,)), unit_planner())
    assert caught.value.diagnostic.code == "missing-return"
    assert caught.value.diagnostic.notes == ()


def test_recursion_is_one_note_per_call_site() -> None:
    f = function("f()", None, (), "void", move("left_gripper", jv(0.01), 11),
                 call("f()", line=12), line=10)
    with pytest.raises(RunError) as caught:
        run_trace(program(call("f()", line=1), functions=(f,)), unit_planner())
    d = caught.value.diagnostic
    assert (d.code, d.span.line) == ("call-depth", 12)
    assert d.notes == ("in f, called at line 12:1 (99 nested calls)", "in f, called at line 1:1")


def test_a_long_chain_keeps_the_innermost_and_the_outermost_calls() -> None:
    # f calls g calls f ...: 100 calls, alternating, so nothing repeats in a row
    f = function("f()", None, (), "void", call("g()", line=11), line=10)
    g = function("g()", None, (), "void", call("f()", line=21), line=20)
    with pytest.raises(RunError) as caught:
        run_trace(program(call("f()", line=1), functions=(f, g)), unit_planner())
    notes = caught.value.diagnostic.notes
    assert len(notes) == MAX_CALL_NOTES
    inner = ["in g, called at line 11:1", "in f, called at line 21:1"] * 4
    assert list(notes) == [*inner, "... 91 more calls ...", "in f, called at line 1:1"]


def test_call_note_wording() -> None:
    assert call_note("reach", "left_arm", Loc(15, 1)) == \
        "in reach (on left_arm), called at line 15:1"
    assert call_note("f", None, Loc(3, 9, 3, 12)) == "in f, called at line 3:9"


_Sites = st.lists(st.sampled_from([call_note(n, c, Loc(line, 1)) for n in "fg"
                                   for c in (None, "left_arm") for line in (1, 2)]),
                  max_size=150)


@given(_Sites)
def test_compressed_notes_are_short_and_keep_both_ends(notes: list[str]) -> None:
    compressed = compress_call_notes(notes)
    assert len(compressed) <= MAX_CALL_NOTES
    if notes:
        assert compressed[0].startswith(notes[0]) and compressed[-1].startswith(notes[-1])
    else:
        assert compressed == ()
    if len(notes) <= MAX_CALL_NOTES and all(a != b for a, b in zip(notes, notes[1:], strict=False)):
        assert compressed == tuple(notes)  # short chains without repetition stay as they are
