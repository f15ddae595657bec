"""Document symbols and rename."""

from __future__ import annotations

import pytest
from lsprotocol import types
from pygls.exceptions import JsonRpcException
from pytest_lsp import LanguageClient

import rdsl
from tests.rdsl.lsp.conftest import doc, find, open_text
from tests.rdsl.lsp.programs import ARMS
from tests.rdsl.lsp.test_navigation import DISPATCH

URI = "file:///tmp/symbols.rdsl"


def apply(text: str, edits: list[types.TextEdit]) -> str:
    """Apply non-overlapping edits (protocol positions, ASCII text)."""
    lines = text.split("\n")
    for edit in sorted(edits, key=lambda e: (e.range.start.line, e.range.start.character),
                       reverse=True):
        start, end = edit.range.start, edit.range.end
        assert start.line == end.line
        line = lines[start.line]
        lines[start.line] = line[:start.character] + edit.new_text + line[end.character:]
    return "\n".join(lines)


async def rename(client: LanguageClient, uri: str, position: types.Position,
                 name: str) -> list[types.TextEdit]:
    found = await client.text_document_rename_async(types.RenameParams(
        text_document=doc(uri), position=position, new_name=name))
    assert found is not None and found.changes is not None
    return list(found.changes[uri])


@pytest.mark.asyncio(loop_scope="module")
async def test_document_symbols(client: LanguageClient) -> None:
    assert list(await open_text(client, URI, ARMS)) == []
    found = await client.text_document_document_symbol_async(
        types.DocumentSymbolParams(text_document=doc(URI)))
    assert found is not None
    shown = [(s.name, s.kind) for s in found if isinstance(s, types.DocumentSymbol)]
    assert shown == [("left_arm is Arm", types.SymbolKind.Interface),
                     ("right_arm is Arm", types.SymbolKind.Interface),
                     ("table", types.SymbolKind.Variable),
                     ("Arm.reach", types.SymbolKind.Function),
                     ("d", types.SymbolKind.Variable)]
    reach = found[3]
    assert isinstance(reach, types.DocumentSymbol)
    assert reach.detail == "void Arm.reach(CVector at)"
    assert [c.name for c in reach.children or []] == ["above"]
    assert (reach.selection_range.start.line, reach.selection_range.start.character) == (7, 9)


@pytest.mark.asyncio(loop_scope="module")
async def test_rename_a_variable(client: LanguageClient) -> None:
    edits = await rename(client, URI, find(ARMS, "table)"), "shelf")
    renamed = apply(ARMS, edits)
    assert "table" not in renamed and renamed.count("shelf") == 4
    assert rdsl.check(renamed) == []


@pytest.mark.asyncio(loop_scope="module")
async def test_rename_a_function_follows_dispatch(client: LanguageClient) -> None:
    uri = "file:///tmp/rename_dispatch.rdsl"
    await open_text(client, uri, DISPATCH)
    renamed = apply(DISPATCH, await rename(client, uri, find(DISPATCH, "wave()", 1), "greet"))
    assert "wave" not in renamed and renamed.count("greet") == 5
    assert rdsl.check(renamed) == []
    renamed = apply(DISPATCH, await rename(client, uri, find(DISPATCH, "twice"), "two"))
    assert renamed.count("two()") == 2 and "twice" not in renamed


@pytest.mark.asyncio(loop_scope="module")
async def test_rename_refuses_predefined_functions_and_bad_names(
        client: LanguageClient) -> None:
    with pytest.raises(JsonRpcException, match="predefined"):
        await client.text_document_prepare_rename_async(types.PrepareRenameParams(
            text_document=doc(URI), position=find(ARMS, "open()")))
    with pytest.raises(JsonRpcException, match="not a name"):
        await rename(client, URI, find(ARMS, "table)"), "repeat")
    with pytest.raises(JsonRpcException, match="not a name"):
        await rename(client, URI, find(ARMS, "table)"), "2x")
    found = await client.text_document_prepare_rename_async(types.PrepareRenameParams(
        text_document=doc(URI), position=find(ARMS, "above)")))
    assert isinstance(found, types.Range) and found.start.line == 9
