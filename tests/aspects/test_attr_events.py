"""Profiling events (issue 10): start/end/hit events in order, fixpoint iteration counts per
circular attribute, and the tree dump with NTAs and chosen attribute values."""

from __future__ import annotations

from types import ModuleType
from typing import Any

import pytest

from rdsl.aspects import Aspect, Language, dump, profiling
from tests.framework.fixtures_loader import generate_and_import

GRAMMAR = """
Graph ::= Vertex*;
Vertex ::= <Name> Edge*;
Edge ::= <Target>;
"""


@pytest.fixture(scope="module")
def nodes(tmp_path_factory: pytest.TempPathFactory) -> ModuleType:
    return generate_and_import(GRAMMAR, tmp_path_factory.mktemp("ev"), "events_nodes")


def test_events_fixpoints_and_dump(nodes: ModuleType) -> None:
    n = nodes
    aspect = Aspect("tests.events")
    vertex = aspect.inh("vertex", on=n.Edge, params=1)

    @vertex.equation(n.Graph)
    def _(graph: Any, child: Any, name: str) -> Any:
        return next(v for v in graph.vertex_list if v.name == name)

    @aspect.circular(n.Vertex, bottom=frozenset())
    def reach(v: Any) -> frozenset[str]:
        found: set[str] = set()
        for edge in v.edge_list:
            target = vertex(edge, edge.target)
            found |= {target.name} | reach(target)
        return frozenset(found)

    @aspect.syn(n.Vertex)
    def reached(v: Any) -> tuple[str, ...]:
        return tuple(sorted(reach(v)))

    @aspect.nta(n.Vertex)
    def loop(v: Any) -> Any:
        return n.Edge(v.name)

    language = Language(n, aspect)
    g = n.Graph([n.Vertex("a", [n.Edge("b")]), n.Vertex("b", [n.Edge("a")])])
    with language, profiling(events=True) as profile:
        assert reach(g.vertex_list[0]) == {"a", "b"}
        assert reach(g.vertex_list[0]) == {"a", "b"}
        loop(g.vertex_list[1])
    events = profile.events
    assert events is not None
    kinds = [(k, name.rsplit(".", 1)[1], node) for k, name, node, _ in events]
    assert kinds[0] == ("start", "reach", "Vertex")
    assert ("start", "vertex", "Graph") in kinds and ("end", "vertex", "Graph") in kinds
    assert kinds[-3:] == [("hit", "reach", "Vertex"), ("start", "loop", "Vertex"),
                          ("end", "loop", "Vertex")]
    assert [k for k, _, _ in kinds].count("start") == [k for k, _, _ in kinds].count("end")
    assert [t for *_, t in events] == sorted(t for *_, t in events)
    assert profile.fixpoints() == {"tests.events.reach": [3]}
    assert ("fixpoint", "reach", "3") in kinds
    with language:
        text = dump(g, reached)
    assert text.splitlines() == [
        "Graph",
        "  vertex_list: List",
        "    Vertex name='a' reached=('a', 'b')",
        "      edge_list: List",
        "        Edge target='b'",
        "    Vertex name='b' reached=('a', 'b')",
        "      edge_list: List",
        "        Edge target='a'",
        "      /loop/: Edge target='b'",
    ]
