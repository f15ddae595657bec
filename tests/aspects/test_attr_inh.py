"""Inherited attributes: the nearest equation wins, child-specific beats all-children,
broadcast through nodes without equations, List/Opt transparency, and 100,000-deep chains
of inherited and synthesized attributes (no RecursionError, recursion limit untouched)."""

from __future__ import annotations

import sys
import threading
from types import ModuleType, SimpleNamespace
from typing import Any

import pytest

from rdsl.aspects import Aspect, AttributeEvaluationError, weave
from rdsl.aspects.evaluation import memoised
from rdsl.ast_spec.node import Node
from tests.framework.fixtures_loader import generate_and_import

GRAMMAR = """
Program ::= Body:Block;
Block ::= Item* [Label];
abstract Item;
Leaf : Item ::= <Name>;
Scope : Item ::= <Name> Inner:Block;
Pair : Item ::= First:Item Second:Item;
Wrap : Item ::= Item;
Label ::= <Text>;
"""


@pytest.fixture(scope="module")
def nodes(tmp_path_factory: pytest.TempPathFactory) -> ModuleType:
    return generate_and_import(GRAMMAR, tmp_path_factory.mktemp("inh"), "attr_inh_nodes")


def scopes(n: ModuleType) -> SimpleNamespace:
    aspect = Aspect("tests.scopes")
    runs: list[Any] = []

    where = aspect.inh("where", on=Node)

    @where.equation(n.Program)
    def _(p: Any, child: Any) -> str:
        return "top"

    @where.equation(n.Scope, child="inner")
    def _(s: Any, child: Any) -> str:
        return f"in {s.name}"

    position = aspect.inh("position", on=Node)

    @position.equation(n.Program)
    def _(p: Any, child: Any) -> str:
        return "root"

    @position.equation(n.Pair)          # for all children of a Pair
    def _(p: Any, child: Any) -> str:
        return "pair"

    @position.equation(n.Pair, child="second")   # but this one wins for the second
    def _(p: Any, child: Any) -> str:
        return "second of pair"

    @position.equation(n.Block, child="item_list")
    def _(b: Any, child: Any) -> str:
        runs.append(child)
        return f"item {child.child_index}"

    path = aspect.inh("path", on=Node, params=1)

    @path.equation(n.Program)
    def _(p: Any, child: Any, sep: str) -> str:
        return ""

    @path.equation(n.Scope)
    def _(s: Any, child: Any, sep: str) -> str:
        return path(s, sep) + sep + s.name

    weave(n, aspect)
    return SimpleNamespace(where=where, position=position, path=path, runs=runs)


def sample(n: ModuleType) -> Any:
    return n.Program(n.Block([
        n.Leaf("a"),
        n.Scope("s", n.Block([n.Leaf("b"), n.Pair(n.Leaf("c"), n.Wrap(n.Leaf("d")))],
                             n.Label("inside"))),
    ], n.Label("outside")))


def find(tree: Any, cls: type, **tokens: str) -> Any:
    return next(x for x in tree.walk()
                if isinstance(x, cls) and all(getattr(x, k) == v for k, v in tokens.items()))


def test_nearest_equation_wins_and_others_broadcast(nodes: ModuleType) -> None:
    s = scopes(nodes)
    tree = sample(nodes)
    assert s.where(find(tree, nodes.Leaf, name="a")) == "top"
    # d is under Wrap, Pair, Block: none defines `where`, the Scope's equation answers
    assert s.where(find(tree, nodes.Leaf, name="d")) == "in s"
    assert s.where(find(tree, nodes.Label, text="inside")) == "in s"
    assert s.where(find(tree, nodes.Scope, name="s")) == "top"  # its own is from above


def test_child_specific_equations_beat_all_children_ones(nodes: ModuleType) -> None:
    s = scopes(nodes)
    tree = sample(nodes)
    pair = find(tree, nodes.Pair)
    assert s.position(pair.first) == "pair"
    assert s.position(pair.second) == "second of pair"
    assert s.position(pair.second.item) == "second of pair"   # broadcast through Wrap
    assert s.position(find(tree, nodes.Leaf, name="b")) == "item 0"


def test_lists_and_opts_are_transparent_and_the_child_is_the_element(nodes: ModuleType) -> None:
    s = scopes(nodes)
    tree = sample(nodes)
    assert s.position(find(tree, nodes.Scope, name="s")) == "item 1"
    assert s.runs[-1] is find(tree, nodes.Scope, name="s")    # the element, not the List
    # the Label sits in an Opt of the Block; no Block equation is for it: broadcast up
    assert s.position(find(tree, nodes.Label, text="outside")) == "root"


