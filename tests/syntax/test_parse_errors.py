"""Every syntax diagnostic code, where it is reported (line and column), what it says, and
error recovery: all errors are reported, each once, with no cascade."""

from __future__ import annotations

import re
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rdsl.ast_spec.source import Severity, render_all_text
from rdsl.syntax.parse import ParseResult, parse_bytes, parse_program


def diagnose(text: str) -> list[tuple[int, int, str]]:
    result = parse_program(text, "e.rdsl")
    assert result.program is None
    return [(d.span.line, d.span.col, d.code) for d in result.diagnostics]


def only(text: str) -> tuple[int, int, str, str]:
    """The one diagnostic of `text`: line, column, code, message."""
    result = parse_program(text, "e.rdsl")
    assert result.program is None
    assert len(result.diagnostics) == 1, [d.message for d in result.diagnostics]
    d = result.diagnostics[0]
    assert d.severity is Severity.ERROR and d.span.file == "e.rdsl"
    return d.span.line, d.span.col, d.code, d.message


# ---------------------------------------------------------------------- one code each


@pytest.mark.parametrize("text, line, col, expected", [
    ("repeat 3\n    f()\n", 1, 8, "expected '(' or the end of the line, found number 3"),
    ("x = \n", 1, 5, "expected an expression, found the end of the line"),
    ("f() g()\n", 1, 5, "expected '.' or the end of the line, found name 'g'"),
    ("left_arm is\n", 1, 12, "expected a name, found the end of the line"),
    ("CVector = 3\n", 1, 9, "expected a name, found '='"),
    ("void f(CVector)\n    g()\n", 1, 15, "expected a name, found ')'"),
    ("sync []\n", 1, 7, "expected a name, found ']'"),
    ("sync [a.b]\n", 1, 8, "expected ']' or ',', found '.'"),
    ("a.b.c\n", 1, 6, "expected '(' or '.', found the end of the line"),
    ("f(1 2)\n", 1, 5, "expected an operator, ')', ',' or a unit, found number 2"),
    ("x = (1 + 2))\n", 1, 12, "expected an operator or the end of the line, found ')'"),
    ("return\n", 1, 7, "expected an expression, found the end of the line"),
    ("f(1]\n", 1, 4, "expected an operator, ')', ',' or a unit, found ']'"),
    ("repeat (2)\nf()\n", 2, 1, "expected an indented block, found name 'f'"),
    ("MirrorX\n", 1, 9, "expected an indented block, found the end of the file"),
    ("f()\n    g()\n", 2, 5, "unexpected indentation"),
    ("    f()\n", 1, 5, "unexpected indentation"),
    ("[1 2 3]\n", 1, 1, "expected a statement or the end of the file, found '['"),
    ("float x = 1 2\n", 1, 13, "expected an operator, a unit or the end of the line, "
                               "found number 2"),
    ("if x\nf()\n", 2, 1, "expected an indented block, found name 'f'"),
    ("else\n    f()\n", 1, 1, "expected a statement or the end of the file, found 'else'"),
    ("sync [a] after\n", 1, 15, "expected '['"),
    ("abstract float f(int x)\n", 1, 17, "expected '.', found '('"),
    ("left_arm follows\n", 1, 17, "expected a name"),
    ("f(<1 + 2>)\n", 1, 6, "expected '>', ',' or a unit, found '+'"),
])
def test_syntax_error(text: str, line: int, col: int, expected: str) -> None:
    assert only(text) == (line, col, "syntax-error", only(text)[3])
    assert only(text)[3].startswith(expected)


def test_jvector_operator_hint() -> None:
    result = parse_program("left_arm.moveTo(<0, a + 1, 2>)\n", "e.rdsl")
    (d,) = result.diagnostics
    assert any("parenthesised expression" in note for note in d.notes)


