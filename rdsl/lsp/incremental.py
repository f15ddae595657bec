"""Incremental re-analysis of an edited document: re-parse the changed top-level statements
only, and re-evaluate only what the edit changed.

A full check of the document (`documents.analyse_document`) evaluates under the
framework's dependency recording (`rdsl.aspects.recording`). After an edit, `reanalyse`
takes one of two paths, else returns None and the caller checks the whole text afresh
(a syntax error in the changed statements, a changed first line, which may name the
robot, a program of fewer than `splice.LONG_LIST` statements):

- *In place*: the changed lines lie in one top-level statement, the line count is the
  same, and the re-parsed statement has the old one's shape (node types, children, spans:
  a number, a name or a string changed with the same length). The changed tokens are
  assigned on the old tree and `Recorder.invalidate(node, token=...)` flushes exactly what
  read them.
- *Spliced* (any other edit: lines inserted or deleted, a statement longer or shorter,
  statements added, removed or merged): `splice` re-parses the window of whole statements
  around the changed lines, replaces the old statements by the new ones and moves the
  spans after them; `cutoff.reevaluate` then recomputes what read the changed structure
  (the list's elements, the moved statements' indexes and spans, the removed nodes' tokens;
  the recorder records these reads) and, from there, only what came out different.

Either way the diagnostics are then demanded again; everything else is memoised.
"""

from __future__ import annotations

from collections.abc import Sequence

from rdsl.aspects import Recorder, resumed
from rdsl.aspects.incremental import INDEX, KIDS, SPAN
from rdsl.ast_spec.gc_pause import collector_paused
from rdsl.ast_spec.node import Node
from rdsl.ast_spec.rdsl_nodes import Compilation
from rdsl.ast_spec.source import Diagnostic
from rdsl.lsp import cutoff, splice
from rdsl.syntax.parse import parse_program

Entry = tuple[object, object]


def changed_lines(old: Sequence[str], new: Sequence[str]) -> tuple[int, int] | None:
    """(first, last) 1-based lines that differ between two texts of the same line count, or
    None when the line counts differ or nothing changed."""
    if len(old) != len(new):
        return None
    first = 0
    while first < len(old) and old[first] == new[first]:
        first += 1
    if first == len(old):
        return None
    last = len(old) - 1
    while last > first and old[last] == new[last]:
        last -= 1
    return first + 1, last + 1


def _statement_at(root: Compilation, first: int, last: int) -> int | None:
    """The index of the top-level statement whose lines hold `first`..`last` alone (no other
    statement shares its first or last line), or None."""
    stmts = root.program.stmt_list
    for index, stmt in enumerate(stmts):
        span = stmt.span
        if span is None or not (span.line <= first and last <= span.end_line):
            continue
        before = stmts[index - 1].span if index > 0 else None
        after = stmts[index + 1].span if index + 1 < len(stmts) else None
        if (before is not None and before.end_line >= span.line) or \
                (after is not None and after.line <= span.end_line):
            return None
        return index
    return None


def _token_edits(old: Node, new: Node) -> list[tuple[Node, str, object]] | None:
    """The (node of `old`, token, new value) assignments that turn `old` into `new`, when
    both have the same shape and spans; None otherwise."""
    edits: list[tuple[Node, str, object]] = []
    olds, news = list(old.walk()), list(new.walk())
    if len(olds) != len(news):
        return None
    for a, b in zip(olds, news, strict=True):
        if type(a) is not type(b) or a.span != b.span or len(a.children()) != len(b.children()):
            return None
        for name in type(a)._token_attrs:
            value = getattr(b, name)
            if getattr(a, name) != value:
                edits.append((a, name, value))
    return edits


def reanalyse(root: Compilation, recorder: object, old_text: str,
              new_text: str) -> list[Diagnostic] | None:
    """The diagnostics of `new_text` after editing `root` (the analysed tree of `old_text`,
    evaluated under `recorder`) in place, or None when the edit needs a full check (the tree
    is then untouched): tokens assigned in place when they can be, else a splice."""
    assert isinstance(recorder, Recorder)
    old_lines, new_lines = old_text.split("\n"), new_text.split("\n")
    with collector_paused(tenure_after=True):
        found = _in_place(root, recorder, old_lines, new_lines)
        if found is None:
            found = _spliced(root, recorder, old_lines, new_lines, new_text)
        return found


