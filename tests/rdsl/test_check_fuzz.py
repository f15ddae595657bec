"""Fuzzing `check` (parse and full analysis) with hypothesis: random bytes, random token
streams and mutations of valid programs never raise; they give positioned diagnostics.

The parser has its own fuzz tests (tests/syntax/test_parse_fuzz.py); these go through
`rdsl.api`, so every analysis aspect runs on whatever parses, and lowering and the trace back
end run on whatever checks clean.
"""

from __future__ import annotations

from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from rdsl.analysis.lowering import lower
from rdsl.api import InputError, check_file, check_source
from rdsl.ast_spec.source import Diagnostic
from rdsl.backends.errors import RunError
from rdsl.backends.planning.planner import unit_planner_for
from rdsl.backends.trace.runner import run_trace
from tests.robot_models import model
from tests.syntax.test_parse_fuzz import PART_B_PROGRAM

EXAMPLES = sorted((Path(__file__).resolve().parents[2] / "examples").glob("*.rdsl"))
YUMI_PROGRAMS = [p.read_text() for p in EXAMPLES if "robot: panda" not in p.read_text()]
YUMI_PROGRAMS.append(PART_B_PROGRAM)  # Part B
FUZZ = settings(max_examples=60, deadline=None,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large])

TOKENS = ["is", "sync", "repeat", "transform", "return", "void", "float", "int", "CVector",
          "JVector", "Transformation", "MirrorX", "MirrorY", "RotateZ", "Scale", "Translate",
          "left_arm", "right_arm", "both_arms", "left_gripper", "Arm", "moveTo", "home",
          "open", "x", "f", "length", "(", ")", "[", "]", "<", ">", "<<", ",", ".", "=", "+",
          "-", "*", "/", "1", "2.5", "90", "deg", "mm", "\n", "\n    ", "\n        ", "//c",
          # Part B (docs/language.md B1)
          "bool", "true", "false", "if", "else", "while", "abstract", "follows", "together",
          "after", "Pose", "Object", "==", "!=", "<=", ">=", "&&", "||", "!", '"s"', "print",
          ".x", "getPosition"]


def assert_well_formed(diagnostics: list[Diagnostic], text: str) -> None:
    lines = max(1, text.count("\n") + 1)
    for d in diagnostics:
        assert 1 <= d.span.line <= lines + 1 and d.span.col >= 1, d
        assert d.code and d.message


def check_and_run(text: str) -> None:
    """Check; when clean, lower and run it on the trace back end (unit): no exception but
    RunError may come out."""
    result = check_source(text, model("yumi"), "fuzz.rdsl")
    assert_well_formed(result.diagnostics, text)
    if result.ok and result.compilation is not None:
        program = lower(result.compilation)
        try:
            run_trace(program, unit_planner_for(model("yumi")), max_time=30.0)
        except RunError as err:
            assert err.diagnostic.code


@FUZZ
@given(st.binary(max_size=300))
def test_random_bytes_through_check_file(tmp_path_factory, data: bytes) -> None:
    path = tmp_path_factory.mktemp("fuzz") / "fuzz.rdsl"
    path.write_bytes(data)
    try:
        result = check_file(path, model("yumi"))
    except InputError as exc:  # not UTF-8: one diagnostic naming the file
        assert [d.code for d in exc.diagnostics] == ["bad-encoding"]
        return
    assert_well_formed(result.diagnostics, data.decode())


@FUZZ
@given(st.lists(st.sampled_from(TOKENS), max_size=80))
def test_random_token_streams(tokens: list[str]) -> None:
    check_and_run(" ".join(tokens))


@st.composite
def mutated(draw: st.DrawFn) -> str:
    lines = draw(st.sampled_from(YUMI_PROGRAMS)).splitlines()
    for _ in range(draw(st.integers(1, 3))):
        if not lines:
            break
        i = draw(st.integers(0, len(lines) - 1))
        match draw(st.sampled_from(["delete", "duplicate", "swap", "indent", "dedent"])):
            case "delete":
                del lines[i]
            case "duplicate":
                lines.insert(i, lines[i])
            case "swap":
                j = draw(st.integers(0, len(lines) - 1))
                lines[i], lines[j] = lines[j], lines[i]
            case "indent":
                lines[i] = "    " + lines[i]
            case "dedent":
                lines[i] = lines[i][4:] if lines[i].startswith("    ") else lines[i][1:]
    return "\n".join(lines) + "\n"


@FUZZ
@given(mutated())
def test_mutations_of_valid_programs(text: str) -> None:
    check_and_run(text)
