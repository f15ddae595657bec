"""Nonterminal attributes: computed subtrees with parent links, memoised, attributable like
parsed subtrees (inherited attributes reach into them), dropped by flush."""

from __future__ import annotations

from types import ModuleType, SimpleNamespace
from typing import Any

import pytest

from rdsl.aspects import Aspect, AttributeEvaluationError, flush, weave
from rdsl.ast_spec.node import List, Node
from tests.framework.fixtures_loader import generate_and_import

GRAMMAR = """
Program ::= Decl* Use* /Builtin:Decl*/;
Decl ::= <Name>;
Use ::= <Name>;
"""


@pytest.fixture(scope="module")
def nodes(tmp_path_factory: pytest.TempPathFactory) -> ModuleType:
    return generate_and_import(GRAMMAR, tmp_path_factory.mktemp("nta"), "attr_nta_nodes")


@pytest.fixture(scope="module")
def lang(nodes: ModuleType) -> SimpleNamespace:
    n = nodes
    aspect = Aspect("tests.builtins")
    built: list[Any] = []

    @aspect.nta(n.Program)
    def builtin(p: Any) -> List[Any]:
        built.append(p)
        return List([n.Decl("print"), n.Decl("len")])

    @aspect.nta(n.Decl)
    def shadow(d: Any, suffix: str) -> Any:          # a parameterised NTA, not in the grammar
        return n.Use(d.name + suffix)

    origin = aspect.inh("origin", on=Node)

    @origin.equation(n.Program, child="decl_list")
    def _(p: Any, child: Any) -> str:
        return "user"

    @origin.equation(n.Program, child="builtin")
    def _(p: Any, child: Any) -> str:
        return f"builtin #{child.child_index}"

    @origin.equation(n.Program, child="use_list")
    def _(p: Any, child: Any) -> str:
        return "use"

    @origin.equation(n.Decl, child="shadow")
    def _(d: Any, child: Any) -> str:
        return f"shadow of {d.name}"

    @aspect.syn(n.Use)
    def decl(u: Any) -> Any:
        program = u.root()
        return next((d for d in [*program.decl_list, *builtin(program)] if d.name == u.name),
                    None)

    weave(n, aspect)
    return SimpleNamespace(builtin=builtin, shadow=shadow, origin=origin, decl=decl,
                           built=built)


def test_an_nta_is_a_subtree_under_its_node(nodes: ModuleType, lang: Any) -> None:
    tree = nodes.Program([nodes.Decl("x")], [nodes.Use("len"), nodes.Use("x")])
    builtins = lang.builtin(tree)
    assert isinstance(builtins, List) and builtins.parent is tree
    assert [d.parent for d in builtins] == [builtins, builtins]
    assert [d.root() for d in builtins] == [tree, tree]
    assert tree.builtin() is builtins and lang.built == [tree]      # memoised
    assert builtins not in tree.children()                          # parsed children only


def test_attributes_on_nta_nodes(nodes: ModuleType, lang: Any) -> None:
    tree = nodes.Program([nodes.Decl("x")], [nodes.Use("len"), nodes.Use("x")])
    length, x = tree.use_list
    assert lang.decl(length) is lang.builtin(tree)[1] and lang.decl(x) is tree.decl_list[0]
    assert [lang.origin(d) for d in lang.builtin(tree)] == ["builtin #0", "builtin #1"]
    assert lang.origin(tree.decl_list[0]) == "user"
    shadow = lang.shadow(tree.decl_list[0], "'")
    assert shadow.name == "x'" and shadow.parent is tree.decl_list[0]
    assert lang.origin(shadow) == "shadow of x"
    assert lang.decl(shadow) is None                                # attributable, too
    assert lang.shadow(tree.decl_list[0], "'") is shadow
    assert lang.shadow(tree.decl_list[0], "2") is not shadow


def test_flush_drops_nta_values(nodes: ModuleType, lang: Any) -> None:
    tree = nodes.Program([], [])
    first = lang.builtin(tree)
    flush(tree)
    second = lang.builtin(tree)
    assert second is not first and second.parent is tree and second.tree_equal(first)


def test_an_nta_must_build_a_fresh_subtree(tmp_path_factory: pytest.TempPathFactory) -> None:
    n = generate_and_import("Program ::= Decl*; Decl ::= <Name>;",
                            tmp_path_factory.mktemp("nta2"), "attr_nta_plain_nodes")
    aspect = Aspect("tests.bad_nta")
    shared = n.Program([n.Decl("taken")])

    @aspect.nta(n.Decl)
    def stolen(d: Any) -> Any:
        return shared.decl_list[0]

    weave(n, aspect)
    with pytest.raises(AttributeEvaluationError, match="already has a parent"):
        stolen(n.Decl("y"))
