"""The rdsl lexer: source text to raw tokens (docs/language.md A1), with lexical diagnostics.

One compiled regular expression splits the text; this module then gives each piece its
terminal name (the names `rdsl.lark` declares) and reports what is wrong without stopping:
`bad-character` (including NUL), `bad-encoding` (bytes that were not UTF-8, decoded with
`surrogateescape`, or U+FFFD, which decoders put in their place), `bad-number` (`1e`,
`1.2.3`, `12abc`), `unterminated-comment`, and for string literals (B1) `bad-escape` (a
backslash not followed by `" \\ n t`) and `unterminated-string` (no closing `"` on the
line). Inside comments any character is allowed.

The result still contains `NEWLINE` tokens; the off-side rule, brackets and vector element
separation are `rdsl.syntax.indenter`'s job. White space and comments leave no token.

A unit word (`deg rad m cm mm`: `rdsl.ir.units.UNITS`) is a `UNIT` token when it directly
follows a number on the same line (`90 deg`, `25mm`); anywhere else it is an ordinary name, so
variables may still be called `m` or `deg`.
"""

from __future__ import annotations

import itertools
import re
from collections.abc import Iterator
from typing import Final

from rdsl.ast_spec.source import Diagnostic, Span, error
from rdsl.ir.units import UNITS


class Token:
    """A token: terminal name, text, and where it is (offsets from 0, lines and columns
    from 1, ends exclusive). lark's parser needs only `type`; the rest is for spans and
    diagnostics. (Not `lark.Token`: that is a `str` with optional positions.)"""

    __slots__ = ("type", "value", "start_pos", "line", "column", "end_line", "end_column",
                 "end_pos")

    def __init__(self, type: str, value: str, start_pos: int, line: int, column: int,
                 end_line: int, end_column: int, end_pos: int) -> None:
        self.type = type
        self.value = value
        self.start_pos = start_pos
        self.line = line
        self.column = column
        self.end_line = end_line
        self.end_column = end_column
        self.end_pos = end_pos

    def retyped(self, type: str, value: str | None = None) -> Token:
        """A token of another type at the same place (the same text unless `value`)."""
        return Token(type, self.value if value is None else value, self.start_pos,
                     self.line, self.column, self.end_line, self.end_column, self.end_pos)

    def point_after(self, type: str) -> Token:
        """A zero-width token of `type` just after this one."""
        return Token(type, "", self.end_pos, self.end_line, self.end_column, self.end_line,
                     self.end_column, self.end_pos)

    def __str__(self) -> str:
        return self.value

    def __repr__(self) -> str:
        return f"Token({self.type!r}, {self.value!r}, {self.line}:{self.column})"


#: Reserved words (docs/language.md A1, B1) and the terminal each becomes.
KEYWORDS: Final[dict[str, str]] = {
    "is": "IS",
    "sync": "SYNC",
    "repeat": "REPEAT",
    "transform": "TRANSFORM",
    "return": "RETURN",
    "void": "TYPE",
    "float": "TYPE",
    "int": "TYPE",
    "CVector": "TYPE",
    "JVector": "JVECTOR",  # a type, and the one that takes `<C>` (B2)
    "Transformation": "TYPE",
    "Scale": "SCALE",
    "Translate": "TRANSLATE",
    "RotateX": "ROTATE",
    "RotateY": "ROTATE",
    "RotateZ": "ROTATE",
    "MirrorX": "MIRROR",
    "MirrorY": "MIRROR",
    "MirrorZ": "MIRROR",
    # Part B (docs/language.md B1).
    "bool": "TYPE",
    "Object": "TYPE",
    "true": "BOOLEAN",
    "false": "BOOLEAN",
    "if": "IF",
    "else": "ELSE",
    "while": "WHILE",
    "abstract": "ABSTRACT",
    "follows": "FOLLOWS",
    "together": "TOGETHER",
    "after": "AFTER",
    "Pose": "POSE",
}

#: The keywords Part B adds (docs/language.md B1): a Part A program that uses one as a name
#: gets the diagnostic `part-b-keyword`, which names it.
PART_B_KEYWORDS: Final = frozenset({
    "bool", "true", "false", "if", "else", "while", "abstract", "follows", "together",
    "after", "Pose", "Object"})

