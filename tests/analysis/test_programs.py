"""Every program in tests/analysis/programs checks with exactly its inline expectations."""

from __future__ import annotations

from pathlib import Path

import pytest

from tests.analysis.expectations import expectations, mismatches

PROGRAMS = sorted((Path(__file__).parent / "programs").glob("*.rdsl"))


@pytest.mark.parametrize("path", PROGRAMS, ids=[p.name for p in PROGRAMS])
def test_program_reports_exactly_its_expectations(path: Path) -> None:
    source = path.read_text()
    problems = mismatches(source, str(path))
    assert not problems, "\n".join(problems)


def test_there_are_rejected_and_accepted_programs() -> None:
    with_expectations = [p for p in PROGRAMS if expectations(p.read_text())]
    assert len(with_expectations) >= 10
    assert len(PROGRAMS) - len(with_expectations) >= 5


def test_expectation_parser_reads_several_markers_per_line() -> None:
    found = expectations("x = 1  // E: first [code-a] // W: second\n")
    assert [(e.line, e.severity.value, e.message, e.code) for e in found] == [
        (1, "error", "first", "code-a"), (1, "warning", "second", None)]
