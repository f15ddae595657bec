"""Run-time errors of the trace back end: a Diagnostic plus the trace written so far."""

from __future__ import annotations

import itertools
from collections.abc import Sequence
from typing import TYPE_CHECKING

import attrs

from rdsl.ast_spec.source import Diagnostic, Span, error, render_text
from rdsl.ir.program import Loc

if TYPE_CHECKING:
    from rdsl.backends.trace_format import Trace


def span_of(file: str, loc: Loc) -> Span:
    """The source span of a lowered construct (a one-column span where the end is unknown)."""
    if loc.end_line <= 0:
        return Span.point(file, loc.line, loc.col)
    return Span(file, loc.line, loc.col, loc.end_line, loc.end_col)


class RunError(Exception):
    """A run-time error (docs/language.md A9/A10): stops the run; `trace` holds what ran before."""

    def __init__(self, diagnostic: Diagnostic, trace: Trace | None = None) -> None:
        super().__init__(render_text(diagnostic, {}))
        self.diagnostic = diagnostic
        self.trace = trace

    def with_note(self, note: str) -> RunError:
        """The same error with `note` after the diagnostic's notes (same span, code, message)."""
        diagnostic = attrs.evolve(self.diagnostic, notes=(*self.diagnostic.notes, note))
        return RunError(diagnostic, self.trace)

    def with_notes(self, notes: Sequence[str]) -> RunError:
        """The same error with its notes replaced by `notes`."""
        return RunError(attrs.evolve(self.diagnostic, notes=tuple(notes)), self.trace)


class RunInterrupted(KeyboardInterrupt):
    """Ctrl-C stopped a run; `trace` holds what ran before, so it can still be written.

    A KeyboardInterrupt, so that code which knows nothing of traces stops as for Ctrl-C."""

    def __init__(self, trace: Trace) -> None:
        super().__init__("interrupted")
        self.trace = trace


def run_error(file: str, loc: Loc, code: str, message: str) -> RunError:
    return RunError(error(span_of(file, loc), code, message))


MAX_CALL_NOTES = 10
"""At most this many call notes on one error; the middle of a longer chain is summarised."""


def call_note(function: str, component: str | None, loc: Loc) -> str:
    """The note naming one call a run-time error happened inside.

    `function` is the source name, `component` the concrete receiver (None for a global
    function), `loc` where it was called: `in reach (on left_arm), called at line 15:1`."""
    receiver = "" if component is None else f" (on {component})"
    return f"in {function}{receiver}, called at line {loc.line}:{loc.col}"


def compress_call_notes(notes: Sequence[str]) -> tuple[str, ...]:
    """A chain of call notes (innermost first) made readable: a call repeated k times in a
    row (recursion) is one note `... (k nested calls)`; a chain longer than
    MAX_CALL_NOTES keeps its innermost notes and the outermost one, with one note counting
    the calls left out between them."""
    runs = [(note, len(list(group))) for note, group in itertools.groupby(notes)]
    if len(runs) > MAX_CALL_NOTES:
        kept = MAX_CALL_NOTES - 2
        hidden = sum(count for _, count in runs[kept:-1])
        runs = [*runs[:kept], (f"... {hidden} more calls ...", 1), runs[-1]]
    return tuple(note if count == 1 else f"{note} ({count} nested calls)"
                 for note, count in runs)

