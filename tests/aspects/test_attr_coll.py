"""Collection attributes: contributions with a condition and a target, several targets in one
tree, `each=True`, contributions given by name from another aspect, memo and flush."""

from __future__ import annotations

from types import ModuleType
from typing import Any

import pytest

from rdsl.aspects import Aspect, flush, profiling, weave
from tests.framework.fixtures_loader import generate_and_import

GRAMMAR = """
Module ::= Func*;
Func ::= <Name> Stmt*;
abstract Stmt;
Call : Stmt ::= <Callee>;
Note : Stmt ::= <Text>;
"""


@pytest.fixture(scope="module")
def nodes(tmp_path_factory: pytest.TempPathFactory) -> ModuleType:
    return generate_and_import(GRAMMAR, tmp_path_factory.mktemp("coll"), "attr_coll_nodes")


def sample(n: ModuleType) -> Any:
    return n.Module([
        n.Func("main", [n.Call("helper"), n.Note("todo: a b"), n.Call("missing"), n.Call("main")]),
        n.Func("helper", [n.Note("fine"), n.Call("helper")]),
        n.Func("idle", []),
    ])


def enclosing_func(node: Any) -> Any:
    while node is not None and type(node).__name__ != "Func":
        node = node.parent
    return node


def test_contributions_go_to_their_targets_when_their_condition_holds(nodes: ModuleType) -> None:
    n = nodes
    aspect = Aspect("tests.calls")
    known = {"main", "helper", "idle"}

    unknown_calls = aspect.coll("unknown_calls", on=n.Module, initial=list, add=list.append)

    @unknown_calls.contribution(n.Call, when=lambda c: c.callee not in known)
    def _(call: Any) -> str:
        return call.callee

    callers = aspect.coll("callers", on=n.Func, initial=set, add=set.add)

    @callers.contribution(n.Call, when=lambda c: c.callee in known,
                          to=lambda c: next(f for f in c.root().func_list if f.name == c.callee))
    def _(call: Any) -> str:
        return enclosing_func(call).name

    weave(n, aspect)
    tree = sample(n)
    main, helper, idle = tree.func_list
    assert unknown_calls(tree) == ["missing"]
    assert callers(main) == {"main"} and callers(helper) == {"main", "helper"}
    assert callers(idle) == set()          # a target nobody contributes to: initial()
    assert idle.callers() == set()


def test_each_contributes_every_item_and_add_may_return_the_value(nodes: ModuleType) -> None:
    n = nodes
    aspect = Aspect("tests.words")
    words = aspect.coll("words", on=n.Module, initial=tuple,
                        add=lambda acc, w: (*acc, w))   # immutable: add returns the new value

    @words.contribution(n.Note, each=True)
    def _(note: Any) -> list[str]:
        return note.text.split()

    weave(n, aspect)
    assert words(sample(n)) == ("todo:", "a", "b", "fine")


def test_the_tree_is_surveyed_once_and_flush_collects_again(nodes: ModuleType) -> None:
    n = nodes
    aspect = Aspect("tests.survey")
    conditions: list[Any] = []

    def counted(call: Any) -> bool:
        conditions.append(call)
        return True

    per_func = aspect.coll("per_func", on=n.Func, initial=list, add=list.append)

    @per_func.contribution(n.Call, when=counted, to=enclosing_func)
    def _(call: Any) -> str:
        return call.callee

    weave(n, aspect)
    tree = sample(n)
    with profiling() as profile:
        assert [per_func(f) for f in tree.func_list] == [["helper", "missing", "main"],
                                                          ["helper"], []]
        assert per_func(tree.func_list[0]) == ["helper", "missing", "main"]
    assert len(conditions) == 4                    # one survey for all three targets
    row = next(r for r in profile.table() if r[0] == "tests.survey.per_func")
    assert row[1:3] == (3, 1)
    tree.func_list[1].stmt_list.append(n.Call("extra"))
    flush(tree)
    assert per_func(tree.func_list[1]) == ["helper", "extra"]
    assert len(conditions) == 9


def test_contributions_by_name_from_another_aspect(nodes: ModuleType) -> None:
    n = nodes
    base = Aspect("tests.base")
    problems = base.coll("problems", on=n.Module, initial=list, add=list.append)

    @problems.contribution(n.Call, when=lambda c: c.callee == "missing")
    def _(call: Any) -> str:
        return "unknown callee"

    extra = Aspect("tests.extra")

    @extra.contribute("problems", n.Func, when=lambda f: not f.stmt_list)
    def _(func: Any) -> str:
        return f"{func.name} is empty"

    weave(n, base)
    assert problems(sample(n)) == ["unknown callee"]
    weave(n, base, extra)                           # only with the aspect that says it
    assert problems(sample(n)) == ["unknown callee", "idle is empty"]
