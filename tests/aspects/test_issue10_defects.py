"""Regression tests of issue 10's framework defects (each failed before its fix): collections
inside circles, NTAs returning parsed children, collections on non-targets, order-free cycle
errors (in test_attr_cycles.py), shared mutable bottoms, typed memo keys, an iteration limit,
inherited-equation signatures, unannotated ad hoc NTAs."""

from __future__ import annotations

from types import ModuleType
from typing import Any

import pytest

from rdsl.aspects import (
    Aspect,
    AttributeEvaluationError,
    WeaveError,
    flush,
    weave,
)
from tests.framework.fixtures_loader import generate_and_import

GRAMMAR = """
Cfg ::= Rule*;
Rule ::= <Name> Alt*;
Alt ::= Sym*;
abstract Sym ::= <Name>;
Term : Sym;
NonTerm : Sym;
Box ::= Item*;
Item ::= <Value:int>;
"""


@pytest.fixture(scope="module")
def nodes(tmp_path_factory: pytest.TempPathFactory) -> ModuleType:
    return generate_and_import(GRAMMAR, tmp_path_factory.mktemp("i10"), "issue10_nodes")


def grammar(n: ModuleType, rules: dict[str, list[list[str]]]) -> Any:
    """A Cfg: upper-case symbols are nonterminals."""
    def sym(s: str) -> Any:
        return n.NonTerm(s) if s.isupper() else n.Term(s)
    return n.Cfg([n.Rule(name, [n.Alt([sym(s) for s in alt]) for alt in alts])
                  for name, alts in rules.items()])


def test_defect1_a_collection_first_demanded_inside_a_circle_is_not_stale(
        nodes: ModuleType) -> None:
    """The nullable-names collection, first demanded inside a circular attribute, must give
    what it gives on a fresh tree (it kept the unfinished iteration's values)."""
    n = nodes
    aspect = Aspect("tests.i10.d1")
    rule_named = aspect.inh("rule_named", on=n.NonTerm, params=1)

    @rule_named.equation(n.Cfg)
    def _(g: Any, child: Any, name: str) -> Any:
        return next((r for r in g.rule_list if r.name == name), None)

    @aspect.circular(n.Rule, bottom=False)
    def nullable(rule: Any) -> bool:
        return any(all(sym_nullable(s) for s in alt.sym_list) for alt in rule.alt_list)

    @aspect.circular(n.Sym, bottom=False)
    def sym_nullable(sym: Any) -> bool:
        return False

    @sym_nullable.equation(n.NonTerm)
    def _(sym: Any) -> bool:
        rule = rule_named(sym, sym.name)
        return rule is not None and nullable(rule)

    names = aspect.coll("nullable_names", on=n.Cfg, initial=set, add=set.add)

    @names.contribution(n.Rule, when=nullable)
    def _(rule: Any) -> str:
        return str(rule.name)

    @aspect.circular(n.Cfg, bottom=frozenset())
    def seen(cfg: Any) -> frozenset[str]:
        # reads the collection inside the circle that computes `nullable`
        found = frozenset(names(cfg))
        return found | frozenset(r.name for r in cfg.rule_list if nullable(r))

    weave(n, aspect)
    rules = {"S": [["x"], ["S"]], "A": [["C", "B"], []], "B": [[]], "C": [["A", "B"], ["A"]]}
    fresh = grammar(n, rules)
    assert names(fresh) == {"A", "B", "C"}
    tree = grammar(n, rules)
    assert seen(tree) == frozenset({"A", "B", "C"})
    assert names(tree) == {"A", "B", "C"}          # was {A, B}: the first iteration's


def test_defect2_an_nta_must_return_a_fresh_tree(nodes: ModuleType) -> None:
    n = nodes
    aspect = Aspect("tests.i10.d2")

    @aspect.nta(n.Box)
    def extra(box: Any) -> Any:
        return box.item_list[0]          # a parsed child of its own host

    weave(n, aspect)
    box = n.Box([n.Item(1), n.Item(2)])
    with pytest.raises(AttributeEvaluationError, match="an NTA must return a fresh tree"):
        extra(box)
    assert box.item_list[0].child_index == 0 and box.item_list[0].parent is box.item_list


def test_defect2_an_nta_may_not_return_its_own_root(nodes: ModuleType) -> None:
    n = nodes
    aspect = Aspect("tests.i10.d2b")

    @aspect.nta(n.Item)
    def twin(item: Any) -> Any:
        return item.root()

    weave(n, aspect)
    box = n.Box([n.Item(1)])
    with pytest.raises(AttributeEvaluationError, match="the root of the node's own tree"):
        twin(box.item_list[0])


def test_defect4_a_collection_on_a_non_target_and_a_bad_to_are_errors(
        nodes: ModuleType) -> None:
    n = nodes
    aspect = Aspect("tests.i10.d4")
    total = aspect.coll("total", on=n.Box, initial=list, add=list.append)

    @total.contribution(n.Item, to=lambda item: item)   # the wrong type of target
    def _(item: Any) -> int:
        return int(item.value)

    weave(n, aspect)
    box = n.Box([n.Item(1), n.Item(2)])
    with pytest.raises(AttributeEvaluationError) as caught:
        total(box.item_list[0])
    message = str(caught.value)
    assert "collection tests.i10.d4.total" in message and "demanded on Item" in message
    assert "not one of its targets" in message and "path Box.item_list[0]" in message
    with pytest.raises(AttributeEvaluationError) as caught:
        total(box)
    message = str(caught.value)
    assert "contribution to collection tests.i10.d4.total from Item" in message
    assert "test_issue10_defects.py" in message and "not a Box" in message


