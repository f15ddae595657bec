"""Circular collections (JastAdd's `coll ... circular`) and collections that enter NTAs
(`through_nta`), on a grammar-analysis language: nullable and FIRST are circular attributes,
FOLLOW is a circular collection whose contributions read FIRST, nullable and FOLLOW itself.
Checked against naive fixpoints on random grammars (hypothesis)."""

from __future__ import annotations

from types import ModuleType, SimpleNamespace
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rdsl.aspects import Aspect, AttributeCycleError, Language, WeaveError, flush, recording
from rdsl.aspects.evaluation import memoised
from tests.framework.fixtures_loader import generate_and_import

GRAMMAR = """
Cfg ::= Rule*;
Rule ::= <Name> Alt*;
Alt ::= Sym*;
abstract Sym ::= <Name>;
Term : Sym;
NonTerm : Sym;
"""

END = "$"


@pytest.fixture(scope="module")
def n(tmp_path_factory: pytest.TempPathFactory) -> ModuleType:
    return generate_and_import(GRAMMAR, tmp_path_factory.mktemp("collcirc"), "coll_circ_nodes")


def analysis(n: ModuleType) -> SimpleNamespace:
    """nullable, FIRST (circular attributes) and FOLLOW (a circular collection)."""
    aspect = Aspect("tests.collcirc")
    rule_named = aspect.inh("rule_named", on=n.Sym, params=1)

    @rule_named.equation(n.Cfg)
    def _(cfg: Any, child: Any, name: str) -> Any:
        return next((r for r in cfg.rule_list if r.name == name), None)

    enclosing_rule = aspect.inh("enclosing_rule", on=n.Sym)

    @enclosing_rule.equation(n.Rule)
    def _(rule: Any, child: Any) -> Any:
        return rule

    @aspect.circular(n.Rule, bottom=False)
    def nullable(rule: Any) -> bool:
        return any(all(sym_nullable(s) for s in alt.sym_list) for alt in rule.alt_list)

    @aspect.circular(n.Sym, bottom=False)
    def sym_nullable(sym: Any) -> bool:
        rule = rule_named(sym, sym.name) if isinstance(sym, n.NonTerm) else None
        return rule is not None and nullable(rule)

    @aspect.circular(n.Rule, bottom=frozenset())
    def first(rule: Any) -> frozenset[str]:
        out: frozenset[str] = frozenset()
        for alt in rule.alt_list:
            out |= first_of(list(alt.sym_list))
        return out

    def first_of(syms: list[Any]) -> frozenset[str]:
        out: frozenset[str] = frozenset()
        for sym in syms:
            if isinstance(sym, n.Term):
                return out | {sym.name}
            rule = rule_named(sym, sym.name)
            if rule is None:
                return out
            out |= first(rule)
            if not nullable(rule):
                return out
        return out

    def rest(sym: Any) -> list[Any]:
        syms = list(sym.parent)
        return syms[sym.child_index + 1:]

    def rest_nullable(sym: Any) -> bool:
        return all(sym_nullable(s) for s in rest(sym))

    follow = aspect.coll("follow", on=n.Rule, initial=set, add=set.update, circular=True)

    @follow.contribution(n.NonTerm, when=lambda s: rule_named(s, s.name) is not None,
                         to=lambda s: rule_named(s, s.name))
    def _(sym: Any) -> set[str]:
        out = set(first_of(rest(sym)))
        if rest_nullable(sym):
            out |= follow(enclosing_rule(sym))  # the collection reads itself
        return out

    @follow.contribution(n.Cfg, when=lambda cfg: len(cfg.rule_list) > 0,
                         to=lambda cfg: cfg.rule_list[0])
    def _(cfg: Any) -> set[str]:
        return {END}

    language = Language(n, aspect, name="grammar analysis")
    return SimpleNamespace(language=language, nullable=nullable, first=first, follow=follow)


@pytest.fixture(scope="module")
def ga(n: ModuleType) -> SimpleNamespace:
    return analysis(n)


Rules = dict[str, list[list[str]]]


def build(n: ModuleType, rules: Rules) -> Any:
    """A Cfg: upper-case symbols are nonterminals; the first rule is the start."""
    def sym(s: str) -> Any:
        return n.NonTerm(s) if s.isupper() else n.Term(s)
    return n.Cfg([n.Rule(name, [n.Alt([sym(s) for s in alt]) for alt in alts])
                  for name, alts in rules.items()])


