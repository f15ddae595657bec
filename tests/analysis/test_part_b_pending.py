"""TEMPORARY (issue 11): until the Part B analyses exist, `rdsl check` reports each Part B
construct as `part-b-not-yet` and nothing else, never a traceback (analysis/part_b_pending.py).
Delete this file with that module."""

from __future__ import annotations

import os

from hypothesis import HealthCheck, given, settings

from rdsl.analysis.part_b_pending import construct
from rdsl.api import check_source
from rdsl.ast_spec import rdsl_nodes as ast
from rdsl.ir.errorcodes import REGISTRY
from rdsl.syntax.parse import parse_program
from tests.robot_models import model
from tests.syntax.test_parse_fuzz import PART_B_PROGRAM
from tests.syntax.test_parse_roundtrip import PART_A_PROGRAMS, PROGRAMS
from tests.syntax.unparse import unparse

FUZZ = settings(max_examples=int(os.environ.get("RDSL_FUZZ", "60")), deadline=None,
                suppress_health_check=[HealthCheck.too_slow])


def test_a_part_b_program_gets_part_b_not_yet_at_each_construct() -> None:
    result = check_source(PART_B_PROGRAM, model("yumi"), "b.rdsl")
    assert result.diagnostics
    assert {d.code for d in result.diagnostics} == {"part-b-not-yet"}
    lines = {d.span.line for d in result.diagnostics}
    assert {1, 3, 4, 5, 7, 8, 16, 17, 18, 20, 23, 24} <= lines
    first = result.diagnostics[0]
    assert first.message == "Part B construct 'abstract' is not analysed yet"


def test_one_error_per_construct_where_it_is() -> None:
    result = check_source("if true\n    left_arm.home()\n", model("yumi"), "b.rdsl")
    assert [(d.span.line, d.span.col, d.message) for d in result.diagnostics] == [
        (1, 1, "Part B construct 'if' is not analysed yet"),
        (1, 4, "Part B construct 'true/false' is not analysed yet"),
    ]


def test_a_part_a_program_is_analysed_as_before() -> None:
    result = check_source("left_arm.hoem()\n", model("yumi"), "a.rdsl")
    assert [d.code for d in result.diagnostics] == ["unknown-function"]


def test_part_a_syntax_builds_no_part_b_node() -> None:
    program = parse_program("JVector j = <1 2>\nleft_arm.moveTo(j)\nfloat x = -a * b\n",
                            "a.rdsl").program
    assert program is not None
    assert [n for n in program.walk() if construct(n) is not None] == []


def _check_never_fails(program: ast.Program) -> list[str]:
    text = unparse(program)
    result = check_source(text, model("yumi"), "f.rdsl")
    for d in result.diagnostics:
        assert d.code in REGISTRY and d.code != "internal-error", (text, d.message)
    return [d.code for d in result.diagnostics]


@FUZZ
@given(PROGRAMS)
def test_checking_random_part_b_programs_gives_diagnostics_never_a_traceback(
        program: ast.Program) -> None:
    codes = _check_never_fails(program)
    if any(construct(n) is not None for n in program.walk()):
        assert set(codes) == {"part-b-not-yet"}


@FUZZ
@given(PART_A_PROGRAMS)
def test_random_part_a_programs_have_no_part_b_construct(program: ast.Program) -> None:
    parsed = parse_program(unparse(program), "f.rdsl").program
    assert parsed is not None
    assert not any(construct(n) is not None for n in parsed.walk())
    assert "part-b-not-yet" not in _check_never_fails(program)
