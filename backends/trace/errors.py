"""Run-time errors of the trace back end: a Diagnostic plus the trace written so far."""

from __future__ import annotations

from typing import TYPE_CHECKING

from rdsl.ast_spec.source import Diagnostic, Span, error, render_text
from rdsl.backends.lowered import Loc

if TYPE_CHECKING:
    from rdsl.backends.trace.trace_format import Trace


def span_of(file: str, loc: Loc) -> Span:
    """The source span of a lowered construct (a one-column span where the end is unknown)."""
    if loc.end_line <= 0:
        return Span.point(file, loc.line, loc.col)
    return Span(file, loc.line, loc.col, loc.end_line, loc.end_col)


class RunError(Exception):
    """A run-time error (LANGUAGE.md A9/A10): stops the run; `trace` holds what ran before."""

    def __init__(self, diagnostic: Diagnostic, trace: Trace | None = None) -> None:
        super().__init__(render_text(diagnostic, {}))
        self.diagnostic = diagnostic
        self.trace = trace


def run_error(file: str, loc: Loc, code: str, message: str) -> RunError:
    return RunError(error(span_of(file, loc), code, message))
