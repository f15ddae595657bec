"""Every feature, at any cursor in the example programs, answers without raising (in process:
the features are pure functions of an `Analysis` and a cursor), and what it answers is
well formed: spans inside the text, tokens sorted and disjoint, renames that keep the
program clean."""

from __future__ import annotations

import functools
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from rdsl.api import check_source
from rdsl.lsp import completion, formatting, hover, navigation, symbols, tokens
from rdsl.lsp.documents import Analysis, analyse_document
from rdsl.lsp.positions import Cursor
from rdsl.lsp.settings import Settings

EXAMPLES = sorted((Path(__file__).resolve().parents[3] / "examples").glob("*.rdsl"))


@functools.cache
def analysed(path: Path) -> Analysis:
    return analyse_document(path.as_uri(), path.read_text(), 1, Settings())


def inside(analysis: Analysis, line: int, col: int) -> bool:
    lines = analysis.lines
    return 1 <= line <= len(lines) and 1 <= col <= len(lines[line - 1]) + 1


@pytest.mark.parametrize("path", EXAMPLES, ids=lambda p: p.stem)
def test_examples_are_clean_and_tokens_well_formed(path: Path) -> None:
    analysis = analysed(path)
    assert analysis.root is not None and not analysis.diagnostics
    found = tokens.semantic_tokens(analysis)
    assert found
    for (a, _, _), (b, _, _) in zip(found, found[1:], strict=False):
        assert (a.line, a.end_col) <= (b.line, b.col)
    for span, _, _ in found:
        assert inside(analysis, span.line, span.col) and inside(analysis, span.line,
                                                                span.end_col - 1)
    new = formatting.formatted(analysis.text, analysis.root, analysis.filename)
    assert new is None or check_source(new, analysis.model, "f").diagnostics == []


@settings(max_examples=150, deadline=None)
@given(st.data())
def test_every_feature_anywhere(data: st.DataObject) -> None:
    analysis = analysed(data.draw(st.sampled_from(EXAMPLES)))
    lines = analysis.lines
    line = data.draw(st.integers(1, len(lines)))
    cursor = Cursor(line, data.draw(st.integers(1, len(lines[line - 1]) + 1)))
    shown = hover.hover(analysis, cursor)
    if shown is not None:
        assert shown[0] and inside(analysis, shown[1].line, shown[1].col)
    for place in navigation.definition(analysis, cursor):
        assert place.uri is not None or inside(analysis, place.span.line, place.span.col)
    for span in navigation.references(analysis, cursor, True):
        assert inside(analysis, span.line, span.col)
    completion.complete(analysis, cursor)
    try:
        spans = symbols.rename(analysis, cursor, "renamed_name")
    except symbols.RenameRefused:
        return
    text = apply(lines, spans, "renamed_name")
    assert analysis.model is not None
    assert check_source(text, analysis.model, "r").diagnostics == []


def apply(lines: list[str], spans: list, name: str) -> str:
    out = list(lines)
    for span in sorted(spans, key=lambda s: (s.line, s.col), reverse=True):
        text = out[span.line - 1]
        out[span.line - 1] = text[:span.col - 1] + name + text[span.end_col - 1:]
    return "\n".join(out)
