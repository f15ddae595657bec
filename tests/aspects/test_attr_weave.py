"""Weave-time checks: every problem is found before any tree exists, all of them are reported
in one WeaveError, each naming the aspect module and the line of the declaration or
equation, and a failing weave installs nothing."""

from __future__ import annotations

import inspect
from pathlib import Path
from types import ModuleType
from typing import Any

import pytest

from rdsl.aspects import Aspect, AttributeEvaluationError, WeaveError, weave
from rdsl.ast_spec.node import Node
from tests.framework.fixtures_loader import generate_and_import

GRAMMAR = """
Program ::= Block /Lib:Decl*/;
Block ::= Stmt*;
abstract Stmt;
Decl : Stmt ::= <Name> [Init:Expr];
Assign : Stmt ::= <Target> Value:Expr;
abstract Expr;
Num : Expr ::= <Digits:int>;
Ref : Expr ::= <Name>;
Orphan ::= Ref;
"""


@pytest.fixture(scope="module")
def nodes(tmp_path_factory: pytest.TempPathFactory) -> ModuleType:
    return generate_and_import(GRAMMAR, tmp_path_factory.mktemp("weave"), "attr_weave_nodes")


@pytest.fixture
def fresh_nodes(tmp_path: Path, request: pytest.FixtureRequest) -> ModuleType:
    """A node module no earlier weave touched (for the checks of the grammar's NTAs)."""
    return generate_and_import(GRAMMAR, tmp_path, f"attr_weave_fresh_{request.node.name}")


def here() -> int:
    """The line number of the caller's next line."""
    frame = inspect.currentframe()
    assert frame is not None and frame.f_back is not None
    return frame.f_back.f_lineno + 1


def with_lib(n: ModuleType, aspect: Aspect) -> None:
    """The grammar's NTA, so that only the problem under test is reported."""

    @aspect.nta(n.Program)
    def lib(p: Any) -> Any:
        return n.List([])  # pragma: no cover - never evaluated


def weave_problems(n: ModuleType, *aspects: Aspect) -> list[str]:
    with pytest.raises(WeaveError) as caught:
        weave(n, *aspects)
    assert str(caught.value).startswith(f"{len(caught.value.problems)} problem")
    return [str(p) for p in caught.value.problems]


def line_of(fn: Any) -> int:
    return int(fn.__code__.co_firstlineno)


def test_a_clean_weave_passes(nodes: ModuleType) -> None:
    aspect = Aspect("tests.clean")
    with_lib(nodes, aspect)
    language = weave(nodes, aspect)
    assert "lib" in language.attributes and language.attribute("lib").kind == "nta"


def test_name_clashes_with_children_tokens_and_node_members(nodes: ModuleType) -> None:
    n = nodes
    aspect = Aspect("tests.clashes")
    with_lib(n, aspect)

    name_line = here()
    @aspect.syn(n.Stmt)
    def name(s: Any) -> str:          # the token `name` of Decl
        return ""

    @aspect.syn(n.Assign)
    def value(s: Any) -> str:         # the child `value` of Assign
        return ""

    parent_line = here()
    @aspect.syn(n.Expr)
    def parent(e: Any) -> str:        # a member of every node
        return ""

    problems = weave_problems(n, aspect)
    assert len(problems) == 3
    assert "`name` clashes with the token `name` of Decl" in problems[0]
    assert f"test_attr_weave.py:{name_line}:" in problems[0]
    assert "(aspect tests.clashes, line" in problems[0]
    assert "`value` clashes with the child `value` of Assign" in problems[1]
    assert "`parent` clashes with the member `parent` of every node" in problems[2]
    assert f"line {parent_line})" in problems[2]


def test_unknown_attribute_child_and_misplaced_equations(nodes: ModuleType) -> None:
    n = nodes
    aspect = Aspect("tests.unknown")
    with_lib(n, aspect)

    @aspect.syn(n.Expr)
    def constant(e: Any) -> bool:
        return False

    @constant.equation(n.Decl)        # Decl is no Expr
    def misplaced(d: Any) -> bool:
        return True

    env = aspect.inh("env", on=n.Num)

    @env.equation(n.Program)
    def top(p: Any, child: Any) -> dict[str, Any]:
        return {}

    @env.equation(n.Decl, child="body")   # Decl has no child `body`
    def no_body(d: Any, child: Any) -> dict[str, Any]:
        return {}

    @aspect.eq("typo_attribute", n.Num)
    def unknown(e: Any) -> int:
        return 0

    problems = weave_problems(n, aspect)
    assert len(problems) == 3, problems
    assert f":{line_of(misplaced)}: equation for `constant` on Decl, which is not a Expr" in (
        problems[0])
    assert f":{line_of(no_body)}: equation for `env` on Decl names unknown child `body`" in (
        problems[1])
    assert "its children: init" in problems[1]
    assert f":{line_of(unknown)}: equation for unknown attribute `typo_attribute`" in problems[2]


