"""Source text, positions and diagnostics: the generic vocabulary every stage reports in.

Nothing here is robot-specific. A `Span` is 1-based (line, column) to (end_line, end_col),
end exclusive, as editors and docs/language.md A10 count. A `Diagnostic` is plain data; rendering
(text with the source line and a caret, or JSON) is a pure function of diagnostics and sources.
"""

from __future__ import annotations

import json
from collections.abc import Iterable, Mapping
from enum import StrEnum

import attrs


class Severity(StrEnum):
    ERROR = "error"
    WARNING = "warning"
    NOTE = "note"


@attrs.frozen(order=True)
class Span:
    """A region of one source file; lines and columns count from 1, the end is exclusive."""

    file: str
    line: int
    col: int
    end_line: int
    end_col: int

    @staticmethod
    def point(file: str, line: int, col: int) -> Span:
        return Span(file, line, col, line, col + 1)

    def to(self, other: Span) -> Span:
        """The smallest span covering `self` and `other` (same file)."""
        start = min((self.line, self.col), (other.line, other.col))
        end = max((self.end_line, self.end_col), (other.end_line, other.end_col))
        return Span(self.file, start[0], start[1], end[0], end[1])


@attrs.frozen
class Diagnostic:
    """One reported problem: where, how bad, a kebab-case code, and a human message."""

    span: Span
    severity: Severity
    code: str
    message: str
    notes: tuple[str, ...] = ()

    @property
    def sort_key(self) -> tuple[str, int, int, int, str]:
        rank = 0 if self.severity is Severity.ERROR else 1
        return (self.span.file, self.span.line, self.span.col, rank, self.message)

    def to_json(self) -> dict[str, object]:
        return {
            "file": self.span.file,
            "line": self.span.line,
            "col": self.span.col,
            "end_line": self.span.end_line,
            "end_col": self.span.end_col,
            "severity": self.severity.value,
            "code": self.code,
            "message": self.message,
        }


def error(span: Span, code: str, message: str, *notes: str) -> Diagnostic:
    return Diagnostic(span, Severity.ERROR, code, message, tuple(notes))


def warning(span: Span, code: str, message: str, *notes: str) -> Diagnostic:
    return Diagnostic(span, Severity.WARNING, code, message, tuple(notes))


def sort_diagnostics(diagnostics: Iterable[Diagnostic]) -> list[Diagnostic]:
    """Sorted by position, duplicates removed (docs/language.md A10: all of them, in order)."""
    return sorted(set(diagnostics), key=lambda d: d.sort_key)


def has_errors(diagnostics: Iterable[Diagnostic]) -> bool:
    return any(d.severity is Severity.ERROR for d in diagnostics)


def render_text(diagnostic: Diagnostic, sources: Mapping[str, str]) -> str:
    """`FILE:LINE:COL: severity: message [code]`, the source line, and a caret under the span."""
    s = diagnostic.span
    head = f"{s.file}:{s.line}:{s.col}: {diagnostic.severity.value}: {diagnostic.message}"
    head += f" [{diagnostic.code}]"
    lines = [head]
    text = sources.get(s.file)
    if text is not None:
        source_lines = text.splitlines()
        if 1 <= s.line <= len(source_lines):
            line = source_lines[s.line - 1].expandtabs(1)
            if len(line) > 200:  # a huge line: show the part around the caret
                start = max(0, s.col - 60)
                shown, offset = line[start : start + 120], start
            else:
                shown, offset = line, 0
            width = (s.end_col - s.col) if s.end_line == s.line else len(line) - s.col + 1
            width = max(1, min(width, len(shown) - (s.col - 1 - offset)))
            lines.append("    " + shown)
            lines.append("    " + " " * max(0, s.col - 1 - offset) + "^" + "~" * (width - 1))
    lines.extend(f"    note: {n}" for n in diagnostic.notes)
    return "\n".join(lines)


def render_all_text(diagnostics: Iterable[Diagnostic], sources: Mapping[str, str]) -> str:
    return "\n".join(render_text(d, sources) for d in sort_diagnostics(diagnostics))


def render_json(diagnostics: Iterable[Diagnostic]) -> str:
    return json.dumps([d.to_json() for d in sort_diagnostics(diagnostics)], indent=2)
