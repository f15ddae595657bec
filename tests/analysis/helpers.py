"""The analysis tests' ways of getting an analysed program, against a library robot.

- `analysed(source, robot_name)`: parse, then `language.analyse`; the tree only. The test
  demands what it looks at (`language.diagnostics(root)`, `reported(root, code)`).
- `checked(source, robot)`: what `rdsl check` runs (`rdsl.api.check_source`): the tree and
  every diagnostic.
"""

from __future__ import annotations

from rdsl.analysis import language
from rdsl.api import check_source
from rdsl.ast_spec.rdsl_nodes import Compilation
from rdsl.ast_spec.source import Diagnostic
from rdsl.syntax.parse import parse_program
from tests.robot_models import model


def analysed(source: str, robot_name: str = "yumi") -> Compilation:
    """The analysed tree of `source` (file name `test.rdsl`); the source must parse."""
    parsed = parse_program(source, "test.rdsl")
    assert parsed.program is not None, parsed.diagnostics
    return language.analyse(parsed.program, model(robot_name), "test.rdsl")


def reported(root: Compilation, code: str) -> list[Diagnostic]:
    """The diagnostics of the analysed tree `root` with the code `code`."""
    return [d for d in language.diagnostics(root) if d.code == code]


def checked(source: str, robot: str = "yumi") -> tuple[Compilation, list[Diagnostic]]:
    """The tree and the diagnostics of checking `source` (file name `t.rdsl`); the source must
    parse."""
    result = check_source(source, model(robot), "t.rdsl")
    assert result.compilation is not None, result.diagnostics
    return result.compilation, result.diagnostics
