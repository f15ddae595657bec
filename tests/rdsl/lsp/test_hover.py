"""Hover: types, the function dispatch chose with its doc comment, components."""

from __future__ import annotations

import pytest
from lsprotocol import types
from pytest_lsp import LanguageClient

from tests.rdsl.lsp.conftest import doc, find, open_text
from tests.rdsl.lsp.programs import ARMS

URI = "file:///tmp/hover.rdsl"


async def hover_at(client: LanguageClient, needle: str, nth: int = 0,
                   shift: int = 0) -> types.Hover | None:
    position = find(ARMS, needle, nth)
    position.character += shift
    return await client.text_document_hover_async(
        types.HoverParams(text_document=doc(URI), position=position))


def text(found: types.Hover | None) -> str:
    assert found is not None
    assert isinstance(found.contents, types.MarkupContent)
    return found.contents.value


@pytest.mark.asyncio(loop_scope="module")
async def test_hover_on_a_call_names_the_dispatched_function(client: LanguageClient) -> None:
    assert list(await open_text(client, URI, ARMS)) == []
    shown = await hover_at(client, "reach(table)", shift=1)
    value = text(shown)
    assert "void Arm.reach(CVector at)" in value
    assert "declared at line 8" in value
    assert "reached through `left_arm is Arm`" in value
    assert "Reach a point from above,\nthen go down to it." in value
    assert shown is not None and shown.range is not None
    assert (shown.range.start.line, shown.range.start.character) == (12, 9)


@pytest.mark.asyncio(loop_scope="module")
async def test_hover_on_a_call_with_an_abstract_receiver_lists_every_member(
        client: LanguageClient) -> None:
    value = text(await hover_at(client, "moveTo(above)", shift=2))
    assert "on **left_arm**" in value and "on **right_arm**" in value
    assert "void left_arm.moveTo(CVector pose)" in value
    assert "predefined: moves the TCP of left_arm" in value


@pytest.mark.asyncio(loop_scope="module")
async def test_hover_on_a_state_call_and_a_plain_call(client: LanguageClient) -> None:
    assert "SRDF state 'open'" in text(await hover_at(client, "open()"))
    assert "float length(CVector v)" in text(await hover_at(client, "length"))


@pytest.mark.asyncio(loop_scope="module")
async def test_hover_on_variables_and_expressions_gives_their_types(
        client: LanguageClient) -> None:
    value = text(await hover_at(client, "table)", 0))
    assert "CVector table" in value and "line 4" in value
    assert "CVector at" in text(await hover_at(client, "at)", 1))
    assert "parameter" in text(await hover_at(client, "at)", 1))
    assert "`CVector`" in text(await hover_at(client, "* 2"))  # table * 2
    assert "`int`" in text(await hover_at(client, "2)"))


@pytest.mark.asyncio(loop_scope="module")
async def test_hover_on_components(client: LanguageClient) -> None:
    value = text(await hover_at(client, "left_gripper"))
    assert "SRDF group of robot `yumi`" in value
    assert "states: " in value and "open" in value
    assert "yumi.srdf:" in value
    value = text(await hover_at(client, "left_arm", 0))
    assert "joints: yumi_joint_1_l" in value
    assert "left_arm is Arm" in value
    value = text(await hover_at(client, "Arm", 0))
    assert "abstract component" in value and "left_arm, right_arm" in value


@pytest.mark.asyncio(loop_scope="module")
async def test_hover_on_a_declared_function_name(client: LanguageClient) -> None:
    value = text(await hover_at(client, "reach(CVector"))
    assert "void Arm.reach(CVector at)" in value and "then go down" in value


@pytest.mark.asyncio(loop_scope="module")
async def test_hover_on_nothing_and_out_of_range(client: LanguageClient) -> None:
    assert await client.text_document_hover_async(
        types.HoverParams(text_document=doc(URI), position=types.Position(line=2,
                                                                          character=0))) is None
    assert await client.text_document_hover_async(types.HoverParams(
        text_document=doc(URI), position=types.Position(line=10_000, character=99))) is None
