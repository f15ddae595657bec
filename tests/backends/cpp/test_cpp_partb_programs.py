"""Part B corners of the C++ generator and trace executor, each compared with the Python
trace model (one executable for all): `print` formatting, the program clock, a global read
before its declaration, the errors of `together`, `follows` and the setters, a `while` that
runs idle, a `together` block cut by the time limit, short-circuiting `&&`/`||` with
effects, and a dispatch used as a value."""

from __future__ import annotations

import math

import pytest

from rdsl.ir import program as ir
from rdsl.ir import transformation as tf
from rdsl.robots.model import RobotModel
from tests.backends.cpp.harness import Compiler, Outcome, assert_same_run, run_many
from tests.backends.partb_builders import (
    comp,
    compare,
    follows,
    getter,
    if_,
    logic,
    not_,
    print_,
    setter,
    text,
    together,
    true,
    while_,
)
from tests.backends.trace_builders import (
    assign,
    binary,
    call,
    const_t,
    cv,
    declare,
    function,
    jv,
    move,
    num,
    program,
    state,
    var,
)


def z_of_left(line: int) -> ir.Field:
    """`left_arm.getPosition().z`: a getter, which waits for the left arm's motions."""
    return ir.Field(getter("left_arm", "getPosition", line), "z", ir.Loc(line, 9))


ARM = jv(*[0] * 7)
REACH = cv(0.4, 0.2, 0.2, 180, 0, 0)

PROGRAMS: dict[str, ir.Program] = {
    # B7: ints in full, floats as %g (-0 as 0), angles normalised into (-180, 180], JVector
    # elements as they are, bools, components, a Transformation as Python's repr
    "print formatting": program(
        print_(text("i="), num(-9223372036854775807), text(" f="), num(-0.0), text(" "),
               num(1e-7), text(" "), num(123456789.0), text(" "), true(),
               text(" "), comp("left_arm"), line=1),
        print_(cv(0, -0.0, 1.5, -180.0, 540.0, -179.9999999999), text(" "),
               cv(1, 2, 3, -179.9999996, 190, -190), line=2),
        print_(jv(400, -0.0, 1e20), text(" "), const_t(tf.rotate_z(30)), line=3),
        print_(line=4)),
    # B6: a getter waits for its component's motions; a motion issued after it starts no
    # earlier than the clock; locate-free prints carry the clock
    "the program clock": program(
        move("left_arm", ARM, 1), move("left_arm", ARM, 2),
        print_(text("joints "), getter("left_arm", "getJoints", 3), line=3),
        move("right_arm", ARM, 4),
        print_(text("at "), getter("right_arm", "getPosition", 5), line=5),
        print_(text("still "), getter("left_gripper", "getJoints", 6), line=6)),
    # A8: a function assigns the global before its declaration ran: reading it is an error
    "a global read before its declaration": program(
        call("f@", line=1), declare("g", "float", num(2.5), line=2),
        functions=(function("f@", None, (), "void",
                            assign("g", 2, num(1.5), line=11),
                            print_(text("g="), var("g", "float", 2, line=12), line=12),
                            line=10),)),
    "together with different counts": program(
        together(("left_arm", "right_arm"), move("left_arm", ARM, 2), move("left_arm", ARM, 3),
                 move("right_arm", ARM, 4), line=1)),
    "a getter inside together": program(
        together(("left_arm", "right_arm"), move("left_arm", ARM, 2),
                 print_(getter("left_arm", "getJoints", 3), line=3), line=1)),
    "a follower that moves": program(
        move("left_arm", REACH, 1),
        follows("left_arm", "right_arm", move("right_arm", ARM, 3), move("left_arm", ARM, 4),
                line=2)),
    "setSpeed out of range": program(setter("left_arm", "setSpeed", num(1.5), line=1)),
    "setMaxForce out of range": program(setter("left_arm", "setMaxForce", num(-2), line=1)),
    # a while whose body never moves: idle-loop after 10,000 iterations, as a repeat forever
    "an idle while": program(move("left_arm", ARM, 1),
                             while_(true(2), print_(line=3), line=2)),
    # the time limit inside an open together block: the block is placed at the end
    "a together block cut by the time limit": program(
        together(("left_arm", "right_arm"), move("left_arm", ARM, 2), move("right_arm", ARM, 3),
                 ir.Repeat(None, (move("left_arm", ARM, 5), move("right_arm", ARM, 6)),
                           ir.Loc(4, 5)), line=1)),
    # `&&` and `||` run their right operand (a getter: it waits) only when it decides
    "short-circuits with effects": program(
        move("left_arm", ARM, 1), move("left_arm", ARM, 2),
        if_(logic("||", true(3), compare("<", z_of_left(3), num(2))),
            (print_(text("one"), line=4),), line=3),
        if_(logic("&&", not_(true(5)), compare("<", z_of_left(5), num(9))),
            (print_(text("two"), line=6),), (print_(text("three"), line=7),), line=5),
        print_(text("clock"), line=8),
        if_(logic("||", not_(true(9)), compare("<", z_of_left(9), num(9))),
            (print_(text("four"), line=10),), line=9)),
    # a call on a component value used as a value: only the chosen case runs
    "a dispatch value": program(
        declare("c", "Component", comp("right_arm"), line=1),
        move("left_arm", ARM, 2), move("right_arm", ARM, 3), move("right_arm", ARM, 4),
        print_(ir.DispatchValue(var("c", "Component", 1, line=5),
                                (("left_arm", getter("left_arm", "getJoints", 5)),
                                 ("right_arm", getter("right_arm", "getJoints", 5))),
                                "JVector", ir.Loc(5, 7)), line=5),
        print_(compare("==", var("c", "Component", 1, line=6), comp("left_arm")), line=6)),
    # one-way syncs wait only for the named components
    "one-way syncs": program(
        move("left_arm", ARM, 1), move("right_arm", ARM, 2), move("right_arm", ARM, 3),
        ir.Sync(("left_arm",), ir.Loc(4, 1), ("right_arm",)), move("left_arm", ARM, 5),
        ir.Sync(("right_arm",), ir.Loc(6, 1), ("left_arm", "left_gripper")),
        state("left_gripper", "open", 7), move("right_arm", ARM, 8)),
    # int overflow and a float comparison in a condition; binary ops keep their errors
    "int overflow in a while": program(
        declare("n", "int", num(2), line=1),
        while_(compare(">", var("n", "int", 1, line=2), num(0.5)),
               assign("n", 1, binary("*", var("n", "int", 1), var("n", "int", 1), "int",
                                     line=3), line=3),
               print_(var("n", "int", 1, line=4), line=4), line=2)),
}


