"""Long operator chains are evaluated bottom-up (`rdsl.analysis.chains`), with the same
diagnostics as the equations' own recursion and without the engine's deep evaluation.

The deep evaluation (`aspects/deep.py`) continues a demand chain past the recursion limit
in helper threads named `rdsl-deep-attribute`; the tests count the helpers started. Without
the bottom-up pass a long sum needs them (so the count can fail), with it none is started.
"""

from __future__ import annotations

import threading
from collections.abc import Iterator

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from rdsl.analysis import chains, language
from rdsl.analysis import diagnostics as diagnostics_
from rdsl.ast_spec.source import Diagnostic
from tests.analysis.helpers import analysed

LONG = 3 * chains.LONG_CHAIN


@pytest.fixture
def deep_helpers(monkeypatch: pytest.MonkeyPatch) -> Iterator[list[str]]:
    """The names of the threads the engine starts for deep demand chains."""
    started: list[str] = []
    start = threading.Thread.start

    def counting(thread: threading.Thread) -> None:
        if thread.name == "rdsl-deep-attribute":
            started.append(thread.name)
        start(thread)

    monkeypatch.setattr(threading.Thread, "start", counting)
    yield started


def _sum(terms: list[str]) -> str:
    return "float x = " + " + ".join(terms) + "\n"


def _without_bottom_up(source: str) -> list[Diagnostic]:
    """The diagnostics as the equations' recursion alone finds them."""
    return diagnostics_.diagnostics(analysed(source))


def test_a_long_sum_needs_no_deep_evaluation(deep_helpers: list[str]) -> None:
    source = _sum(["1"] * 20_000)
    root = analysed(source)
    assert chains.evaluate_long_chains(root) == 19_999  # every Add of the spine
    assert deep_helpers == []
    assert language.diagnostics(root) == []
    assert deep_helpers == []


def test_without_it_the_same_sum_recurses_deeply(deep_helpers: list[str]) -> None:
    assert _without_bottom_up(_sum(["1"] * 20_000)) == []
    assert len(deep_helpers) > 0


def test_short_chains_are_left_to_the_equations() -> None:
    root = analysed(_sum(["1"] * (chains.LONG_CHAIN - 1)))
    assert chains.evaluate_long_chains(root) == 0


def test_chains_in_every_statement_position_are_found() -> None:
    chain = " + ".join(["2"] * LONG)
    source = (f"float x = {chain}\n"
              f"x = {chain}\n"
              f"repeat ({chain})\n"
              f"    x = 1\n"
              f"float f(float a)\n"
              f"    return {chain}\n"
              f"f({chain})\n")
    root = analysed(source)
    assert chains.evaluate_long_chains(root) == 5 * (LONG - 1)
    assert language.diagnostics(root) == _without_bottom_up(source)


TERMS = st.sampled_from(["1", "2.5", "3 mm", "4 cm", "5 deg", "1 rad", "[0, 0, 0, 0, 0, 0]",
                         "(2 * 3)", "7 / 2", "x"])


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(st.lists(TERMS, min_size=LONG, max_size=LONG + 50),
       st.lists(st.sampled_from(["+", "-", "*", "/"]), min_size=LONG + 50,
                max_size=LONG + 50))
def test_same_diagnostics_as_the_recursion(terms: list[str], ops: list[str]) -> None:
    """Random long chains of mixed operators, units and types (errors included): the
    bottom-up pass reports exactly what the recursion reports."""
    pairs = zip(ops[:len(terms) - 1], terms[1:], strict=True)
    expression = terms[0] + "".join(f" {op} {t}" for op, t in pairs)
    source = f"float x = 1\nfloat y = {expression}\n"
    assert language.diagnostics(analysed(source)) == _without_bottom_up(source)
