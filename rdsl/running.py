"""`rdsl run`: check, lower and execute a program on a back end, then report.

Kept apart from the argument parsing in `rdsl.cli` so the steps are callable from Python.
Files the user names (`--trace`, `--timeline`) are written atomically: a failed run never
leaves a half-written file behind, and the trace written so far is kept on a run-time error.
"""

from __future__ import annotations

from pathlib import Path

import attrs

from rdsl.api import CheckResult, check_file
from rdsl.ast_spec.source import Diagnostic
from rdsl.backends.errors import RunError, RunInterrupted
from rdsl.backends.output_files import write_text_atomically
from rdsl.backends.registry import RunOptions, get_backend
from rdsl.backends.timeline import timeline_svg
from rdsl.backends.trace_format import Trace, dumps
from rdsl.ir.program import Program
from rdsl.robots.model import RobotModel


@attrs.frozen
class RunOutcome:
    """A finished (or stopped) run: its trace, and the diagnostics of check and run."""

    check: CheckResult
    trace: Trace | None
    diagnostics: tuple[Diagnostic, ...]
    failed: bool
    interrupted: bool = False  # Ctrl-C: `trace` is what ran before it


def compile_program(path: Path, model: RobotModel) -> tuple[CheckResult, Program | None]:
    """Check the file; lower it when it has no errors."""
    from rdsl.analysis.lowering import lower

    result = check_file(path, model)
    if not result.ok or result.compilation is None:
        return result, None
    return result, lower(result.compilation)


def run_file(path: Path, model: RobotModel, backend: str, options: RunOptions) -> RunOutcome:
    """Check, lower and run `path` on `backend`. Raises InputError for unreadable input."""
    result, program = compile_program(path, model)
    if program is None:
        return RunOutcome(result, None, tuple(result.diagnostics), failed=True)
    try:
        ran = get_backend(backend).run(program, model, options)
    except RunError as err:
        return RunOutcome(result, err.trace, (*result.diagnostics, err.diagnostic), failed=True)
    except RunInterrupted as stopped:
        return RunOutcome(result, stopped.trace, tuple(result.diagnostics), failed=True,
                          interrupted=True)
    return RunOutcome(result, ran.trace, (*result.diagnostics, *ran.warnings), failed=False)


def write_outputs(trace: Trace, components: tuple[str, ...], trace_path: Path | None,
                  timeline_path: Path | None) -> None:
    if trace_path is not None:
        write_text_atomically(trace_path, dumps(trace))
    if timeline_path is not None:
        write_text_atomically(timeline_path, timeline_svg(trace, components or None))
