"""Programs that exercise the C++ generator's corners, compiled with g++ and compared with the
Python trace back end: identifiers C++ reserves, transformations and ordered side effects,
run-time errors (same FILE:LINE:COL, code and message, and the same trace up to the error),
and a broken lowering that must still compile."""

from __future__ import annotations

import re
from pathlib import Path

import pytest

from rdsl.backends.cpp import build_cpp
from rdsl.ir import program as ir
from rdsl.robots.model import RobotModel
from rdsl.running import compile_program
from tests.backends.cpp.harness import Compiler, Outcome, assert_same_run, run_both, run_cpp
from tests.backends.trace_builders import (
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
    var,
)

PROGRAMS = Path(__file__).resolve().parent / "programs"
A = cv(0.4, 0.2, 0.25, 180, 0, 90)


def compiled(name: str, model: RobotModel) -> ir.Program:
    result, lowered = compile_program(PROGRAMS / name, model)
    assert lowered is not None, result.diagnostics
    return lowered


def test_reserved_identifiers_are_mangled(yumi: RobotModel, tmp_path: Path,
                                         cxx: Compiler) -> None:
    # class, int64_t, std, main, _Foo, rdsl_rt, __x, a__b, EOF, NULL, errno, assert
    cpp, py = run_both(compiled("mangling.rdsl", yumi), yumi, tmp_path, cxx)
    assert cpp.trace is not None and len(cpp.trace.motions) == 5
    assert_same_run(cpp, py)
    source = (tmp_path / "package" / "src" / "mangling.cpp").read_text()
    declared = set(re.findall(r"(?:Var|Global)<[\w:]+> (\w+)\{", source))
    assert {"v_int64_t", "v_std", "v_main", "vw_9_Foo", "v_errno", "v_NULL", "v_EOF"} <= declared
    code = re.sub(r'"(\\.|[^"\\])*"', '""', re.sub(r"//[^\n]*", "", source))
    identifiers = set(re.findall(r"\b[A-Za-z_]\w*\b", code))
    assert not {i for i in identifiers - {"__GNUC__"} if "__" in i or re.match(r"_[A-Z]", i)}


def test_transformations_and_ordered_side_effects(yumi: RobotModel, tmp_path: Path,
                                                  cxx: Compiler) -> None:
    cpp, py = run_both(compiled("dynamic.rdsl", yumi), yumi, tmp_path, cxx)
    assert cpp.trace is not None and len(cpp.trace.motions) >= 15
    assert [w[3] for w in cpp.warnings] == ["translate-angles"]
    assert_same_run(cpp, py)


def _error_program(kind: str) -> ir.Program:
    if kind == "negative-repeat-count":
        return program(move("left_arm", A, 1), declare("n", "int", num(-2), 2),
                       repeat(var("n", "int", 2, line=3), move("left_arm", A, 4), line=3))
    if kind == "joint-limit":
        return program(move("right_arm", A, 1),
                       move("left_arm", jv(0, -130, 135, 30, 0, 40, 999), 2))
    if kind == "read-before-assignment":  # a global read by a function called before it is set
        reach = function("reach()", None, (), "void", move("left_arm", var("g", "CVector", 3, 5),
                                                           5, 3), line=4)
        return program(move("left_arm", A, 1), call("reach()", line=2),
                       declare("g", "CVector", A, 3), functions=(reach,))
    if kind == "call-depth":  # unbounded recursion
        again = function("again()", None, (), "void", move("left_gripper", jv(0.01), 3),
                         call("again()", line=4), line=2)
        return program(call("again()", line=1), functions=(again,))
    if kind == "int-overflow":
        big = binary("*", num(2**62), num(4), "int", line=2)
        return program(move("left_arm", A, 1), declare("x", "int", big, 2))
    raise AssertionError(kind)


@pytest.mark.parametrize("kind", ["negative-repeat-count", "joint-limit",
                                  "read-before-assignment", "call-depth", "int-overflow"])
def test_run_time_errors_match_python(kind: str, yumi: RobotModel, tmp_path: Path,
                                      cxx: Compiler) -> None:
    cpp, py = run_both(_error_program(kind), yumi, tmp_path, cxx)
    assert py.error is not None and py.error[3] == kind
    assert cpp.error is not None and cpp.error[0] == "test.rdsl"
    assert_same_run(cpp, py)


