"""`rdsl build --backend pybullet -o DIR`: run in simulation and keep what happened.

`build_pybullet(program, model, out_dir, options, force=False)` writes `DIR/trace.json`
(time model `physics`), `DIR/timeline.svg` and `DIR/final.png` (the final state, rendered
headless). Every file is written through a temporary file and renamed, so a reader never
sees half a file. On a run-time error the three files show the run up to the error, and the
RunError is raised again.

Directories: `DIR` may be missing (it is created), empty, or one rdsl build wrote earlier;
it is written through `OutputDirectory` (`rdsl.backends.output_files`, the same rules as the
C++ back end): the three files are rewritten unless the user edited them (then the build is
refused before it runs, naming the file, unless `force=True`), files an earlier build wrote
and this one does not are removed if unmodified, and nothing else in DIR is touched. A
non-empty folder without the marker is refused (`BuildDirectoryError`, a FileExistsError)
unless `force=True`; a path that is a file: `NotADirectoryError`.
"""

from __future__ import annotations

from pathlib import Path

from rdsl.backends.errors import RunError, RunInterrupted
from rdsl.backends.output_files import MARKER, OutputConflict, OutputDirectory
from rdsl.backends.pybullet.executor import execute
from rdsl.backends.registry import RunOptions
from rdsl.backends.result import RunResult
from rdsl.backends.timeline import timeline_svg
from rdsl.backends.trace_format import Trace, dumps
from rdsl.ir.program import Program
from rdsl.robots.model import RobotModel

__all__ = ["MARKER", "OUTPUTS", "BuildDirectoryError", "build_pybullet", "prepare_directory"]

OUTPUTS = ("trace.json", "timeline.svg", "final.png")


BuildDirectoryError = OutputConflict
"""The output directory cannot be used; the message names the files and says why."""


def prepare_directory(out_dir: Path, force: bool = False) -> OutputDirectory:
    """Check `out_dir` before the run and create it, or raise (see the module doc)."""
    out_dir = Path(out_dir)
    if out_dir.exists() and not out_dir.is_dir():
        raise NotADirectoryError(f"{out_dir} exists and is not a directory")
    try:
        return OutputDirectory.prepare(out_dir, "pybullet", dict.fromkeys(OUTPUTS), force)
    except (FileExistsError, NotADirectoryError):
        raise
    except OSError as err:
        raise PermissionError(f"{out_dir}: cannot write ({err.strerror or err})") from None


def _write_traces(trace: Trace, components: tuple[str, ...],
                  directory: OutputDirectory) -> None:
    directory.write({"trace.json": dumps(trace).encode("utf-8"),
                     "timeline.svg": timeline_svg(trace, components or None).encode("utf-8")})


def build_pybullet(program: Program, model: RobotModel, out_dir: Path, options: RunOptions,
                   force: bool = False) -> RunResult:
    """Simulate `program` and write trace.json, timeline.svg and final.png into `out_dir`."""
    out_dir = Path(out_dir)
    stopped: RunError | RunInterrupted | None = None
    with prepare_directory(out_dir, force) as directory:
        try:
            result = execute(program, model, options, final_image=out_dir / "final.png")
        except (RunError, RunInterrupted) as err:
            if err.trace is not None:
                _write_traces(err.trace, program.components, directory)
            stopped = err
        else:
            _write_traces(result.trace, program.components, directory)
        finally:
            directory.record("final.png")  # the executor wrote it (atomically), if it did
    if stopped is not None:
        raise stopped
    return result