@pytest.mark.parametrize("text, col, word", [
    ("float if = 2\n", 7, "if"),
    ("if = 2\n", 1, "if"),
    ("x = while + 1\n", 5, "while"),
    ("f(after)\n", 3, "after"),
    ("abstract(3)\n", 1, "abstract"),
    ("void Arm.follows()\n    f()\n", 10, "follows"),
    ("void together(float x)\n    f()\n", 6, "together"),
    ("true = 1\n", 1, "true"),
    ("else = 1\n", 1, "else"),
    ("after(1)\n", 1, "after"),
    ("float Object = 1\n", 7, "Object"),
    ("bool(3)\n", 1, "bool"),
    ("CVector Pose = [1 2 3 4 5 6]\n", 9, "Pose"),
    ("float else\n", 7, "else"),
    ("left_arm is false\n", 13, "false"),
])
def test_a_part_b_keyword_as_a_name_is_part_b_keyword(text: str, col: int, word: str) -> None:
    line, got_col, code, message = only(text)
    assert (line, got_col, code) == (1, col, "part-b-keyword")
    assert message.startswith(f"'{word}' is a keyword of the Part B language")


def test_other_errors_in_a_statement_with_a_part_b_keyword_have_a_note() -> None:
    (d,) = parse_program("Pose(1, 2)\n", "e.rdsl").diagnostics
    assert d.code == "syntax-error"
    assert d.notes == ("'Pose' is a keyword of the Part B language (docs/language.md B1): "
                       "where it is meant as a name, rename it",)


@pytest.mark.parametrize("text, col", [
    ("bool b = a < b < c\n", 16),
    ("bool b = a == b != c\n", 17),
    ("bool b = x && a <= b > c\n", 22),
    ("f(a < b < c)\n", 9),
    ("bool b = 1 + a < b - 2 >= c\n", 24),
])
def test_chained_comparison(text: str, col: int) -> None:
    line, got_col, code, message = only(text)
    assert (line, got_col, code) == (1, col, "chained-comparison")
    assert message.startswith("comparisons do not chain")


@pytest.mark.parametrize("text", ["bool b = (a < b) < c\n", "bool b = a < b && b < c\n",
                                  "bool b = a < (b < c)\n", "bool b = a < b || c > d\n"])
def test_comparisons_in_parentheses_or_joined_by_and_or_do_not_chain(text: str) -> None:
    assert parse_program(text, "e.rdsl").diagnostics == []


def test_misuse_of_the_api_is_an_internal_error_diagnostic_not_an_exception() -> None:
    not_text: Any = b"f()\n"
    result = parse_program(not_text, "e.rdsl")
    assert result.program is None
    assert [d.code for d in result.diagnostics] == ["internal-error"]


def test_unexpected_indentation_explains_which_statements_open_blocks() -> None:
    (d,) = parse_program("f()\n    g()\n", "e.rdsl").diagnostics
    assert any("'repeat'" in note for note in d.notes)


def test_tab_indent() -> None:
    assert only("repeat\n\tf()\n") == (2, 1, "tab-indent",
                                       "a tab in the indentation: use spaces")


def test_tab_indent_is_reported_once_with_a_count_of_the_other_lines() -> None:
    result = parse_program("repeat\n\tf()\n\tg()\n\th()\n", "e.rdsl")
    (d,) = result.diagnostics
    assert (d.span.line, d.code) == (2, "tab-indent")
    assert d.notes == ("2 more lines are indented with tabs",)


def test_a_tab_after_the_indentation_is_white_space() -> None:
    assert parse_program("f(1,\t2)\t// x\n", "e.rdsl").diagnostics == []


def test_bad_dedent() -> None:
    line, col, code, message = only("repeat\n    f()\n  g()\n")
    assert (line, col, code) == (3, 1, "bad-dedent")
    assert message == ("this line is indented to column 3, which matches no enclosing "
                       "block (those start at column 1, 5)")


def test_a_misaligned_line_stays_in_its_block() -> None:
    text = "repeat\n    f()\n  g()\n    h()\n  k()\nm()\n"
    assert diagnose(text) == [(3, 1, "bad-dedent")]
    text = "repeat\n         f()\n    g()\nMirrorX\n    h()\n"
    assert diagnose(text) == [(3, 1, "bad-dedent")]


def test_bad_dedent_is_reported_once_for_a_run_of_lines() -> None:
    assert diagnose("repeat\n    f()\n  g()\n  h()\n  k()\nm()\n") == [(3, 1, "bad-dedent")]


def test_unterminated_comment() -> None:
    assert only("f()\n/* never\nclosed\n") == (
        2, 1, "unterminated-comment", "this '/*' comment is never closed by '*/'")


