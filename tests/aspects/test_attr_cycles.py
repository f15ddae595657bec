"""Cycle reporting: a non-circular attribute that depends on itself raises
AttributeCycleError listing the cycle (node type, attribute(args), source span per step),
never a RecursionError, also when the cycle closes 10,000 levels down."""

from __future__ import annotations

from types import ModuleType
from typing import Any

import pytest

from rdsl.aspects import Aspect, AttributeCycleError, weave
from rdsl.aspects.evaluation import memoised
from rdsl.ast_spec.source import Span
from tests.framework.fixtures_loader import generate_and_import

GRAMMAR = """
Root ::= Cell;
Cell ::= <Name> [Next:Cell];
"""


@pytest.fixture(scope="module")
def nodes(tmp_path_factory: pytest.TempPathFactory) -> ModuleType:
    return generate_and_import(GRAMMAR, tmp_path_factory.mktemp("cyc"), "attr_cyc_nodes")


def span(line: int) -> Span:
    return Span("cells.txt", line, 3, line, 9)


def test_a_two_step_cycle_lists_both_steps_with_spans(nodes: ModuleType) -> None:
    n = nodes
    aspect = Aspect("tests.two_step")

    @aspect.syn(n.Cell)
    def ping(c: Any, k: int) -> int:
        return pong(c) + k

    @aspect.syn(n.Cell)
    def pong(c: Any) -> int:
        return ping(c, 1)

    weave(n, aspect)
    cell = n.Cell("a", None, span=span(4))
    n.Root(cell)
    for _ in range(2):                     # no stale in-progress entry after the error
        with pytest.raises(AttributeCycleError) as caught:
            ping(cell, 7)
        steps = caught.value.steps
        assert [(s.node_type, s.attribute, s.args) for s in steps] == [
            ("Cell", "pong", ()), ("Cell", "ping", (1,)), ("Cell", "pong", ())]
        assert all(s.span == span(4) for s in steps)
    message = str(caught.value).splitlines()
    assert message[0] == ("attribute cycle: pong on Cell (path Root.cell) depends on itself "
                          "(2 steps):")
    assert message[1:4] == ["  Cell.pong() at cells.txt:4:3", "  Cell.ping(1) at cells.txt:4:3",
                            "  Cell.pong() at cells.txt:4:3"]
    assert "declare the attribute circular" in message[-1]


def test_a_cycle_through_an_inherited_attribute(nodes: ModuleType) -> None:
    n = nodes
    aspect = Aspect("tests.inh_cycle")
    above = aspect.inh("above", on=n.Cell, params=0)

    @above.equation(n.Root)
    def _(r: Any, child: Any) -> str:
        return label(child)

    @above.equation(n.Cell, child="next")
    def _(c: Any, child: Any) -> str:
        return "cell " + c.name

    @aspect.syn(n.Cell)
    def label(c: Any) -> str:
        return above(c) + "/" + c.name

    weave(n, aspect)
    inner = n.Cell("b", None, span=span(2))
    top = n.Cell("a", inner, span=span(1))
    n.Root(top)
    assert label(inner) == "cell a/b"
    with pytest.raises(AttributeCycleError) as caught:
        label(top)
    assert [(s.node_type, s.attribute, s.span.line if s.span else None)
            for s in caught.value.steps] == [("Cell", "label", 1), ("Cell", "above", 1),
                                             ("Cell", "label", 1)]


def test_a_cycle_closing_10000_levels_down_is_reported_not_a_recursion_error(
        nodes: ModuleType) -> None:
    n = nodes
    aspect = Aspect("tests.deep_cycle")

    @aspect.syn(n.Cell)
    def last(c: Any) -> str:
        return last(c.next) if c.next is not None else last(c.root().cell)  # back to the top

    weave(n, aspect)
    cell = None
    for k in range(10_000, 0, -1):
        cell = n.Cell(f"c{k}", cell, span=span(k))
    n.Root(cell)
    with pytest.raises(AttributeCycleError) as caught:
        last(cell)
    steps = caught.value.steps
    assert len(steps) == 10_001 and steps[0] == steps[-1]
    assert [s.span.line for s in steps[:3] if s.span] == [1, 2, 3]
    text = str(caught.value)
    assert "... 9961 more steps ..." in text and len(text.splitlines()) == 43


def test_a_non_circular_attribute_on_a_cycle_of_circular_ones(nodes: ModuleType) -> None:
    """Issue 10, defect 5: a non-circular attribute on a cycle is an AttributeCycleError in
    any demand order (it used to give a value when the circular one was demanded first, and
    a cycle error when the non-circular one was)."""
    n = nodes
    aspect = Aspect("tests.mixed")

    @aspect.circular(n.Cell, bottom=0)
    def bounded(c: Any) -> int:
        return min(3, helper(c) + 1)

    @aspect.syn(n.Cell)
    def helper(c: Any) -> int:
        return bounded(c.next) if c.next is not None else bounded(c)

    weave(n, aspect)
    for first in (bounded, helper):
        b = n.Cell("b", None)
        a = n.Cell("a", b)
        n.Root(a)
        with pytest.raises(AttributeCycleError) as caught:
            first(a)
        assert [s.attribute for s in caught.value.steps][-1] == caught.value.steps[0].attribute
        assert {s.attribute for s in caught.value.steps} == {"helper", "bounded"}
        with pytest.raises(AttributeCycleError):  # and again: nothing stale was memoised
            bounded(b)
        assert memoised(a) == {} and memoised(b) == {}
    other = n.Cell("x", None)
    n.Root(other)
    with pytest.raises(AttributeCycleError) as caught:
        helper(other)
    assert [s.attribute for s in caught.value.steps] == ["helper", "bounded", "helper"]
