"""Splicing an edit into the tree: re-parse only the top-level statements an edit touched
and put them in place of the old ones, moving everything after them.

`plan` finds the *window* of an edit: the lines from the end of the last top-level
statement wholly before the changed lines to the start of the first one wholly after them
(so the window holds whole statements and the comments and blank lines between them). The
new text of the window is parsed alone, padded with blank lines so that its spans are those
of the whole document. It is the parse of the whole text restricted to the window when the
window starts outside a comment (checked: the rest of the line before it opens no `/*`)
and it parses without a diagnostic (an unclosed bracket or comment, an indented first line
or a body cut short would be one), since top-level statements start in column 1 and the
window ends where a statement started in the old text, which the edit did not touch.

`apply` replaces the window's old statements by the new ones and moves the spans of every
node after the window by the change in line count (packed spans: one addition per node),
and gives the program, its statement list and the root the spans a fresh parse would give.
What it returns says which nodes were removed and which spans were moved, for the caller to
find what to re-evaluate (`incremental`). Only a program of at least `LONG_LIST` statements
(before and after) is spliced: the recorder records the reads of a long list's elements only,
and those records say what read the list.
"""

from __future__ import annotations

from collections.abc import Sequence

import attrs

from rdsl.aspects.incremental import LONG_LIST
from rdsl.ast_spec.node import List, Node, shift_packed
from rdsl.ast_spec.rdsl_nodes import Compilation, Stmt
from rdsl.ast_spec.source import Span
from rdsl.syntax.parse import parse_program


@attrs.frozen
class Plan:
    """An edit as a splice: the old statements `first`..`stop` (a slice of the program's
    list) give way to `statements`, and every line after the window moves by `delta`."""

    first: int
    stop: int
    statements: tuple[Stmt, ...]
    delta: int


@attrs.frozen
class Spliced:
    """What `apply` did: the statements taken out, those put in, the statements after them
    whose index in the list changed, the nodes whose spans it moved, and the ancestors
    whose spans it set again (the list, the program, the root)."""

    removed: tuple[Stmt, ...]
    inserted: tuple[Stmt, ...]
    renumbered: tuple[Stmt, ...]
    moved: tuple[Node, ...]
    ancestors: tuple[Node, ...]


def _common(old: Sequence[str], new: Sequence[str]) -> tuple[int, int]:
    """(lines equal at the start, lines equal at the end, not overlapping the start)."""
    limit = min(len(old), len(new))
    prefix = 0
    while prefix < limit and old[prefix] == new[prefix]:
        prefix += 1
    suffix = 0
    while suffix < limit - prefix and old[-1 - suffix] == new[-1 - suffix]:
        suffix += 1
    return prefix, suffix


def plan(root: Compilation, old_lines: Sequence[str], new_lines: Sequence[str]) -> Plan | None:
    """The splice that turns the tree of `old_lines` into that of `new_lines`, or None when
    the edit needs a full parse: the first line changed (it may name the robot), the window
    starts inside a comment, or its new text does not parse cleanly."""
    prefix, suffix = _common(old_lines, new_lines)
    if prefix == len(old_lines) == len(new_lines) or prefix == 0:
        return None
    first_changed, last_changed = prefix + 1, len(old_lines) - suffix  # old line numbers
    stmts = root.program.stmt_list
    if len(stmts) < LONG_LIST:
        return None
    spans = [s.span for s in stmts]
    if any(s is None for s in spans):
        return None
    first = 0
    while first < len(stmts) and spans[first].end_line < first_changed:  # type: ignore[union-attr]
        first += 1
    stop = first
    while stop < len(stmts) and spans[stop].line <= last_changed:  # type: ignore[union-attr]
        stop += 1
    before = spans[first - 1] if first > 0 else None
    start = before.end_line + 1 if before is not None else 1
    end = spans[stop].line - 1 if stop < len(stmts) else len(old_lines)  # type: ignore[union-attr]
    if before is not None and "/*" in old_lines[before.end_line - 1][before.end_col - 1:]:
        return None  # the window might start inside a block comment
    if first < stop and (spans[first].line < start or spans[stop - 1].end_line > end):  # type: ignore[union-attr]
        return None  # a statement shares a line with one outside the window
    delta = len(new_lines) - len(old_lines)
    fragment = "\n" * (start - 1) + "\n".join(new_lines[start - 1:end + delta])
    parsed = parse_program(fragment, root.file)
    if parsed.program is None or parsed.diagnostics:
        return None
    statements = tuple(parsed.program.stmt_list)
    if len(stmts) - (stop - first) + len(statements) < LONG_LIST:
        return None  # reads of a shorter list are not recorded (`LONG_LIST`)
    return Plan(first, stop, statements, delta)


def _moved(packed: int | Span | None, delta: int) -> int | Span | None:
    if isinstance(packed, int):
        shifted = shift_packed(packed, delta)
        if shifted is None:  # beyond 2**32 lines: no program gets here
            raise ValueError(f"a span cannot move {delta} lines")
        return shifted
    if isinstance(packed, Span):
        return Span(packed.file, packed.line + delta, packed.col, packed.end_line + delta,
                    packed.end_col)
    return packed


def whole_span(file: str, text: str) -> Span:
    """The span of the whole program of `text`, as the parser gives it (to the end of the
    last line, which a trailing newline does not count)."""
    lines = text.splitlines() or [""]
    return Span(file, 1, 1, len(lines), len(lines[-1]) + 1)


def apply(root: Compilation, edit: Plan, new_text: str) -> Spliced:
    """Splice `edit` into `root` (see the module docs)."""
    stmts = root.program.stmt_list
    removed = tuple(stmts[i] for i in range(edit.first, edit.stop))
    for stmt in removed:
        stmts.remove(stmt)
    for offset, stmt in enumerate(edit.statements):
        fragment = stmt.parent
        assert isinstance(fragment, List)
        fragment.remove(stmt)  # out of the fragment's list
        stmts.insert(edit.first + offset, stmt)
    after = range(edit.first + len(edit.statements), len(stmts))
    renumbered = tuple(stmts[i] for i in after) if len(removed) != len(edit.statements) else ()
    moved: list[Node] = []
    if edit.delta:
        delta = edit.delta
        for index in after:
            for node in stmts[index].walk():
                node._span = _moved(node._span, delta)
                moved.append(node)
    whole = whole_span(root.file, new_text)
    end = Span(root.file, whole.end_line, whole.end_col, whole.end_line, whole.end_col)
    spans = [s.span for s in stmts]
    first_span, last_span = (spans[0], spans[-1]) if spans else (None, None)
    if first_span is not None and last_span is not None:
        stmts.span = Span(root.file, first_span.line, first_span.col, last_span.end_line,
                          last_span.end_col)
    else:
        stmts.span = end
    root.program.span = whole
    root.span = whole
    return Spliced(removed, edit.statements, renumbered, tuple(moved),
                   (stmts, root.program, root))
