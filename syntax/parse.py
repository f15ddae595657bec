"""Parse rdsl source text into a `Program` and its syntax diagnostics.

`parse_program(text, filename)` runs the lexer (`lexer.py`), the layout pass
(`indenter.py`), and an LALR(1) parser whose tables lark generates from `rdsl.lark` (once,
cached: `lark_tables.py`). It never raises: every problem in the input is a `Diagnostic`,
and so, as a last resort, is an internal failure (code `internal-error`).

The driver loop over lark's tables is ours, for speed: on the fast path it calls the
`builder.py` method of each production as it reduces, so the AST is built while parsing,
with no parse tree, and one-symbol productions cost no call. On that path the lexer, the
layout pass and the parser are one stream (`lexer.iter_tokens`, `indenter.LayoutPass`): the
tokens of a large file never all exist at once (they would take as much memory as its
tree). When a lexical or layout error turns up, or a syntax error stops the parser, the
file is read again, as token lists, without building, with error recovery, to report every
syntax error, not only the first: the state is saved at the start of every statement; at an
error the parser goes back to the start of the statement that failed, that statement
(with its block, if it opens one) is skipped, and parsing resumes at the next line of the
same indentation, or at the end of the enclosing block. A statement with a syntax error
thus costs one diagnostic. Syntax errors on a line that already has a lexical error, and
at the end of a line with an unclosed bracket (already reported), are not reported again.
What was expected at an error is lark's `InteractiveParser.accepts()` on the state stack
there.

`program` is None whenever there is an error: analysis never sees a partial tree.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Any, Final

import attrs

from rdsl.ast_spec import rdsl_nodes as ast
from rdsl.ast_spec.gc_pause import collector_paused, tenure
from rdsl.ast_spec.source import Diagnostic, Span, error, has_errors, sort_diagnostics
from rdsl.syntax.builder import Builder
from rdsl.syntax.indenter import Layout, LayoutPass, layout
from rdsl.syntax.lark_tables import Tables, tables
from rdsl.syntax.lexer import PART_B_KEYWORDS, Token, iter_tokens, tokenize


@attrs.frozen
class ParseResult:
    """The tree (None if any diagnostic is an error) and every diagnostic, sorted."""

    program: ast.Program | None
    diagnostics: list[Diagnostic]


#: Source texts from this many characters on (some 4,000 lines) are large: their tree is
#: moved to the collector's oldest generation when built (`gc_pause.tenure`).
LARGE_SOURCE: Final = 150_000


def parse_program(text: str, filename: str) -> ParseResult:
    """Parse one rdsl source file. Never raises.

    The cyclic garbage collector is paused meanwhile: every node built survives, so its
    collections would only walk the growing tree again and again (a third of the time on a
    large file). The tree of a large file is then tenured (`gc_pause.tenure`)."""
    with collector_paused():
        try:
            result = _parse(text, filename)
            if result.program is not None and len(text) >= LARGE_SOURCE:
                tenure()
            return result
        except Exception as exc:  # noqa: BLE001 - the promise is: diagnostics, never a traceback
            return ParseResult(None, [error(Span.point(filename, 1, 1), "internal-error",
                                            f"the parser failed unexpectedly: {exc!r}")])


def parse_bytes(data: bytes, filename: str) -> ParseResult:
    """Parse a file's bytes: UTF-8 (a byte-order mark is allowed); bytes that are not UTF-8
    are reported (`bad-encoding`) where they occur."""
    return parse_program(data.decode("utf-8", errors="surrogateescape"), filename)


def _parse(text: str, filename: str) -> ParseResult:
    if text.startswith("\ufeff"):
        text = text[1:]
    lalr = tables()
    # The fast path: lexer, layout pass and parser run as one stream, building the tree;
    # whether the text has lexical or layout errors is known once it is read. A program
    # with any error is read again below, as lists, for the error recovery.
    lexical: list[Diagnostic] = []
    layout_pass = LayoutPass(iter_tokens(text, filename, lexical), text, filename)
    builder = Builder(filename, text)
    program = _build(lalr, layout_pass.tokens(), builder)
    if program is not None:
        diagnostics = _front_diagnostics(lexical, layout_pass.diagnostics)
        if not has_errors(diagnostics):
            if builder.diagnostics:  # a chained comparison, ...
                return ParseResult(None, sort_diagnostics(diagnostics + builder.diagnostics))
            return ParseResult(program, sort_diagnostics(diagnostics))
    del program, builder, layout_pass
    raw, lexical = tokenize(text, filename)
    lay = layout(raw, text, filename)
    del raw
    diagnostics = _front_diagnostics(lexical, lay.diagnostics)
    lexical_lines = frozenset(d.span.line for d in lexical) | lay.tab_lines
    syntax, skipped = _recover(lalr, lay, filename, lexical_lines)
    # A dedent that matches no level inside text skipped after a syntax error is most
    # likely a consequence of that error (the error broke the block structure).
    diagnostics = [d for d in diagnostics
                   if not (d.code == "bad-dedent" and d.span.line in skipped)]
    diagnostics += syntax
    if not has_errors(diagnostics):  # cannot happen: the two parsers agree
        diagnostics.append(error(Span.point(filename, 1, 1), "internal-error",
                                 "the program was rejected without a diagnostic"))
    return ParseResult(None, sort_diagnostics(diagnostics))


def _front_diagnostics(lexical: list[Diagnostic],
                       layout_diagnostics: list[Diagnostic]) -> list[Diagnostic]:
    """The lexer's and the layout pass's diagnostics. A string left open swallows the rest
    of its line, brackets included: an unclosed bracket on that line is a consequence, not
    a second error."""
    open_strings = {d.span.line for d in lexical if d.code == "unterminated-string"}
    return lexical + [d for d in layout_diagnostics
                      if not (d.code == "unclosed-bracket" and d.span.line in open_strings)]


# ---------------------------------------------------------------------- building parse


def _build(tables: Tables, tokens: Iterable[Token], builder: Builder) -> ast.Program | None:
    """Parse `tokens`, building the AST at each reduction; None at the first syntax error
    (the caller then runs `_recover` for the diagnostics)."""
    callbacks = [None if name is None else builder.callback(name)
                 for name in tables.rule_names]
    states = tables.states
    state_stack: list[int] = [tables.start]
    value_stack: list[Any] = []
    push_state, push_value = state_stack.append, value_stack.append
    for tok in tokens:
        ttype = tok.type
        while True:
            action = states[state_stack[-1]].get(ttype)
            if action is None:
                return None
            if action[0]:
                push_state(action[1])
                push_value(tok)
                break
            size, origin, rule = action[1]
            callback = callbacks[rule]
            if callback is None:  # a one-symbol rule: the value stays
                state_stack[-1] = states[state_stack[-2]][origin][1]
                continue
            if size:
                values = value_stack[-size:]
                del state_stack[-size:]
                del value_stack[-size:]
            else:
                values = []
            push_value(callback(values))
            push_state(states[state_stack[-1]][origin][1])
    end = tables.end
    while True:
        action = states[state_stack[-1]].get("$END")
        if action is None or action[0]:
            return None
        size, origin, rule = action[1]
        callback = callbacks[rule]
        if callback is None:
            state_stack[-1] = states[state_stack[-2]][origin][1]
        else:
            if size:
                values = value_stack[-size:]
                del state_stack[-size:]
                del value_stack[-size:]
            else:
                values = []
            push_value(callback(values))
            push_state(states[state_stack[-1]][origin][1])
        if state_stack[-1] == end:
            program = value_stack[-1]
            assert isinstance(program, ast.Program)
            return program


# ---------------------------------------------------------------------- error recovery

#: The parser is at the start of a statement exactly when `sync` (which only ever starts a
#: statement) may come next.
_STATEMENT_START: Final = "SYNC"
_LAYOUT: Final = frozenset({"_NL", "_INDENT", "_DEDENT"})


def _step(tables: Tables, stack: list[int], ttype: str) -> bool:
    """Feed one terminal to a stack of states (no values); False if it is a syntax error
    (the stack may then have been reduced: callers work on copies or restore)."""
    states = tables.states
    is_end = ttype == "$END"
    while True:
        action = states[stack[-1]].get(ttype)
        if action is None:
            return False
        if action[0]:
            if is_end:
                return False
            stack.append(action[1])
            return True
        size, origin, _ = action[1]
        if size:
            del stack[-size:]
        stack.append(states[stack[-1]][origin][1])
        if is_end and stack[-1] == tables.end:
            return True


@attrs.define
class _Checkpoint:
    """The parser at the start of a statement: the next token's index, the block depth
    there, and the state stack."""

    index: int
    depth: int
    stack: list[int]


def _recover(tables: Tables, lay: Layout, filename: str,
             lexical_lines: frozenset[int]) -> tuple[list[Diagnostic], set[int]]:
    """Parse `lay.tokens` with error recovery: the syntax diagnostics, and the lines of the
    text skipped (from each error to where parsing resumed)."""
    tokens = lay.tokens
    n = len(tokens)
    depth_before = _depths(tokens)
    end = _end_token(tokens)
    states = tables.states
    stack = [tables.start]
    checkpoint = _Checkpoint(0, 0, list(stack))
    diagnostics: list[Diagnostic] = []
    failed: set[tuple[int, int]] = set()  # (token index, checkpoint index) that failed
    skipped: set[int] = set()
    i = 0
    while True:
        tok = tokens[i] if i < n else end
        if _step(tables, stack, tok.type):
            if i >= n:
                return diagnostics, skipped
            i += 1
            if tok.type in _LAYOUT and _STATEMENT_START in states[stack[-1]]:
                checkpoint = _Checkpoint(i, depth_before[i], list(stack))
            continue
        if not (lay.is_quiet(i) or tok.line in lexical_lines):  # else: already reported
            expected = _expected_before(tables, checkpoint, tokens, i)
            before = tokens[checkpoint.index:i]  # the failed statement up to the error
            following = tokens[i + 1] if i + 1 < n else end
            diagnostics.append(_part_b_keyword(expected, tok, before, following, filename)
                               or _syntax_error(expected, tok, before, filename))
        if i >= n:
            return diagnostics, skipped
        resume = _resume_at(tokens, depth_before, i, checkpoint.depth)
        skipped.update(range(tok.line, tokens[min(resume, n - 1)].line + 1))
        if resume == i and (i, checkpoint.index) in failed:
            resume = i + 1  # this token cannot be parsed here at all: drop it
        failed.add((i, checkpoint.index))
        stack = list(checkpoint.stack)
        checkpoint = _Checkpoint(resume, checkpoint.depth, checkpoint.stack)
        i = resume


def _expected_before(tables: Tables, checkpoint: _Checkpoint, tokens: Sequence[Token],
                     i: int) -> set[str]:
    """The terminals acceptable just before token `i`, replayed from the statement start."""
    stack = list(checkpoint.stack)
    for k in range(checkpoint.index, min(i, len(tokens))):
        _step(tables, stack, tokens[k].type)
    return tables.accepts(stack)


def _depths(tokens: Sequence[Token]) -> list[int]:
    """The block depth before each token (and after the last)."""
    depths = [0] * (len(tokens) + 1)
    d = 0
    for k, tok in enumerate(tokens):
        depths[k] = d
        if tok.type == "_INDENT":
            d += 1
        elif tok.type == "_DEDENT":
            d -= 1
    depths[len(tokens)] = d
    return depths


def _resume_at(tokens: Sequence[Token], depth_before: Sequence[int], i: int,
               depth: int) -> int:
    """Where to go on after an error at token `i` in a statement that started at block depth
    `depth`: the next statement at that depth, or the `_DEDENT` that ends its block, or the
    end (`len(tokens)`). A line that starts with `else` continues the failed statement (an
    `if`), so it is skipped with its block."""
    n = len(tokens)
    j = i
    while j < n:
        kind = tokens[j].type
        if kind == "_DEDENT" and depth_before[j] == depth:
            return j
        if (j > i and depth_before[j] == depth and kind not in _LAYOUT and kind != "ELSE"
                and tokens[j - 1].type in ("_NL", "_DEDENT")):
            return j
        j += 1
    return n


def _end_token(tokens: Sequence[Token]) -> Token:
    if not tokens:
        return Token("$END", "", 0, 1, 1, 1, 1, 0)
    return tokens[-1].point_after("$END")


# ---------------------------------------------------------------------- messages


def _error_span(tok: Token, filename: str) -> Span:
    return Span(filename, tok.line, tok.column, tok.end_line,
                max(tok.end_column, tok.column + 1) if tok.end_line == tok.line
                else tok.end_column)


#: Tokens that, right after a Part B keyword, show it was meant as a name (`if = 2`,
#: `abstract(3)`, `true.x`).
_AFTER_A_NAME: Final = frozenset({"EQUAL", "LPAR", "DOT", "IS"})


def _part_b_keyword(expected: set[str], tok: Token, before: Sequence[Token], following: Token,
                    filename: str) -> Diagnostic | None:
    """`part-b-keyword` (B1): a Part A program that uses a word Part B made a keyword as a
    name. Recognised where a name was expected inside a statement and a Part B keyword came
    (`float if = 2`), or at the start of a statement when a token that follows names comes
    next (`else = 2`), or where the token after a Part B keyword is one that follows names
    (`if = 2`)."""
    if (tok.value in PART_B_KEYWORDS and tok.type != "NAME" and "NAME" in expected
            and (before or following.type in _AFTER_A_NAME)):
        word, at = tok.value, tok
    elif (tok.type in _AFTER_A_NAME and before and before[-1].value in PART_B_KEYWORDS
          and before[-1].type != "NAME"):
        word, at = before[-1].value, before[-1]
    else:
        return None
    return error(_error_span(at, filename), "part-b-keyword",
                 f"'{word}' is a keyword of the Part B language (docs/language.md B1) and "
                 f"cannot be a name: rename it",
                 "the keywords of Part B: " + " ".join(sorted(PART_B_KEYWORDS, key=str.lower)))


def _syntax_error(expected: set[str], tok: Token, before: Sequence[Token],
                  filename: str) -> Diagnostic:
    """The diagnostic for a syntax error at `tok`, where `expected` could have come, in the
    statement whose tokens up to `tok` are `before`."""
    span = _error_span(tok, filename)
    notes: list[str] = []
    if tok.type == "_INDENT":
        message = "unexpected indentation: this line is indented deeper than the one above"
        if "_INDENT" not in expected:
            notes.append("only a function declaration, 'repeat' or a transformation "
                         "opens an indented block")
    elif expected == {"_INDENT"}:
        message = f"expected an indented block, found {describe_token(tok)}"
    else:
        message = f"expected {describe_expected(expected)}, found {describe_token(tok)}"
    if tok.type in _OPERATORS and "JV_CLOSE" in expected:
        notes.append("a JVector element is a number, a name or a parenthesised expression: "
                     "write <(a + b) ...>")
    if tok.type == "COMMA" and tok.value == "":
        notes.append("inside [ ] and < >, white space separates elements")
    if tok.type == "ELSE" and not before:
        notes.append("'else' continues an 'if': it stands at the indentation of its 'if', "
                     "right after the 'if' block")
    # Part B words that stand where a Part A name could (`Pose(1, 2)`, `x = true(1)`);
    # keywords that open statements (`if`, `while`, ...) are most likely meant as such.
    words = [t.value for t in (*before, tok)
             if t.value in PART_B_KEYWORDS and t.type in ("BOOLEAN", "POSE", "TYPE")]
    if words:
        notes.append(f"'{words[0]}' is a keyword of the Part B language (docs/language.md "
                     f"B1): where it is meant as a name, rename it")
    return error(span, "syntax-error", message, *notes)


#: How terminals read in messages.
_WORDS: Final = {
    "NAME": "a name", "NUMBER": "a number", "UNIT": "a unit",
    "TYPE": "a type", "JVECTOR": "a type", "IS": "'is'", "SYNC": "'sync'", "REPEAT": "'repeat'",
    "TRANSFORM": "'transform'", "RETURN": "'return'", "SCALE": "'Scale'",
    "TRANSLATE": "'Translate'", "POSE": "'Pose'", "STRING": "a string",
    "BOOLEAN": "'true' or 'false'", "IF": "'if'", "ELSE": "'else'", "WHILE": "'while'",
    "ABSTRACT": "'abstract'", "FOLLOWS": "'follows'", "TOGETHER": "'together'",
    "AFTER": "'after'", "ROTATE": "'RotateX', 'RotateY' or 'RotateZ'",
    "MIRROR": "'MirrorX', 'MirrorY' or 'MirrorZ'", "COMPOSE": "'<<'", "PLUS": "'+'",
    "MINUS": "'-'", "STAR": "'*'", "SLASH": "'/'", "EQUAL": "'='", "DOT": "'.'",
    "COMMA": "','", "LPAR": "'('", "RPAR": "')'", "LSQB": "'['", "RSQB": "']'",
    "JV_OPEN": "'<'", "JV_CLOSE": "'>'", "LT": "'<'", "GT": "'>'", "LE": "'<='",
    "GE": "'>='", "EQEQ": "'=='", "NE": "'!='", "AND": "'&&'", "OR": "'||'", "BANG": "'!'",
    "_NL": "the end of the line", "_INDENT": "an indented block",
    "_DEDENT": "the end of the block", "$END": "the end of the file",
}
_OPERATORS: Final = frozenset({"COMPOSE", "PLUS", "MINUS", "STAR", "SLASH", "OR", "AND",
                               "EQEQ", "NE", "LT", "LE", "GT", "GE"})
_EXPRESSION_START: Final = frozenset(
    {"NAME", "NUMBER", "LPAR", "LSQB", "JV_OPEN", "MINUS", "SCALE", "TRANSLATE", "ROTATE",
     "MIRROR", "POSE", "STRING", "BOOLEAN", "BANG"})
_STATEMENT_START_TOKENS: Final = frozenset(
    {"TYPE", "JVECTOR", "NAME", "RETURN", "SYNC", "REPEAT", "TRANSFORM", "SCALE",
     "TRANSLATE", "ROTATE", "MIRROR", "POSE", "IF", "WHILE", "TOGETHER", "ABSTRACT"})
#: Order of mention: punctuation that closes something first, layout last.
_ORDER: Final = ["RPAR", "RSQB", "JV_CLOSE", "COMMA", "LPAR", "EQUAL", "DOT", "IS"]


def describe_expected(expected: set[str]) -> str:
    """What the parser expected, in words: `an expression`, `')' or ','`, ..."""
    expected = set(expected)
    phrases: list[str] = []
    if _STATEMENT_START_TOKENS <= expected:
        expected -= _STATEMENT_START_TOKENS
        phrases.append("a statement")
    if _EXPRESSION_START <= expected:
        expected -= _EXPRESSION_START
        phrases.append("an expression")
    if _OPERATORS <= expected:
        expected -= _OPERATORS | {"DOT"}  # after an operand: a binary operator or `.`
        phrases.append("an operator")
    if "TYPE" in expected:
        expected.discard("JVECTOR")  # one of the types
    ordered = sorted(expected, key=lambda t: (_ORDER.index(t) if t in _ORDER else len(_ORDER),
                                              t.startswith("_") or t == "$END", t))
    phrases += [_WORDS.get(t, t) for t in ordered]
    if not phrases:
        return "nothing more"
    if len(phrases) == 1:
        return phrases[0]
    return ", ".join(phrases[:-1]) + " or " + phrases[-1]


def describe_token(tok: Token) -> str:
    """The token found, in words: `name 'x'`, `number 42`, `the end of the line`, ..."""
    kind = tok.type
    if kind == "NAME":
        return f"name '{tok.value}'"
    if kind == "NUMBER":
        return f"number {tok.value}"
    if kind in ("TYPE", "JVECTOR"):
        return f"type '{tok.value}'"
    if kind == "UNIT":
        return f"unit '{tok.value}'"
    if kind == "COMMA" and tok.value == "":
        return "another element"
    if kind == "STRING":
        return "a string"
    if kind == "BOOLEAN":
        return f"'{tok.value}'"
    if kind in ("ROTATE", "MIRROR"):
        return f"'{tok.value}'"
    return _WORDS.get(kind, repr(tok.value))
