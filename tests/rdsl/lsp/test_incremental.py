"""Incremental re-analysis (`rdsl.lsp.incremental`): after any sequence of one-line edits the
document's diagnostics are exactly those of a fresh `rdsl check` of the edited text, whether
the edit took the incremental path (a token changed in place) or a full check."""

from __future__ import annotations

import sys
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from lsprotocol import types
from pytest_lsp import LanguageClient

import rdsl
from rdsl.api import check_source, resolve_robot
from rdsl.aspects import collection
from rdsl.lsp import settings as settings_
from rdsl.lsp.documents import Analysis, analyse_document
from rdsl.lsp.incremental import changed_lines

sys.path.insert(0, str(Path(__file__).resolve().parents[3] / "bench"))
from check_bench import generate  # noqa: E402

from tests.rdsl.lsp.conftest import change_text, open_text, pos  # noqa: E402

URI = "file:///tmp/incremental.rdsl"
FILE = "/tmp/incremental.rdsl"
LINES = 160
"""Enough statements for the survey to be split in parts (`collection.PART_MIN`)."""

# A few statements with problems, so that edits can both make and mend diagnostics.
TROUBLE = """CVector far = [0.9, 0.9, 0.9, 180, 0, 90]
left_arm.moveTo(far)
int count = 3
repeat (count)
    left_arm.moveTo([0.3, 0.1, 0.2, 180, 0, 90])
"""


def fresh(text: str) -> list[object]:
    return list(check_source(text, resolve_robot("yumi"), FILE).diagnostics)


def analyse(text: str, previous: Analysis | None = None) -> Analysis:
    found = analyse_document(URI, text, None, settings_.Settings(), previous)
    assert found.fault is None, found.fault  # the incremental path never fails
    return found


@pytest.fixture(scope="module")
def base() -> str:
    text = generate(LINES, 3)
    assert len(text.split("\n")) >= collection.PART_MIN
    return text + "\n" + TROUBLE


def _edit(line: str, kind: int, at: int, char: str) -> str:
    """One edit of one line: replace a digit by `char`'s digit (the token path), replace any
    character, insert one, delete one, or replace the line by `char`."""
    digits = [i for i, c in enumerate(line) if c.isdigit()]
    if kind == 0 and digits:
        i = digits[at % len(digits)]
        return line[:i] + str(ord(char) % 10) + line[i + 1:]
    if not line:
        return char
    i = at % len(line)
    if kind == 1:
        return line[:i] + char + line[i + 1:]
    if kind == 2:
        return line[:i] + char + line[i:]
    if kind == 3:
        return line[:i] + line[i + 1:]
    return char


EDITS = st.lists(st.tuples(st.integers(0, 10_000), st.sampled_from([0, 0, 0, 1, 2, 3, 4]),
                           st.integers(0, 200), st.sampled_from("0123456789xq.;[ ")),
                 min_size=1, max_size=4)


@settings(max_examples=60, deadline=None, suppress_health_check=[HealthCheck.too_slow,
                                                                   HealthCheck.function_scoped_fixture])
@given(edits=EDITS)
def test_edited_diagnostics_equal_a_fresh_check(base: str, edits: list[tuple[int, int, int, str]]
                                                ) -> None:
    analysis = analyse(base)
    lines = base.split("\n")
    for line_at, kind, at, char in edits:
        index = 1 + line_at % (len(lines) - 1)  # not the first line (it may name the robot)
        lines[index] = _edit(lines[index], kind, at, char)
        text = "\n".join(lines)
        analysis = analyse(text, analysis)
        assert list(analysis.diagnostics) == fresh(text)


def _replace_number(text: str, old: str, new: str) -> str:
    assert text.count(old) == 1
    return text.replace(old, new)


def test_a_number_edit_is_incremental_and_makes_and_mends_a_diagnostic(base: str) -> None:
    first = analyse(base)
    assert first.recorder is not None
    unreachable = _replace_number(base, "[0.9, 0.9, 0.9,", "[0.9, 0.9, 9.9,")
    second = analyse(unreachable, first)
    assert second.root is first.root  # the same tree, edited in place
    assert list(second.diagnostics) == fresh(unreachable)
    near = _replace_number(unreachable, "[0.9, 0.9, 9.9,", "[0.3, 0.1, 0.2,")
    third = analyse(near, second)
    assert third.root is first.root
    assert list(third.diagnostics) == fresh(near)
    assert first.diagnostics != third.diagnostics  # the far target was one problem less
    assert second.recorder is not None and second.recorder.flushed < 200  # not everything


def test_a_new_line_in_a_short_program_takes_a_full_check(base: str) -> None:
    """Fewer statements than `LONG_LIST`: their list's reads are not recorded, so no splice
    (tests/rdsl/lsp/test_splice.py splices longer programs)."""
    from rdsl.aspects.incremental import LONG_LIST  # noqa: PLC0415

    first = analyse(base)
    assert first.root is not None and len(first.root.program.stmt_list) < LONG_LIST
    text = base + "\nleft_arm.moveTo(nowhere)\n"
    second = analyse(text, first)
    assert second.root is not first.root
    assert [d.code for d in second.diagnostics] == [d.code for d in fresh(text)]


def test_changed_lines() -> None:
    assert changed_lines(["a", "b", "c"], ["a", "x", "c"]) == (2, 2)
    assert changed_lines(["a", "b", "c"], ["y", "b", "x"]) == (1, 3)
    assert changed_lines(["a"], ["a"]) is None
    assert changed_lines(["a"], ["a", "b"]) is None


@pytest.mark.asyncio(loop_scope="module")
async def test_the_server_publishes_after_in_place_edits_what_check_reports(
        client: LanguageClient, base: str) -> None:
    uri = "file:///tmp/served.rdsl"
    lines = base.split("\n")
    assert [d.code for d in await open_text(client, uri, base)] == ["unreachable-pose"]
    row = next(i for i, line in enumerate(lines) if "[0.9, 0.9, 0.9," in line)
    column = lines[row].index("0.9")
    for new, codes in (("0.3, 0.1, 0.2", []), ("9.3, 0.1, 0.2", ["unreachable-pose"]),
                       ("0.3, 0.1, 0.2", [])):
        found = await change_text(client, uri, new, types.Range(start=pos(row, column),
                                                               end=pos(row, column + 13)))
        lines[row] = lines[row][:column] + new + lines[row][column + 13:]
        expected = rdsl.check("\n".join(lines), "yumi", "/tmp/served.rdsl")
        assert [d.code for d in found] == [d.code for d in expected] == codes
        assert [d.message for d in found] == [d.message for d in expected]