@pytest.fixture(scope="module")
def outcomes(yumi: RobotModel, cxx: Compiler, tmp_path_factory: pytest.TempPathFactory
             ) -> dict[str, tuple[Outcome, Outcome]]:
    names = list(PROGRAMS)
    ran = run_many([(PROGRAMS[n], yumi) for n in names], tmp_path_factory.mktemp("partb"),
                   cxx, max_time=30.0)
    return dict(zip(names, ran, strict=True))


@pytest.mark.parametrize("name", list(PROGRAMS))
def test_part_b_program_runs_the_same(name: str,
                                      outcomes: dict[str, tuple[Outcome, Outcome]]) -> None:
    cpp, py = outcomes[name]
    assert_same_run(cpp, py)


def test_what_the_programs_show(outcomes: dict[str, tuple[Outcome, Outcome]]) -> None:
    """The comparisons above compare something: the expected errors and prints happen."""
    def error(name: str) -> str | None:
        e = outcomes[name][0].error
        return None if e is None else e[3]

    printed = outcomes["print formatting"][0].printed
    assert printed[0] == "[0.000 s] i=-9223372036854775807 f=0 1e-07 1.23457e+08 true left_arm"
    assert printed[1] == "[0.000 s] [0, 0, 1.5, 180, 180, 180] [1, 2, 3, 180, -170, 170]"
    assert printed[2].startswith("[0.000 s] <400, 0, 1e+20> Transformation(scale=1, ")
    assert printed[3] == "[0.000 s] "
    clock = outcomes["the program clock"][0].printed
    assert [line.split(" ")[0] + " " + line.split(" ")[2] for line in clock] == [
        "[2.000 joints", "[3.000 at", "[3.000 still"]
    assert error("a global read before its declaration") == "read-before-assignment"
    assert error("together with different counts") == "together-count"
    assert error("a getter inside together") == "getter-in-together"
    assert error("a follower that moves") in ("follower-moved", "follow-infeasible")
    assert error("setSpeed out of range") == error("setMaxForce out of range") == "setter-range"
    assert error("int overflow in a while") == "int-overflow"
    idle = outcomes["an idle while"][0].trace
    assert idle is not None and [e.kind for e in idle.events][-1] == "idle-loop"
    cut = outcomes["a together block cut by the time limit"][0].trace
    assert cut is not None and any(m.step is not None for m in cut.motions)
    assert outcomes["short-circuits with effects"][0].printed == (
        "[0.000 s] one", "[0.000 s] three", "[0.000 s] clock", "[2.000 s] four")
    synced = outcomes["one-way syncs"][0].trace
    assert synced is not None and [s.after for s in synced.syncs] == [
        ("right_arm",), ("left_arm", "left_gripper")]
    assert not math.isnan(synced.makespan)