def test_parameterised_inherited_attribute(nodes: ModuleType) -> None:
    s = scopes(nodes)
    tree = nodes.Program(nodes.Block([nodes.Scope("x", nodes.Block([nodes.Scope(
        "y", nodes.Block([nodes.Leaf("z")], None))], None))], None))
    leaf = find(tree, nodes.Leaf)
    assert s.path(leaf, "/") == "/x/y" and s.path(leaf, ".") == ".x.y"
    assert leaf.path("/") == "/x/y"


def test_only_the_demanding_node_memoises(nodes: ModuleType) -> None:
    s = scopes(nodes)
    tree = sample(nodes)
    leaf = find(tree, nodes.Leaf, name="b")
    assert s.position(leaf) == s.position(leaf) == "item 0"
    assert len(s.runs) == 1
    assert list(memoised(leaf).values()) == ["item 0"]
    assert all(memoised(node) == {} for node in tree.walk() if node is not leaf)


def test_a_detached_subtree_has_no_equation(nodes: ModuleType) -> None:
    s = scopes(nodes)
    with pytest.raises(AttributeEvaluationError, match="no equation for inherited attribute"):
        s.where(nodes.Leaf("alone"))


def chain_language(n: ModuleType) -> SimpleNamespace:
    aspect = Aspect("tests.chains")
    depth = aspect.inh("depth", on=Node, params=0)

    @depth.equation(n.Program)
    def _(p: Any, child: Any) -> int:
        return 0

    @depth.equation(n.Wrap)
    def _(w: Any, child: Any) -> int:
        return depth(w) + 1

    @aspect.syn(n.Item)
    def height(i: Any) -> int:
        return 0

    @height.equation(n.Wrap)
    def _(w: Any) -> int:
        return height(w.item) + 1

    weave(n, aspect)
    return SimpleNamespace(depth=depth, height=height)


DEEP = 100_000


def test_chains_100000_deep_evaluate_without_touching_the_recursion_limit(
        nodes: ModuleType) -> None:
    chains = chain_language(nodes)
    innermost: Any = nodes.Leaf("bottom")
    item: Any = innermost
    for _ in range(DEEP):
        item = nodes.Wrap(item)
    tree = nodes.Program(nodes.Block([item], None))
    limit = sys.getrecursionlimit()
    threads = threading.active_count()
    assert chains.depth(innermost) == DEEP          # inherited, demanded at the bottom
    assert chains.height(item) == DEEP              # synthesized, demanded at the top
    assert sys.getrecursionlimit() == limit
    assert threading.active_count() == threads      # the helper threads are gone
    middle = innermost
    for _ in range(DEEP // 2):
        middle = middle.parent
    assert chains.depth(middle) == DEEP // 2 and chains.height(middle) == DEEP // 2
    assert tree.body.item_list[0] is item


def test_a_deep_chain_costs_no_frame_objects(nodes: ModuleType) -> None:
    """Measuring the frames left (deep.py) must not build a frame object per frame: it did
    (following `f_back`), and on a deep chain those were most of the memory (250 bytes per
    frame, several frames per level). Peak traced memory per level stays under 600 bytes
    (it was 1,100: the memo table, the stack entry and the frame objects)."""
    import tracemalloc  # noqa: PLC0415 - only this test traces

    from rdsl.aspects.deep import frame_depth  # noqa: PLC0415

    def count_back() -> int:
        frame: Any = sys._getframe()
        depth = 0
        while frame is not None:
            depth += 1
            frame = frame.f_back
        return depth

    def nested(k: int) -> tuple[int, int]:
        return (frame_depth() + 1, count_back() + 1) if k == 0 else nested(k - 1)

    for k in (0, 1, 63, 64, 65, 300):
        probed, walked = nested(k)
        assert probed == walked
    chains = chain_language(nodes)
    levels = 20_000
    item: Any = nodes.Leaf("bottom")
    for _ in range(levels):
        item = nodes.Wrap(item)
    nodes.Program(nodes.Block([item], None))
    tracemalloc.start()
    try:
        assert chains.height(item) == levels
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert peak / levels < 600, f"{peak / levels:.0f} bytes per level"


def test_a_deep_chain_after_the_recursion_limit_was_lowered(nodes: ModuleType) -> None:
    """The evaluation state of a thread is made once; if the recursion limit was higher then
    (hypothesis raises it while a test runs), a later deep chain must still measure its room
    against the current limit, not overflow it."""
    from rdsl.aspects.state import STATE, EvalState  # noqa: PLC0415

    chains = chain_language(nodes)
    limit = sys.getrecursionlimit()
    sys.setrecursionlimit(limit * 4)
    token = STATE.set(EvalState())  # the state made while the limit was high
    try:
        sys.setrecursionlimit(limit)
        item: Any = nodes.Leaf("bottom")
        for _ in range(20_000):
            item = nodes.Wrap(item)
        nodes.Program(nodes.Block([item], None))
        assert chains.height(item) == 20_000
    finally:
        STATE.reset(token)
        sys.setrecursionlimit(limit)
