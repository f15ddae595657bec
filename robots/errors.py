"""The one error type of robot loading, and the diagnostic codes it carries.

Loading a robot either returns a complete `RobotModel` or raises `RobotLoadError`, whose
`diagnostics` name the file and line of every problem found (never a Python traceback).
SRDF elements that name something the URDF (or the SRDF) lacks are skipped, as MoveIt's
srdfdom skips them: each gives a warning (`robot_warning`), which a loaded model keeps in
`RobotModel.warnings` and a `RobotLoadError` lists with its errors.

Its codes (`robot-...`, the category `robot` of the registry `rdsl.ir.errorcodes`) are
explained in docs/diagnostics.md, "Robot descriptions".
"""

from __future__ import annotations

from collections.abc import Iterable

from rdsl.ast_spec.source import Diagnostic, Severity, Span, error, warning
from rdsl.ir import errorcodes


class RobotLoadError(Exception):
    """A robot description could not be loaded; `diagnostics` says where and why."""

    def __init__(self, diagnostics: Iterable[Diagnostic]) -> None:
        self.diagnostics: list[Diagnostic] = sorted(diagnostics, key=lambda d: d.sort_key)
        errors = [d for d in self.diagnostics if d.severity is Severity.ERROR]
        first = (errors or self.diagnostics)[0].message if self.diagnostics else "robot load failed"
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


def robot_warning(file: str, line: int, col: int, code: str, message: str) -> Diagnostic:
    """A warning at a point of a robot description file: an SRDF element that names
    something the robot lacks, which is skipped as MoveIt's srdfdom skips it."""
    assert errorcodes.lookup(code).category == "robot", code
    return warning(Span.point(file, max(1, line), max(1, col)), code, message)
