"""Property: on random trees, memoised attribute values do not depend on the order of
demands, equal the values after a flush, and equal a direct (uncached) interpreter."""

from __future__ import annotations

from types import ModuleType, SimpleNamespace
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rdsl.aspects import Aspect, flush, weave
from rdsl.ast_spec.node import Node
from tests.framework.fixtures_loader import generate_and_import

GRAMMAR = """
Prog ::= Exp;
abstract Exp;
Num : Exp ::= <V:int>;
Var : Exp ::= <Name>;
Add : Exp ::= Left:Exp Right:Exp;
Let : Exp ::= <Name> Bound:Exp Body:Exp;
"""


@pytest.fixture(scope="module")
def nodes(tmp_path_factory: pytest.TempPathFactory) -> ModuleType:
    return generate_and_import(GRAMMAR, tmp_path_factory.mktemp("prop"), "attr_prop_nodes")


@pytest.fixture(scope="module")
def lang(nodes: ModuleType) -> SimpleNamespace:
    n = nodes
    aspect = Aspect("tests.lets")
    binding = aspect.inh("binding", on=Node, params=1)

    @binding.equation(n.Prog)
    def _(p: Any, child: Any, name: str) -> int:
        return 0

    @binding.equation(n.Let, child="body")
    def _(let: Any, child: Any, name: str) -> int:
        return value(let.bound) if name == let.name else binding(let, name)

    @aspect.syn(n.Exp)
    def value(e: Any) -> int:
        return int(e.v)

    @value.equation(n.Var)
    def _(e: Any) -> int:
        return int(binding(e, e.name))

    @value.equation(n.Add)
    def _(e: Any) -> int:
        return int(value(e.left) + value(e.right))

    @value.equation(n.Let)
    def _(e: Any) -> int:
        return int(value(e.body))

    depth = aspect.inh("depth", on=Node, params=0)

    @depth.equation(n.Prog)
    def _(p: Any, child: Any) -> int:
        return 0

    @depth.equation(n.Let)
    def _(let: Any, child: Any) -> int:
        return depth(let) + 1

    weave(n, aspect)
    return SimpleNamespace(value=value, binding=binding, depth=depth)


Spec = Any
names = st.sampled_from("xyz")
specs = st.recursive(
    st.one_of(st.tuples(st.just("num"), st.integers(-5, 5)), st.tuples(st.just("var"), names)),
    lambda inner: st.one_of(st.tuples(st.just("add"), inner, inner),
                            st.tuples(st.just("let"), names, inner, inner)),
    max_leaves=25)


def build(n: ModuleType, spec: Spec) -> Any:
    kind = spec[0]
    if kind == "num":
        return n.Num(spec[1])
    if kind == "var":
        return n.Var(spec[1])
    if kind == "add":
        return n.Add(build(n, spec[1]), build(n, spec[2]))
    return n.Let(spec[1], build(n, spec[2]), build(n, spec[3]))


def interpret(spec: Spec, env: dict[str, int]) -> int:
    kind = spec[0]
    if kind == "num":
        return int(spec[1])
    if kind == "var":
        return env.get(spec[1], 0)
    if kind == "add":
        return interpret(spec[1], env) + interpret(spec[2], env)
    return interpret(spec[3], {**env, spec[1]: interpret(spec[2], env)})


def observe(lang: Any, order: list[Any]) -> list[tuple[int, int, int]]:
    return [(lang.value(e), lang.binding(e, "x"), lang.depth(e)) for e in order]


@settings(max_examples=120, deadline=None)
@given(specs, st.randoms(use_true_random=False))
def test_cached_flushed_and_uncached_evaluation_agree(nodes: ModuleType, lang: Any,
                                                      spec: Spec, rng: Any) -> None:
    prog = nodes.Prog(build(nodes, spec))
    exps = [e for e in prog.walk() if isinstance(e, nodes.Exp)]
    shuffled = exps[:]
    rng.shuffle(shuffled)
    first = dict(zip(map(id, shuffled), observe(lang, shuffled), strict=True))
    again = observe(lang, exps)                    # all hits now
    flush(prog)
    fresh = observe(lang, list(reversed(exps)))[::-1]
    assert [first[id(e)] for e in exps] == again == fresh
    assert lang.value(prog.exp) == interpret(spec, {})
    sub = exps[len(exps) // 2]
    flush(sub)                                     # a subtree: same values again
    assert observe(lang, exps) == again
