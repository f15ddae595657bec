"""The back-end registry: names -> back ends, built in and from `rdsl.backends` entry points.

A back end runs or builds a lowered program (`rdsl.backends.lowered.Program`); it never redoes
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

from rdsl.backends.lowered import Program
from rdsl.backends.trace.runner import TraceResult
from rdsl.robots.model import RobotModel


@attrs.frozen
class RunOptions:
    """How to run a program (the `rdsl run` options, docs/design.md command line)."""

    time_model: str = "model"  # "unit" | "model" (trace back end)
    start_state: str | None = None  # None: the robot's documented home state
    max_time: float | None = None  # seconds of program time
    gui: bool = False
    record: Path | None = None
    on_collision: str = "warn"  # "warn" | "stop"
    progress: bool = False  # a progress bar (only on a terminal)


class Backend(Protocol):
    """What `rdsl run` and `rdsl build` need of a back end."""

    name: str

    def run(self, program: Program, model: RobotModel, options: RunOptions) -> TraceResult:
        """Execute the program; raise `RunError` (with the trace so far) on a run-time error."""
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
