"""Dependency recording and `invalidate` (issue 10): on random let-programs and random edits
(tokens, replaced children, list inserts and removals), incremental results equal a fresh
evaluation of the edited tree; values that read nothing edited stay memoised; the graph
exports as JSON and DOT."""

from __future__ import annotations

import json
from types import ModuleType, SimpleNamespace
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rdsl.aspects import Aspect, Language, recording
from rdsl.aspects.evaluation import memoised, path_of
from tests.framework.fixtures_loader import generate_and_import

GRAMMAR = """
Prog ::= Stmt*;
abstract Stmt;
Let : Stmt ::= <Name> Expr;
Print : Stmt ::= Expr;
abstract Expr;
Num : Expr ::= <Val:int>;
Var : Expr ::= <Name>;
Add : Expr ::= Left:Expr Right:Expr;
"""

NAMES = ["a", "b", "c"]


@pytest.fixture(scope="module")
def lang(tmp_path_factory: pytest.TempPathFactory) -> SimpleNamespace:
    n = generate_and_import(GRAMMAR, tmp_path_factory.mktemp("inc"), "incremental_nodes")
    aspect = Aspect("tests.incremental")
    lookup = aspect.inh("lookup", on=n.Expr, params=1)

    @lookup.equation(n.Prog, child="stmt_list")
    def _(prog: Any, child: Any, name: str) -> Any:
        found = None
        for stmt in prog.stmt_list[: child.child_index]:
            if isinstance(stmt, n.Let) and stmt.name == name:
                found = stmt
        return found

    @aspect.syn(n.Var)
    def decl(var: Any) -> Any:
        return lookup(var, var.name)

    @aspect.syn(n.Expr)
    def value(e: Any) -> int:
        raise NotImplementedError

    @value.equation(n.Num)
    def _(e: Any) -> int:
        return int(e.val)

    @value.equation(n.Var)
    def _(e: Any) -> int:
        let = decl(e)
        return int(value(let.expr)) if let is not None else 0

    @value.equation(n.Add)
    def _(e: Any) -> int:
        return int(value(e.left)) + int(value(e.right))

    @aspect.syn(n.Prog)
    def output(prog: Any) -> list[int]:
        return [value(s.expr) for s in prog.stmt_list if isinstance(s, n.Print)]

    unknown = aspect.coll("unknown", on=n.Prog, initial=list, add=list.append)

    @unknown.contribution(n.Var, when=lambda var: decl(var) is None)
    def _(var: Any) -> str:
        return str(var.name)

    language = Language(n, aspect, name="incremental test language")
    return SimpleNamespace(n=n, language=language, decl=decl, value=value, output=output,
                           unknown=unknown)


def exprs(depth: int = 0) -> st.SearchStrategy[Any]:
    leaf = st.one_of(st.tuples(st.just("num"), st.integers(0, 9)),
                     st.tuples(st.just("var"), st.sampled_from(NAMES)))
    if depth >= 3:
        return leaf
    return st.one_of(leaf, st.tuples(st.just("add"), exprs(depth + 1), exprs(depth + 1)))


stmts = st.one_of(st.tuples(st.just("let"), st.sampled_from(NAMES), exprs()),
                  st.tuples(st.just("print"), exprs()))


def build_expr(n: ModuleType, spec: Any) -> Any:
    if spec[0] == "num":
        return n.Num(spec[1])
    if spec[0] == "var":
        return n.Var(spec[1])
    return n.Add(build_expr(n, spec[1]), build_expr(n, spec[2]))


def build_stmt(n: ModuleType, spec: Any) -> Any:
    if spec[0] == "let":
        return n.Let(spec[1], build_expr(n, spec[2]))
    return n.Print(build_expr(n, spec[1]))