#: The escapes of string literals (B1) and the character each stands for.
ESCAPES: Final[dict[str, str]] = {'"': '"', "\\": "\\", "n": "\n", "t": "\t"}

#: Operators and punctuation. `<` and `>` are classified further by the indenter (vector
#: bracket or comparison).
OPERATORS: Final[dict[str, str]] = {
    "<<": "COMPOSE",
    "<=": "LE",
    ">=": "GE",
    "==": "EQEQ",
    "!=": "NE",
    "&&": "AND",
    "||": "OR",
    "!": "BANG",
    "<": "LT",
    ">": "GT",
    "(": "LPAR",
    ")": "RPAR",
    "[": "LSQB",
    "]": "RSQB",
    ",": "COMMA",
    ".": "DOT",
    "=": "EQUAL",
    "+": "PLUS",
    "-": "MINUS",
    "*": "STAR",
    "/": "SLASH",
}

#: Line separators: exactly those of `str.splitlines`, so that line numbers agree with the
#: source line shown under a diagnostic.
_NEWLINE_CHARS = "\n\r\x0b\x0c\x1c\x1d\x1e\x85\u2028\u2029"
NEWLINE_RE: Final = re.compile(r"\r\n|[" + _NEWLINE_CHARS + "]")

# White space before a token is matched as part of the token's match (the named group is
# the token itself), so the loop below sees one match per token rather than two; white
# space at the very end of the text is the last, unnamed alternative. `BAD` never matches
# a blank, so the optional blank prefix never swallows a character that starts a token.
_OPS_PATTERN = "|".join(re.escape(op) for op in sorted(OPERATORS, key=len, reverse=True))
_TOKEN_RE: Final = re.compile(
    r"[ \t]*(?:"
    r"(?P<NEWLINE>\r\n|[" + _NEWLINE_CHARS + r"])"
    r"|(?P<LINE_COMMENT>//[^" + _NEWLINE_CHARS + r"]*)"
    r"|(?P<BLOCK_COMMENT>/\*(?s:.*?)\*/)"
    r"|(?P<OPEN_COMMENT>/\*(?s:.*))"
    r"|(?P<NUMBER>(?:[0-9]+\.[0-9]*|\.[0-9]+|[0-9]+)(?:[eE][+-]?[0-9]+)?)(?![A-Za-z0-9_.])"
    r"|(?P<NUMBER_SUFFIX>(?:[0-9]+\.[0-9]*|\.[0-9]+|[0-9]+)[A-Za-z0-9_.]*)"
    r"|(?P<NAME>[A-Za-z_][A-Za-z0-9_]*)"
    r"|(?P<STRING>\"(?:[^\"\\" + _NEWLINE_CHARS + r"]|\\[^" + _NEWLINE_CHARS + r"])*\")"
    r"|(?P<OPEN_STRING>\"(?:[^\"\\" + _NEWLINE_CHARS + r"]|\\[^" + _NEWLINE_CHARS
    + r"])*\\?)"
    r"|(?P<OP>" + _OPS_PATTERN + r")"
    r"|(?P<BAD>[^ \t]))"
    r"|[ \t]+"
)
_NUMBER_RE: Final = re.compile(
    r"(?P<digits>(?:[0-9]+\.[0-9]*|\.[0-9]+|[0-9]+)(?:[eE][+-]?[0-9]+)?)(?P<unit>[A-Za-z]*)"
)
_UNIT_WORDS: Final = " ".join(UNITS)


def is_int_text(text: str) -> bool:
    """Whether a number's digits are an int literal (`42`), not a float (`1.5`, `1e3`)."""
    return text.isdigit() and text.isascii()  # (`isdigit` alone admits other scripts' digits)


def tokenize(text: str, filename: str) -> tuple[list[Token], list[Diagnostic]]:
    """Split `text` into raw tokens (`NEWLINE` included, no white space or comments) and the
    lexical diagnostics. Never raises: every character is either part of a token, skipped
    white space or a comment, or reported."""
    diagnostics: list[Diagnostic] = []
    return list(iter_tokens(text, filename, diagnostics)), diagnostics


