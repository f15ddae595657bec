"""Every examples/*.rdsl, generated with the trace executor, compiled with g++ and run, gives
the trace of the Python trace back end under the `unit` time model."""

from __future__ import annotations

from pathlib import Path

import pytest

from rdsl.running import compile_program
from tests.backends.cpp.harness import Compiler, assert_same_run, run_both
from tests.robot_models import model

EXAMPLES = sorted((Path(__file__).resolve().parents[3] / "examples").glob("*.rdsl"))


def robot_of(path: Path) -> str:
    return "panda" if path.read_text(encoding="utf-8").startswith("// robot: panda") else "yumi"


def test_there_are_examples() -> None:
    assert len(EXAMPLES) >= 5


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.stem)
def test_example_trace_matches_python(path: Path, tmp_path: Path, cxx: Compiler) -> None:
    robot = model(robot_of(path))
    result, program = compile_program(path, robot)
    assert program is not None, result.diagnostics
    cpp, py = run_both(program, robot, tmp_path, cxx)
    assert py.error is None and cpp.error is None
    assert cpp.trace is not None and len(cpp.trace.motions) > 0
    assert_same_run(cpp, py)
