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

import itertools
from collections import deque
from collections.abc import Callable, Iterable, Iterator, Sequence
from typing import Final

import attrs

from rdsl.ast_spec.source import Diagnostic, Span, error
from rdsl.syntax.lexer import BATCH, Token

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


def layout(raw: Iterable[Token], text: str, filename: str) -> Layout:
    """Apply the off-side rule, bracket rules and element separation to raw tokens."""
    layout_pass = LayoutPass(raw, text, filename)
    out = list(layout_pass.tokens())
    # An unclosed bracket swallows from the first token on a later line than the bracket's
    # (but not beyond where it was found to be unclosed) up to the `_NL` that ends it.
    quiet = tuple((min(_next_line(out, opened), cut), last)
                  for opened, cut, last in layout_pass.swallowed)
    return Layout(out, layout_pass.diagnostics, quiet, frozenset(layout_pass.tab_lines))


class _Ahead:
    """The raw tokens, read lazily, and a few after the current one (the layout rules look
    at most four tokens ahead), so that a stream of tokens need never be a list."""

    __slots__ = ("next_raw", "buffer")

    def __init__(self, raw: Iterable[Token]) -> None:
        #: The next token from the source (the look-ahead bypassed); StopIteration at its end.
        self.next_raw: Callable[[], Token] = iter(raw).__next__
        #: The tokens read ahead, not yet taken.
        self.buffer: deque[Token] = deque()

    def peek(self, k: int) -> Token | None:
        """The `k`-th raw token after the current one (k >= 1), None past the end."""
        buffer = self.buffer
        try:
            while len(buffer) < k:
                buffer.append(self.next_raw())
        except StopIteration:
            return None
        return buffer[k - 1]


class LayoutPass:
    """One layout pass over raw tokens: `tokens()` yields the parser's tokens as the raw
    ones are read; once it is exhausted, `diagnostics`, `tab_lines` and `swallowed` (per
    unclosed bracket: the index of the bracket in the output, the output length when it was
    found unclosed, and the index of the `_NL` that ends it) are complete. The parser's fast
    path builds while this runs, so the tokens of a large file never all exist at once."""

    def __init__(self, raw: Iterable[Token], text: str, filename: str) -> None:
        self._raw = raw
        self._text = text
        self._filename = filename
        self.diagnostics: list[Diagnostic] = []
        self.tab_lines: list[int] = []
        self.swallowed: list[tuple[int, int, int]] = []

    def tokens(self) -> Iterator[Token]:
        """The parser's tokens, one by one."""
        return itertools.chain.from_iterable(self.batches())

    def batches(self) -> Iterator[list[Token]]:  # noqa: C901 - one pass, its rules in order
        """The parser's tokens in lists of about `lexer.BATCH` (a generator resumed once a
        batch, not once a token)."""
        out: list[Token] = []
        emit = out.append
        text, filename = self._text, self._filename
        diagnostics = self.diagnostics
        swallowed = self.swallowed
        levels: list[int] = [0]  # indentation columns of the open blocks
        aliases: list[set[int]] = [set()]  # columns meaning the same level after a bad dedent
        brackets: list[Token] = []  # open brackets, innermost last
        opened_at: list[int] = []  # output index of each open bracket
        line_open = False  # a statement line has started and not yet ended
        prev: Token | None = None  # previous significant token emitted on this logical line
        last: Token | None = None  # the last token emitted
        count = 0  # tokens emitted
        tabbed_lines = self.tab_lines
        first_tab: Span | None = None
        ahead = _Ahead(self._raw)
        buffer, next_raw = ahead.buffer, ahead.next_raw

        prev_raw: Token | None = None  # the raw token before `raw_tok`
        while True:
            if len(out) >= BATCH:
                yield out
                out = []
                emit = out.append
            try:  # the next raw token: a peeked one first
                raw_tok = buffer.popleft() if buffer else next_raw()
            except StopIteration:
                break
            tok = raw_tok
            kind = tok.type
            if kind == "NEWLINE":
                if line_open and not brackets:
                    last = tok.retyped("_NL", tok.value)
                    count += 1
                    emit(last)
                    line_open = False
                    prev = None
                prev_raw = raw_tok
                continue

            if (line_open and brackets and (prev_raw is None or prev_raw.type == "NEWLINE")
                    and _starts_statement(ahead, tok)):
                opener = brackets[0]
                diagnostics.append(error(
                    _span(opener, filename), "unclosed-bracket",
                    f"'{_SHOW[opener.type]}' is never closed (expected "
                    f"'{_show_closer(brackets[-1])}' before the statement on line {tok.line})"))
                swallowed.append((opened_at[0], count, count))
                brackets.clear()
                opened_at.clear()
                assert last is not None
                last = last.point_after("_NL")
                count += 1
                emit(last)
                line_open = False
                prev = None

            if not line_open:
                # The first token of a logical line. Its indentation is the white space that
                # starts the line, before any comment (so `/* note */ x = 1` is not indented,
                # nor is code after a multi-line comment).
                start_of_line = prev_raw.end_pos if prev_raw is not None else 0
                leading = text[start_of_line:tok.start_pos]
                width = len(leading) - len(leading.lstrip(" \t"))
                tabbed = "\t" in leading[:width]
                column = _tab_width(leading[:width]) if tabbed else width
                if tabbed:
                    if first_tab is None:
                        first_tab = Span(filename, tok.line, 1, tok.line, max(2, tok.column))
                    tabbed_lines.append(tok.line)
                if column != levels[-1]:
                    for layout_tok in _indent(column, tok, levels, aliases, diagnostics,
                                              filename, tabbed):
                        last = layout_tok
                        count += 1
                        emit(last)
                line_open = True

            if kind == "LT":
                if (prev is None or prev.type not in OPERAND_END
                        or (brackets and brackets[-1].type in ("LSQB", "JV_OPEN")
                            and _starts_element(ahead, tok, prev))):
                    tok = tok.retyped("JV_OPEN", tok.value)
                    kind = "JV_OPEN"
            elif kind == "GT":
                if brackets and brackets[-1].type == "JV_OPEN":
                    tok = tok.retyped("JV_CLOSE", tok.value)
                    kind = "JV_CLOSE"

            if (brackets and brackets[-1].type in ("LSQB", "JV_OPEN") and prev is not None
                    and prev.type in OPERAND_END and prev.end_pos < tok.start_pos
                    and (kind in OPERAND_START
                         or (kind == "MINUS" and _starts_element(ahead, tok, prev)))):
                last = tok.retyped("COMMA", "")
                count += 1
                emit(last)

            if kind in _CLOSER:
                brackets.append(tok)
                opened_at.append(count)
            elif kind in ("RPAR", "RSQB", "JV_CLOSE") and brackets:
                # A closer closes its opener and all inside it; one that matches no open
                # bracket closes the innermost (the parser reports the mismatch, once).
                k = _matching(brackets, kind)
                del brackets[k:]
                del opened_at[k:]
            last = tok
            count += 1
            emit(tok)
            prev = tok
            prev_raw = raw_tok

        if brackets:
            opener = brackets[0]
            diagnostics.append(error(
                _span(opener, filename), "unclosed-bracket",
                f"'{_SHOW[opener.type]}' is never closed "
                f"(expected '{_show_closer(brackets[-1])}' before the end of the file)"))
            swallowed.append((opened_at[0], count, count))
            assert last is not None
            last = last.point_after("_NL")
            count += 1
            emit(last)
            line_open = False
        end = last.point_after("_POS") if last is not None else \
            Token("_POS", "", 0, 1, 1, 1, 1, 0)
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
        yield out


