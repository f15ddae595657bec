"""Large and deep inputs: a 100,000-line program parses in a few seconds, deep nesting does
not recurse, a 5 MB file of garbage gives diagnostics."""

from __future__ import annotations

import time

from rdsl.ast_spec import rdsl_nodes as ast
from rdsl.syntax.parse import parse_bytes, parse_program

BODY = """\
left_arm is Arm
CVector above = [0.40, 0.20, 0.25, 180, 0, 90]
void Arm.reach{i}(CVector at, float h)
    Arm.moveTo(at + [0 0 0.10 0 0 0] * h)
    repeat (3)
        MirrorY
            Arm.moveTo(at)
    transform (RotateY 45 << Scale 0.5)
        Arm.moveTo(<0, -130, 135, 30, 0, 40, 0>)
sync [left_arm right_arm]
"""


def test_100000_lines_parse_in_a_few_seconds() -> None:
    text = "".join(BODY.format(i=i) for i in range(10_000))
    assert text.count("\n") == 100_000
    t0 = time.process_time()
    result = parse_program(text, "big.rdsl")
    seconds = time.process_time() - t0
    assert result.diagnostics == []
    assert result.program is not None and len(result.program.stmt_list) == 40_000
    assert seconds < 15, f"{seconds:.1f} s of CPU for 100,000 lines"


def test_100000_lines_with_an_error_at_the_end_are_fast_too() -> None:
    text = "".join(BODY.format(i=i) for i in range(10_000)) + "repeat 3\n"
    t0 = time.process_time()
    result = parse_program(text, "big.rdsl")
    seconds = time.process_time() - t0
    assert [(d.span.line, d.code) for d in result.diagnostics] == [(100_001, "syntax-error")]
    assert seconds < 20, f"{seconds:.1f} s of CPU"


def test_a_long_left_deep_sum_builds_without_recursion() -> None:
    result = parse_program("float x = " + " + ".join(["1"] * 100_000) + "\n", "deep.rdsl")
    assert result.diagnostics == [] and result.program is not None
    decl = result.program.stmt_list[0]
    assert isinstance(decl, ast.VarDecl)
    depth, node = 0, decl.init
    while isinstance(node, ast.Add):
        node, depth = node.left, depth + 1
    assert depth == 99_999


def test_deeply_nested_parentheses_and_negations() -> None:
    n = 20_000
    result = parse_program("float x = " + "(" * n + "1" + ")" * n + " - " + "-" * n + "2\n",
                           "deep.rdsl")
    assert result.diagnostics == [] and result.program is not None
    assert sum(1 for node in result.program.walk() if isinstance(node, ast.Neg)) == n


def test_deeply_nested_blocks() -> None:
    depth = 300
    text = "".join(" " * k + "repeat\n" for k in range(depth)) + " " * depth + "f()\n"
    result = parse_program(text, "deep.rdsl")
    assert result.diagnostics == [] and result.program is not None
    assert sum(1 for n in result.program.walk() if isinstance(n, ast.Repeat)) == depth


def test_five_megabytes_of_garbage_give_diagnostics() -> None:
    data = bytes(range(256)) * (5 * 1024 * 1024 // 256)
    result = parse_bytes(data, "garbage.rdsl")
    assert result.program is None and result.diagnostics


def test_five_megabytes_on_one_line() -> None:
    text = "float x = " + "1 " * 2_500_000 + "\n"  # 5 MB
    result = parse_program(text, "long.rdsl")
    assert [(d.span.line, d.span.col, d.code) for d in result.diagnostics] == [
        (1, 13, "syntax-error")]
