"""Diagnostics on open and on change: the same as `rdsl check`, with codes and notes."""

from __future__ import annotations

import pytest
from lsprotocol import types
from pytest_lsp import LanguageClient

import rdsl
from tests.rdsl.lsp.conftest import change_text, open_text

GOOD = "left_arm.moveTo(<0, -130, 135, 30, 0, 40, 0>)\n"
BAD = """CVector p = [0.4, 0.2, 0.1, 180, 0, 90]
CVector p = [0.4, 0.2, 0.1, 180, 0, 90]
left_arm.moveTo(q)
left_arm.mvoeTo(p)
"""


@pytest.mark.asyncio(loop_scope="module")
async def test_open_publishes_what_check_reports(client: LanguageClient) -> None:
    found = await open_text(client, "file:///tmp/bad.rdsl", BAD)
    expected = rdsl.check(BAD, "yumi", "/tmp/bad.rdsl")
    assert [d.code for d in found] == [d.code for d in expected]
    assert [d.message for d in found] == [d.message for d in expected]
    assert [(d.range.start.line + 1, d.range.start.character + 1) for d in found] == \
        [(d.span.line, d.span.col) for d in expected]
    assert {d.source for d in found} == {"rdsl"}
    assert found[0].severity == types.DiagnosticSeverity.Error


@pytest.mark.asyncio(loop_scope="module")
async def test_notes_are_related_information_pointing_at_their_line(
        client: LanguageClient) -> None:
    found = await open_text(client, "file:///tmp/dup.rdsl", BAD)
    duplicate = next(d for d in found if d.code == "duplicate-variable")
    assert duplicate.related_information
    note = duplicate.related_information[0]
    assert "line 1" in note.message
    assert note.location.range.start.line == 0
    assert note.location.uri == "file:///tmp/dup.rdsl"


@pytest.mark.asyncio(loop_scope="module")
async def test_every_change_republishes(client: LanguageClient) -> None:
    uri = "file:///tmp/change.rdsl"
    assert list(await open_text(client, uri, GOOD)) == []
    found = await change_text(client, uri, GOOD + "left_arm.moveTo(nowhere)\n")
    assert [d.code for d in found] == ["unknown-variable"]
    edit = types.Range(start=types.Position(line=1, character=16),
                       end=types.Position(line=1, character=23))
    found = await change_text(client, uri, "<0, -130, 135, 30, 0, 40, 0>", edit)
    assert list(found) == []


@pytest.mark.asyncio(loop_scope="module")
async def test_syntax_errors_are_published(client: LanguageClient) -> None:
    found = await open_text(client, "file:///tmp/syntax.rdsl", "left_arm.moveTo(<0, 0\n")
    expected = rdsl.check("left_arm.moveTo(<0, 0\n")
    assert [d.code for d in found] == [d.code for d in expected] != []


@pytest.mark.asyncio(loop_scope="module")
async def test_robot_comment_chooses_the_panda(client: LanguageClient) -> None:
    text = "// robot: panda\npanda_hand.open()\nleft_arm.home()\n"
    found = await open_text(client, "file:///tmp/panda.rdsl", text)
    assert [d.code for d in found] == [d.code for d in rdsl.check(text, "panda")]
    assert [d.range.start.line for d in found] == [2]  # only left_arm is unknown


@pytest.mark.asyncio(loop_scope="module")
async def test_unknown_robot_in_the_comment_is_a_diagnostic_there(
        client: LanguageClient) -> None:
    found = await open_text(client, "file:///tmp/nobot.rdsl", "// robot: r2d2\nsync\n")
    assert [d.code for d in found] == ["robot-unknown"]
    assert (found[0].range.start.line, found[0].range.start.character) == (0, 10)
    assert "r2d2" in found[0].message
    assert any("r2d2" in m.message for m in client.log_messages)