def naive(rules: Rules) -> tuple[dict[str, bool], dict[str, set[str]], dict[str, set[str]]]:
    """nullable, FIRST and FOLLOW by the textbook iteration, no framework."""
    nullable = dict.fromkeys(rules, False)
    first: dict[str, set[str]] = {r: set() for r in rules}
    follow: dict[str, set[str]] = {r: set() for r in rules}
    if rules:
        follow[next(iter(rules))].add(END)

    def first_of(syms: list[str]) -> tuple[set[str], bool]:
        out: set[str] = set()
        for s in syms:
            if not s.isupper():
                return out | {s}, False
            if s not in rules:
                return out, False
            out |= first[s]
            if not nullable[s]:
                return out, False
        return out, True

    changed = True
    while changed:
        changed = False
        for r, alts in rules.items():
            for alt in alts:
                f, null = first_of(alt)
                if null and not nullable[r]:
                    nullable[r] = changed = True
                if not f <= first[r]:
                    first[r] |= f
                    changed = True
                for i, s in enumerate(alt):
                    if s.isupper() and s in rules:
                        f_rest, null_rest = first_of(alt[i + 1:])
                        add = f_rest | (follow[r] if null_rest else set())
                        if not add <= follow[s]:
                            follow[s] |= add
                            changed = True
    return nullable, first, follow


NAMES = ["S", "A", "B", "C", "D"]
symbols = st.sampled_from([*NAMES, "a", "b", "c"])
grammars = st.dictionaries(st.sampled_from(NAMES),
                           st.lists(st.lists(symbols, max_size=4), max_size=3),
                           min_size=1, max_size=5)


@settings(max_examples=200, deadline=None)
@given(rules=grammars, order=st.randoms(use_true_random=False))
def test_follow_as_a_circular_collection_equals_the_naive_fixpoint(
        n: ModuleType, ga: SimpleNamespace, rules: Rules, order: Any) -> None:
    nullable, first, follow = naive(rules)
    cfg = build(n, rules)
    demands = [(kind, rule) for rule in cfg.rule_list for kind in ("nullable", "first",
                                                                    "follow")]
    order.shuffle(demands)  # any demand order gives the same fixpoint
    with ga.language:
        for kind, rule in demands:
            got = getattr(ga, kind)(rule)
            want = {"nullable": nullable, "first": first, "follow": follow}[kind][rule.name]
            assert got == want, (kind, rule.name, rules)


def test_the_collection_reads_itself_across_targets(n: ModuleType,
                                                    ga: SimpleNamespace) -> None:
    """FOLLOW(B) needs FOLLOW(S) and FOLLOW(S) needs FOLLOW(B): one fixpoint."""
    cfg = build(n, {"S": [["a", "B"], ["c"]], "B": [["b", "S"], []]})
    s, b = cfg.rule_list
    with ga.language:
        assert ga.follow(b) == {END}
        assert ga.follow(s) == {END}
        assert ga.first(s) == {"a", "c"}
        flush(cfg)
        cfg2 = build(n, {"S": [["B", "x"]], "B": [["b", "B"], []]})
        assert ga.follow(cfg2.rule_list[1]) == {"x"}
        assert "#survey follow" in memoised(cfg2)


def test_a_non_circular_collection_that_reads_itself_is_a_cycle(n: ModuleType) -> None:
    aspect = Aspect("tests.collcirc.cycle")
    names = aspect.coll("names", on=n.Cfg, initial=set, add=set.add)

    @names.contribution(n.Rule)
    def _(rule: Any) -> str:
        return f"{rule.name}{len(names(rule.parent.parent))}"  # reads its own survey

    language = Language(n, aspect)
    with language, pytest.raises(AttributeCycleError, match="names"):
        names(build(n, {"S": [[]]}))


def test_circular_collections_record_their_dependencies(n: ModuleType,
                                                       ga: SimpleNamespace) -> None:
    """After a token edit, incremental FOLLOW equals a fresh evaluation."""
    rules: Rules = {"S": [["A", "x"]], "A": [["a", "A"], []]}
    cfg = build(n, rules)
    with ga.language, recording() as deps:
        a = cfg.rule_list[1]
        assert ga.follow(a) == {"x"}
        cfg.rule_list[0].alt_list[0].sym_list[1].name = "y"
        deps.invalidate()
        assert ga.follow(a) == {"y"}
        assert ga.follow(a) == ga.follow(cfg.copy().rule_list[1])