def observe(lang: SimpleNamespace, prog: Any) -> list[Any]:
    """Everything the attributes say about the tree, nodes named by their paths."""
    n = lang.n
    seen: list[Any] = [lang.output(prog), lang.unknown(prog)]
    for node in prog.walk():
        if isinstance(node, n.Expr):
            seen.append((path_of(node), lang.value(node)))
        if isinstance(node, n.Var):
            found = lang.decl(node)
            seen.append((path_of(node), None if found is None else path_of(found)))
    return seen


def edit(lang: SimpleNamespace, prog: Any, choice: int, kind: str,
         spec: Any) -> tuple[Any, str | None]:
    """Apply one edit; return the node whose children or token changed, and the token's
    name (None for a child edit)."""
    n = lang.n
    nodes = list(prog.walk())
    if kind == "token":
        candidates = [x for x in nodes if isinstance(x, n.Num | n.Var | n.Let)]
        if not candidates:
            return prog, None
        target = candidates[choice % len(candidates)]
        if isinstance(target, n.Num):
            target.val = (target.val + 1 + choice) % 10
            return target, "val"
        target.name = NAMES[(NAMES.index(target.name) + 1) % len(NAMES)]
        return target, "name"
    if kind == "replace":
        candidates = [x for x in nodes if isinstance(x, n.Expr)]
        if not candidates:
            return prog, None
        old = candidates[choice % len(candidates)]
        parent = old.parent
        parent.replace_child(old, build_expr(n, spec[2] if spec[0] == "let" else spec[1]))
        return parent, None
    stmt_list = prog.stmt_list
    if kind == "insert" or len(stmt_list) == 0:
        stmt_list.insert(choice % (len(stmt_list) + 1), build_stmt(n, spec))
    else:
        stmt_list.remove(stmt_list[choice % len(stmt_list)])
    return stmt_list, None


@settings(max_examples=120, deadline=None)
@given(program=st.lists(stmts, min_size=1, max_size=6),
       edits=st.lists(st.tuples(st.integers(0, 50),
                                st.sampled_from(["token", "replace", "insert", "remove"]),
                                stmts), min_size=1, max_size=5))
def test_incremental_results_equal_a_fresh_evaluation(lang: SimpleNamespace,
                                                      program: list[Any],
                                                      edits: list[Any]) -> None:
    n = lang.n
    prog = n.Prog([build_stmt(n, s) for s in program])
    with lang.language, recording() as deps:
        observe(lang, prog)
        for choice, kind, spec in edits:
            changed, token = edit(lang, prog, choice, kind, spec)
            if token is None:
                deps.invalidate(changed)
            elif choice % 2:  # the token, named
                deps.invalidate(changed, token=token)
            else:  # the tokens assigned since the last invalidate
                deps.invalidate()
            incremental = observe(lang, prog)
            fresh = observe(lang, prog.copy())
            assert incremental == fresh


def test_values_that_read_nothing_edited_stay_memoised(lang: SimpleNamespace) -> None:
    n = lang.n
    kept_num = n.Num(7)
    edited = n.Num(1)
    prog = n.Prog([n.Let("a", n.Add(kept_num, n.Num(2))), n.Print(n.Var("a")),
                   n.Print(edited)])
    with lang.language, recording() as deps:
        assert lang.output(prog) == [9, 1]
        edited.val = 5
        flushed = deps.invalidate(edited)
        assert memoised(kept_num) == {"value": 7}          # not re-evaluated
        assert "value" in memoised(prog.stmt_list[0].expr)  # the let's Add: untouched
        assert memoised(edited) == {} and "output" not in memoised(prog)
        assert 0 < flushed
        assert lang.output(prog) == [9, 5]
        entries = json.loads(deps.to_json())
        assert "Num@Prog.stmt_list[0].expr.left.value" in entries["entries"]
        assert ["Var@Prog.stmt_list[1].expr.decl", "Var@Prog.stmt_list[1].expr.value"] \
            in entries["edges"]
        dot = deps.to_dot()
        assert dot.startswith("digraph dependencies {") and dot.endswith("}")
        assert '"Var@Prog.stmt_list[1].expr.decl" -> "Var@Prog.stmt_list[1].expr.value";' \
            in dot