def test_duplicate_equations_and_declarations(nodes: ModuleType) -> None:
    n = nodes
    aspect = Aspect("tests.duplicates")
    with_lib(n, aspect)

    @aspect.syn(n.Expr)
    def folded(e: Any) -> int:
        return 0

    @folded.equation(n.Num)
    def first(e: Any) -> int:
        return 1

    @folded.equation(n.Num)
    def second(e: Any) -> int:
        return 2

    scope = aspect.inh("scope", on=n.Num)

    @scope.equation(n.Program)
    def all_children(p: Any, child: Any) -> str:
        return "top"

    @scope.equation(n.Decl, child="init")
    def init_one(d: Any, child: Any) -> str:
        return "init"

    @scope.equation(n.Decl, child="Init")          # the same child, by component name
    def init_two(d: Any, child: Any) -> str:
        return "init again"

    other = Aspect("tests.duplicates_elsewhere")
    declared_at = here()
    other.inh("scope", on=n.Num)

    problems = weave_problems(n, aspect, other)
    assert len(problems) == 3, problems
    assert f":{line_of(second)}: second equation for `folded` on Num (the first is at " in (
        problems[0])
    assert f"test_attr_weave.py:{line_of(first)})" in problems[0]
    assert f":{line_of(init_two)}: second equation for `scope` on Decl, child `Init`" in (
        problems[1])
    assert f"tests.duplicates_elsewhere, line {declared_at})" in problems[2]
    assert "attribute `scope` is declared twice: also at" in problems[2]


def test_parameter_counts_must_agree(nodes: ModuleType) -> None:
    n = nodes
    aspect = Aspect("tests.arity")
    with_lib(n, aspect)

    @aspect.syn(n.Expr)
    def scaled(e: Any, factor: int) -> int:
        return 0

    @scaled.equation(n.Num)
    def forgot_factor(e: Any) -> int:
        return 1

    lookup = aspect.inh("lookup", on=n.Num)

    @lookup.equation(n.Program)
    def by_name(p: Any, child: Any, name: str) -> None:
        return None

    @lookup.equation(n.Block)
    def no_name(b: Any, child: Any) -> None:
        return None

    problems = weave_problems(n, aspect)
    assert len(problems) == 2, problems
    assert f":{line_of(forgot_factor)}: equation for `scaled` on Num takes 0 parameter" in (
        problems[0])
    assert f":{line_of(no_name)}: equation for `lookup` on Block takes 0 parameter" in (
        problems[1])


def test_inherited_attribute_without_equation_above_some_node(nodes: ModuleType) -> None:
    n = nodes
    aspect = Aspect("tests.missing_inh")
    with_lib(n, aspect)
    declared_at = here()
    depth = aspect.inh("depth", on=n.Expr)

    @depth.equation(n.Decl, child="init")
    def _(d: Any, child: Any) -> int:
        return 1

    problems = weave_problems(n, aspect)
    # Num/Ref under Assign reach Program with no equation; Ref under Orphan reaches Orphan
    assert len(problems) == 2, problems
    assert all(f"test_attr_weave.py:{declared_at}:" in p for p in problems)
    assert ("inherited attribute `depth` can be demanded by Ref with no equation on any "
            "ancestor along Program.block > Block.stmt_list > Assign.value > Ref "
            "(Program is a root)") in problems[0]
    assert "(Orphan is a root)" in problems[1]
    assert "Orphan.ref > Ref" in problems[1]


def test_an_equation_high_enough_satisfies_the_check(nodes: ModuleType) -> None:
    n = nodes
    aspect = Aspect("tests.enough_inh")
    with_lib(n, aspect)
    depth = aspect.inh("depth", on=Node)   # Program, a root, may demand it: no problem

    @depth.equation(n.Program)
    def _(p: Any, child: Any) -> int:
        return 0

    @depth.equation(n.Orphan)
    def _(o: Any, child: Any) -> int:
        return 0

    weave(n, aspect)
    assert depth(n.Orphan(n.Ref("x")).ref) == 0