def _indent(column: int, tok: Token, levels: list[int], aliases: list[set[int]],
            diagnostics: list[Diagnostic], filename: str, tabbed: bool) -> list[Token]:
    """The `_INDENT`/`_DEDENT` tokens for a line whose first token is at `column` (0-based);
    a line indented with tabs is already reported and gets no `bad-dedent`."""
    top = levels[-1]
    if column == top or column in aliases[-1]:
        return []
    if column > top:
        levels.append(column)
        aliases.append(set())
        return [tok.retyped("_INDENT", "")]
    # Close the blocks deeper than `column`. A column between two levels is a misaligned
    # line of the inner block: it stays in that block, whose column it becomes (the old
    # one stays valid too), so the lines after it, aligned either way, need no diagnostic.
    out: list[Token] = []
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
            return out
        levels.pop()
        aliases.pop()
        out.append(tok.retyped("_DEDENT", ""))
    return out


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


def _starts_element(ahead: _Ahead, tok: Token, prev: Token) -> bool:
    """Whether `-` or `<` (`tok`, the current raw token), after the operand `prev` inside a
    vector, starts a new element: white space before it and none after it (`[1 -2]`,
    `[a <1 2>]`)."""
    if prev.end_pos >= tok.start_pos:
        return False
    after = ahead.peek(1)
    return after is not None and after.start_pos == tok.end_pos and after.type != "NEWLINE"


def _matching(brackets: Sequence[Token], closer: str) -> int:
    """The index in `brackets` of the innermost opener `closer` closes (else the last)."""
    for k in range(len(brackets) - 1, -1, -1):
        if _CLOSER[brackets[k].type] == closer:
            return k
    return len(brackets) - 1


def _starts_statement(ahead: _Ahead, tok: Token) -> bool:
    """Whether `tok` (the current raw token, the first of its line), inside brackets, begins
    a line the way only a statement does: a statement keyword, a type followed by a name and
    `=`, `(`, `.` or the line's end (a parameter `T name` is followed by `,` or `)`),
    `Component name =`, or `S follows`."""
    kind = tok.type
    if kind in STATEMENT_ONLY:
        return True
    peek = ahead.peek
    if kind == "NAME":  # `Arm other = ...` (B2) or `S follows M` (B4)
        after = [t.type for t in (peek(1), peek(2)) if t is not None]
        return after[:1] == ["FOLLOWS"] or after == ["NAME", "EQUAL"]
    k = 0  # the type's last token, counted after `tok`
    if kind == "JVECTOR" and _type_of(peek(1)) == "LT":
        k = 3  # `JVector<C> name`: look at what follows `>` as after a type
        if _type_of(peek(k)) != "GT":
            return False
    elif kind not in ("TYPE", "JVECTOR"):
        return False
    if _type_of(peek(k + 1)) != "NAME":
        return False
    following = peek(k + 2)
    return following is None or following.type in ("EQUAL", "LPAR", "DOT", "NEWLINE")


def _type_of(tok: Token | None) -> str | None:
    return None if tok is None else tok.type


def _show_closer(opener: Token) -> str:
    return {"LPAR": ")", "LSQB": "]", "JV_OPEN": ">"}[opener.type]


def _span(tok: Token, filename: str) -> Span:
    return Span(filename, tok.line, tok.column, tok.end_line, tok.end_column)
