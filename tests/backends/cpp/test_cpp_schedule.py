"""Every program of the trace back end's schedule tests
(tests/backends/trace/test_trace_schedule.py) runs the same as C++: generated with the trace
executor, compiled with g++ and run.

The programs are taken from those tests themselves: each test function is called once with its
module's `run_trace` wrapped by a recorder that keeps (program, max_time) and returns the real
result, so the original assertions still run and every program added there is compared here.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path
from typing import Any

import pytest

from rdsl.ir import program as ir
from rdsl.robots.model import RobotModel
from tests.backends.cpp.harness import Compiler, assert_same_run, run_both
from tests.backends.trace import test_trace_schedule


def schedule_programs() -> list[tuple[str, ir.Program, float | None]]:
    """(test name, program, max_time) of every run_trace call of the schedule tests."""
    module = test_trace_schedule
    real: Callable[..., Any] = module.run_trace
    found: list[tuple[str, ir.Program, float | None]] = []
    current = ""

    def recording(program: ir.Program, planner: object, max_time: float | None = None,
                  **kwargs: Any) -> Any:
        found.append((current, program, max_time))
        return real(program, planner, max_time, **kwargs)

    setattr(module, "run_trace", recording)  # noqa: B010 (a module attribute mypy cannot see)
    try:
        for name in sorted(n for n in dir(module) if n.startswith("test_")):
            current = name
            getattr(module, name)()
    finally:
        setattr(module, "run_trace", real)  # noqa: B010
    return found


PROGRAMS = schedule_programs()


def test_every_schedule_test_was_captured() -> None:
    tests = {name for name, _, _ in PROGRAMS}
    module = test_trace_schedule
    assert tests == {n for n in dir(module) if n.startswith("test_")}
    assert len(PROGRAMS) >= 15


@pytest.mark.parametrize(("name", "program", "max_time"), PROGRAMS,
                         ids=[f"{n}-{i}" for i, (n, _, _) in enumerate(PROGRAMS)])
def test_schedule_program_matches_python(name: str, program: ir.Program, max_time: float | None,
                                         yumi: RobotModel, tmp_path: Path, cxx: Compiler) -> None:
    cpp, py = run_both(program, yumi, tmp_path, cxx, max_time)
    assert py.error is None
    assert_same_run(cpp, py)
