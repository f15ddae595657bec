"""The code examples of the thesis (chapters 3 and 5) that are valid under docs/language.md check
clean. The programs, adapted to the YuMi's and the Panda's component names and completed with
the declarations the thesis leaves out, are in tests/thesis_programs.py. Examples that need
Part B (`getPosition`, `if`, `FromFunction`) are not valid under Part A and are left out;
their syntax is tested in tests/syntax/test_parse_examples.py."""

from __future__ import annotations

import pytest

from tests.analysis.expectations import mismatches
from tests.thesis_programs import EXAMPLES


@pytest.mark.parametrize("section", sorted(EXAMPLES))
def test_thesis_example_checks_clean(section: str) -> None:
    problems = mismatches(EXAMPLES[section], f"<thesis {section}>")
    assert not problems, "\n".join(problems)