def test_a_token_edit_flushes_exactly_what_read_that_token(lang: SimpleNamespace) -> None:
    """`invalidate(node, token=...)` flushes the readers of that token only (per-token
    recording): the name lookups and the collection (which read no `val`) stay, where a
    child edit of the same node flushes everything hosted above it."""
    n = lang.n
    edited = n.Num(1)
    var = n.Var("a")
    prog = n.Prog([n.Let("a", n.Add(edited, n.Num(2))), n.Print(var), n.Print(n.Var("q"))])
    with lang.language, recording() as deps:
        assert lang.output(prog) == [3, 0] and lang.unknown(prog) == ["q"]
        edited.val = 5
        flushed = deps.invalidate(edited, token="val")
        # value of the Num, the Add, the Var, and output: nothing else
        assert flushed == 4
        # the name lookup and decl read no `val`; value did
        assert memoised(var) == {"decl": prog.stmt_list[0], ("lookup", "a"): prog.stmt_list[0]}
        assert {"unknown", "#survey unknown"} <= set(memoised(prog))
        assert "output" not in memoised(prog)
        assert lang.output(prog) == [7, 0]
        # the same edit reported as a child edit: the host rule flushes more
        edited.val = 6
        assert deps.invalidate(edited) > 4
        assert "#survey unknown" not in memoised(prog)
        assert lang.output(prog) == [8, 0] and lang.unknown(prog) == ["q"]


def test_assigned_tokens_are_remembered_until_invalidate(lang: SimpleNamespace) -> None:
    """`invalidate()` with no arguments flushes the readers of every token assigned since
    the last call: a token read by a collection's contribution redoes the survey."""
    n = lang.n
    unknown_var = n.Var("q")
    prog = n.Prog([n.Let("a", n.Num(1)), n.Print(unknown_var)])
    with lang.language, recording() as deps:
        assert lang.unknown(prog) == ["q"]
        unknown_var.name = "r"
        assert deps.written == [(unknown_var, "name")]
        assert deps.invalidate() > 0 and deps.written == []
        assert lang.unknown(prog) == ["r"]
        unknown_var.name = "a"
        deps.invalidate()
        assert lang.unknown(prog) == [] and lang.output(prog) == [1]


def test_token_reads_are_plain_slot_reads_outside_recording(lang: SimpleNamespace) -> None:
    """The recording descriptors are removed when the last block closes."""
    n = lang.n
    with recording(), recording():
        assert type(n.Num.__dict__["val"]).__name__ == "TokenSlot"
    assert type(n.Num.__dict__["val"]).__name__ == "member_descriptor"
    num = n.Num(3)
    num.val = 4
    assert num.val == 4


def test_recording_inside_profiling_counts_for_both(lang: SimpleNamespace) -> None:
    """With a profile inside, the recorder is told through its methods (not its log
    directly) and passes everything on: the profile counts, the invalidation still works."""
    from rdsl.aspects import profiling  # noqa: PLC0415

    n = lang.n
    edited = n.Num(1)
    prog = n.Prog([n.Let("a", edited), n.Print(n.Var("a"))])
    with lang.language, profiling() as profile, recording() as deps:
        assert lang.output(prog) == [1]
        assert lang.output(prog) == [1]
        edited.val = 4
        assert deps.invalidate(edited, token="val") == 3   # value of Num, of Var, output
        assert lang.output(prog) == [4]
    rows = {name: (evaluations, hits) for name, evaluations, hits, _ in profile.table()}
    assert rows["tests.incremental.output"] == (2, 1)
    assert rows["tests.incremental.value"][0] == 4