def test_a_broken_lowering_still_compiles_and_fails_at_run_time(
        yumi: RobotModel, tmp_path: Path, cxx: Compiler) -> None:
    """Type errors a checked program never has become run-time errors, never bad C++."""
    loc = ir.Loc(9, 1)
    broken = function(
        "broken()", None, (), "int",
        ir.Motion("left_arm", "moveTo", num(3), None, (), loc),               # a number target
        ir.Assign("nowhere@1", "nowhere", A, loc),                            # no such variable
        ir.Return(binary("<<", A, num(1), "Transformation"), loc),            # CVector << int
        line=8)
    unknown_call = ir.Call("missing()", (), ir.Loc(5, 1))
    prog = program(
        move("left_arm", A, 1),
        ir.Transform(num(2), (move("left_arm", A, 3),), ir.Loc(2, 1)),  # never reached
        functions=(broken,))
    prog = ir.Program(prog.file, prog.robot, prog.components, prog.component_joints,
                      prog.functions, (prog.body[0],
                                       ir.Declare("z@4", "z", "float",
                                                  binary("/", num(1), num(0), "float", line=4),
                                                  ir.Loc(4, 1)),
                                       unknown_call, *prog.body[1:]))
    cpp, py = run_both(prog, yumi, tmp_path, cxx)
    assert cpp.error is not None and cpp.error[1:4] == (4, 1, "division-by-zero")
    assert_same_run(cpp, py)


def test_errors_are_reported_like_python(yumi: RobotModel, tmp_path: Path,
                                        cxx: Compiler) -> None:
    """The exact first line of the diagnostic on stderr, and exit status 1."""
    cpp, _ = run_both(_error_program("joint-limit"), yumi, tmp_path, cxx)
    assert isinstance(cpp, Outcome) and cpp.error is not None
    file, line, col, code, message = cpp.error
    assert (file, line, col, code) == ("test.rdsl", 2, 1, "joint-limit")
    assert message.startswith("left_arm.moveTo(<0 -130 135 30 0 40 999>): joint 7 of left_arm")


def test_a_very_deep_expression_is_written_flat_and_runs(yumi: RobotModel, tmp_path: Path,
                                                         cxx: Compiler) -> None:
    """5000 nested additions (deeper than Python's default recursion limit): generated, compiled
    and run (the Python interpreter reports nesting-too-deep here; C++ has no such limit)."""
    y = var("y", "float", 2)
    total: ir.Expr = y
    for _ in range(4999):
        total = binary("+", total, y, "float", line=3)
    f = function("f(float)", None, (("y", "float"),), "float", ir.Return(total, ir.Loc(3, 5)),
                 line=2)
    x = ir.CallValue("f(float)", (num(1.0),), "float", ir.Loc(4, 11))
    z = binary("/", var("x", "float", 4), num(20000), "float", line=5)
    target = ir.MakeCVector((num(0.4), num(0.2), z, num(180), num(0), num(90)), ir.Loc(5, 17))
    prog = program(declare("x", "float", x, 4), move("left_arm", target, 5), functions=(f,))
    package = tmp_path / "package"
    build_cpp(prog, yumi, package, executor="trace")
    assert "t4999" in (package / "src" / "test.cpp").read_text()  # one temporary per step
    outcome, status = run_cpp(cxx.program(package))
    assert status == 0 and outcome.trace is not None
    (motion,) = outcome.trace.motions
    assert motion.target_pose is not None and motion.target_pose[2] == 0.25


def test_generated_code_keeps_the_source_s_variables_and_constructors(
        yumi: RobotModel, tmp_path: Path) -> None:
    """Issue 13's editable code: a composition of constructors prints as their composition
    (not folded into `from_parts`), a variable stays a variable where the source reads it."""
    source = tmp_path / "editable.rdsl"
    source.write_text("Transformation t = RotateZ 30 << MirrorY\n"
                      "CVector p = [0.3, 0.2, 0.3, 180, 0, 90]\n"
                      "transform t\n"
                      "    right_arm.moveTo(p)\n")
    result, lowered = compile_program(source, yumi)
    assert lowered is not None, result.diagnostics
    build_cpp(lowered, yumi, tmp_path / "package", executor="trace")
    code = (tmp_path / "package" / "src" / "editable.cpp").read_text()
    assert ("rdsl_rt::compose(Loc{1, 20}, rdsl_rt::Transformation::rotate_z(30.0), "
            "rdsl_rt::Transformation::mirror_y())") in code
    assert "from_parts" not in code
    moves = [line.strip() for line in code.splitlines() if "move_to(" in line]
    assert moves == ['rt_.move_to(Loc{4, 5}, "right_arm", v_p.value());']
