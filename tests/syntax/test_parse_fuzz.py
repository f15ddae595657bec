"""Hypothesis fuzzing of `parse_program`: random bytes, random text, random token streams and
mutations of valid programs never raise; they give a tree or well-formed diagnostics, and a
few mutated lines give a few diagnostics, not a cascade."""

from __future__ import annotations

import os
import re

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from rdsl.ast_spec.source import Severity, has_errors, render_all_text
from rdsl.syntax.parse import ParseResult, parse_bytes, parse_program
from tests.syntax.test_parse_examples import LANGUAGE_MD_EXAMPLE, VALID_EXAMPLES

CODES = {"syntax-error", "tab-indent", "bad-dedent", "unterminated-comment", "bad-character",
         "bad-number", "bad-encoding", "unclosed-bracket", "bad-escape", "unterminated-string",
         "part-b-keyword", "chained-comparison"}
#: RDSL_FUZZ=n runs n examples per test (default 150; thousands for a long search).
FUZZ = settings(max_examples=int(os.environ.get("RDSL_FUZZ", "150")), deadline=None,
                suppress_health_check=[HealthCheck.too_slow])


def check(result: ParseResult, text: str) -> None:
    """What every result must satisfy, whatever the input."""
    assert (result.program is None) == has_errors(result.diagnostics)
    assert result.diagnostics == sorted(result.diagnostics, key=lambda d: d.sort_key)
    n_lines = max(1, len(text.splitlines()))
    for d in result.diagnostics:
        assert d.code in CODES, (d.code, d.message)
        assert d.severity is Severity.ERROR
        assert d.span.file == "f.rdsl"
        assert 1 <= d.span.line <= n_lines + 1 and d.span.col >= 1
        assert (d.span.line, d.span.col) <= (d.span.end_line, d.span.end_col)
        assert d.message and "\n" not in d.message
    render_all_text(result.diagnostics, {"f.rdsl": text})
    if result.program is not None:
        for node in result.program.walk():
            assert node.span is not None


@FUZZ
@given(st.binary(max_size=400))
def test_random_bytes(data: bytes) -> None:
    result = parse_bytes(data, "f.rdsl")
    check(result, data.decode("utf-8", errors="surrogateescape"))


@FUZZ
@given(st.text(alphabet=st.sampled_from(list("aXy_09.e-+*/<>=()[],;\"#@\\ \t\n\r/*")
                                        + ["\x00", "\u00e9", "\u2028", "\ufeff"]),
               max_size=300))
def test_random_text(text: str) -> None:
    check(parse_program(text, "f.rdsl"), text)


TOKENS = ["is", "sync", "repeat", "transform", "return", "void", "float", "int", "CVector",
          "JVector", "Transformation", "Scale", "Translate", "RotateX", "RotateY", "MirrorZ",
          "left_arm", "Arm", "x", "f", "moveTo", "deg", "mm", "m", "0", "42", "1.5", ".5",
          "1e-3", "1e", "<<", "<", ">", "(", ")", "[", "]", ",", ".", "=", "+", "-", "*",
          "/", "//", "/*", "*/", "==", "&&", "!", "@", "\n", "\n", "\n    ", "\n  ", "\t",
          " ", " ",
          # Part B (docs/language.md B1)
          "bool", "true", "false", "if", "else", "while", "abstract", "follows", "together",
          "after", "Pose", "Object", "||", "!=", "<=", ">=", '"', '"s"', '"\\n"', '"\\q"',
          "print", "p.x", ".yaw"]


@FUZZ
@given(st.lists(st.sampled_from(TOKENS), max_size=120), st.sampled_from(["", " "]))
def test_random_token_streams(tokens: list[str], sep: str) -> None:
    text = sep.join(tokens)
    check(parse_program(text, "f.rdsl"), text)


PART_B_PROGRAM = """\
abstract Arm
left_arm is Arm
abstract float Arm.reachOf(CVector p)
Arm other = right_arm
JVector<left_arm> home = <0 -130 -135 30 0 40 0>
CVector p = [0.4 0.2 -0.1 180 0 90]
bool ok = p.z > 0 && !left_arm.contact()
if p.x < 0.5 || ok
    left_arm.moveTo(p)
else if p.y >= 0
    other.moveLinear(p)
else
    print("far: \\"", p.x, "\\"\\n")
while p.z > 0.1
    p = p - [0 0 0.01 0 0 0]
sync
sync [left_arm] after [right_arm]
right_arm follows left_arm
    left_arm.moveTo(p)
together [left_arm right_arm]
    left_arm.moveTo(p)
    right_arm.moveTo(p)
transform Pose p << RotateZ p.yaw
    Arm.gripper().open()
"""
PROGRAMS = [LANGUAGE_MD_EXAMPLE, *VALID_EXAMPLES.values(), PART_B_PROGRAM]


def test_the_part_b_program_parses() -> None:
    result = parse_program(PART_B_PROGRAM, "f.rdsl")
    assert result.diagnostics == [] and result.program is not None


@st.composite
def mutated(draw: st.DrawFn) -> tuple[str, int]:
    """A valid program with a few lines deleted, duplicated, swapped or re-indented; and
    the number of changes."""
    lines = draw(st.sampled_from(PROGRAMS)).splitlines()
    changes = draw(st.integers(1, 3))
    for _ in range(changes):
        if not lines:
            break
        i = draw(st.integers(0, len(lines) - 1))
        op = draw(st.sampled_from(["delete", "duplicate", "swap", "indent", "dedent", "tab",
                                   "join", "cut"]))
        if op == "delete":
            del lines[i]
        elif op == "duplicate":
            lines.insert(i, lines[i])
        elif op == "swap":
            j = draw(st.integers(0, len(lines) - 1))
            lines[i], lines[j] = lines[j], lines[i]
        elif op == "indent":
            lines[i] = " " * draw(st.integers(1, 6)) + lines[i]
        elif op == "dedent":
            lines[i] = lines[i].lstrip()
        elif op == "tab":
            lines[i] = "\t" + lines[i].lstrip()
        elif op == "join" and i + 1 < len(lines):
            lines[i:i + 2] = [lines[i] + " " + lines[i + 1].lstrip()]
        elif op == "cut":
            k = draw(st.integers(0, len(lines[i])))
            lines[i] = lines[i][:k]
    return "\n".join(lines) + "\n", changes


@FUZZ
@given(mutated())
def test_mutated_programs(case: tuple[str, int]) -> None:
    text, changes = case
    result = parse_program(text, "f.rdsl")
    check(result, text)
    # No cascade: each change costs at most a couple of diagnostics.
    assert len(result.diagnostics) <= 2 * changes, [
        (d.span.line, d.code, d.message) for d in result.diagnostics]


@FUZZ
@given(st.sampled_from(PROGRAMS), st.integers(0, 2000), st.text(min_size=1, max_size=3))
def test_inserted_characters(program: str, where: int, junk: str) -> None:
    where %= len(program) + 1
    text = program[:where] + junk + program[where:]
    check(parse_program(text, "f.rdsl"), text)


def test_kebab_case_codes() -> None:
    assert all(re.fullmatch(r"[a-z]+(-[a-z]+)*", c) for c in CODES)
