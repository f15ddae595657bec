"""docs/diagnostics.md: one section per registered code, in the part of its category, and
every example in it true.

- Program checks: the wrong example reports its code (its inline expectations hold), the
  corrected one checks clean; an "At run time:" example checks clean and its run on the trace
  back end reports what it marks.
- Grammar files: the same for `.ast` examples, read and generated.
- Run time: a wrong example checks clean and its run reports what it marks, the corrected
  one runs clean; sections without examples are listed in RUN_TIME_WITHOUT_EXAMPLE.
- Input and the command line, robot descriptions: described, without examples.
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from functools import cache
from pathlib import Path

import pytest

from rdsl.api import check_source
from rdsl.ast_spec.codegen import generate_source
from rdsl.ast_spec.grammar import GrammarError, parse_grammar
from rdsl.ast_spec.source import Diagnostic
from rdsl.backends.errors import RunError
from rdsl.backends.registry import Backend, RunOptions, get_backend
from rdsl.ir.errorcodes import REGISTRY, lookup
from tests.analysis.expectations import codes_reported, compare, mismatches, model, robot_of
from tests.ir.test_errorcodes import cpp_codes, python_codes

ROOT = Path(__file__).resolve().parents[2]
DOC = ROOT / "docs" / "diagnostics.md"
_HEAD = re.compile(r"^(?:## (?P<part>.+?)|### `(?P<code>[a-z0-9-]+)`)\s*$", re.M)
_BLOCK = re.compile(r"^(Wrong|Corrected|At run time):\s*\n```(rdsl|ast)\n(.*?)```", re.S | re.M)

#: The parts of the page and the category of the codes each explains.
PARTS = {
    "Program checks": "static",
    "Input and the command line": "static",
    "Grammar files": "static",
    "Robot descriptions": "robot",
    "Run time": "run-time",
}
PROGRAM, INPUT, GRAMMAR, ROBOT, RUN = PARTS

#: Run-time codes no program that passes `rdsl check` shows on the trace back end: found
#: only by the PyBullet or MoveIt back ends, or only for a broken lowering (a bug).
RUN_TIME_WITHOUT_EXAMPLE = {
    "nesting-too-deep", "planning-failed", "unknown-joint", "collision", "simulator",
    "cannot-write", "missing-target", "void-value", "arity", "internal", "locate-failed",
    # Part B run-time codes: examples once the front end checks Part B programs
    "getter-in-together", "follower-moved", "backend-unsupported",
}


@dataclass
class Section:
    code: str
    part: str
    text: str
    examples: dict[str, tuple[str, str]] = field(default_factory=dict)  # kind -> (lang, text)


def sections() -> dict[str, Section]:
    text = DOC.read_text(encoding="utf-8")
    heads = list(_HEAD.finditer(text))
    found: dict[str, Section] = {}
    part = ""
    for head, nxt in zip(heads, [*heads[1:], None], strict=True):
        if head.group("part"):
            part = head.group("part")
            continue
        code = head.group("code")
        assert code not in found, f"two sections for {code}"
        body = text[head.end(): nxt.start() if nxt else len(text)]
        examples = {kind: (lang, block) for kind, lang, block in _BLOCK.findall(body)}
        found[code] = Section(code, part, body, examples)
    return found


SECTIONS = sections() if DOC.exists() else {}


def of_part(part: str) -> list[str]:
    return sorted(c for c, s in SECTIONS.items() if s.part == part)


def test_every_registered_code_has_a_section_and_every_section_a_registered_code() -> None:
    assert not set(REGISTRY) - set(SECTIONS), "registered codes without a section"
    assert not set(SECTIONS) - set(REGISTRY), "sections of codes not in ir/errorcodes.py"


@pytest.mark.parametrize("code", sorted(SECTIONS))
def test_section_stands_in_the_part_of_its_category(code: str) -> None:
    part = SECTIONS[code].part
    assert part in PARTS, f"{code}: under an unknown part {part!r}"
    assert PARTS[part] == lookup(code).category, f"{code}: under {part!r}"


# --- program checks --------------------------------------------------------------------


@pytest.mark.parametrize("code", of_part(PROGRAM))
def test_section_has_a_wrong_and_a_corrected_example(code: str) -> None:
    examples = SECTIONS[code].examples
    assert {"Wrong", "Corrected"} <= set(examples), f"{code}: needs both examples"
    assert {lang for lang, _ in examples.values()} == {"rdsl"}


@pytest.mark.parametrize("code", of_part(PROGRAM))
def test_wrong_example_reports_its_code(code: str) -> None:
    wrong = SECTIONS[code].examples["Wrong"][1]
    assert code in codes_reported(wrong)
    assert not mismatches(wrong, f"<{code} wrong>"), mismatches(wrong, f"<{code} wrong>")


@pytest.mark.parametrize("code", of_part(PROGRAM))
def test_corrected_example_checks_clean(code: str) -> None:
    corrected = SECTIONS[code].examples["Corrected"][1]
    assert not mismatches(corrected, f"<{code} corrected>")
    assert not codes_reported(corrected)


# --- run time --------------------------------------------------------------------------


@cache
def trace_backend() -> Backend:
    return get_backend("trace")


def run(source: str, filename: str) -> list[Diagnostic]:
    """Check `source` (it must check clean) and run it on the trace back end with the default
    options of `rdsl run --backend trace`: the run's warnings, or the error that stopped it."""
    robot = model(robot_of(source))
    checked = check_source(source, robot, filename)
    assert not checked.diagnostics, [str(d.message) for d in checked.diagnostics]
    from rdsl.analysis.lowering import lower

    assert checked.compilation is not None
    try:
        result = trace_backend().run(lower(checked.compilation), robot, RunOptions())
    except RunError as err:
        return [err.diagnostic]
    return list(result.warnings)


