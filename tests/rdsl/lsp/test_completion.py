"""Completion: functions on a component, variables in scope, components, keywords, snippets."""

from __future__ import annotations

import pytest
from lsprotocol import types
from pytest_lsp import LanguageClient

from tests.rdsl.lsp.conftest import change_text, doc, find, open_text, pos
from tests.rdsl.lsp.programs import ARMS

URI = "file:///tmp/complete.rdsl"


async def complete(client: LanguageClient, position: types.Position,
                   uri: str = URI) -> dict[str, types.CompletionItem]:
    found = await client.text_document_completion_async(
        types.CompletionParams(text_document=doc(uri), position=position))
    assert isinstance(found, types.CompletionList)
    return {f"{i.label}:{i.detail}": i for i in found.items}


def labels(items: dict[str, types.CompletionItem], kind: types.CompletionItemKind) -> set[str]:
    return {i.label for i in items.values() if i.kind == kind}


@pytest.mark.asyncio(loop_scope="module")
async def test_after_a_component_and_a_dot_its_functions(client: LanguageClient) -> None:
    assert list(await open_text(client, URI, ARMS)) == []
    # typing `left_arm.` makes the text unparsable: completion uses the last tree
    end = len(ARMS.split("\n")) - 1
    found = await change_text(client, URI, ARMS + "left_arm.")
    assert found  # a syntax error
    items = await complete(client, pos(end, len("left_arm.")))
    assert set(labels(items, types.CompletionItemKind.Function)) >= {"moveTo", "reach",
                                                                      "home", "ready"}
    reach = items["reach:void Arm.reach(CVector at)"]
    assert reach.insert_text == "reach(${1:at})"
    assert reach.insert_text_format == types.InsertTextFormat.Snippet
    assert "Reach a point from above" in str(reach.documentation)
    assert "moveTo:void left_arm.moveTo(CVector pose)" in items
    assert "open" not in labels(items, types.CompletionItemKind.Function)  # gripper state
    items = await complete(client, pos(end, len("left_arm")))  # before the dot: everything
    assert "left_arm" in labels(items, types.CompletionItemKind.Class)


@pytest.mark.asyncio(loop_scope="module")
async def test_abstract_receiver_and_fields(client: LanguageClient) -> None:
    text = ARMS + "left_gripper.\n"
    await change_text(client, URI, text)
    items = await complete(client, pos(len(ARMS.split("\n")) - 1, len("left_gripper.")))
    assert {"open", "close", "moveTo"} <= labels(items, types.CompletionItemKind.Function)
    assert "reach" not in labels(items, types.CompletionItemKind.Function)
    text = ARMS + "float z = table.\n"
    await change_text(client, URI, text)
    items = await complete(client, pos(len(ARMS.split("\n")) - 1, len("float z = table.")))
    assert labels(items, types.CompletionItemKind.Field) == {"x", "y", "z", "roll", "pitch",
                                                             "yaw"}


@pytest.mark.asyncio(loop_scope="module")
async def test_variables_in_scope_components_keywords_snippets(
        client: LanguageClient) -> None:
    assert list(await change_text(client, URI, ARMS)) == []
    # inside Arm.reach, after `above` is declared: at, above, table; not d (declared later)
    inside = find(ARMS, "Arm.moveTo(at)")
    items = await complete(client, inside)
    assert labels(items, types.CompletionItemKind.Variable) == {"at", "above", "table"}
    assert {"left_arm", "right_arm", "Arm", "left_gripper"} <= labels(
        items, types.CompletionItemKind.Class)
    assert {"repeat", "sync", "transform", "follows"} <= labels(
        items, types.CompletionItemKind.Keyword)
    snippets = {i.label: i for i in items.values() if i.kind == types.CompletionItemKind.Snippet}
    assert {"follows", "together", "transform"} <= set(snippets)
    assert snippets["follows"].insert_text is not None
    assert "follows" in snippets["follows"].insert_text
    assert "length" in labels(items, types.CompletionItemKind.Function)
    # at the top level after the function: table only (at and above are local)
    items = await complete(client, find(ARMS, "left_arm.reach"))
    assert labels(items, types.CompletionItemKind.Variable) == {"table"}
    items = await complete(client, pos(len(ARMS.split("\n")) - 1, 0))
    assert labels(items, types.CompletionItemKind.Variable) == {"table", "d"}


@pytest.mark.asyncio(loop_scope="module")
async def test_no_completion_in_a_comment_or_out_of_range(client: LanguageClient) -> None:
    items = await complete(client, find(ARMS, "point"))
    assert items == {}
    assert await client.text_document_completion_async(
        types.CompletionParams(text_document=doc(URI), position=pos(9999, 3))) is None


@pytest.mark.asyncio(loop_scope="module")
async def test_variables_on_an_empty_indented_line_at_the_end_of_a_body(
        client: LanguageClient) -> None:
    text = ARMS.replace("    Arm.moveTo(at)\n", "    Arm.moveTo(at)\n    \n")
    uri = "file:///tmp/complete-empty.rdsl"
    await open_text(client, uri, text)
    line = text.split("\n").index("    ")
    items = await complete(client, pos(line, 4), uri)
    assert labels(items, types.CompletionItemKind.Variable) == {"at", "above", "table"}
    items = await complete(client, pos(line, 0), uri)  # not indented: the top level
    assert labels(items, types.CompletionItemKind.Variable) == {"table"}
