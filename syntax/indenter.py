"""The layout pass: raw tokens to the token stream the LALR grammar reads (docs/language.md A1).

What it does, in one left-to-right pass with a stack of indentation levels and a stack of
open brackets:

- Off-side rule. Outside brackets a line break ends a statement (`_NL`); a line indented
  deeper than the previous one opens a block (`_INDENT`), a shallower one closes blocks
  (`_DEDENT` per level). Blank and comment-only lines do not count; a line's indentation
  is the white space it starts with, before any comment (a comment is white space, so
  `x = 1 /* ... */ + 2` is one line even when the comment spans lines). A tab in the
  indentation is `tab-indent` ("use spaces"); a dedent to a column that is no enclosing
  level is `bad-dedent` (the line is then taken to be a misaligned line of the inner
  block, and both columns count as that block's for as long as it lasts, so one
  misaligned line or run of lines gives one diagnostic).
- Brackets. Inside `( )`, `[ ]` and the `< >` of a JVector line breaks and indentation are
  white space. A line that starts with a statement keyword (`repeat sync return transform`,
  `if else while together abstract`)
  or a declaration (`T name =`, `T name(`, `T name` alone) while a bracket is open ends the
  bracket: `unclosed-bracket` at the opening bracket, and the line is read as a new
  statement, so a missing `)` costs one diagnostic, not the rest of the file.
- `<` and `>`. `<` where an operand is expected (after an operator, `(`, `[`, `,`, `=`, a
  keyword, a type (`JVector<C>`), or at the start of a line) opens a JVector (`JV_OPEN`);
  after an operand it is the comparison `LT` (B1), except directly inside a vector, where a `<` with
  white space before it and none after it starts a new element, as `-` does (`[a <1 2>]`).
  `>` closes the JVector when the innermost open bracket is a JVector's `<` (`JV_CLOSE`),
  else it is `GT`.
- Vector elements. Directly inside `[ ]` and `< >`, white space between the end of one
  operand and the start of the next separates elements: the pass inserts the `COMMA` the
  grammar expects (value "", zero width). A `-` with white space before it and none after it
  starts a new element (as in MATLAB): `[1 -2]` is two elements, `[1 - 2]` and `[1-2]` are
  one. A call must touch its `(`: `[f (x)]` is two elements.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Final

import attrs

from rdsl.ast_spec.source import Diagnostic, Span, error
from rdsl.syntax.lexer import Token

#: Token types after which an operand has ended (so `<` is a comparison and white space
#: before another operand separates vector elements).
OPERAND_END: Final = frozenset(
    {"NAME", "NUMBER", "UNIT", "RPAR", "RSQB", "JV_CLOSE", "MIRROR", "STRING", "BOOLEAN"}
)
#: Token types that start an operand (`!` too: it is never a binary operator, so `[a !b]`
#: is two elements).
OPERAND_START: Final = frozenset(
    {"NAME", "NUMBER", "LPAR", "LSQB", "JV_OPEN", "SCALE", "TRANSLATE", "ROTATE", "MIRROR",
     "POSE", "STRING", "BOOLEAN", "BANG"}
)
#: Tokens that only ever start a statement: seeing one first on a line inside brackets means
#: a bracket was left open (so does a type that starts a declaration, see
#: `_starts_statement`).
STATEMENT_ONLY: Final = frozenset({"REPEAT", "SYNC", "RETURN", "TRANSFORM", "IF", "ELSE",
                                    "WHILE", "TOGETHER", "ABSTRACT"})

_CLOSER: Final = {"LPAR": "RPAR", "LSQB": "RSQB", "JV_OPEN": "JV_CLOSE"}
_SHOW: Final = {"LPAR": "(", "LSQB": "[", "JV_OPEN": "<"}


@attrs.frozen
class Layout:
    """The parser's token stream, the layout diagnostics, the token index ranges swallowed by
    an unclosed bracket, and the lines indented with tabs (both already reported: a syntax
    error there would only repeat that diagnostic)."""

    tokens: list[Token]
    diagnostics: list[Diagnostic]
    quiet: tuple[tuple[int, int], ...]
    tab_lines: frozenset[int]

    def is_quiet(self, index: int) -> bool:
        """Whether token `index` lies where an unclosed bracket swallowed the text: on a line
        after the bracket's, up to the `_NL` that ends it."""
        return any(start <= index <= end for start, end in self.quiet)


