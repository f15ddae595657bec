"""`rdsl build --backend pybullet -o DIR`: run in simulation and keep what happened.

`build_pybullet(program, model, out_dir, options, force=False)` writes `DIR/trace.json`
(time model `physics`), `DIR/timeline.svg` and `DIR/final.png` (the final state, rendered
headless). Every file is written through a temporary file and renamed, so a reader never
sees half a file. On a run-time error the three files show the run up to the error, and the
RunError is raised again.

Directories: `DIR` may be missing (it is created), empty, or one this back end created
earlier (it holds the marker file `MARKER`); anything else is refused with
`BuildDirectoryError` unless `force=True`, so a build never overwrites a folder of the
user's by mistake.
"""

from __future__ import annotations

from pathlib import Path

from rdsl.backends.lowered import Program
from rdsl.backends.pybullet.executor import execute
from rdsl.backends.pybullet.recording import write_text_atomically
from rdsl.backends.registry import RunOptions
from rdsl.backends.trace.errors import RunError
from rdsl.backends.trace.runner import TraceResult
from rdsl.backends.trace.timeline import timeline_svg
from rdsl.backends.trace.trace_format import Trace, dumps
from rdsl.robots.model import RobotModel

MARKER = ".rdsl-build"
"""The file that marks a directory as made by `rdsl build` (its text names the back end)."""
OUTPUTS = ("trace.json", "timeline.svg", "final.png")


class BuildDirectoryError(Exception):
    """The output directory cannot be used; the message names it and says why."""


def prepare_directory(out_dir: Path, force: bool = False) -> None:
    """Make `out_dir` ready for a build, or raise BuildDirectoryError (see the module doc)."""
    out_dir = Path(out_dir)
    if out_dir.exists() and not out_dir.is_dir():
        raise BuildDirectoryError(f"{out_dir} exists and is not a directory")
    if out_dir.is_dir() and not force and not (out_dir / MARKER).is_file() and any(
            out_dir.iterdir()):
        raise BuildDirectoryError(
            f"{out_dir} is not empty and was not created by rdsl build; choose another "
            f"directory or pass --force")
    try:
        out_dir.mkdir(parents=True, exist_ok=True)
        if not (out_dir / MARKER).is_file():
            write_text_atomically(out_dir / MARKER, "pybullet\n")
    except OSError as err:
        raise BuildDirectoryError(f"{out_dir}: cannot write ({err.strerror or err})") from None


def _write_traces(trace: Trace, components: tuple[str, ...], out_dir: Path) -> None:
    write_text_atomically(out_dir / "trace.json", dumps(trace))
    write_text_atomically(out_dir / "timeline.svg", timeline_svg(trace, components or None))


def build_pybullet(program: Program, model: RobotModel, out_dir: Path, options: RunOptions,
                   force: bool = False) -> TraceResult:
    """Simulate `program` and write trace.json, timeline.svg and final.png into `out_dir`."""
    out_dir = Path(out_dir)
    prepare_directory(out_dir, force)
    try:
        result = execute(program, model, options, final_image=out_dir / "final.png")
    except RunError as err:
        if err.trace is not None:
            _write_traces(err.trace, program.components, out_dir)
        raise
    _write_traces(result.trace, program.components, out_dir)
    return result