@pytest.mark.parametrize("text, col, shown", [
    ("f() @\n", 5, "'@'"),
    ("f() $\n", 5, "'$'"),
    ("x = 1 # 2\n", 7, "'#'"),
    ("x = 1;\n", 6, "';'"),
    ("float caf\u00e9 = 1\n", 10, "U+00E9"),
    ("x = `a\n", 5, "'`'"),
    ("x = 1\u00a0+ 2\n", 6, "U+00A0"),
])
def test_bad_character(text: str, col: int, shown: str) -> None:
    line, got_col, code, message = only(text)
    assert (line, got_col, code) == (1, col, "bad-character")
    assert shown in message


def test_nul_byte() -> None:
    assert only("f(\x00)\n") == (1, 3, "bad-character", "NUL byte in the source")


def test_a_run_of_bad_characters_is_one_diagnostic() -> None:
    assert diagnose("x = 1 @@@ $$\n") == [(1, 7, "bad-character"), (1, 11, "bad-character")]


@pytest.mark.parametrize("number", ["1e", "1.2.3", "12abc", "3e5e", "1..2", "0x10", "2kg"])
def test_bad_number(number: str) -> None:
    line, col, code, message = only(f"float x = {number}\n")
    assert (line, col, code) == (1, 11, "bad-number")
    assert f"'{number}' is not a number" in message


def test_bad_encoding() -> None:
    result = parse_bytes(b"f()\n  \xff\xfe g()\nh()\n", "e.rdsl")
    assert [(d.span.line, d.span.col, d.code) for d in result.diagnostics] == [
        (2, 3, "bad-encoding")]
    assert "0xff" in result.diagnostics[0].message


def test_replacement_character_is_bad_encoding() -> None:
    assert only("float l\ufffdnge = 1\n")[:3] == (1, 8, "bad-encoding")


def test_anything_goes_inside_comments() -> None:
    result = parse_bytes(b"// \xff\xfe \x00 @ $\n/* \xe9 */ f()\n", "e.rdsl")
    assert result.diagnostics == [] and result.program is not None


def test_valid_utf8_bytes_parse() -> None:
    result = parse_bytes("// caf\u00e9\nf()\n".encode(), "e.rdsl")
    assert result.diagnostics == [] and result.program is not None


def test_unclosed_bracket_before_a_statement() -> None:
    text = "f(1,\nrepeat\n    g()\nh()\n"
    line, col, code, message = only(text)
    assert (line, col, code) == (1, 2, "unclosed-bracket")
    assert message == "'(' is never closed (expected ')' before the statement on line 2)"


def test_unclosed_bracket_before_a_declaration_but_not_a_parameter() -> None:
    assert diagnose("x = [1 2\nCVector v = x\n") == [(1, 5, "unclosed-bracket")]
    assert parse_program("void f(float a,\n       float b)\n    g(a, b)\n",
                         "e.rdsl").diagnostics == []


def test_unclosed_bracket_at_the_end_of_the_file() -> None:
    assert only("g(1, [2\n") == (1, 2, "unclosed-bracket",
                                 "'(' is never closed (expected ']' before the end of the file)")


def test_unclosed_jvector() -> None:
    assert diagnose("left_arm.moveTo(<1 2 3)\n") == [(1, 23, "syntax-error")]


# ---------------------------------------------------------------------- recovery


def test_every_error_is_reported_sorted_each_once() -> None:
    text = ("x = (1 +\n"                  # 1: unclosed
            "CVector y = [1 2 3]\n"       # 2: fine
            "repeat 3\n"                  # 3: syntax
            "    left_arm.moveTo(y)\n"    # 4: (block of the bad repeat: skipped)
            "float z = 1 @ 2\n"           # 5: bad character (no syntax error too)
            "left_arm.moveTo(<1 2 + 3>)\n"  # 6: syntax
            "z = 4 4\n"                   # 7: syntax
            "repeat (2)\n"                # 8
            "z = 1\n"                     # 9: syntax (no block)
            "transform\n"                 # 10: syntax
            "    f()\n"                   # 11
            "f(1 2)\n"                    # 12: syntax
            "good()\n"
            "/* never closed\n")          # 14: unterminated
    assert diagnose(text) == [
        (1, 5, "unclosed-bracket"),
        (3, 8, "syntax-error"),
        (5, 13, "bad-character"),
        (6, 22, "syntax-error"),
        (7, 7, "syntax-error"),
        (9, 1, "syntax-error"),
        (10, 10, "syntax-error"),
        (12, 5, "syntax-error"),
        (14, 1, "unterminated-comment"),
    ]


