"""Diagnostics in the protocol's terms: the same ones as `rdsl check`, with their codes.

A diagnostic's notes become its related information. A note that names a line of the
program (`the first declaration is at line 3`) points there; any other note points at the
diagnostic itself, so the client still shows it beside the message.
"""

from __future__ import annotations

import re
from collections.abc import Sequence

from lsprotocol import types
from pygls.workspace.position_codec import PositionCodec

from rdsl.ast_spec.source import Diagnostic, Severity, Span
from rdsl.lsp.positions import to_range

SOURCE = "rdsl"
LINE_IN_NOTE = re.compile(r"\bline (\d+)\b")

_SEVERITY = {
    Severity.ERROR: types.DiagnosticSeverity.Error,
    Severity.WARNING: types.DiagnosticSeverity.Warning,
    Severity.NOTE: types.DiagnosticSeverity.Information,
}


def _note_span(note: str, own: Span, lines: Sequence[str]) -> Span:
    match = LINE_IN_NOTE.search(note)
    if match is not None:
        line = int(match.group(1))
        if 1 <= line <= len(lines):
            text = lines[line - 1]
            start = len(text) - len(text.lstrip()) + 1
            return Span(own.file, line, start, line, max(start + 1, len(text) + 1))
    return own


def to_lsp(diagnostic: Diagnostic, uri: str, lines: Sequence[str],
           codec: PositionCodec) -> types.Diagnostic:
    """One diagnostic of a document as the protocol has it."""
    own = diagnostic.span
    related = [types.DiagnosticRelatedInformation(
        location=types.Location(uri=uri, range=to_range(_note_span(note, own, lines), lines,
                                                        codec)),
        message=note) for note in diagnostic.notes]
    return types.Diagnostic(
        range=to_range(own, lines, codec),
        message=diagnostic.message,
        severity=_SEVERITY[diagnostic.severity],
        code=diagnostic.code,
        source=SOURCE,
        related_information=related or None,
    )


def publishable(diagnostics: Sequence[Diagnostic], uri: str, lines: Sequence[str],
                codec: PositionCodec, limit: int | None = None) -> list[types.Diagnostic]:
    """The diagnostics of a document, in the order `rdsl check` reports them: the first
    `limit` of them, and then one more saying how many were left out."""
    shown = diagnostics if limit is None else diagnostics[:limit]
    found = [to_lsp(d, uri, lines, codec) for d in shown]
    left_out = len(diagnostics) - len(shown)
    if left_out:
        last = found[-1]
        found.append(types.Diagnostic(
            range=last.range, severity=types.DiagnosticSeverity.Information, source=SOURCE,
            message=f"{left_out:,} more diagnostics are not shown (`rdsl check` lists "
                    "them all)"))
    return found
