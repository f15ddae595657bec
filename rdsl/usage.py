"""What the command line refuses before any work starts: options that would do nothing, and
output paths that cannot be written (docs/design.md, "Command line contract").

Each check returns the problems as sentences; the command line prints them as usage errors
(exit 2). Pure functions of the parsed options and the file system, so they are testable
without running anything.
"""

from __future__ import annotations

import math
import os
from collections.abc import Iterator
from pathlib import Path

import attrs


@attrs.frozen
class Given:
    """The options of `rdsl run` or `rdsl build` as the user gave them (None: not given)."""

    command: str  # "run" | "build"
    backend: str
    robot: str | None = None
    urdf: Path | None = None
    srdf: Path | None = None
    time_model: str | None = None
    max_time: float | None = None
    gui: bool = False
    record: Path | None = None
    on_collision: str | None = None
    start_state: str | None = None
    executor: str | None = None
    trace: Path | None = None
    timeline: Path | None = None
    output: Path | None = None
    view: str | None = None
    record_size: str | None = None  # as written: WIDTHxHEIGHT
    moveit_config: Path | None = None


def option_problems(given: Given) -> list[str]:
    """Options that contradict each other or that the chosen back end would ignore."""
    problems = []
    if given.robot is not None and (given.urdf is not None or given.srdf is not None):
        problems.append("--robot and --urdf/--srdf both choose the robot: give one of them")
    if given.max_time is not None and not (math.isfinite(given.max_time)
                                           and given.max_time > 0):
        problems.append(f"--max-time must be a number of seconds greater than 0, "
                        f"got {given.max_time:g}")
    if given.record_size is not None and parse_size(given.record_size) is None:
        low, high = SIZE_RANGE
        problems.append(f"--record-size must be WIDTHxHEIGHT in pixels, each from {low} to "
                        f"{high} (e.g. 640x480), got {given.record_size!r}")
    problems.extend(_ignored(given))
    return problems


def _ignored(given: Given) -> Iterator[str]:
    where = f"{given.command} --backend {given.backend}"
    simulated = given.backend == "pybullet"
    if given.time_model is not None and given.backend != "trace":
        yield (f"--time-model has no effect with {where}: the simulation measures the times "
               f"(use --backend trace for the unit or model time model)")
    for flag, value in (("--gui", given.gui), ("--record", given.record is not None),
                        ("--on-collision", given.on_collision is not None)):
        if value and not simulated:
            yield f"{flag} has no effect with {where}: only the PyBullet back end simulates"
    if given.command == "build" and given.backend == "cpp":
        for flag, value in (("--max-time", given.max_time is not None),
                            ("--start-state", given.start_state is not None)):
            if value:
                yield (f"{flag} has no effect with {where}: give it to the built program "
                       f"(rdsl_program {flag} ...)")
    for flag, value in (("--view", given.view is not None),
                        ("--record-size", given.record_size is not None)):
        if not value:
            continue
        if not simulated:
            yield f"{flag} has no effect with {where}: only the PyBullet back end draws pictures"
        elif given.command == "run" and given.record is None:
            yield (f"{flag} has no effect without --record: it sets up the recording's "
                   f"pictures (rdsl build --backend pybullet uses it for final.png)")
    if given.executor is not None and given.backend != "cpp":
        yield f"--executor has no effect with {where}: it chooses the C++ package's executor"
    if given.moveit_config is not None and (given.backend != "cpp"
                                            or given.executor == "trace"):
        yield (f"--moveit-config has no effect with {where}"
               f"{' --executor trace' if given.executor == 'trace' else ''}: only the "
               f"MoveIt executor of the C++ back end runs on a MoveIt configuration")


SIZE_RANGE = (16, 4096)
"""Pixels: the smallest and the largest width or height of `--record-size`."""


def parse_size(text: str) -> tuple[int, int] | None:
    """`640x480` -> (640, 480) (width, height in pixels); None unless `text` is
    WIDTHxHEIGHT with both within SIZE_RANGE."""
    width, sep, height = text.strip().lower().partition("x")
    if not (sep and width.isascii() and width.isdigit() and height.isascii()
            and height.isdigit()):
        return None
    size = int(width), int(height)
    low, high = SIZE_RANGE
    return size if all(low <= v <= high for v in size) else None


def output_problems(given: Given) -> list[str]:
    """Output paths that cannot be written, found before the run starts."""
    problems = []
    for flag, path in (("--trace", given.trace), ("--timeline", given.timeline),
                       ("--record", given.record)):
        if path is not None:
            problem = file_problem(path)
            if problem:
                problems.append(f"{flag} {path}: {problem}")
    if given.output is not None:
        problem = directory_problem(given.output)
        if problem:
            problems.append(f"-o {given.output}: {problem}")
    return problems


def file_problem(path: Path) -> str | None:
    """Why a file cannot be written at `path` (its folder must exist), or None."""
    if path.is_dir():
        return "is a directory"
    folder = path.parent if str(path.parent) else Path(".")
    if not folder.is_dir():
        return f"the folder {folder} does not exist"
    if not os.access(folder, os.W_OK | os.X_OK):
        return f"the folder {folder} is not writable"
    if path.exists() and not os.access(path, os.W_OK):
        return "the file is not writable"
    return None


def directory_problem(path: Path) -> str | None:
    """Why `path` cannot become an output directory (missing parents are created), or None."""
    if path.exists() and not path.is_dir():
        return "exists and is not a directory"
    existing = path
    while not existing.exists():
        if existing.parent == existing:
            break
        existing = existing.parent
    if not existing.is_dir():
        return f"{existing} is not a directory"
    if not os.access(existing, os.W_OK | os.X_OK):
        return f"{existing} is not writable"
    return None
