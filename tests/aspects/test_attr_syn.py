"""Synthesized attributes: refinement per subclass, parameters, memoisation, flush, and the
errors for demanding an attribute where it cannot be evaluated."""

from __future__ import annotations

from types import ModuleType, SimpleNamespace
from typing import Any

import pytest

from rdsl.aspects import Aspect, AttributeEvaluationError, flush, weave
from rdsl.aspects.evaluation import memoised
from tests.framework.fixtures_loader import generate_and_import

GRAMMAR = """
Program ::= Expr;
abstract Expr;
Num : Expr ::= <Value:int>;
Neg : Expr ::= Expr;
abstract Binary : Expr ::= Left:Expr Right:Expr;
Add : Binary;
Mul : Binary;
Sub : Binary;
"""


@pytest.fixture(scope="module")
def nodes(tmp_path_factory: pytest.TempPathFactory) -> ModuleType:
    return generate_and_import(GRAMMAR, tmp_path_factory.mktemp("syn"), "attr_syn_nodes")


def arithmetic(n: ModuleType) -> SimpleNamespace:
    """An aspect with counting equations, woven fresh for each test."""
    runs: dict[str, list[Any]] = {"result": [], "scaled": [], "kind": []}
    aspect = Aspect("tests.arithmetic")

    @aspect.syn(n.Expr)
    def result(e: Any) -> int:
        raise AssertionError("every concrete Expr refines result")

    @result.equation(n.Num)
    def _(e: Any) -> int:
        runs["result"].append(e)
        return int(e.value)

    @result.equation(n.Neg)
    def _(e: Any) -> int:
        runs["result"].append(e)
        return -result(e.expr)

    @result.equation(n.Binary)
    def _(e: Any) -> int:  # the default for binaries: addition
        runs["result"].append(e)
        return result(e.left) + result(e.right)

    @result.equation(n.Mul)
    def _(e: Any) -> int:  # more specific than Binary: wins for Mul
        runs["result"].append(e)
        return result(e.left) * result(e.right)

    @aspect.syn(n.Expr)
    def scaled(e: Any, factor: int) -> int:
        runs["scaled"].append((e, factor))
        return result(e) * factor

    @aspect.syn(n.Expr)
    def kind(e: Any) -> str:
        runs["kind"].append(e)
        return "expr"

    @kind.equation(n.Binary)
    def _(e: Any) -> str:
        runs["kind"].append(e)
        return "binary"

    weave(n, aspect)
    return SimpleNamespace(result=result, scaled=scaled, kind=kind, runs=runs)


def test_most_specific_equation_wins(nodes: ModuleType) -> None:
    a = arithmetic(nodes)
    tree = nodes.Program(nodes.Add(nodes.Num(2), nodes.Mul(nodes.Num(3), nodes.Neg(nodes.Num(4)))))
    assert a.result(tree.expr) == 2 + 3 * -4
    sub = nodes.Sub(nodes.Num(5), nodes.Num(1))
    assert a.result(sub) == 6              # Sub has no equation of its own: Binary's applies
    assert a.kind(sub) == "binary" and a.kind(nodes.Num(1)) == "expr"


def test_an_equation_runs_once_per_node(nodes: ModuleType) -> None:
    a = arithmetic(nodes)
    shared = nodes.Num(7)
    tree = nodes.Program(nodes.Add(shared, nodes.Neg(nodes.Num(1))))
    for _ in range(3):
        assert a.result(tree.expr) == 6
        assert a.result(shared) == 7
    assert len(a.runs["result"]) == 4      # Add, Num 7, Neg, Num 1: once each
    assert len({id(x) for x in a.runs["result"]}) == 4


def test_an_equation_runs_once_per_node_and_argument(nodes: ModuleType) -> None:
    a = arithmetic(nodes)
    num = nodes.Num(3)
    assert [a.scaled(num, f) for f in (1, 2, 1, 2, 3)] == [3, 6, 3, 6, 9]
    assert a.runs["scaled"] == [(num, 1), (num, 2), (num, 3)]


