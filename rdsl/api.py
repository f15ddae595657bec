"""The public Python API: check a program against a robot, from text or from a file.

    >>> import rdsl
    >>> [d.code for d in rdsl.check("left_arm.moveTo(<0, -130, 135, 30, 0, 40, 0>)")]
    []
"""

from __future__ import annotations

from pathlib import Path

import attrs

from rdsl.ast_spec.gc_pause import collector_paused
from rdsl.ast_spec.rdsl_nodes import Compilation
from rdsl.ast_spec.source import Diagnostic, Span, error, has_errors, sort_diagnostics
from rdsl.robots.errors import RobotLoadError
from rdsl.robots.library import load_robot, load_robot_files
from rdsl.robots.model import RobotModel
from rdsl.syntax.parse import parse_program

MAX_SOURCE_BYTES = 16 * 1024 * 1024
"""Larger source files are refused with a diagnostic (no robot program is that long)."""


@attrs.frozen
class CheckResult:
    """The outcome of checking one program: its diagnostics, and the analysed tree if the
    program parsed (None otherwise); `sources` maps file names to text for rendering."""

    diagnostics: list[Diagnostic]
    sources: dict[str, str]
    compilation: Compilation | None = None

    @property
    def ok(self) -> bool:
        return not has_errors(self.diagnostics)


class InputError(Exception):
    """Unreadable input (a missing file, a broken robot description): exit code 2."""

    def __init__(self, diagnostics: list[Diagnostic]) -> None:
        super().__init__("; ".join(d.message for d in diagnostics))
        self.diagnostics = diagnostics


def resolve_robot(
    robot: str | RobotModel = "yumi", urdf: Path | None = None, srdf: Path | None = None
) -> RobotModel:
    """A robot of the library by name, or any robot from URDF + SRDF. Raises InputError."""
    try:
        if urdf is not None or srdf is not None:
            if urdf is None or srdf is None:
                raise InputError([error(Span.point("<command line>", 1, 1), "usage",
                                        "--urdf and --srdf must be given together")])
            return load_robot_files(urdf, srdf)
        if isinstance(robot, RobotModel):
            return robot
        return load_robot(robot)
    except RobotLoadError as exc:
        raise InputError(exc.diagnostics) from None


def read_source(path: Path) -> str:
    """The text of a source file, or InputError naming the file (missing, too big, binary)."""
    name = str(path)
    try:
        size = path.stat().st_size
        if size > MAX_SOURCE_BYTES:
            raise InputError([error(Span.point(name, 1, 1), "file-too-large",
                                    f"the file is {size:,} bytes; at most "
                                    f"{MAX_SOURCE_BYTES:,} are accepted")])
        data = path.read_bytes()
    except OSError as exc:
        raise InputError([error(Span.point(name, 1, 1), "unreadable-file",
                                f"cannot read the file: {exc.strerror or exc}")]) from None
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as exc:
        line = data.count(b"\n", 0, exc.start) + 1
        col = exc.start - (data.rfind(b"\n", 0, exc.start) + 1) + 1
        raise InputError([error(Span.point(name, line, col), "bad-encoding",
                                f"the file is not UTF-8 text (byte 0x{data[exc.start]:02x})")
                          ]) from None


def check_source(source: str, model: RobotModel, filename: str = "<input>") -> CheckResult:
    """Parse and analyse `source` against `model`; never raises for bad programs."""
    from rdsl.analysis.language import analyse, diagnostics

    sources = {filename: source}
    # Checking allocates millions of long-lived objects (nodes, memo entries) and no cyclic
    # garbage: the collector is paused, and what the check built is tenured on the way out.
    with collector_paused(tenure_after=True):
        parsed = parse_program(source, filename)
        if parsed.program is None:
            return CheckResult(sort_diagnostics(parsed.diagnostics), sources)
        root = analyse(parsed.program, model, filename)
        found = sort_diagnostics([*parsed.diagnostics, *diagnostics(root)])
    return CheckResult(found, sources, root)


def check(source: str, robot: str | RobotModel = "yumi",
          filename: str = "<input>") -> list[Diagnostic]:
    """The diagnostics of program text `source` checked against `robot` (default: YuMi)."""
    return check_source(source, resolve_robot(robot), filename).diagnostics


def check_file(path: Path, model: RobotModel) -> CheckResult:
    """Check a program file. Raises InputError when the file cannot be read."""
    return check_source(read_source(path), model, str(path))
