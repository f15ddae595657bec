"""Go to definition, find references, highlights: variables, functions, components."""

from __future__ import annotations

from pathlib import Path

import pytest
from lsprotocol import types
from pytest_lsp import LanguageClient

from rdsl.robots.library import robot_files
from tests.rdsl.lsp.conftest import doc, find, open_text
from tests.rdsl.lsp.programs import ARMS

URI = "file:///tmp/nav.rdsl"

DISPATCH = """left_arm is Arm
right_arm is Arm

void Arm.wave()
    Arm.home()

void left_arm.wave()
    left_arm.ready()

void Arm.twice()
    Arm.wave()
    Arm.wave()

left_arm.twice()
right_arm.wave()
"""


def starts(locations: list[types.Location] | None) -> list[tuple[int, int]]:
    assert locations is not None
    return sorted((loc.range.start.line, loc.range.start.character) for loc in locations)


async def definition(client: LanguageClient, uri: str, position: types.Position):
    found = await client.text_document_definition_async(
        types.DefinitionParams(text_document=doc(uri), position=position))
    assert found is None or isinstance(found, list)
    return [f for f in found or [] if isinstance(f, types.Location)]


async def references(client: LanguageClient, uri: str, position: types.Position,
                     declaration: bool = True) -> list[types.Location]:
    found = await client.text_document_references_async(types.ReferenceParams(
        text_document=doc(uri), position=position,
        context=types.ReferenceContext(include_declaration=declaration)))
    return list(found or [])


@pytest.mark.asyncio(loop_scope="module")
async def test_definition_of_variables_and_parameters(client: LanguageClient) -> None:
    assert list(await open_text(client, URI, ARMS)) == []
    assert starts(await definition(client, URI, find(ARMS, "table)"))) == [(3, 8)]
    assert starts(await definition(client, URI, find(ARMS, "at +"))) == [(7, 23)]
    assert starts(await definition(client, URI, find(ARMS, "above)"))) == [(8, 12)]


@pytest.mark.asyncio(loop_scope="module")
async def test_references_of_a_variable(client: LanguageClient) -> None:
    found = starts(await references(client, URI, find(ARMS, "table =")))
    assert found == [(3, 8), (12, 15), (13, 16), (15, 17)]
    without = starts(await references(client, URI, find(ARMS, "table ="), declaration=False))
    assert without == [(12, 15), (13, 16), (15, 17)]


@pytest.mark.asyncio(loop_scope="module")
async def test_definition_of_a_call_and_a_component(client: LanguageClient) -> None:
    assert starts(await definition(client, URI, find(ARMS, "reach(table)"))) == [(7, 9)]
    found = await definition(client, URI, find(ARMS, "left_arm", 1))
    srdf = [f for f in found if f.uri.endswith(".srdf")]
    assert len(srdf) == 1
    _, srdf_path = robot_files("yumi")
    assert Path(srdf_path).resolve().as_uri() == srdf[0].uri
    line = Path(srdf_path).read_text().split("\n")[srdf[0].range.start.line]
    assert '<group name="left_arm"' in line
    assert (0, 0) in starts([f for f in found if f.uri == URI])  # `left_arm is Arm`
    found = await definition(client, URI, find(ARMS, "Arm.moveTo"))
    assert starts(found) == [(0, 0), (1, 0)]  # Arm: both `is` statements


@pytest.mark.asyncio(loop_scope="module")
async def test_definition_of_a_state_is_its_group_state_in_the_srdf(
        client: LanguageClient) -> None:
    found = await definition(client, URI, find(ARMS, "open()"))
    assert len(found) == 1 and found[0].uri.endswith(".srdf")
    _, srdf_path = robot_files("yumi")
    line = Path(srdf_path).read_text().split("\n")[found[0].range.start.line]
    assert "group_state" in line and '"open"' in line and "left_gripper" in line


@pytest.mark.asyncio(loop_scope="module")
async def test_dispatch_aware_definition_and_references(client: LanguageClient) -> None:
    uri = "file:///tmp/dispatch.rdsl"
    assert [d.code for d in await open_text(client, uri, DISPATCH)] == []
    # `Arm.wave()` inside Arm.twice runs left_arm.wave on left_arm, Arm.wave on right_arm
    assert starts(await definition(client, uri, find(DISPATCH, "wave()", 2))) == [(3, 9),
                                                                                   (6, 14)]
    # references of left_arm.wave: its declaration and the two calls that may run it
    found = starts(await references(client, uri, find(DISPATCH, "wave()", 1)))
    assert found == [(6, 14), (10, 8), (11, 8)]
    # references of Arm.wave add `right_arm.wave()`
    found = starts(await references(client, uri, find(DISPATCH, "wave()", 0)))
    assert found == [(3, 9), (10, 8), (11, 8), (14, 10)]


@pytest.mark.asyncio(loop_scope="module")
async def test_references_of_a_component_and_highlights(client: LanguageClient) -> None:
    found = starts(await references(client, URI, find(ARMS, "Arm", 0)))
    assert found == [(0, 12), (1, 13), (7, 5), (9, 4), (10, 4)]
    highlights = await client.text_document_document_highlight_async(
        types.DocumentHighlightParams(text_document=doc(URI), position=find(ARMS, "above =")))
    assert highlights is not None and len(highlights) == 2