def test_attributes_are_methods_too(nodes: ModuleType) -> None:
    a = arithmetic(nodes)
    tree = nodes.Mul(nodes.Num(6), nodes.Num(7))
    assert tree.result() == 42 and tree.scaled(2) == 84
    assert len(a.runs["result"]) == 3      # one memo table behind both spellings
    assert a.result(tree) == 42 and len(a.runs["result"]) == 3


def test_flush_of_a_subtree_and_of_the_whole_tree(nodes: ModuleType) -> None:
    a = arithmetic(nodes)
    left, right = nodes.Num(1), nodes.Neg(nodes.Num(2))
    tree = nodes.Program(nodes.Add(left, right))
    assert a.result(tree.expr) == -1 and len(a.runs["result"]) == 4
    flush(right)                          # Neg and its Num forget; Add keeps its value
    assert a.result(tree.expr) == -1 and len(a.runs["result"]) == 4
    assert a.result(right) == -2 and len(a.runs["result"]) == 6
    flush(tree)
    assert a.result(tree.expr) == -1 and len(a.runs["result"]) == 10


def test_memoised_is_what_a_node_keeps_until_flush(nodes: ModuleType) -> None:
    a = arithmetic(nodes)
    num = nodes.Num(3)
    assert memoised(num) == {}
    assert a.result(num) == 3 and a.scaled(num, 2) == 6
    assert memoised(num) == {"result": 3, ("scaled", 2): 6}
    flush(num)
    assert memoised(num) == {}


def test_a_subclass_the_weave_never_saw_dispatches_by_its_mro(nodes: ModuleType) -> None:
    a = arithmetic(nodes)

    class Pow(nodes.Mul):  # type: ignore[name-defined]
        __slots__ = ()

    assert a.result(Pow(nodes.Num(2), nodes.Num(5))) == 10  # Mul's equation


def test_demanding_on_a_node_type_it_is_not_declared_on(nodes: ModuleType) -> None:
    a = arithmetic(nodes)
    with pytest.raises(AttributeEvaluationError, match="declared on Expr.*not on Program"):
        a.result(nodes.Program(nodes.Num(1)))


def test_demanding_before_weaving_is_an_error(nodes: ModuleType) -> None:
    aspect = Aspect("tests.unwoven")

    @aspect.syn(nodes.Expr)
    def unwoven(e: Any) -> int:
        return 1

    with pytest.raises(AttributeEvaluationError, match="before its aspect was woven"):
        unwoven(nodes.Num(1))
    weave(nodes, aspect)
    assert unwoven(nodes.Num(1)) == 1


def test_an_exception_in_an_equation_leaves_no_stale_entry(nodes: ModuleType) -> None:
    aspect = Aspect("tests.failing")
    calls: list[int] = []

    @aspect.syn(nodes.Num)
    def checked(e: Any) -> int:
        calls.append(1)
        if len(calls) == 1:
            raise ValueError("first time fails")
        return int(e.value)

    weave(nodes, aspect)
    num = nodes.Num(5)
    with pytest.raises(ValueError):
        checked(num)
    assert checked(num) == 5 and len(calls) == 2


def test_generic_arity_attributes(nodes: ModuleType) -> None:
    aspect = Aspect("tests.generic")
    seen: list[tuple[Any, ...]] = []

    @aspect.syn(nodes.Num)
    def shifted(e: Any, *offsets: int) -> int:
        seen.append(offsets)
        return int(e.value) + sum(offsets)

    weave(nodes, aspect)
    num = nodes.Num(1)
    assert [shifted(num), shifted(num, 1), shifted(num, 1, 2), shifted(num, 1)] == [1, 2, 4, 2]
    assert seen == [(), (1,), (1, 2)]