RUN_EXAMPLES = sorted(
    [(c, "At run time") for c in SECTIONS if "At run time" in SECTIONS[c].examples]
    + [(c, "Wrong") for c in of_part(RUN) if "Wrong" in SECTIONS[c].examples])


@pytest.mark.parametrize(("code", "kind"), RUN_EXAMPLES)
def test_run_time_example_reports_its_code(code: str, kind: str) -> None:
    source = SECTIONS[code].examples[kind][1]
    reported = run(source, f"<{code} {kind}>")
    assert code in {d.code for d in reported}
    assert not compare(source, reported), compare(source, reported)


@pytest.mark.parametrize("code", of_part(RUN))
def test_run_time_section_has_examples_unless_listed(code: str) -> None:
    examples = SECTIONS[code].examples
    if code in RUN_TIME_WITHOUT_EXAMPLE:
        assert not examples, f"{code} has examples now: remove it from the list"
    else:
        assert set(examples) == {"Wrong", "Corrected"}, f"{code}: needs both examples"


@pytest.mark.parametrize("code", sorted(c for c in of_part(RUN)
                                        if "Corrected" in SECTIONS[c].examples))
def test_run_time_corrected_example_runs_clean(code: str) -> None:
    assert run(SECTIONS[code].examples["Corrected"][1], f"<{code} corrected>") == []


def back_end_codes() -> set[str]:
    """The codes the back ends report (their Python modules and the C++ runtime)."""
    return set(cpp_codes()) | {code for code, files in python_codes().items()
                               if any(f.startswith("backends/") for f in files)}


def test_program_checks_reported_at_run_time_say_so() -> None:
    static = back_end_codes() & set(of_part(PROGRAM))
    assert "division-by-zero" in static
    silent = [c for c in static if "at run time" not in SECTIONS[c].text.lower()]
    assert not silent, f"sections that do not say how the back ends report them: {silent}"


def test_the_run_time_part_names_the_program_checks_with_run_time_examples() -> None:
    intro = DOC.read_text(encoding="utf-8").split(f"\n## {RUN}\n", 1)[1].split("\n### ", 1)[0]
    named = set(re.findall(r"`([a-z0-9-]+)`", intro)) & set(REGISTRY)
    with_example = {c for c, kind in RUN_EXAMPLES if kind == "At run time"}
    assert named == with_example


# --- grammar files ---------------------------------------------------------------------


def grammar_diagnostics(text: str, filename: str) -> list[Diagnostic]:
    """What reading an `.ast` file and generating its node classes reports."""
    try:
        generate_source(parse_grammar(text, filename))
    except GrammarError as err:
        return err.diagnostics
    return []


@pytest.mark.parametrize("code", of_part(GRAMMAR))
def test_grammar_examples_are_true(code: str) -> None:
    examples = SECTIONS[code].examples
    assert set(examples) == {"Wrong", "Corrected"}, f"{code}: needs both examples"
    assert {lang for lang, _ in examples.values()} == {"ast"}
    wrong = examples["Wrong"][1]
    reported = grammar_diagnostics(wrong, f"{code}.ast")
    assert code in {d.code for d in reported}
    assert not compare(wrong, reported), compare(wrong, reported)
    assert grammar_diagnostics(examples["Corrected"][1], f"{code}-corrected.ast") == []


# --- described only --------------------------------------------------------------------


@pytest.mark.parametrize("code", of_part(INPUT) + of_part(ROBOT))
def test_input_and_robot_sections_describe_their_code(code: str) -> None:
    section = SECTIONS[code]
    assert not section.examples
    assert len(section.text.split()) >= 8, f"{code}: say what it means"