def layout(raw: Sequence[Token], text: str, filename: str) -> Layout:
    """Apply the off-side rule, bracket rules and element separation to raw tokens."""
    out: list[Token] = []
    emit = out.append
    diagnostics: list[Diagnostic] = []
    quiet: list[tuple[int, int]] = []
    levels: list[int] = [0]  # indentation columns of the open blocks
    aliases: list[set[int]] = [set()]  # columns that mean the same level after a bad dedent
    brackets: list[Token] = []  # open brackets, innermost last
    opened_at: list[int] = []  # index in `out` of each open bracket
    line_open = False  # a statement line has started and not yet ended
    prev: Token | None = None  # previous significant token emitted on this logical line
    tabbed_lines: list[int] = []
    first_tab: Span | None = None
    n = len(raw)

    for i in range(n):
        tok = raw[i]
        kind = tok.type
        if kind == "NEWLINE":
            if line_open and not brackets:
                emit(tok.retyped("_NL", tok.value))
                line_open = False
                prev = None
            continue

        if line_open and brackets and _starts_statement(raw, i):
            opener = brackets[0]
            diagnostics.append(error(
                _span(opener, filename), "unclosed-bracket",
                f"'{_SHOW[opener.type]}' is never closed (expected "
                f"'{_show_closer(brackets[-1])}' before the statement on line {tok.line})"))
            quiet.append((_next_line(out, opened_at[0]), len(out)))
            brackets.clear()
            opened_at.clear()
            emit(out[-1].point_after("_NL"))
            line_open = False
            prev = None

        if not line_open:
            # The first token of a logical line. Its indentation is the white space that
            # starts the line, before any comment (so `/* note */ x = 1` is not indented,
            # nor is code after a multi-line comment).
            start_of_line = raw[i - 1].end_pos if i > 0 else 0
            leading = text[start_of_line:tok.start_pos]
            width = len(leading) - len(leading.lstrip(" \t"))
            tabbed = "\t" in leading[:width]
            column = _tab_width(leading[:width]) if tabbed else width
            if tabbed:
                if first_tab is None:
                    first_tab = Span(filename, tok.line, 1, tok.line, max(2, tok.column))
                tabbed_lines.append(tok.line)
            _indent(column, tok, levels, aliases, emit, diagnostics, filename, tabbed)
            line_open = True

        if kind == "LT":
            if (prev is None or prev.type not in OPERAND_END
                    or (brackets and brackets[-1].type in ("LSQB", "JV_OPEN")
                        and _starts_element(raw, i, prev))):
                tok = tok.retyped("JV_OPEN", tok.value)
                kind = "JV_OPEN"
        elif kind == "GT":
            if brackets and brackets[-1].type == "JV_OPEN":
                tok = tok.retyped("JV_CLOSE", tok.value)
                kind = "JV_CLOSE"

        if (brackets and brackets[-1].type in ("LSQB", "JV_OPEN") and prev is not None
                and prev.type in OPERAND_END and prev.end_pos < tok.start_pos
                and (kind in OPERAND_START
                     or (kind == "MINUS" and _starts_element(raw, i, prev)))):
            emit(tok.retyped("COMMA", ""))

        if kind in _CLOSER:
            brackets.append(tok)
            opened_at.append(len(out))
        elif kind in ("RPAR", "RSQB", "JV_CLOSE") and brackets:
            # A closer closes its opener and all inside it; one that matches no open bracket
            # closes the innermost (the parser reports the mismatch, once).
            k = _matching(brackets, kind)
            del brackets[k:]
            del opened_at[k:]
        emit(tok)
        prev = tok

    if brackets:
        opener = brackets[0]
        diagnostics.append(error(
            _span(opener, filename), "unclosed-bracket",
            f"'{_SHOW[opener.type]}' is never closed "
            f"(expected '{_show_closer(brackets[-1])}' before the end of the file)"))
        quiet.append((_next_line(out, opened_at[0]), len(out)))
        emit(out[-1].point_after("_NL"))
        line_open = False
    end = out[-1].point_after("_POS") if out else Token("_POS", "", 0, 1, 1, 1, 1, 0)
    if line_open:
        emit(end.retyped("_NL"))
    for _ in range(len(levels) - 1):
        emit(end.retyped("_DEDENT"))
    if first_tab is not None:
        more = len(tabbed_lines) - 1
        notes = (f"{more} more line{'s are' if more > 1 else ' is'} indented with tabs",) \
            if more else ()
        diagnostics.append(error(first_tab, "tab-indent",
                                 "a tab in the indentation: use spaces", *notes))
    return Layout(out, diagnostics, tuple(quiet), frozenset(tabbed_lines))