#: Tokens per batch of `token_batches`: enough that the batches cost nothing per token,
#: few enough that the tokens of a batch take no memory to speak of (some 200 KB).
BATCH: Final = 1024


def iter_tokens(text: str, filename: str, diagnostics: list[Diagnostic]) -> Iterator[Token]:
    """The raw tokens of `text` one by one, as `tokenize` lists them; the lexical
    diagnostics are appended to `diagnostics` as they are found (all of them once the
    iterator is exhausted). The parser's fast path reads tokens this way, so that the
    tokens of a large file never all exist at once (180 bytes each: as much as its tree)."""
    return itertools.chain.from_iterable(token_batches(text, filename, diagnostics))


def token_batches(text: str, filename: str, diagnostics: list[Diagnostic],
                  size: int = BATCH) -> Iterator[list[Token]]:
    """The raw tokens of `text` in lists of about `size` (`iter_tokens`): a generator
    resumed once a batch rather than once a token (a tenth of the lexer's time)."""
    tokens: list[Token] = []
    append = tokens.append
    line = 1
    line_start = 0
    bad_start = -1  # start of a run of bad characters not yet reported
    bad_line = bad_col = 0
    last_number_line = -1  # line of the previous token if it was a NUMBER, else -1
    # One string object per distinct name or number text: the tree keeps these texts (a
    # file of 110,000 motions repeats a handful), and equal names are then also identical.
    texts: dict[str, str] = {}
    shared = texts.setdefault

    def flush_bad(end: int) -> None:
        nonlocal bad_start
        if bad_start >= 0:
            diagnostics.append(_bad_characters(text[bad_start:end], filename, bad_line,
                                               bad_col))
            bad_start = -1

    for m in _TOKEN_RE.finditer(text):
        if len(tokens) >= size:
            yield tokens
            tokens = []
            append = tokens.append
        kind = m.lastgroup
        if kind is None:  # white space at the very end
            if bad_start >= 0:
                flush_bad(m.start())
            continue
        start, end = m.span(kind)  # (a token's group ends its match)
        if bad_start >= 0 and (kind != "BAD" or m.start() < start):
            flush_bad(m.start())  # the run ends at the white space or token after it
        if kind == "BAD":
            if bad_start < 0:
                bad_start, bad_line, bad_col = start, line, start - line_start + 1
            continue
        col = start - line_start + 1
        value = text[start:end]
        if kind == "NAME":
            value = shared(value, value)
            tok_type = KEYWORDS.get(value, "NAME")
            if last_number_line == line and value in UNITS:
                tok_type = "UNIT"
            append(Token(tok_type, value, start, line, col, line, col + len(value), end))
            last_number_line = -1
        elif kind == "OP":
            append(Token(OPERATORS[value], value, start, line, col, line, col + len(value), end))
            last_number_line = -1
        elif kind == "NUMBER":
            last_number_line = line
            value = shared(value, value)
            append(Token("NUMBER", value, start, line, col, line, col + len(value), end))
        elif kind == "NUMBER_SUFFIX":  # a unit glued on (`25mm`), or junk
            last_number_line = line
            tokens.extend(_number(value, filename, start, line, col, diagnostics))
        elif kind in ("STRING", "OPEN_STRING"):
            last_number_line = -1
            append(_string(value, kind == "STRING", filename, start, line, col, end,
                           diagnostics))
        elif kind == "NEWLINE":
            append(Token("NEWLINE", value, start, line, col, line, col + 1, end))
            line += 1
            line_start = end
            last_number_line = -1
        elif kind == "LINE_COMMENT":
            continue
        else:  # BLOCK_COMMENT or OPEN_COMMENT: may span lines
            if kind == "OPEN_COMMENT":
                diagnostics.append(error(
                    Span(filename, line, col, line, col + 2), "unterminated-comment",
                    "this '/*' comment is never closed by '*/'"))
            breaks = list(NEWLINE_RE.finditer(value))
            if breaks:
                line += len(breaks)
                line_start = start + breaks[-1].end()
                last_number_line = -1
    flush_bad(len(text))
    if tokens:
        yield tokens


