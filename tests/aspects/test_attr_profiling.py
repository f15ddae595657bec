"""Profiling: evaluations, cache hits and self time per attribute, only inside `profiling()`,
also across the helper threads of deep chains."""

from __future__ import annotations

import threading
from types import ModuleType, SimpleNamespace
from typing import Any

import pytest

from rdsl.aspects import Aspect, format_table, profiling, weave
from tests.framework.fixtures_loader import generate_and_import

GRAMMAR = """
Top ::= Expr;
abstract Expr;
Lit : Expr ::= <N:int>;
Plus : Expr ::= Left:Expr Right:Expr;
"""


@pytest.fixture(scope="module")
def nodes(tmp_path_factory: pytest.TempPathFactory) -> ModuleType:
    return generate_and_import(GRAMMAR, tmp_path_factory.mktemp("profile"), "attr_profile_nodes")


@pytest.fixture(scope="module")
def sums(nodes: ModuleType) -> SimpleNamespace:
    aspect = Aspect("tests.sums")

    @aspect.syn(nodes.Expr)
    def total(e: Any) -> int:
        return int(e.n)

    @total.equation(nodes.Plus)
    def _(e: Any) -> int:
        return total(e.left) + total(e.right)

    @aspect.syn(nodes.Expr)
    def doubled(e: Any) -> int:
        return 2 * total(e)

    weave(nodes, aspect)
    return SimpleNamespace(total=total, doubled=doubled)


def balanced(n: ModuleType, leaves: int) -> Any:
    level: list[Any] = [n.Lit(k) for k in range(leaves)]
    while len(level) > 1:
        level = [n.Plus(level[i], level[i + 1]) if i + 1 < len(level) else level[i]
                 for i in range(0, len(level), 2)]
    return level[0]


def rows(profile: Any) -> dict[str, tuple[int, int, float]]:
    return {name: (ev, hits, sec) for name, ev, hits, sec in profile.table()}


def test_counts_of_evaluations_and_hits(nodes: ModuleType, sums: Any) -> None:
    tree = balanced(nodes, 16)                  # 16 leaves, 15 sums: 31 nodes
    nodes.Top(tree)
    with profiling() as profile:
        assert sums.doubled(tree) == 2 * sum(range(16))
        assert sums.doubled(tree) == 2 * sum(range(16))
        assert sums.total(tree.left) == sum(range(8))
    got = rows(profile)
    assert got["tests.sums.total"][:2] == (31, 1)   # once per node; then the left subtree: a hit
    assert got["tests.sums.doubled"][:2] == (1, 1)
    assert all(sec >= 0.0 for _, _, sec in got.values())
    with profiling() as again:
        sums.doubled(tree)
    assert rows(again) == {"tests.sums.doubled": (0, 1, 0.0)}


def test_nothing_is_counted_outside_a_profiling_block(nodes: ModuleType, sums: Any) -> None:
    with profiling() as profile:
        pass
    sums.total(balanced(nodes, 4))
    assert profile.table() == []


def test_nested_blocks_have_their_own_tables(nodes: ModuleType, sums: Any) -> None:
    tree = balanced(nodes, 4)
    with profiling() as outer:
        sums.total(tree.left)
        with profiling() as inner:
            sums.total(tree)
        sums.total(tree)
    assert rows(inner)["tests.sums.total"][:2] == (4, 1)   # 3 new nodes + root, left hit
    assert rows(outer)["tests.sums.total"][:2] == (3, 1)


def test_self_times_add_up(nodes: ModuleType, sums: Any) -> None:
    tree = balanced(nodes, 2048)
    with profiling() as profile:
        sums.doubled(tree)
    got = rows(profile)
    assert got["tests.sums.total"][2] > got["tests.sums.doubled"][2]  # its own time only


def test_other_threads_are_not_profiled(nodes: ModuleType, sums: Any) -> None:
    tree = balanced(nodes, 8)
    with profiling() as profile:
        worker = threading.Thread(target=sums.total, args=(tree,))
        worker.start()
        worker.join()
    assert profile.table() == []


def test_deep_chains_are_profiled_across_helper_threads(nodes: ModuleType, sums: Any) -> None:
    expr: Any = nodes.Lit(1)
    for _ in range(5000):
        expr = nodes.Plus(expr, nodes.Lit(1))
    with profiling() as profile:
        assert sums.total(expr) == 5001
    assert rows(profile)["tests.sums.total"][:2] == (10_001, 0)


def test_format_table(nodes: ModuleType, sums: Any) -> None:
    with profiling() as profile:
        sums.doubled(balanced(nodes, 4))
    text = format_table(profile.table()).splitlines()
    assert text[0].split() == ["attribute", "evaluations", "cache", "hits", "seconds"]
    assert set(text[1]) <= {"-", " "} and set(text[-2]) <= {"-", " "}
    names = [line.split()[0] for line in text[2:-2]]
    assert sorted(names) == ["tests.sums.doubled", "tests.sums.total"]
    assert text[-1].split()[:3] == ["total", "8", "0"]