def _indent(column: int, tok: Token, levels: list[int], aliases: list[set[int]],
            emit: Callable[[Token], None], diagnostics: list[Diagnostic],
            filename: str, tabbed: bool) -> None:
    """Emit `_INDENT`/`_DEDENT` for a line whose first token is at `column` (0-based); a
    line indented with tabs is already reported and gets no `bad-dedent`."""
    top = levels[-1]
    if column == top or column in aliases[-1]:
        return
    if column > top:
        levels.append(column)
        aliases.append(set())
        emit(tok.retyped("_INDENT", ""))
        return
    # Close the blocks deeper than `column`. A column between two levels is a misaligned
    # line of the inner block: it stays in that block, whose column it becomes (the old
    # one stays valid too), so the lines after it, aligned either way, need no diagnostic.
    while len(levels) > 1 and column not in aliases[-1] and column < levels[-1]:
        if column > levels[-2]:
            if not tabbed:
                enclosing = ", ".join(str(c + 1) for c in levels)
                diagnostics.append(error(
                    Span(filename, tok.line, 1, tok.line, tok.column + 1), "bad-dedent",
                    f"this line is indented to column {column + 1}, which matches no "
                    f"enclosing block (those start at column {enclosing})"))
            aliases[-1].add(levels[-1])
            levels[-1] = column
            return
        levels.pop()
        aliases.pop()
        emit(tok.retyped("_DEDENT", ""))


def _tab_width(indentation: str) -> int:
    """The width of an indentation with tabs, a tab reaching the next multiple of 4 (the
    program is wrong anyway; this guess keeps the block structure of consistently tabbed
    lines, so that the one `tab-indent` diagnostic is the only one)."""
    column = 0
    for ch in indentation:
        column = (column // 4 + 1) * 4 if ch == "\t" else column + 1
    return column


def _next_line(out: Sequence[Token], index: int) -> int:
    """The index of the first token after `out[index]` on a later line (or past the end)."""
    line = out[index].line
    k = index + 1
    while k < len(out) and out[k].line == line:
        k += 1
    return k


def _starts_element(raw: Sequence[Token], i: int, prev: Token) -> bool:
    """Whether `-` or `<` at `i`, after the operand `prev` inside a vector, starts a new
    element: white space before it and none after it (`[1 -2]`, `[a <1 2>]`)."""
    tok = raw[i]
    return (prev.end_pos < tok.start_pos and i + 1 < len(raw)
            and raw[i + 1].start_pos == tok.end_pos and raw[i + 1].type != "NEWLINE")


def _matching(brackets: Sequence[Token], closer: str) -> int:
    """The index in `brackets` of the innermost opener `closer` closes (else the last)."""
    for k in range(len(brackets) - 1, -1, -1):
        if _CLOSER[brackets[k].type] == closer:
            return k
    return len(brackets) - 1


def _starts_statement(raw: Sequence[Token], i: int) -> bool:
    """Whether token `i`, inside brackets, begins a line the way only a statement does: a
    statement keyword, a type followed by a name and `=`, `(`, `.` or the line's end (a
    parameter `T name` is followed by `,` or `)`), `Component name =`, or `S follows`."""
    if i > 0 and raw[i - 1].type != "NEWLINE":
        return False
    kind = raw[i].type
    if kind in STATEMENT_ONLY:
        return True
    if kind == "NAME":  # `Arm other = ...` (B2) or `S follows M` (B4)
        after = [t.type for t in raw[i + 1:i + 3]]
        return after[:1] == ["FOLLOWS"] or after == ["NAME", "EQUAL"]
    if kind == "JVECTOR" and raw[i + 1:i + 2] and raw[i + 1].type == "LT":
        i += 3  # `JVector<C> name`: look at what follows `>` as after a type
        if i >= len(raw) or raw[i].type != "GT":
            return False
    elif kind not in ("TYPE", "JVECTOR"):
        return False
    if i + 1 >= len(raw) or raw[i + 1].type != "NAME":
        return False
    return i + 2 >= len(raw) or raw[i + 2].type in ("EQUAL", "LPAR", "DOT", "NEWLINE")


def _show_closer(opener: Token) -> str:
    return {"LPAR": ")", "LSQB": "]", "JV_OPEN": ">"}[opener.type]


def _span(tok: Token, filename: str) -> Span:
    return Span(filename, tok.line, tok.column, tok.end_line, tok.end_column)