def _number(value: str, filename: str, start: int, line: int, col: int,
            diagnostics: list[Diagnostic]) -> tuple[Token, ...]:
    """A number, possibly glued to its unit (`25mm`); junk after the digits is `bad-number`
    (the token is still produced so that parsing goes on undisturbed)."""
    end = start + len(value)
    m = _NUMBER_RE.fullmatch(value)
    if m is None or (m.group("unit") and m.group("unit") not in UNITS):
        diagnostics.append(error(
            Span(filename, line, col, line, col + len(value)), "bad-number",
            f"'{value}' is not a number: write digits as in 42, 1.5, .5 or 1e-3, "
            f"optionally followed by a unit ({_UNIT_WORDS})"))
        digits = m.group("digits") if m is not None else "0"
        return (Token("NUMBER", digits, start, line, col, line, col + len(value), end),)
    digits, unit = m.group("digits"), m.group("unit")
    split = start + len(digits)
    dcol = col + len(digits)
    number = Token("NUMBER", digits, start, line, col, line, dcol, split)
    if unit:
        return number, Token("UNIT", unit, split, line, dcol, line, dcol + len(unit), end)
    return (number,)


def _string(value: str, closed: bool, filename: str, start: int, line: int, col: int,
            end: int, diagnostics: list[Diagnostic]) -> Token:
    """A string literal (B1): its token carries the decoded text. A bad escape, a missing
    closing quote and bytes that are not UTF-8 are reported; the token is produced anyway,
    so parsing goes on."""
    end_col = col + len(value)
    if not closed:
        diagnostics.append(error(
            Span(filename, line, col, line, col + 1), "unterminated-string",
            "this string is not closed by '\"' on its line (strings end on the line they "
            "start)"))
    body = value[1:-1] if closed else value[1:]
    decoded: list[str] = []
    k = 0
    while k < len(body):
        ch = body[k]
        if ch == "\\" and k + 1 < len(body):
            esc = body[k + 1]
            if esc in ESCAPES:
                decoded.append(ESCAPES[esc])
            else:
                at = col + 1 + k
                diagnostics.append(error(
                    Span(filename, line, at, line, at + 2), "bad-escape",
                    f"'\\{_shown(esc)}' is not an escape: a string knows \\\", \\\\, "
                    f"\\n and \\t (write \\\\ for a backslash)"))
            k += 2
            continue
        if ch == "\\":  # a backslash just before the end of an unterminated string
            k += 1
            continue
        if "\udc80" <= ch <= "\udcff" or ch == "\ufffd" or ch == "\x00":
            at = col + 1 + k
            diagnostics.append(_bad_characters(ch, filename, line, at))
        decoded.append(ch)
        k += 1
    return Token("STRING", "".join(decoded), start, line, col, line, end_col, end)


def _shown(ch: str) -> str:
    return ch if ch.isascii() and ch.isprintable() else f"U+{ord(ch):04X}"


def _bad_characters(run: str, filename: str, line: int, col: int) -> Diagnostic:
    """One diagnostic for a run of characters that start no token."""
    span = Span(filename, line, col, line, col + len(run))
    escaped = [c for c in run if "\udc80" <= c <= "\udcff"]
    if escaped:
        byte = ord(escaped[0]) - 0xDC00
        return error(span, "bad-encoding",
                     f"the file is not valid UTF-8 here (byte 0x{byte:02x})")
    if "\ufffd" in run:  # what a decoder puts for bytes that are not UTF-8
        return error(span, "bad-encoding",
                     "the file is not valid UTF-8 here (U+FFFD, the replacement character)")
    if "\x00" in run:
        return error(span, "bad-character", "NUL byte in the source")
    shown = ", ".join(_show_char(c) for c in dict.fromkeys(run))
    if len(shown) > 60:
        shown = shown[:57] + "..."
    what = "character" if len(run) == 1 else "characters"
    return error(span, "bad-character", f"unexpected {what} {shown} in the source")


def _show_char(c: str) -> str:
    if c.isascii() and c.isprintable():
        return f"'{c}'"
    if c.isprintable() and not c.isspace():
        return f"'{c}' (U+{ord(c):04X})"
    return f"U+{ord(c):04X}"
