"""Semantic tokens, formatting and quick fixes."""

from __future__ import annotations

import pytest
from lsprotocol import types
from pytest_lsp import LanguageClient

import rdsl
from rdsl.lsp.features import LEGEND
from rdsl.syntax.parse import parse_program
from tests.rdsl.lsp.conftest import doc, open_text, pos
from tests.rdsl.lsp.test_symbols import apply

URI = "file:///tmp/editing.rdsl"

UNITS = """left_arm is Arm
void Arm.turn(float by)
    Arm.moveTo([0.4, 0.2, 25 mm, 180 deg, 0, by])
left_arm.turn(90)
"""


def decode(data: list[int], text: str) -> list[tuple[str, str, set[str]]]:
    """(token text, type, modifiers) of an encoded token list (ASCII text)."""
    lines = text.split("\n")
    out = []
    line = start = 0
    for i in range(0, len(data), 5):
        dl, ds, length, kind, bits = data[i:i + 5]
        line += dl
        start = ds if dl else start + ds
        mods = {m for b, m in enumerate(LEGEND.token_modifiers) if bits & (1 << b)}
        out.append((lines[line][start:start + length], LEGEND.token_types[kind], mods))
    return out


@pytest.mark.asyncio(loop_scope="module")
async def test_semantic_tokens_mark_components_functions_and_units(
        client: LanguageClient) -> None:
    assert list(await open_text(client, URI, UNITS)) == []
    found = await client.text_document_semantic_tokens_full_async(
        types.SemanticTokensParams(text_document=doc(URI)))
    assert found is not None
    shown = decode(list(found.data), UNITS)
    assert ("left_arm", "class", set()) in shown
    assert ("Arm", "class", {"abstract"}) in shown
    assert ("turn", "function", {"declaration"}) in shown
    assert ("turn", "function", set()) in shown
    assert ("moveTo", "function", {"defaultLibrary"}) in shown
    assert ("by", "parameter", {"declaration"}) in shown and ("by", "parameter", set()) in shown
    assert ("25", "number", set()) in shown and ("mm", "unit", set()) in shown
    assert ("deg", "unit", set()) in shown
    assert ("float", "type", set()) in shown


MESSY = """left_arm is Arm
void Arm.reach(CVector at)
  // the approach
  CVector above = at + [0, 0, 0.10,
                        0, 0, 0]
  Arm.moveTo(above)\t
  repeat (2)
        Arm.moveTo(at)
left_arm.reach([0.4, 0.2, 0.1, 180, 0, 90])
"""

TIDY = """left_arm is Arm
void Arm.reach(CVector at)
    // the approach
    CVector above = at + [0, 0, 0.10,
                          0, 0, 0]
    Arm.moveTo(above)
    repeat (2)
        Arm.moveTo(at)
left_arm.reach([0.4, 0.2, 0.1, 180, 0, 90])
"""


@pytest.mark.asyncio(loop_scope="module")
async def test_formatting_normalises_indentation(client: LanguageClient) -> None:
    uri = "file:///tmp/messy.rdsl"
    assert [d.code for d in await open_text(client, uri, MESSY)] == []
    edits = await client.text_document_formatting_async(types.DocumentFormattingParams(
        text_document=doc(uri), options=types.FormattingOptions(tab_size=4,
                                                                insert_spaces=True)))
    assert edits is not None and len(edits) == 1
    assert edits[0].new_text == TIDY
    before, after = parse_program(MESSY, "m"), parse_program(TIDY, "m")
    assert before.program is not None and after.program is not None
    assert before.program.tree_equal(after.program)
    uri = "file:///tmp/tidy.rdsl"
    await open_text(client, uri, TIDY)
    assert not await client.text_document_formatting_async(types.DocumentFormattingParams(
        text_document=doc(uri), options=types.FormattingOptions(tab_size=4,
                                                                insert_spaces=True)))


TYPOS = """CVector table = [0.4, 0.2, 0.1, 180, 0, 90]
left_arm.moveTo(tabel)
left_arm.mvoeTo(table)
lft_arm.moveTo(table)
"""


@pytest.mark.asyncio(loop_scope="module")
async def test_quick_fixes_for_did_you_mean(client: LanguageClient) -> None:
    uri = "file:///tmp/typos.rdsl"
    found = await open_text(client, uri, TYPOS)
    assert len(found) == 3
    text = TYPOS
    for line in (1, 2, 3):
        actions = await client.text_document_code_action_async(types.CodeActionParams(
            text_document=doc(uri), range=types.Range(start=pos(line, 0), end=pos(line, 0)),
            context=types.CodeActionContext(diagnostics=[])))
        assert actions is not None and len(actions) == 1
        action = actions[0]
        assert isinstance(action, types.CodeAction)
        assert action.kind == types.CodeActionKind.QuickFix
        assert action.edit is not None and action.edit.changes is not None
        text = apply(text, list(action.edit.changes[uri]))
    assert rdsl.check(text) == []
    assert "left_arm.moveTo(table)" in text and "left_arm.mvoeTo" not in text
    none = await client.text_document_code_action_async(types.CodeActionParams(
        text_document=doc(uri), range=types.Range(start=pos(0, 0), end=pos(0, 3)),
        context=types.CodeActionContext(diagnostics=[])))
    assert not none
