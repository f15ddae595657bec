"""The back-end registry: names -> back ends, built in and from `rdsl.backends` entry points.

A back end runs or builds a lowered program (`rdsl.ir.program.Program`); it never redoes
analysis. Built-in: `trace` (the reference interpreter), `pybullet` (simulation), `cpp`
(a ROS 2 / MoveIt package). Third-party back ends register an entry point in the group
`rdsl.backends` whose object follows `Backend`.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from importlib.metadata import entry_points
from pathlib import Path
from typing import Protocol

import attrs

from rdsl.backends.result import RunResult
from rdsl.ir.program import Program
from rdsl.robots.model import RobotModel


@attrs.frozen
class RunOptions:
    """How to run a program (the `rdsl run` options, docs/design.md command line)."""

    time_model: str = "model"  # "unit" | "model" (trace back end)
    start_state: str | None = None  # None: the robot's documented home state
    max_time: float | None = None  # seconds of program time
    gui: bool = False
    record: Path | None = None
    on_collision: str = "stop"  # "stop": a collision ends the run with an error | "warn"
    progress: bool = False  # a progress bar (only on a terminal)
    view: str = "iso"  # pybullet pictures (GIF, final.png): "iso" | "front" | "top"
    record_size: tuple[int, int] = (640, 480)  # pixels, width x height of those pictures


@attrs.frozen
class BuildOptions:
    """How to build a program (the `rdsl build` options)."""

    executor: str = "moveit"  # "moveit" | "trace" (cpp back end)
    force: bool = False  # write into a directory that rdsl did not create
    run: RunOptions = RunOptions()  # for a back end that runs the program to build (pybullet)
    moveit_config: Path | None = None  # cpp, executor moveit: the MoveIt config package to fit


class BuildRefused(Exception):
    """The build's input does not fit (a MoveIt configuration without the program's
    groups): the message names both sides of every mismatch; a usage error (exit 2)."""


class BuildUnsupported(Exception):
    """The back end writes no build output (the message says what to use instead)."""


class Backend(Protocol):
    """What `rdsl run` and `rdsl build` need of a back end."""

    name: str

    def run(self, program: Program, model: RobotModel, options: RunOptions) -> RunResult:
        """Execute the program; raise `RunError` (with the trace so far) on a run-time error."""
        ...

    def build(self, program: Program, model: RobotModel, out_dir: Path,
              options: BuildOptions) -> RunResult | None:
        """Write the back end's output into `out_dir`; the run's result if building ran the
        program. Raises `BuildUnsupported` if it builds nothing, `RunError` on a run-time
        error, `FileExistsError`/`NotADirectoryError`/`PermissionError` for a directory it
        must not or cannot write."""
        ...


BUILTIN: dict[str, str] = {
    "trace": "rdsl.backends.trace.backend:TraceBackend",
    "pybullet": "rdsl.backends.pybullet.backend:PyBulletBackend",
    "cpp": "rdsl.backends.cpp.backend:CppBackend",
}


def _load(spec: str) -> Callable[[], Backend]:
    module, _, name = spec.partition(":")
    factory: Callable[[], Backend] = getattr(importlib.import_module(module), name)
    return factory


def available() -> dict[str, str]:
    """Every back end name -> where it comes from (built in, or an entry point)."""
    found = dict(BUILTIN)
    for ep in entry_points(group="rdsl.backends"):
        found.setdefault(ep.name, ep.value)
    return found


def get_backend(name: str) -> Backend:
    """The back end called `name`; KeyError if there is none, ImportError if it is not built."""
    return _load(available()[name])()