def test_structure_reads_are_recorded_as_tokens(lang: SimpleNamespace) -> None:
    """A node's span and child index, and a long list's elements, are recorded like tokens
    (`SPAN`, `INDEX`, `KIDS`), so that a splice can flush what read them; a short list's
    elements are not (walks read every list); the slots are plain again after recording."""
    from rdsl.aspects.incremental import INDEX, KIDS, LONG_LIST, SPAN  # noqa: PLC0415
    from rdsl.ast_spec.node import List, Node  # noqa: PLC0415
    from rdsl.ast_spec.source import Span  # noqa: PLC0415

    n = lang.n
    long_prog = n.Prog([n.Let("a", n.Num(1))] + [n.Print(n.Num(i)) for i in range(LONG_LIST)])
    short_prog = n.Prog([n.Let("a", n.Num(1)), n.Print(n.Var("a"))])
    for stmt in long_prog.stmt_list:
        stmt.span = Span("f", stmt.child_index + 1, 1, stmt.child_index + 1, 9)
    with lang.language, recording() as deps:
        assert len(lang.output(long_prog)) == LONG_LIST
        assert lang.output(short_prog) == [1]
        var = short_prog.stmt_list[1].expr
        assert lang.decl(var) is short_prog.stmt_list[0]  # reads child_index
        first = long_prog.stmt_list[1]
        assert first.span.line == 2
    deps.index()
    assert (long_prog, "output") in deps.token_readers[(long_prog.stmt_list, KIDS)]
    assert (short_prog.stmt_list, KIDS) not in deps.token_readers
    # the lookup's equation read the index of the statement holding the use
    assert [key[0] for _, key in deps.token_readers[(var.parent, INDEX)]] == ["lookup"]
    assert (first, SPAN) not in deps.token_readers  # read outside any equation
    assert type(Node.__dict__[SPAN]).__name__ == "member_descriptor"
    assert type(Node.__dict__[INDEX]).__name__ == "member_descriptor"
    assert KIDS not in List.__dict__
    # a run ends after the runs it demanded: `finished` orders what an entry read first
    assert deps.finished[(var, "decl")] < deps.finished[(short_prog, "output")]


def test_a_span_read_by_an_equation_is_flushed_by_a_span_edit(
        tmp_path_factory: pytest.TempPathFactory) -> None:
    from rdsl.aspects.incremental import SPAN  # noqa: PLC0415
    from rdsl.ast_spec.source import Span  # noqa: PLC0415

    n = generate_and_import(GRAMMAR, tmp_path_factory.mktemp("span"), "span_nodes")
    aspect = Aspect("tests.span")

    @aspect.syn(n.Let)
    def where(let: Any) -> str:
        return f"line {let.span.line}"

    language = Language(n, aspect, name="span test language")
    let = n.Let("a", n.Num(1), span=Span("f", 3, 1, 3, 6))
    prog = n.Prog([let])
    with language, recording() as deps:
        assert where(let) == "line 3"
        let.span = Span("f", 5, 1, 5, 6)  # the statement moved down two lines
        assert deps.invalidate(let, token=SPAN) == 1
        assert where(let) == "line 5"
    assert prog.stmt_list[0] is let


def test_reads_since_index_are_the_edges_index_adds(lang: SimpleNamespace) -> None:
    """`reads_since_index` finds, in the log not yet indexed, the readers of the asked entries
    (a reuse or a nested run), at increasing positions: the edges `index` then adds."""
    n = lang.n
    prog = n.Prog([n.Let("a", n.Num(1)), n.Print(n.Var("a")), n.Print(n.Var("a"))])
    uses = [s.expr for s in prog.stmt_list[1:]]
    with lang.language, recording() as deps:
        lang.output(prog)
        targets = {(use, "decl") for use in uses}
        found = deps.reads_since_index(targets)
        deps.index()
        assert deps.reads_since_index(targets) == []  # nothing new since
    assert {(reader, entry) for reader, entry, _ in found} == {
        (reader, entry) for entry in targets for reader in deps.readers[entry]}
    assert {reader for reader, _, _ in found} == {(use, "value") for use in uses}
    positions = [at for _, _, at in found]
    assert positions == sorted(positions) and all(0 <= at < deps.position for at in positions)
