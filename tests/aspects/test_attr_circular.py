"""Circular attributes: fixpoints from bottom for syn and inh attributes, JastAdd-style
(every circular attribute of one cycle iterates to a common fixpoint, and only final values
stay memoised). Checked on nullable/FIRST of small grammars and on reachability in cyclic
graphs, against direct worklist computations."""

from __future__ import annotations

from types import ModuleType, SimpleNamespace
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rdsl.aspects import Aspect, flush, profiling, weave
from tests.framework.fixtures_loader import generate_and_import

GRAMMAR = """
Cfg ::= Rule*;
Rule ::= <Name> Alt*;
Alt ::= Sym*;
abstract Sym ::= <Name>;
Term : Sym;
NonTerm : Sym;
Graph ::= Vertex*;
Vertex ::= <Name> Edge*;
Edge ::= <Target>;
"""


@pytest.fixture(scope="module")
def nodes(tmp_path_factory: pytest.TempPathFactory) -> ModuleType:
    return generate_and_import(GRAMMAR, tmp_path_factory.mktemp("circ"), "attr_circ_nodes")


@pytest.fixture(scope="module")
def analysis(nodes: ModuleType) -> SimpleNamespace:
    n = nodes
    aspect = Aspect("tests.grammar_analysis")
    rule_named = aspect.inh("rule_named", on=n.NonTerm, params=1)

    @rule_named.equation(n.Cfg)
    def _(g: Any, child: Any, name: str) -> Any:
        return next((r for r in g.rule_list if r.name == name), None)

    @aspect.circular(n.Rule, bottom=False)
    def nullable(rule: Any) -> bool:
        return any(all(sym_nullable(s) for s in alt.sym_list) for alt in rule.alt_list)

    # On a cycle every attribute must be circular (JastAdd's rule): the symbol ones too.
    @aspect.circular(n.Sym, bottom=False)
    def sym_nullable(sym: Any) -> bool:
        return False

    @sym_nullable.equation(n.NonTerm)
    def _(sym: Any) -> bool:
        rule = rule_named(sym, sym.name)
        return rule is not None and nullable(rule)

    @aspect.circular(n.Rule, bottom=frozenset())
    def first(rule: Any) -> frozenset[str]:
        found: set[str] = set()
        for alt in rule.alt_list:
            for sym in alt.sym_list:
                found |= sym_first(sym)
                if not sym_nullable(sym):
                    break
        return frozenset(found)

    @aspect.circular(n.Sym, bottom=frozenset())
    def sym_first(sym: Any) -> frozenset[str]:
        return frozenset({sym.name})

    @sym_first.equation(n.NonTerm)
    def _(sym: Any) -> frozenset[str]:
        rule = rule_named(sym, sym.name)
        return first(rule) if rule is not None else frozenset()

    # reachability: a circular syn attribute and a circular inh one in one cycle
    vertex_named = aspect.inh("vertex_named", on=n.Vertex, params=1)

    @vertex_named.equation(n.Graph)
    def _(g: Any, child: Any, name: str) -> Any:
        return next((v for v in g.vertex_list if v.name == name), None)

    @aspect.circular(n.Vertex, bottom=frozenset())
    def reachable(v: Any) -> frozenset[str]:
        found: set[str] = set()
        for edge in v.edge_list:
            found.add(edge.target)
            found |= reach_via(edge)
        return frozenset(found)

    reach_via = aspect.inh("reach_via", on=n.Edge, circular=True, bottom=frozenset(),
                           params=0)

    @reach_via.equation(n.Vertex, child="edge_list")
    def _(v: Any, edge: Any) -> frozenset[str]:
        target = vertex_named(v, edge.target)
        return reachable(target) if target is not None else frozenset()

    weave(n, aspect)
    return SimpleNamespace(nullable=nullable, first=first, reachable=reachable,
                           reach_via=reach_via)


def grammar(n: ModuleType, rules: dict[str, list[list[str]]]) -> Any:
    """Upper-case symbols are nonterminals."""
    def sym(s: str) -> Any:
        return n.NonTerm(s) if s.isupper() else n.Term(s)
    return n.Cfg([n.Rule(name, [n.Alt([sym(s) for s in alt]) for alt in alts])
                      for name, alts in rules.items()])


def expected_nullable_first(rules: dict[str, list[list[str]]]) -> tuple[dict[str, bool],
                                                                        dict[str, set[str]]]:
    """The textbook worklist computation, as the oracle."""
    nullable = {r: False for r in rules}
    first: dict[str, set[str]] = {r: set() for r in rules}
    changed = True
    while changed:
        changed = False
        for r, alts in rules.items():
            for alt in alts:
                if not nullable[r] and all(s.isupper() and nullable.get(s, False) for s in alt):
                    nullable[r] = changed = True
                for s in alt:
                    add = first.get(s, set()) if s.isupper() else {s}
                    if not add <= first[r]:
                        first[r] |= add
                        changed = True
                    if not (s.isupper() and nullable.get(s, False)):
                        break
    return nullable, first


EXPRESSIONS = {
    "E": [["T", "E2"]],
    "E2": [["plus", "T", "E2"], []],
    "T": [["F", "T2"]],
    "T2": [["times", "F", "T2"], []],
    "F": [["lp", "E", "rp"], ["id"]],
    "S": [["A", "B", "x"]],
    "A": [["B"], ["a"], []],      # A and B are mutually recursive and nullable
    "B": [["A", "b"], ["A"]],
}


