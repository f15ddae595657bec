"""Every program in examples/ checks clean against its robot (`// robot: panda` on line 1)."""

from __future__ import annotations

from pathlib import Path

import pytest

from tests.analysis.expectations import mismatches

EXAMPLES = sorted((Path(__file__).resolve().parents[2] / "examples").glob("*.rdsl"))


def test_there_are_examples_for_both_robots() -> None:
    robots = {("panda" if p.read_text().startswith("// robot: panda") else "yumi")
              for p in EXAMPLES}
    assert len(EXAMPLES) >= 5 and robots == {"yumi", "panda"}


@pytest.mark.parametrize("path", EXAMPLES, ids=[p.name for p in EXAMPLES])
def test_example_checks_clean(path: Path) -> None:
    problems = mismatches(path.read_text(), str(path))
    assert not problems, "\n".join(problems)
