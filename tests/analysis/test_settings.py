"""Setter arguments out of range where they are constants (analysis/settings.py, docs/
language.md B3, B6). Needs the Part B predefined functions (analysis/predefined.py)."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from rdsl.analysis.diagnostics import problems
from tests.analysis.helpers import analysed

CODES = {"speed-out-of-range", "force-not-positive"}


def codes_at(source: str) -> list[tuple[int, str]]:
    root = analysed(source)
    return sorted((d.span.line, d.code) for d in problems(root) if d.code in CODES)


FACTORS = {"-1": -1.0, "0": 0.0, "0.001": 0.001, "0.5": 0.5, "1": 1.0, "1.0": 1.0,
           "1.0001": 1.0001, "2": 2.0, "50 / 100": 0.5, "-(0.25)": -0.25}
"""Factors as written, and their values."""


@settings(max_examples=40, deadline=None)
@given(st.sampled_from(sorted(FACTORS)))
def test_set_speed_needs_a_factor_in_the_half_open_unit_interval(factor: str) -> None:
    value = FACTORS[factor]
    expected = [] if 0 < value <= 1 else [(1, "speed-out-of-range")]
    assert codes_at(f"left_arm.setSpeed({factor})\n") == expected


@settings(max_examples=30, deadline=None)
@given(st.integers(-5, 5))
def test_forces_are_positive(force: int) -> None:
    source = (f"left_arm.setMaxForce({force})\n"
              f"left_arm.contactMove([0.4, 0.2, 0.05, 180, 0, 90], {force})\n")
    expected = [] if force > 0 else [(1, "force-not-positive"), (2, "force-not-positive")]
    assert codes_at(source) == expected


def test_values_known_only_at_run_time_are_not_checked_here() -> None:
    source = ("void slow(float f)\n    left_arm.setSpeed(f)\nslow(2)\n"
              "float g = 0.5\ng = 3\nleft_arm.setSpeed(g)\n"
              "left_arm.contactMove([0.4, 0.2, 0.05, 180, 0, 90])\n")
    assert codes_at(source) == []