def test_nullable_and_first_of_a_small_grammar(nodes: ModuleType, analysis: Any) -> None:
    tree = grammar(nodes, EXPRESSIONS)
    want_nullable, want_first = expected_nullable_first(EXPRESSIONS)
    rules = {r.name: r for r in tree.rule_list}
    assert {name: analysis.nullable(r) for name, r in rules.items()} == want_nullable
    assert {name: set(analysis.first(r)) for name, r in rules.items()} == want_first
    assert analysis.first(rules["E"]) == {"lp", "id"}
    assert analysis.first(rules["S"]) == {"a", "b", "x"}


def test_values_of_a_cycle_are_final_once_memoised(nodes: ModuleType, analysis: Any) -> None:
    """Demanding the outer rule first must leave correct (final) values for the inner ones."""
    tree = grammar(nodes, {"A": [["B", "a"]], "B": [["C", "b"], ["A"]], "C": [["A", "c"], []]})
    rules = {r.name: r for r in tree.rule_list}
    want = expected_nullable_first({"A": [["B", "a"]], "B": [["C", "b"], ["A"]],
                                    "C": [["A", "c"], []]})[1]
    assert want == {"A": {"b"}, "B": {"b"}, "C": {"b"}}
    assert analysis.first(rules["A"]) == {"b"}   # C is nullable, so b can start B, B A
    with profiling() as profile:
        values = {name: analysis.first(r) for name, r in rules.items()}
    assert values == want
    first_row = next(row for row in profile.table() if row[0].endswith(".first"))
    assert first_row[1] == 0 and first_row[2] == 3    # all three were memoised, final


def test_reachability_in_a_cyclic_graph(nodes: ModuleType, analysis: Any) -> None:
    n = nodes
    graph = n.Graph([
        n.Vertex("a", [n.Edge("b")]),
        n.Vertex("b", [n.Edge("c"), n.Edge("d")]),
        n.Vertex("c", [n.Edge("a")]),
        n.Vertex("d", []),
        n.Vertex("e", [n.Edge("e")]),
        n.Vertex("f", [n.Edge("a"), n.Edge("nowhere")]),
    ])
    vertices = {v.name: v for v in graph.vertex_list}
    got = {name: set(analysis.reachable(v)) for name, v in vertices.items()}
    assert got == {"a": {"a", "b", "c", "d"}, "b": {"a", "b", "c", "d"},
                   "c": {"a", "b", "c", "d"}, "d": set(), "e": {"e"},
                   "f": {"a", "b", "c", "d", "nowhere"}}
    edge_to_d = vertices["b"].edge_list[1]
    assert analysis.reach_via(edge_to_d) == frozenset()    # the inherited circular one


def closure(edges: dict[str, list[str]], start: str) -> set[str]:
    seen: set[str] = set()
    todo = list(edges.get(start, []))
    while todo:
        v = todo.pop()
        if v not in seen:
            seen.add(v)
            todo.extend(edges.get(v, []))
    return seen


graphs = st.dictionaries(st.sampled_from("abcdefg"),
                         st.lists(st.sampled_from("abcdefgh"), max_size=3), min_size=1)


@settings(max_examples=80, deadline=None)
@given(graphs, st.randoms(use_true_random=False))
def test_reachability_agrees_with_a_graph_search(nodes: ModuleType, analysis: Any,
                                                edges: dict[str, list[str]],
                                                rng: Any) -> None:
    graph = nodes.Graph([nodes.Vertex(v, [nodes.Edge(t) for t in ts]) for v, ts in edges.items()])
    order = list(graph.vertex_list)
    rng.shuffle(order)                        # demand order must not matter
    for v in order:
        assert analysis.reachable(v) == closure(edges, v.name)
    flush(graph)
    for v in reversed(order):
        assert analysis.reachable(v) == closure(edges, v.name)


@settings(max_examples=60, deadline=None)
@given(st.dictionaries(st.sampled_from("ABCD"),
                       st.lists(st.lists(st.sampled_from("ABCDxyz"), max_size=3), max_size=3),
                       min_size=1))
def test_nullable_and_first_agree_with_the_worklist(nodes: ModuleType, analysis: Any,
                                                    rules: dict[str, list[list[str]]]) -> None:
    tree = grammar(nodes, rules)
    want_nullable, want_first = expected_nullable_first(rules)
    for r in reversed(tree.rule_list):
        assert analysis.nullable(r) == want_nullable[r.name]
        assert analysis.first(r) == want_first[r.name]


def test_a_20000_deep_chain_of_circular_attributes(tmp_path_factory: pytest.TempPathFactory
                                                    ) -> None:
    n = generate_and_import("Chain ::= Link; Link ::= <Mark:bool> [Next:Link];",
                            tmp_path_factory.mktemp("circ_chain"), "attr_circ_chain_nodes")
    aspect = Aspect("tests.marked_ahead")

    @aspect.circular(n.Link, bottom=False)
    def marked_ahead(link: Any) -> bool:
        return bool(link.mark) or (link.next is not None and marked_ahead(link.next))

    weave(n, aspect)
    last = link = n.Link(True, None)
    for _ in range(20_000):
        link = n.Link(False, link)
    n.Chain(link)
    assert marked_ahead(link) is True
    with profiling() as profile:
        assert marked_ahead(last.parent.parent) is True     # final values, memoised
    assert profile.table()[0][1:3] == (0, 1)