def _in_place(root: Compilation, recorder: Recorder, old_lines: list[str],
              new_lines: list[str]) -> list[Diagnostic] | None:
    """The token path: the changed lines lie in one statement whose new text has the old
    one's shape; its changed tokens are assigned and `invalidate(token=...)` flushes."""
    from rdsl.analysis import chains
    from rdsl.analysis.diagnostics import diagnostics

    changed = changed_lines(old_lines, new_lines)
    if changed is None or changed[0] == 1:  # the first line may name the robot
        return None
    index = _statement_at(root, *changed)
    if index is None:
        return None
    old_stmt = root.program.stmt_list[index]
    span = old_stmt.span
    assert span is not None
    fragment = "\n" * (span.line - 1) + "\n".join(new_lines[span.line - 1:span.end_line])
    parsed = parse_program(fragment, root.file)
    if parsed.program is None or parsed.diagnostics or len(parsed.program.stmt_list) != 1:
        return None
    edits = _token_edits(old_stmt, parsed.program.stmt_list[0])
    if edits is None:
        return None
    whole = splice.whole_span(root.file, "\n".join(new_lines))
    with resumed(recorder):
        if root.program.span != whole:  # the last line's length changed (a comment)
            root.program.span = root.span = whole
            recorder.invalidate(root.program, root, token=SPAN)
        for node, name, value in edits:
            setattr(node, name, value)
        # Each assigned token by name: `invalidate()` alone would also take the token
        # assignments evaluation made (nodes that attributes build, such as the
        # predefined functions) for edits, and flush whatever read those.
        for name in dict.fromkeys(name for _, name, _ in edits):
            recorder.invalidate(*(node for node, n, _ in edits if n == name), token=name)
        chains.evaluate_long_chains(root, [old_stmt])  # as `language.diagnostics` does
        return diagnostics(root)


def _spliced(root: Compilation, recorder: Recorder, old_lines: list[str],
             new_lines: list[str], new_text: str) -> list[Diagnostic] | None:
    """The splice path: the statements of the edit's window re-parsed and spliced in
    (`splice`), then re-evaluation with cut-off (`cutoff`) from what read the edited list,
    the moved spans and the removed nodes."""
    from rdsl.analysis import chains
    from rdsl.analysis.diagnostics import diagnostics
    from rdsl.analysis.language import language

    edit = splice.plan(root, old_lines, new_lines)
    if edit is None:
        return None
    done = splice.apply(root, edit, new_text)
    seeds, dead = _suspects(recorder, done)
    with resumed(recorder):
        cutoff.reevaluate(recorder, language().attributes, root, seeds, dead)
        chains.evaluate_long_chains(root, list(done.inserted))
        return diagnostics(root)


def _suspects(recorder: Recorder, done: splice.Spliced) -> tuple[set[Entry], set[Entry]]:
    """(seeds, dead) of a splice for `cutoff.reevaluate`. The seeds are the entries that
    read what the splice changed besides the removed nodes: the elements of the program's
    list, the index of a statement after the window, a span that moved, a token of a removed
    node (the recorder records these reads as tokens: `rdsl.aspects.incremental.SPAN`,
    `INDEX`, `KIDS`); the dead ones are the removed nodes' entries (their records are dropped
    from the recorder's indexes here)."""
    recorder.index()
    token_readers, keys = recorder.token_readers, recorder.keys
    seeds: set[Entry] = set()
    if done.removed or done.inserted:  # else the list holds the same statements
        seeds.update(token_readers.get((done.ancestors[0], KIDS), ()))
    for node in done.ancestors:
        seeds.update(token_readers.get((node, SPAN), ()))
    for node in done.renumbered:
        seeds.update(token_readers.get((node, INDEX), ()))
    for node in done.moved:
        found = token_readers.get((node, SPAN))
        if found:
            seeds.update(found)
    dead: set[Entry] = set()
    for stmt in done.removed:
        for node in stmt.walk():
            dead.update((node, key) for key in keys.pop(node, ()))
            recorder.hosted.pop(node, None)
            for name in (*type(node)._token_attrs, SPAN, INDEX, KIDS):
                seeds.update(token_readers.pop((node, name), ()))
    return seeds - dead, dead
