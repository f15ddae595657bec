"""The one error type of robot loading, and the diagnostic codes it carries.

Loading a robot either returns a complete `RobotModel` or raises `RobotLoadError`, whose
`diagnostics` name the file and line of every problem found (never a Python traceback).

Codes (kebab-case):

- `robot-file`: a file cannot be read (missing, a directory, no permission).
- `robot-xml`: the file is not well-formed XML.
- `robot-xml-forbidden`: the XML declares a DTD, an entity (e.g. "billion laughs") or refers
  to an external entity; such files are rejected before anything is expanded or fetched.
- `robot-urdf`: the URDF is structurally wrong (wrong root element, a missing attribute, a
  number that is not a number, a joint whose parent or child link does not exist, not a tree).
- `robot-missing-limits`: a revolute or prismatic joint has no `<limit>` or no lower, upper
  or velocity bound.
- `robot-srdf`: the SRDF is structurally wrong (wrong root element, a missing attribute, a
  duplicate group or state name, a subgroup cycle, a chain that is not a path in the tree).
- `robot-unknown-joint`: an SRDF element names a joint that the URDF does not have.
- `robot-unknown-link`: an SRDF element names a link that the URDF does not have.
- `robot-unknown-group`: an SRDF element names a group that the SRDF does not declare.
- `robot-state-joint`: a group state sets a joint that is not an actuated joint of its
  group, or leaves one of them unset.
- `robot-state-limits`: a group state value is outside the joint's limits.
- `robot-unknown-state`: the default start state asked for is not a group_state.
- `robot-unknown`: `load_robot` was given a name that is not in the robot library.
"""

from __future__ import annotations

from collections.abc import Iterable

from rdsl.ast_spec.source import Diagnostic, Span, error

CODES: tuple[str, ...] = (
    "robot-file",
    "robot-xml",
    "robot-xml-forbidden",
    "robot-urdf",
    "robot-missing-limits",
    "robot-srdf",
    "robot-unknown-joint",
    "robot-unknown-link",
    "robot-unknown-group",
    "robot-state-joint",
    "robot-state-limits",
    "robot-unknown-state",
    "robot-unknown",
)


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
    assert code in CODES, code
    return error(Span.point(file, max(1, line), max(1, col)), code, message)