def test_defect6_a_mutable_bottom_is_never_shared(nodes: ModuleType) -> None:
    n = nodes
    aspect = Aspect("tests.i10.d6")

    @aspect.circular(n.Item, bottom=set())
    def grown(item: Any) -> set[int]:
        value: set[int] = grown(item)    # the approximation: mutated in place
        value.add(int(item.value))
        return set(value)

    bottoms: list[list[int]] = []

    @aspect.circular(n.Box, bottom=list)  # a factory: called once per entry
    def listed(box: Any) -> list[int]:
        value: list[int] = listed(box)
        if not value:
            bottoms.append(value)
        return sorted({0, *value, len(box.item_list)})

    weave(n, aspect)
    one = n.Box([n.Item(1), n.Item(2)])
    two = n.Box([n.Item(3)])
    assert grown(one.item_list[0]) == {1}
    assert grown(one.item_list[1]) == {2}
    assert grown(two.item_list[0]) == {3}
    assert listed(one) == [0, 2] and listed(two) == [0, 1]
    assert len(bottoms) == 2 and bottoms[0] is not bottoms[1]
    assert grown.attribute.bottom == set()


def test_defect7_memo_keys_keep_types_apart(nodes: ModuleType) -> None:
    n = nodes
    aspect = Aspect("tests.i10.d7")

    @aspect.syn(n.Item)
    def tagged(item: Any, key: object) -> str:
        return f"{type(key).__name__}:{key}"

    @aspect.syn(n.Item)
    def pair(item: Any, a: object, b: object) -> str:
        return f"{type(a).__name__},{type(b).__name__}"

    weave(n, aspect)
    item = n.Item(0)
    n.Box([item])
    assert [tagged(item, k) for k in (1, True, 1.0)] == ["int:1", "bool:True", "float:1.0"]
    assert [pair(item, 1, k) for k in (1, True, 1.0)] == ["int,int", "int,bool", "int,float"]
    with pytest.raises(AttributeEvaluationError) as caught:
        tagged(item, [1])
    message = str(caught.value)
    assert "tests.i10.d7.tagged" in message and "unhashable" in message
    assert "parameters must be hashable and positional" in message
    with pytest.raises(AttributeEvaluationError, match="unhashable"):
        pair(item, {}, 1)
    with pytest.raises(TypeError, match=r"^tagged\(\) got an unexpected keyword argument"):
        tagged(item, key=1)  # type: ignore[call-arg]


def test_defect8_a_non_monotonic_circle_stops_with_a_message(nodes: ModuleType) -> None:
    from rdsl.aspects import CircularNonConvergence, set_iteration_limit  # noqa: PLC0415
    n = nodes
    aspect = Aspect("tests.i10.d8")

    @aspect.circular(n.Item, bottom=0, max_iterations=50)
    def flip(item: Any) -> int:
        return 1 - flop(item)

    @aspect.circular(n.Item, bottom=0)
    def flop(item: Any) -> int:
        return flip(item)

    @aspect.circular(n.Box, bottom=0)
    def counter(box: Any) -> int:
        return counter(box) + 1          # never converges

    weave(n, aspect)
    item = n.Item(7)
    n.Box([item])
    with pytest.raises(CircularNonConvergence) as caught:
        flip(item)
    message = str(caught.value)
    assert "did not converge in 50 iterations" in message
    assert "tests.i10.d8.flip" in message and "tests.i10.d8.flop" in message
    assert "Item (path Box.item_list[0])" in message
    assert {name for name, _ in caught.value.changing} == {"tests.i10.d8.flip",
                                                          "tests.i10.d8.flop"}
    previous = set_iteration_limit(30)
    try:
        with pytest.raises(CircularNonConvergence, match="in 30 iterations"):
            counter(n.Box([]))
    finally:
        set_iteration_limit(previous)
    flush(item)


def test_defect9_a_forgotten_child_parameter_is_a_weave_problem(nodes: ModuleType) -> None:
    n = nodes
    aspect = Aspect("tests.i10.d9")
    look = aspect.inh("look", on=n.NonTerm)

    @look.equation(n.Cfg)
    def forgot(g: n.Cfg, name: str) -> Any:  # (node, child, name) was meant
        return None

    with pytest.raises(WeaveError) as caught:
        weave(n, aspect)
    [problem] = caught.value.problems
    assert problem.module == __name__ and problem.line == forgot.__code__.co_firstlineno
    assert "second parameter `name` is annotated str" in problem.message
    assert "was the `child` parameter forgotten?" in problem.message
    assert "test_defect9_a_forgotten_child_parameter_is_a_weave_problem.<locals>.forgot" \
        in problem.message

    lonely = Aspect("tests.i10.d9b")
    alone = lonely.inh("alone", on=n.NonTerm)

    @alone.equation(n.Cfg)
    def _(g: Any) -> Any:
        return None

    with pytest.raises(WeaveError, match=r"takes 1 parameter\(s\): it must take \(node, child"):
        weave(n, lonely)


def test_defect10_an_unannotated_ad_hoc_nta_is_checked_for_missing_equations(
        nodes: ModuleType) -> None:
    """Inherited attributes demanded inside an ad hoc NTA without a return annotation were not
    checked at weave time (it failed at run time: 'is the node in a complete tree?')."""
    n = nodes
    aspect = Aspect("tests.i10.d10")
    depth = aspect.inh("depth", on=n.Item)

    @depth.equation(n.Box, child="Item")
    def _(box: Any, child: Any) -> int:
        return 1

    @aspect.nta(n.Box)
    def spare(box: Any):  # type: ignore[no-untyped-def]  # no annotation: any node type
        return n.Item(0)

    with pytest.raises(WeaveError) as caught:
        weave(n, aspect)
    message = str(caught.value)
    assert "inherited attribute `depth` can be demanded by Item" in message
    assert "Box.spare > Item" in message
