"""Checking and lowering random programs, Part B included, gives diagnostics, never a
traceback; a program that checks clean lowers (property tests over the parser's generators)."""

from __future__ import annotations

import os
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from rdsl.analysis.lowering import lower
from rdsl.api import check_source
from rdsl.ast_spec import rdsl_nodes as ast
from rdsl.ir.errorcodes import REGISTRY
from tests.robot_models import model
from tests.syntax.test_parse_fuzz import PART_B_PROGRAM
from tests.syntax.test_parse_roundtrip import PROGRAMS
from tests.syntax.unparse import unparse

FUZZ = settings(max_examples=int(os.environ.get("RDSL_FUZZ", "60")), deadline=None,
                suppress_health_check=[HealthCheck.too_slow])


def _check_never_fails(text: str) -> list[str]:
    result = check_source(text, model("yumi"), "f.rdsl")
    for d in result.diagnostics:
        assert d.code in REGISTRY and d.code != "internal-error", (text, d.message)
    if result.ok and result.compilation is not None:
        lower(result.compilation)  # an error-free program always lowers
    return [d.code for d in result.diagnostics]


def test_the_part_b_sample_program_gets_its_real_diagnostics() -> None:
    result = check_source(PART_B_PROGRAM, model("yumi"), "b.rdsl")
    found = {(d.span.line, d.code) for d in result.diagnostics}
    assert (3, "missing-implementation") in found  # no reachOf on left_arm
    assert (4, "type-mismatch") in found  # right_arm is no Arm: it has no `is`
    assert (24, "abstract-receiver") in found  # Arm.gripper() at top level


@FUZZ
@given(PROGRAMS)
def test_checking_random_programs_gives_diagnostics_never_a_traceback(
        program: ast.Program) -> None:
    _check_never_fails(unparse(program))


PART_B_LINES = [line for path in sorted(
    (Path(__file__).parent / "programs").glob("part_b_*.rdsl"))
    for line in path.read_text().split("\n") if line.strip() and not line.startswith("//")]


@FUZZ
@given(st.lists(st.sampled_from(PART_B_LINES), min_size=1, max_size=14))
def test_random_part_b_line_mixes_check_and_lower_without_a_traceback(
        lines: list[str]) -> None:
    _check_never_fails("\n".join(line.split("  // ")[0] for line in lines) + "\n")
