"""The PyBullet back end refuses Part B cleanly (until its own issue builds it; both C++
executors run it): `first_part_b` finds the first Part B construct; `run` reports it as a
diagnostic, `build` as the CLI's unsupported-build error."""

from __future__ import annotations

from pathlib import Path

import pytest

from rdsl.backends.errors import RunError
from rdsl.backends.registry import BuildOptions, BuildUnsupported, RunOptions, get_backend
from rdsl.ir import program as ir
from rdsl.ir.walk import first_part_b, statements
from rdsl.robots.model import RobotModel
from tests.backends.partb_builders import (
    Robot,
    box,
    compare,
    getter,
    if_,
    print_,
    setter,
    sync_after,
    text,
    together,
    true,
    while_,
)
from tests.backends.trace_builders import cv, function, jv, move, num, program, repeat, sync

R = Robot()
ARM = jv(*[0] * 7)


def part_a() -> ir.Program:
    return program(move("left_arm", ARM, 1), sync("left_arm", "right_arm", line=2),
                   repeat(num(2), move("right_arm", ARM, 4), line=3))


@pytest.mark.parametrize(("prog", "what", "line"), [
    (R.program(move("left_arm", ARM, 1), R.move("left_arm", cv(0.3, 0, 0.3, 0, 0, 0), 2,
                                                kind="moveLinear")), "moveLinear", 2),
    (R.program(repeat(num(1), if_(true(3), (), line=3), line=2)), "if", 3),
    (R.program(while_(compare("<", num(1), num(2)), line=4)), "while", 4),
    (R.program(move("left_arm", ARM, 1), print_(text("hi"), line=5)), "print", 5),
    (R.program(setter("left_arm", "setSpeed", num(0.5), line=6)), "setSpeed", 6),
    (R.program(sync_after(("left_arm",), ("right_arm",), line=7)), "sync ... after", 7),
    (R.program(together(("left_arm", "right_arm"), line=8)), "together", 8),
    (R.program(move("left_arm", getter("left_arm", "getJoints", 9), 9)), "getJoints", 9),
    (R.program(move("left_arm", ARM, 3), objects=(box("lego", (0, 0, 0, 0, 0, 0),
                                                      (1, 1, 1), line=2),)),
     "objects (`box`, `cylinder`, ...)", 2),
    (R.program(functions=(function("f", None, (("b", "bool"),), "void", line=10),)),
     "a bool parameter", 10),
])
def test_first_part_b_finds_the_construct(prog: ir.Program, what: str, line: int) -> None:
    assert first_part_b(prog) == (what, ir.Loc(line, 1))


def test_a_part_a_program_has_no_part_b() -> None:
    prog = part_a()
    assert len(list(statements(prog.body))) == 4
    assert first_part_b(prog) is None
    # a full sync lowers with `after` listing the same components: still Part A
    assert first_part_b(R.program(sync_after(("left_arm", "right_arm"),
                                             ("right_arm", "left_arm")))) is None


PART_B = R.program(move("left_arm", ARM, 1),
                   R.move("left_arm", cv(0.3, 0, 0.3, 0, 0, 0), 12, kind="moveLinear"))


@pytest.mark.parametrize("backend", ["pybullet"])
def test_run_refuses_part_b_with_a_diagnostic(backend: str, yumi: RobotModel) -> None:
    with pytest.raises(RunError) as info:
        get_backend(backend).run(PART_B, yumi, RunOptions())
    d = info.value.diagnostic
    assert (d.code, d.span.line) == ("backend-unsupported", 12)
    assert d.message == (f"the {backend} back end does not run Part B yet: `moveLinear` at "
                         "line 12")


@pytest.mark.parametrize("backend", ["pybullet"])
def test_build_refuses_part_b_as_unsupported(backend: str, yumi: RobotModel,
                                             tmp_path: Path) -> None:
    with pytest.raises(BuildUnsupported) as info:
        get_backend(backend).build(PART_B, yumi, tmp_path / "out", BuildOptions())
    assert str(info.value) == (f"test.rdsl:12:1: the {backend} back end does not build Part B "
                               "yet: `moveLinear` at line 12")
    assert not (tmp_path / "out").exists()


def test_a_described_construct_is_not_put_in_backticks(yumi: RobotModel) -> None:
    prog = R.program(move("left_arm", ARM, 3), objects=(box("lego", (0, 0, 0, 0, 0, 0),
                                                            (1, 1, 1), line=2),))
    with pytest.raises(RunError) as info:
        get_backend("pybullet").run(prog, yumi, RunOptions())
    assert info.value.diagnostic.message == (
        "the pybullet back end does not run Part B yet: objects (`box`, `cylinder`, ...) at "
        "line 2")
