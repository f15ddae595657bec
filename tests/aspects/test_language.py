"""Language objects (issue 10): weaves scoped to a `Language`, languages and variants side by
side in one process, the default language over every `weave`, and `refine`."""

from __future__ import annotations

from types import ModuleType
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rdsl.aspects import Aspect, AttributeEvaluationError, Language, WeaveError, weave
from rdsl.ast_spec.node import Node
from tests.framework.fixtures_loader import generate_and_import

EXPR = """
abstract Expr;
Num : Expr ::= <N:int>;
Add : Expr ::= Left:Expr Right:Expr;
Neg : Expr ::= Expr;
Top ::= Expr;
"""

TREE = """
Forest ::= Tree*;
Tree ::= <Name> Tree*;
"""


@pytest.fixture(scope="module")
def ex(tmp_path_factory: pytest.TempPathFactory) -> ModuleType:
    return generate_and_import(EXPR, tmp_path_factory.mktemp("lang"), "lang_expr_nodes")


@pytest.fixture(scope="module")
def tr(tmp_path_factory: pytest.TempPathFactory) -> ModuleType:
    return generate_and_import(TREE, tmp_path_factory.mktemp("lang"), "lang_tree_nodes")


def test_defect3_a_second_weave_keeps_the_first_languages_equations(
        ex: ModuleType, tr: ModuleType) -> None:
    """A generic `size` aspect woven into two languages, each with its own extra equation:
    the second weave used to replace the one evaluator, so the first language lost its
    equation (a count of 4 instead of 202)."""
    generic = Aspect("tests.lang.generic")

    @generic.syn(Node)
    def size(node: Any) -> int:
        return 1 + sum(size(kid) for kid in node.children())

    expr_extra = Aspect("tests.lang.expr_extra")

    @expr_extra.eq("size", ex.Num)
    def _(num: Any) -> int:
        return int(num.n)            # a literal counts as its value

    tree_extra = Aspect("tests.lang.tree_extra")

    @tree_extra.eq("size", tr.Tree)
    def _(tree: Any) -> int:
        return 10 + sum(size(kid) for kid in tree.tree_list)

    weave(ex, generic, expr_extra)
    expr = ex.Top(ex.Add(ex.Num(100), ex.Num(100)))
    assert size(expr) == 202
    weave(tr, generic, tree_extra)
    forest = tr.Forest([tr.Tree("a", [tr.Tree("b", [])])])
    assert size(forest) == 1 + 1 + 20        # Forest, its List, two trees
    assert size(ex.Top(ex.Add(ex.Num(100), ex.Num(100)))) == 202


def base_aspect(ex: ModuleType, label: str) -> Aspect:
    aspect = Aspect(f"tests.lang.{label}")

    @aspect.syn(ex.Expr)
    def value(e: Any) -> int:
        raise NotImplementedError

    @value.equation(ex.Num)
    def _(e: Any) -> int:
        return int(e.n)

    @value.equation(ex.Add)
    def _(e: Any) -> int:
        return int(value(e.left) + value(e.right))

    @value.equation(ex.Neg)
    def _(e: Any) -> int:
        return -int(value(e.expr))

    depth = aspect.inh("depth", on=ex.Expr)

    @depth.equation(ex.Top)
    def _(top: Any, child: Any) -> int:
        return 0

    @depth.equation(ex.Add)
    def _(add: Any, child: Any) -> int:
        return int(depth(add)) + 1

    @depth.equation(ex.Neg)
    def _(neg: Any, child: Any) -> int:
        return int(depth(neg)) + 1

    aspect.value = value  # type: ignore[attr-defined]
    aspect.depth = depth  # type: ignore[attr-defined]
    return aspect


def saturating(ex: ModuleType) -> Aspect:
    """An extension: `value` of an Add saturates at 10 (refines the base equation), and a
    Num below depth 2 counts double."""
    ext = Aspect("tests.lang.saturating")

    @ext.refine("value", ex.Add)
    def _(refined: Any, e: Any) -> int:
        return min(10, int(refined(e)))

    @ext.refine("value", ex.Num)
    def _(refined: Any, e: Any) -> int:
        return int(refined(e)) * (2 if e.depth() < 2 else 1)

    return ext


@st.composite
def exprs(draw: st.DrawFn, depth: int = 0) -> Any:
    kind = draw(st.sampled_from(["num", "add", "neg"] if depth < 5 else ["num"]))
    if kind == "num":
        return ("num", draw(st.integers(-5, 9)))
    if kind == "neg":
        return ("neg", draw(exprs(depth + 1)))
    return ("add", draw(exprs(depth + 1)), draw(exprs(depth + 1)))


def build(ex: ModuleType, spec: Any) -> Any:
    if spec[0] == "num":
        return ex.Num(spec[1])
    if spec[0] == "neg":
        return ex.Neg(build(ex, spec[1]))
    return ex.Add(build(ex, spec[1]), build(ex, spec[2]))


def plain(spec: Any) -> int:
    if spec[0] == "num":
        return int(spec[1])
    if spec[0] == "neg":
        return -plain(spec[1])
    return plain(spec[1]) + plain(spec[2])