# ---------------------------------------------------------------- collections through NTAs


def nta_language(n: ModuleType, through: bool) -> SimpleNamespace:
    aspect = Aspect(f"tests.collcirc.nta{int(through)}")

    @aspect.nta(n.Cfg)
    def augmented(cfg: Any) -> Any:  # JastAdd-style start rule S' -> S $
        start = cfg.rule_list[0].name if len(cfg.rule_list) else "S"
        return n.Rule(f"{start}'", [n.Alt([n.NonTerm(start), n.Term(END)])])

    terms = aspect.coll("terms", on=n.Cfg, initial=list, add=list.append)

    @terms.contribution(n.Term)
    def _(term: Any) -> str:
        return str(term.name)

    if through:
        terms.through_nta(n.Cfg, augmented)
    return SimpleNamespace(language=Language(n, aspect), terms=terms, augmented=augmented)


def test_a_collection_enters_an_nta_only_when_told(n: ModuleType) -> None:
    plain = nta_language(n, through=False)
    entering = nta_language(n, through=True)
    cfg = build(n, {"S": [["a", "S"], ["b"]]})
    with plain.language:
        assert plain.terms(cfg) == ["a", "b"]
    flush(cfg)
    with entering.language:
        assert entering.terms(cfg) == ["a", "b", END]   # parsed children first
        assert entering.augmented(cfg).name == "S'"     # the survey built it


def test_through_nta_must_name_an_nta(n: ModuleType) -> None:
    aspect = Aspect("tests.collcirc.bad")

    @aspect.syn(n.Cfg)
    def not_an_nta(cfg: Any) -> Any:
        return None

    terms = aspect.coll("terms", on=n.Cfg, initial=list, add=list.append)
    terms.through_nta(n.Cfg, not_an_nta)
    with pytest.raises(WeaveError, match=r"terms.through_nta\(Cfg, 'not_an_nta'\)`: not an NTA"):
        Language(n, aspect)


def rules_of(cfg: Any) -> Rules:
    """The Rules dict a (possibly edited) Cfg stands for; a later rule of the same name is
    invisible to `rule_named` (the first wins), so it is dropped here too."""
    rules: Rules = {}
    for rule in cfg.rule_list:
        if rule.name not in rules:
            rules[rule.name] = [[s.name for s in alt.sym_list] for alt in rule.alt_list]
    return rules


@settings(max_examples=120, deadline=None)
@given(rules=grammars,
       edits=st.lists(st.tuples(st.integers(0, 99), st.sampled_from(["rename", "replace"]),
                                symbols), min_size=1, max_size=4))
def test_incremental_fixpoints_equal_the_naive_ones_after_edits(
        n: ModuleType, ga: SimpleNamespace, rules: Rules, edits: list[Any]) -> None:
    """Random grammars, random edits (a symbol's name set, a symbol replaced by a new
    one): after `invalidate`, nullable, FIRST and FOLLOW (circular attributes and a circular
    collection) equal the naive fixpoints of the edited grammar."""
    cfg = build(n, rules)
    with ga.language, recording() as deps:
        def check() -> None:
            nullable, first, follow = naive(rules_of(cfg))
            seen: set[str] = set()
            for rule in cfg.rule_list:
                if rule.name in seen:
                    continue
                seen.add(rule.name)
                assert ga.nullable(rule) == nullable[rule.name]
                assert ga.first(rule) == first[rule.name]
                assert ga.follow(rule) == follow[rule.name]

        check()
        for choice, kind, symbol in edits:
            syms = [s for s in cfg.walk() if isinstance(s, n.Sym)]
            if not syms:
                break
            target = syms[choice % len(syms)]
            if kind == "rename" and target.name.isupper() == symbol.isupper():
                target.name = symbol              # same kind of symbol: a token edit
                deps.invalidate(target, token="name")
            else:
                alt = target.parent.parent
                fresh = n.NonTerm(symbol) if symbol.isupper() else n.Term(symbol)
                target.parent.replace_child(target, fresh)
                deps.invalidate(alt)
            check()
