"""Inline expected diagnostics, mypy style: `// E: message [code]` on the offending line.

A program carries its expectations in comments: `// E: ...` for an error, `// W: ...` for a
warning, several on one line separated by further ` // E:` / ` // W:` markers. The message
may be a prefix of the reported one; a trailing `[code]` must match the code exactly. A first
line `// robot: panda` checks against the Panda instead of the YuMi. No line numbers are kept
by hand: the expectation sits on the line it is about.
"""

from __future__ import annotations

import re
from collections.abc import Sequence

import attrs

from rdsl.api import check_source
from rdsl.ast_spec.source import Diagnostic, Severity
from tests.robot_models import model

_MARK = re.compile(r"//\s*([EW]):\s*(.*?)\s*(?=//\s*[EW]:|$)")
_CODE = re.compile(r"^(.*?)\s*\[([a-z0-9]+(?:-[a-z0-9]+)*)\]$")
_ROBOT = re.compile(r"^//\s*robot:\s*(\w+)")


@attrs.frozen
class Expected:
    line: int
    severity: Severity
    message: str
    code: str | None

    def matches(self, d: Diagnostic) -> bool:
        return (d.span.line == self.line and d.severity is self.severity
                and d.message.startswith(self.message)
                and (self.code is None or d.code == self.code))

    def __str__(self) -> str:
        code = f" [{self.code}]" if self.code else ""
        return f"line {self.line}: {self.severity.value}: {self.message}{code}"


def expectations(source: str) -> list[Expected]:
    found = []
    for number, text in enumerate(source.splitlines(), start=1):
        for kind, body in _MARK.findall(text):
            code_match = _CODE.match(body)
            message, code = (code_match.group(1), code_match.group(2)) if code_match else (
                body, None)
            severity = Severity.ERROR if kind == "E" else Severity.WARNING
            found.append(Expected(number, severity, message, code))
    return found


def robot_of(source: str) -> str:
    first = source.splitlines()[0] if source else ""
    match = _ROBOT.match(first)
    return match.group(1) if match else "yumi"


def mismatches(source: str, filename: str) -> list[str]:
    """What differs between the inline expectations and the reported diagnostics."""
    return compare(source, check_source(source, model(robot_of(source)), filename).diagnostics)


def compare(source: str, reported: Sequence[Diagnostic]) -> list[str]:
    """What differs between the inline expectations of `source` and `reported`."""
    problems = []
    unmatched = list(reported)
    for expected in expectations(source):
        hit = next((d for d in unmatched if expected.matches(d)), None)
        if hit is None:
            near = [f"{d.severity.value}: {d.message} [{d.code}]" for d in reported
                    if d.span.line == expected.line]
            problems.append(f"missing   {expected}  (reported on that line: {near or 'none'})")
        else:
            unmatched.remove(hit)
    for d in unmatched:
        problems.append(f"unexpected line {d.span.line}:{d.span.col}: {d.severity.value}: "
                        f"{d.message} [{d.code}]")
    return problems


def codes_reported(source: str) -> set[str]:
    return {d.code for d in check_source(source, model(robot_of(source)), "<doc>").diagnostics}