def test_errors_inside_blocks_and_after_them() -> None:
    text = ("void Arm.f(CVector p)\n"
            "    Arm.moveTo(p +)\n"        # 2
            "    repeat (2)\n"
            "        Arm.moveTo(p p)\n"    # 4
            "        Arm.moveTo(p)\n"
            "    Arm.moveTo(p))\n"         # 6
            "sync [a b\n"                  # 7: unclosed (f() is read as an element)
            "f()\n")
    assert diagnose(text) == [(2, 19, "syntax-error"), (4, 22, "syntax-error"),
                              (6, 18, "syntax-error"), (7, 6, "unclosed-bracket")]


def test_an_erroneous_block_header_skips_its_block_only() -> None:
    text = "repeat 3\n    f(\n    g(((\nh(\nrepeat\n    k()\nk(\n"
    assert diagnose(text) == [(1, 8, "syntax-error"), (2, 6, "unclosed-bracket"),
                              (7, 2, "unclosed-bracket")]


def test_diagnostics_render_with_the_source_line_and_a_caret() -> None:
    text = "f()\nrepeat 3\n    f()\n"
    result = parse_program(text, "e.rdsl")
    assert render_all_text(result.diagnostics, {"e.rdsl": text}) == (
        "e.rdsl:2:8: error: expected '(' or the end of the line, found number 3 "
        "[syntax-error]\n"
        "    repeat 3\n"
        "           ^")


_STATEMENTS = ["f()", "x = 1", "CVector v = [1 2 3 4 5 6]", "left_arm.moveTo(v)",
               "sync [a b]", "a is B", "JVector j = <1, -2>", "float y = (1 + 2) * 3"]


@settings(max_examples=60, deadline=None)
@given(st.lists(st.sampled_from(_STATEMENTS), min_size=1, max_size=25),
       st.data())
def test_one_diagnostic_per_broken_line(lines: list[str], data: st.DataObject) -> None:
    """Breaking some lines of a valid program (a stray token at the end) gives exactly one
    syntax error on each broken line, and nothing else."""
    broken = data.draw(st.sets(st.integers(0, len(lines) - 1), min_size=1))
    junk = data.draw(st.sampled_from([")", "]", "= =", "+", "repeat", "7 7", ",", "."]))
    text = "".join(line + (" " + junk if i in broken else "") + "\n"
                   for i, line in enumerate(lines))
    result = parse_program(text, "e.rdsl")
    assert result.program is None
    assert [(d.span.line, d.code) for d in result.diagnostics] == [
        (i + 1, "syntax-error") for i in sorted(broken)]


def _codes(result: ParseResult) -> set[str]:
    return {d.code for d in result.diagnostics}


def test_every_code_is_kebab_case() -> None:
    texts = ["repeat 3\n", "repeat\n\tf()\n", "repeat\n  f()\n g()\n", "/*", "@", "1e",
             "f(\n"]
    codes = set().union(*(_codes(parse_program(t, "e.rdsl")) for t in texts))
    texts += ['print("\\q")\n', 'print("a\n', "float if\n", "bool b = a < b < c\n"]
    codes = set().union(*(_codes(parse_program(t, "e.rdsl")) for t in texts))
    assert codes == {"syntax-error", "tab-indent", "bad-dedent", "unterminated-comment",
                     "bad-character", "bad-number", "unclosed-bracket", "bad-escape",
                     "unterminated-string", "part-b-keyword", "chained-comparison"}
    assert all(re.fullmatch(r"[a-z]+(-[a-z]+)*", c) for c in codes)


def test_an_error_in_an_if_header_skips_its_else_parts_too() -> None:
    text = "if x <\n    f()\nelse if y\n    g()\nelse\n    k()\nh(\n"
    assert diagnose(text) == [(1, 7, "syntax-error"), (7, 2, "unclosed-bracket")]


def test_an_else_without_if_is_one_error_with_a_note() -> None:
    result = parse_program("else\n    f()\ng()\n", "e.rdsl")
    (d,) = result.diagnostics
    assert (d.span.line, d.code) == (1, "syntax-error")
    assert any("'else' continues an 'if'" in note for note in d.notes)
