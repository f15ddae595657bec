"""One evaluation of the watched file: check it, run it, keep what the page and API show.

The run goes through the same steps as `rdsl run` (`rdsl.running`): check, lower, run on a
back end. The trace model is the default; `--backend pybullet` runs the simulator where it
accepts the program, and otherwise (a Part B program, which it refuses) the trace model,
with the refusal shown as a warning so the page still plays something.
"""

from __future__ import annotations

import io
import time
from pathlib import Path

import attrs

from rdsl.api import InputError
from rdsl.ast_spec.source import Diagnostic, Severity, Span, error, sort_diagnostics
from rdsl.backends.errors import RunError, RunInterrupted
from rdsl.backends.registry import RunOptions, get_backend
from rdsl.backends.result import RunResult
from rdsl.backends.trace_format import Trace, trace_to_json
from rdsl.ir.program import ObjectDecl, Program
from rdsl.robots.model import RobotModel
from rdsl.running import compile_program


@attrs.frozen
class Snapshot:
    """What the page and `GET /api/state` show of one evaluation of the file.

    `version` counts evaluations from 1; `objects` are the program's world objects (those
    of the last program that lowered, so a typo does not empty the scene); `trace` is None
    when the program did not run; `backend` is the back end that ran it."""

    version: int
    file: str
    diagnostics: tuple[Diagnostic, ...]
    trace: Trace | None
    objects: tuple[ObjectDecl, ...]
    backend: str | None
    seconds: float

    @property
    def errors(self) -> int:
        return sum(d.severity is Severity.ERROR for d in self.diagnostics)

    def state_json(self) -> dict[str, object]:
        """The body of `GET /api/state`."""
        return {"version": self.version, "file": self.file, "backend": self.backend,
                "diagnostics": [d.to_json() for d in self.diagnostics],
                "trace": None if self.trace is None else trace_to_json(self.trace)}


def evaluate(path: Path, model: RobotModel, backend: str, options: RunOptions, version: int,
             previous: Snapshot | None = None) -> Snapshot:
    """Check and run `path`; never raises for a bad or unreadable program (its diagnostics
    say what is wrong), nor for a failure of rdsl itself (an `internal-error` diagnostic:
    the page must stay up while the user edits)."""
    began = time.perf_counter()
    objects = () if previous is None else previous.objects
    try:
        return _evaluate(path, model, backend, options, version, objects, began)
    except Exception as exc:  # a bug of rdsl: reported on the page, which stays up
        return _internal(path, version, objects, began, exc)


def _evaluate(path: Path, model: RobotModel, backend: str, options: RunOptions, version: int,
              objects: tuple[ObjectDecl, ...], began: float) -> Snapshot:
    try:
        result, program = compile_program(path, model)
    except InputError as exc:
        return Snapshot(version, str(path), tuple(exc.diagnostics), None, objects, None,
                        time.perf_counter() - began)
    found = list(result.diagnostics)
    if program is None:
        return Snapshot(version, str(path), tuple(sort_diagnostics(found)), None, objects,
                        None, time.perf_counter() - began)
    trace, ran_on, problems = run_program(program, model, backend, options)
    return Snapshot(version, str(path), tuple(sort_diagnostics([*found, *problems])), trace,
                    program.objects, ran_on, time.perf_counter() - began)


def run_program(program: Program, model: RobotModel, backend: str, options: RunOptions
                ) -> tuple[Trace | None, str, list[Diagnostic]]:
    """Run a lowered program: its trace (what ran before a run-time error), the back end that
    ran it, and the run's diagnostics."""
    try:
        ran = _run(program, model, backend, options)
    except RunError as err:
        return err.trace, backend, [err.diagnostic]
    except RunInterrupted as stopped:
        return stopped.trace, backend, []
    return ran.trace, backend, list(ran.warnings)


def _run(program: Program, model: RobotModel, backend: str, options: RunOptions) -> RunResult:
    """Run on the back end; the trace model's `print` lines go into the trace only (the
    page shows them), not to the terminal that `rdsl live` prints its addresses on."""
    if backend != "trace":
        return get_backend(backend).run(program, model, options)
    from rdsl.backends.trace.backend import planner_for
    from rdsl.backends.trace.runner import run_trace

    planner = planner_for(model, options.time_model, options.start_state)
    start = model.start_configuration(options.start_state)
    return run_trace(program, planner, options.max_time, start_joints=start, robot=model,
                     stdout=io.StringIO())


def _internal(path: Path, version: int, objects: tuple[ObjectDecl, ...], began: float,
              exc: BaseException) -> Snapshot:
    d = error(Span.point(str(path), 1, 1), "internal-error",
              f"rdsl failed on this program ({type(exc).__name__}); please report it")
    return Snapshot(version, str(path), (d,), None, objects, None, time.perf_counter() - began)
