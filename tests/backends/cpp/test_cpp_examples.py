"""Every examples/*.rdsl and every examples/stenmark/*.rdsl (Part B: objects, grasping,
contact, `follows`, `together`, getters, `while`, `print` ...), generated with the trace
executor, compiled with g++ and run, gives the trace of the Python trace back end under the
`unit` time model: the same motions, times, `after` lists, syncs, events (grasp, release,
contact with its point, locate, print), objects and printed lines (IK and FK values within
1e-6). All programs are compiled into one executable (the headers are parsed once)."""

from __future__ import annotations

from pathlib import Path

import pytest

from rdsl.running import compile_program
from tests.backends.cpp.harness import Compiler, Outcome, assert_same_run, run_many
from tests.robot_models import model

ROOT = Path(__file__).resolve().parents[3] / "examples"
EXAMPLES = sorted(ROOT.glob("*.rdsl"))
STENMARK = sorted((ROOT / "stenmark").glob("*.rdsl"))
ALL = EXAMPLES + STENMARK


def robot_of(path: Path) -> str:
    return "panda" if path.read_text(encoding="utf-8").startswith("// robot: panda") else "yumi"


def test_there_are_examples() -> None:
    assert len(EXAMPLES) >= 5 and len(STENMARK) >= 13


@pytest.fixture(scope="module")
def outcomes(cxx: Compiler, tmp_path_factory: pytest.TempPathFactory
             ) -> dict[str, tuple[Outcome, Outcome]]:
    programs = []
    for path in ALL:
        robot = model(robot_of(path))
        result, program = compile_program(path, robot)
        assert program is not None, result.diagnostics
        programs.append((program, robot))
    ran = run_many(programs, tmp_path_factory.mktemp("examples"), cxx)
    return {path.stem: outcome for path, outcome in zip(ALL, ran, strict=True)}


@pytest.mark.parametrize("path", ALL, ids=lambda p: p.stem)
def test_example_trace_matches_python(path: Path, outcomes: dict[str, tuple[Outcome, Outcome]]
                                      ) -> None:
    cpp, py = outcomes[path.stem]
    assert py.error is None and cpp.error is None, (cpp.error, py.error)
    assert cpp.trace is not None and len(cpp.trace.motions) > 0
    assert_same_run(cpp, py)


def test_the_part_b_examples_use_the_world_and_print(
        outcomes: dict[str, tuple[Outcome, Outcome]]) -> None:
    """The comparison covers what Part B adds: grasps, contacts, prints, objects that moved."""
    traces = [cpp.trace for cpp, _ in outcomes.values() if cpp.trace is not None]
    kinds = {e.kind for t in traces for e in t.events}
    assert {"grasp", "release", "contact", "locate", "print"} <= kinds
    assert any(m.kind == "follow" for t in traces for m in t.motions)
    assert any(m.step is not None for t in traces for m in t.motions)
    assert any(o.final_pose != o.initial_pose for t in traces for o in t.objects)
    assert any(cpp.printed for cpp, _ in outcomes.values())