def saturated(spec: Any, depth: int = 0) -> int:
    if spec[0] == "num":
        return int(spec[1]) * (2 if depth < 2 else 1)
    if spec[0] == "neg":
        return -saturated(spec[1], depth + 1)
    return min(10, saturated(spec[1], depth + 1) + saturated(spec[2], depth + 1))


@pytest.fixture(scope="module")
def variants(ex: ModuleType) -> tuple[Language, Language, Aspect]:
    base = base_aspect(ex, "base")
    return (Language(ex, base, name="base"), Language(ex, base, saturating(ex), name="sat"),
            base)


@settings(max_examples=60, deadline=None)
@given(specs=st.lists(exprs(), min_size=1, max_size=4), order=st.lists(st.booleans(),
                                                                         max_size=12))
def test_two_variants_of_one_language_are_isolated(
        ex: ModuleType, variants: tuple[Language, Language, Aspect], specs: list[Any],
        order: list[bool]) -> None:
    """Hypothesis: trees evaluated under the base and the extended variant, in any
    interleaving, each give their own language's answer (no equation or cache leaks)."""
    base, sat, aspect = variants
    value = aspect.value  # type: ignore[attr-defined]
    trees = [(spec, ex.Top(build(ex, spec)), ex.Top(build(ex, spec))) for spec in specs]
    for step, use_base in enumerate(order or [True, False]):
        spec, base_tree, sat_tree = trees[step % len(trees)]
        if use_base:
            with base:
                assert value(base_tree.expr) == plain(spec)
        else:
            with sat:
                assert value(sat_tree.expr) == saturated(spec)
                assert sat_tree.expr.value() == saturated(spec)   # the method too
    for spec, base_tree, sat_tree in trees:
        with sat:
            assert value(sat_tree.expr) == saturated(spec)
        with base:
            assert value(base_tree.expr) == plain(spec)


def test_languages_nest_and_an_attribute_outside_the_language_is_named(
        ex: ModuleType, variants: tuple[Language, Language, Aspect]) -> None:
    base, sat, aspect = variants
    other = Aspect("tests.lang.other")

    @other.syn(ex.Expr)
    def doubled(e: Any) -> int:
        return 2 * int(aspect.value(e))  # type: ignore[attr-defined]

    both = Language(ex, aspect, other, name="both")
    tree = ex.Top(ex.Add(ex.Num(3), ex.Num(4)))
    with both:
        assert doubled(tree.expr) == 14
        with sat:
            inner = ex.Top(ex.Num(1))
            assert aspect.value(inner.expr) == 2  # type: ignore[attr-defined]
            with pytest.raises(AttributeEvaluationError) as caught:
                doubled(inner.expr)
        assert doubled(ex.Top(ex.Num(5)).expr) == 10
    message = str(caught.value)
    assert "tests.lang.other.doubled" in message and "is not part of sat" in message
    assert "Num (path Top.expr)" in message


def test_refine_errors_name_the_refinement(ex: ModuleType) -> None:
    base = base_aspect(ex, "refine_errors")
    bad = Aspect("tests.lang.bad_refine")

    @bad.refine("value", ex.Top)
    def _(refined: Any, top: Any) -> int:
        return 0

    @bad.refine("nothing", ex.Num)
    def _(refined: Any, num: Any) -> int:
        return 0

    with pytest.raises(WeaveError) as caught:
        Language(ex, base, bad)
    messages = [p.message for p in caught.value.problems]
    assert any("refinement of `value` on Top: no woven aspect declares an equation there"
               in m for m in messages)
    assert any("refinement of unknown attribute `nothing`" in m for m in messages)


def test_refinements_chain_in_weave_order(ex: ModuleType) -> None:
    base = base_aspect(ex, "chain")
    plus_one = Aspect("tests.lang.plus_one")

    @plus_one.refine("value", ex.Num)
    def _(refined: Any, e: Any) -> int:
        return int(refined(e)) + 1

    times_ten = Aspect("tests.lang.times_ten")

    @times_ten.refine("value", ex.Num)
    def _(refined: Any, e: Any) -> int:
        return int(refined(e)) * 10

    with Language(ex, base, plus_one, times_ten):
        assert base.value(ex.Top(ex.Num(2)).expr) == 30  # type: ignore[attr-defined]
    with Language(ex, base, times_ten, plus_one):
        assert base.value(ex.Top(ex.Num(2)).expr) == 21  # type: ignore[attr-defined]


def test_an_attribute_demanded_before_weaving_says_not_woven_yet(ex: ModuleType) -> None:
    aspect = Aspect("tests.lang.unwoven")

    @aspect.syn(ex.Expr)
    def never(e: Any) -> int:
        return 0

    with pytest.raises(AttributeEvaluationError) as caught:
        never(ex.Top(ex.Num(1)).expr)
    message = str(caught.value)
    assert "tests.lang.unwoven.never" in message and "is not woven yet" in message
    assert "Num (path Top.expr)" in message
