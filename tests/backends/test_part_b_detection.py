"""`first_part_b` finds a program's first Part B construct: the PyBullet back end runs such a
program online (`online.py`) and the C++ generator emits every chain and the end effectors
for it (`robot_data.py`); a Part A program has none."""

from __future__ import annotations

import pytest

from rdsl.ir import program as ir
from rdsl.ir.walk import first_part_b, statements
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
