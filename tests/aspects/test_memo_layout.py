"""The memo layout (aspects/memo.py): a list per node with a slot per attribute of its
class, `Table`s for attributes with parameters. Checked: a `Table` answers as a dict would
under any sequence of stores, reads and removals; memos made before their class's layout
grew still work; an attribute declared without a fixed number of parameters keeps its
demands with and without arguments apart; two languages' attributes of the same name keep
their values apart on one node."""

from __future__ import annotations

from types import ModuleType
from typing import Any

import pytest
from hypothesis import given
from hypothesis import strategies as st

from rdsl.aspects import Aspect, Language
from rdsl.aspects.evaluation import memoised
from rdsl.aspects.memo import ABSENT, Table, entries, layout_of
from tests.framework.fixtures_loader import generate_and_import

GRAMMAR = """
Program ::= Item*;
Item ::= <Name:str>;
"""


@pytest.fixture(scope="module")
def nodes(tmp_path_factory: pytest.TempPathFactory) -> ModuleType:
    return generate_and_import(GRAMMAR, tmp_path_factory.mktemp("memo"), "memo_layout_nodes")


KEYS = st.sampled_from([(1, int), (True, bool), (1.0, float), ("a", str), ("b", str),
                        ((1, 2), tuple)])
OPERATION = st.tuples(st.sampled_from(["set", "get", "pop", "in"]), KEYS, st.integers())


@given(st.lists(OPERATION, max_size=40))
def test_a_table_answers_as_a_dict_does(operations: list[tuple[str, Any, int]]) -> None:
    table, model = Table(), {}
    for operation, key, value in operations:
        if operation == "set":
            table[key] = value
            model[key] = value
        elif operation == "get":
            assert table.get(key, ABSENT) == model.get(key, ABSENT)
        elif operation == "pop":
            assert table.pop(key, ABSENT) == model.pop(key, ABSENT)
        else:
            assert (key in table) == (key in model)
        assert sorted(table.items(), key=repr) == sorted(model.items(), key=repr)


def test_a_table_refuses_unhashable_keys() -> None:
    with pytest.raises(TypeError):
        Table()[([1], list)] = 1


def test_memos_made_before_the_layout_grew_keep_working(nodes: ModuleType) -> None:
    n = nodes
    aspect = Aspect("tests.memo_growth")

    @aspect.syn(n.Item)
    def first(item: Any) -> str:
        return item.name + "1"

    @aspect.syn(n.Item)
    def second(item: Any) -> str:
        return first(item) + "2"

    language = Language(n, aspect)
    tree = n.Program([n.Item("a"), n.Item("b")])
    a, b = tree.item_list
    layout = layout_of(n.Item)
    with language:
        assert first(a) == "a1"
        assert len(a._cache) == len(layout.attributes)      # as long as the layout then
        assert second(b) == "b12"                            # the layout grows
        assert len(a._cache) == len(layout.attributes) - 1  # a's memo is now short
        assert second(a) == "a12"                            # and is extended
        assert len(a._cache) == len(layout.attributes)
        assert memoised(a) == {"first": "a1", "second": "a12"}


def test_an_attribute_without_fixed_parameters_keeps_both_kinds_apart(
        nodes: ModuleType) -> None:
    n = nodes
    aspect = Aspect("tests.memo_generic")
    runs: list[tuple[Any, ...]] = []
    label = aspect.inh("label", on=n.Item)  # no params=: a generic accessor

    @label.equation(n.Program)
    def _(program: Any, child: Any, *suffix: str) -> str:
        runs.append(suffix)
        return child.name + "".join(suffix)

    language = Language(n, aspect)
    tree = n.Program([n.Item("x")])
    item = tree.item_list[0]
    with language:
        assert label(item) == "x" and label(item, "!") == "x!"
        assert label(item) == "x" and label(item, "!") == "x!"   # memoised, both
    assert runs == [(), ("!",)]
    assert memoised(item) == {"label": "x", ("label", "!"): "x!"}


def test_two_languages_attributes_of_one_name_keep_their_values_apart(
        nodes: ModuleType) -> None:
    n = nodes
    one, two = Aspect("tests.memo_one"), Aspect("tests.memo_two")

    @one.syn(n.Item)
    def shout(item: Any) -> str:
        return item.name.upper()

    @two.syn(n.Item, name="shout")  # the same name as `shout` of the other aspect
    def shout_too(item: Any) -> str:
        return item.name * 2

    first, second = Language(n, one), Language(n, two)
    item = n.Program([n.Item("ab")]).item_list[0]
    with first:
        assert shout(item) == "AB"
    with second:
        assert shout_too(item) == "abab"       # its own slot: not the other's value
    assert sorted((a.qualified_name, v) for a, _, v in entries(item)) == [
        ("tests.memo_one.shout", "AB"), ("tests.memo_two.shout", "abab")]
