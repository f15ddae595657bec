"""The one error type of robot loading, and the diagnostic codes it carries.

Loading a robot either returns a complete `RobotModel` or raises `RobotLoadError`, whose
`diagnostics` name the file and line of every problem found (never a Python traceback).

Its codes (`robot-...`, the category `robot` of the registry `rdsl.ir.errorcodes`) are
explained in docs/diagnostics.md, "Robot descriptions".
"""

from __future__ import annotations

from collections.abc import Iterable

from rdsl.ast_spec.source import Diagnostic, Span, error
from rdsl.ir import errorcodes


class RobotLoadError(Exception):
    """A robot description could not be loaded; `diagnostics` says where and why."""

    def __init__(self, diagnostics: Iterable[Diagnostic]) -> None:
        self.diagnostics: list[Diagnostic] = sorted(diagnostics, key=lambda d: d.sort_key)
        first = self.diagnostics[0].message if self.diagnostics else "robot load failed"
        super().__init__(first)

    def __str__(self) -> str:
        return "\n".join(
            f"{d.span.file}:{d.span.line}:{d.span.col}: {d.severity.value}: {d.message} [{d.code}]"
            for d in self.diagnostics
        )


def robot_error(file: str, line: int, col: int, code: str, message: str) -> Diagnostic:
    """An error diagnostic at a point of a robot description file (1-based line and column)."""
    assert errorcodes.lookup(code).category == "robot", code
    return error(Span.point(file, max(1, line), max(1, col)), code, message)