def test_grammar_nta_without_attribute_and_bad_contributions(fresh_nodes: ModuleType) -> None:
    n = fresh_nodes
    aspect = Aspect("tests.nta_missing")

    @aspect.syn(n.Expr)
    def plain(e: Any) -> int:
        return 0

    @aspect.contribute("nowhere", n.Ref)
    def to_unknown(r: Any) -> str:
        return ""

    @aspect.contribute("plain", n.Ref)
    def to_non_collection(r: Any) -> str:
        return ""

    problems = weave_problems(n, aspect)
    assert len(problems) == 3, problems
    # Problems sort by file, then line: the node module and this test file may sort either
    # way round (they live in different folders), so look each one up.
    nta, unknown, non_collection = (
        next(p for p in problems if text in p) for text in (
            "NTA component /Lib:Decl/ of Program has no woven `nta` attribute `lib`",
            f":{line_of(to_unknown)}: contribution to unknown attribute `nowhere`",
            f":{line_of(to_non_collection)}: contribution to non-collection attribute"))
    assert problems.index(unknown) < problems.index(non_collection)  # same file: by line
    assert len({nta, unknown, non_collection}) == 3


def test_a_failing_weave_installs_nothing(fresh_nodes: ModuleType) -> None:
    n = fresh_nodes
    aspect = Aspect("tests.failing_weave")

    @aspect.syn(n.Num)
    def never_installed(e: Any) -> int:
        return 0

    with pytest.raises(WeaveError):
        weave(n, aspect)                      # the grammar's NTA `lib` is missing
    assert not hasattr(n.Num, "never_installed")
    with pytest.raises(AttributeEvaluationError, match="before its aspect was woven"):
        never_installed(n.Num(1))
    with_lib(n, aspect)
    weave(n, aspect)
    assert never_installed(n.Num(1)) == 0
    later = Aspect("tests.later_weave")            # the NTA of the earlier weave counts

    @later.syn(n.Num)
    def added_later(e: Any) -> int:
        return 1

    weave(n, later)
    assert added_later(n.Num(1)) == 1


def test_weave_rejects_what_is_not_an_aspect(nodes: ModuleType) -> None:
    with pytest.raises(TypeError, match="neither an Aspect nor a module"):
        weave(nodes, object())
    with pytest.raises(TypeError, match="not a generated node module"):
        weave(inspect, Aspect("tests.empty"))


def test_equations_by_name_belong_to_the_aspect_that_gives_them(nodes: ModuleType) -> None:
    n = nodes
    base = Aspect("tests.by_name_base")
    with_lib(n, base)

    @base.syn(n.Expr)
    def shown(e: Any) -> str:
        return "expr"

    refinement = Aspect("tests.by_name_refinement")

    @refinement.eq("shown", n.Num)
    def _(e: Any) -> str:
        return f"number {e.digits}"

    weave(n, base)
    assert shown(n.Num(3)) == "expr"
    weave(n, base, refinement)
    assert shown(n.Num(3)) == "number 3" and shown(n.Ref("r")) == "expr"


def test_misused_equations_and_declarations(nodes: ModuleType) -> None:
    n = nodes
    aspect = Aspect("tests.misused")
    with_lib(n, aspect)
    tally = aspect.coll("tally", on=n.Program, initial=list, add=list.append)

    @aspect.syn(n.Expr)
    def plain(e: Any) -> int:
        return 0

    @aspect.eq("tally", n.Num)
    def to_coll(e: Any) -> int:
        return 1

    @aspect.eq("plain", n.Num, child="digits")
    def with_child(e: Any) -> int:
        return 1

    not_a_node_line = here()
    aspect.inh("sideways", on=int)

    problems = weave_problems(n, aspect)
    assert len(problems) == 3, problems
    assert f":{line_of(to_coll)}: `tally` is a collection: give contributions" in problems[0]
    assert f":{line_of(with_child)}: `plain` is not inherited: its equations take no child" in (
        problems[1])
    assert f":{not_a_node_line}: attribute `sideways` is declared on <class 'int'>" in (
        problems[2])
    assert tally.attribute.kind == "coll"
