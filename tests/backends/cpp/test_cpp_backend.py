"""The registry's "cpp" back end runs a program as generated C++ and gives the trace of the
Python trace back end under `unit`, for another start state too; errors are RunErrors."""

from __future__ import annotations

from pathlib import Path

import pytest

from rdsl.backends.errors import RunError
from rdsl.backends.planning.planner import unit_planner_for
from rdsl.backends.registry import RunOptions, get_backend
from rdsl.backends.trace import run_trace
from rdsl.robots.model import RobotModel
from rdsl.running import compile_program
from tests.backends.cpp.harness import assert_same_trace
from tests.backends.trace_builders import jv, move, program, state

EXAMPLE = Path(__file__).resolve().parents[3] / "examples" / "stirring.rdsl"


def test_cpp_backend_runs_an_example_like_the_trace_backend(yumi: RobotModel) -> None:
    _, lowered = compile_program(EXAMPLE, yumi)
    assert lowered is not None
    options = RunOptions(time_model="unit", start_state="ready", max_time=7.0)
    ran = get_backend("cpp").run(lowered, yumi, options)
    expected = run_trace(lowered, unit_planner_for(yumi, "ready"), 7.0,
                         start_joints=yumi.start_configuration("ready")).trace
    assert len(ran.trace.motions) == 7 and ran.trace.events[0].kind == "time-limit"
    assert_same_trace(ran.trace, expected)


def test_cpp_backend_reports_a_run_time_error(yumi: RobotModel) -> None:
    prog = program(state("left_gripper", "open", 1), move("left_gripper", jv(90), 2))
    with pytest.raises(RunError) as caught:
        get_backend("cpp").run(prog, yumi, RunOptions(time_model="unit"))
    d = caught.value.diagnostic
    assert (d.span.file, d.span.line, d.span.col, d.code) == ("test.rdsl", 2, 1, "joint-limit")
    assert caught.value.trace is not None and len(caught.value.trace.motions) == 1


def test_cpp_backend_runs_part_b_and_prints_like_the_trace_backend(
        yumi: RobotModel, capsys: pytest.CaptureFixture[str]) -> None:
    """`rdsl run --backend cpp` of a Part B program (objects, locate, getters, print): the
    trace back end's trace, and its printed lines on stdout with the clock prefix."""
    path = EXAMPLE.parent / "stenmark" / "WorkspaceMajUseMe.rdsl"
    _, lowered = compile_program(path, yumi)
    assert lowered is not None
    ran = get_backend("cpp").run(lowered, yumi, RunOptions(time_model="unit"))
    cpp_printed = capsys.readouterr().out
    expected = get_backend("trace").run(lowered, yumi, RunOptions(time_model="unit"))
    assert capsys.readouterr().out == cpp_printed
    assert cpp_printed.startswith("[0.000 s] the large brick is at [0.42, -0.12, 0.0095, ")
    assert [e.kind for e in ran.trace.events] == ["locate", "print", "locate", "print"]
    assert_same_trace(ran.trace, expected.trace)
