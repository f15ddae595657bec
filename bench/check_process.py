"""Process-level figures of `check_bench.py`: `rdsl check` run as a user runs it, in a fresh
Python process, timed from outside (wall clock, start-up included) with the child's peak
resident memory (`os.wait4`'s rusage of that one child: `ru_maxrss`, KiB on Linux).

- start-up: a one-line program, best and median of several runs (goal < 0.3 s);
- the 10,000-line diamond program of `check_inputs` (goal < 1.0 s, start-up included);
- the large inputs: a 4 MB long sum and 110,000 moves (goals < 10 s and < 500 MB each).

The start-up and diamond programs are first checked once, untimed, with the bytecode cache
writable (`warm_bytecode`): the figures are those of an installed `rdsl`, not of a checkout
that compiles its sources in every process.
"""

from __future__ import annotations

import os
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Sequence
from pathlib import Path

import attrs
from check_inputs import ONE_LINE, diamond_program, long_sum, many_moves

REPO = Path(__file__).resolve().parents[1]
GOAL_STARTUP_SECONDS = 0.3
GOAL_DIAMOND_SECONDS = 1.0
GOAL_LARGE_SECONDS = 10.0
GOAL_LARGE_MB = 500.0
DIAMOND_LINES = 10_000
SUM_BYTES = 4_000_000
MOVES = 110_000


@attrs.frozen
class ProcessRun:
    """One `rdsl check` process: wall seconds, CPU seconds (user + system: what an idle
    machine's wall time would be, the machine being shared), peak RSS (MB), exit status and
    diagnostic lines."""

    wall: float
    cpu: float
    peak_mb: float
    status: int
    diagnostics: int


def _child_env() -> dict[str, str]:
    return dict(os.environ, PYTHONPATH=os.pathsep.join(
        p for p in (str(REPO), os.environ.get("PYTHONPATH", "")) if p))


def warm_bytecode(path: Path) -> None:
    """Run `rdsl check PATH` once, untimed, allowed to write the bytecode cache: the timed
    runs then load `__pycache__` as an installed package does (pip compiles on install).
    Without it, under PYTHONDONTWRITEBYTECODE=1 (set on the shared machine) a fresh
    checkout compiles every module of the front end in every run, some 0.1 s of start-up
    that no user pays."""
    env = _child_env()
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    subprocess.run([sys.executable, "-m", "rdsl", "check", str(path)], cwd=REPO, env=env,
                   stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, check=False)


def check_process(path: Path) -> ProcessRun:
    """Run `python -m rdsl check PATH` from the repository root and measure it."""
    env = _child_env()
    with tempfile.TemporaryFile() as err:
        start = time.perf_counter()
        child = subprocess.Popen([sys.executable, "-m", "rdsl", "check", str(path)],
                                 cwd=REPO, env=env, stdout=subprocess.DEVNULL, stderr=err)
        _, status, usage = os.wait4(child.pid, 0)
        wall = time.perf_counter() - start
        child.returncode = os.waitstatus_to_exitcode(status)  # reaped: Popen must not wait
        err.seek(0)
        text = err.read().decode("utf-8", errors="replace")
    found = sum(1 for line in text.splitlines() if ": error: " in line or ": warning: " in line)
    return ProcessRun(wall, usage.ru_utime + usage.ru_stime, usage.ru_maxrss / 1024,
                      child.returncode, found)


def _program_file(folder: Path, name: str, text: str) -> Path:
    path = folder / name
    path.write_text(text, encoding="utf-8")
    return path


def _status(run: ProcessRun) -> str:
    return f"exit {run.status}, {run.diagnostics} diagnostics"


def startup_lines(folder: Path, runs: int) -> list[str]:
    """The start-up figure: a one-line program, best and median of `runs` processes."""
    path = _program_file(folder, "one_line.rdsl", ONE_LINE)
    warm_bytecode(path)
    results = [check_process(path) for _ in range(runs)]
    best, median = min(r.wall for r in results), statistics.median(r.wall for r in results)
    verdict = "met" if median < GOAL_STARTUP_SECONDS else "NOT met"
    cpu = statistics.median(r.cpu for r in results)
    return [f"start-up (one-line program, {runs} processes): best {best:.3f} s, median "
            f"{median:.3f} s (cpu {cpu:.3f} s), peak {max(r.peak_mb for r in results):.0f} MB, "
            f"{_status(results[0])}",
            f"goal start-up < {GOAL_STARTUP_SECONDS} s (median): {verdict}"]


def diamond_lines(folder: Path, runs: int) -> list[str]:
    """The diamond program's figure: wall time of `rdsl check`, start-up included."""
    path = _program_file(folder, "diamond.rdsl", diamond_program(DIAMOND_LINES))
    warm_bytecode(path)
    results = [check_process(path) for _ in range(runs)]
    best, median = min(r.wall for r in results), statistics.median(r.wall for r in results)
    verdict = "met" if median < GOAL_DIAMOND_SECONDS else "NOT met"
    cpu = statistics.median(r.cpu for r in results)
    return [f"diamond ({DIAMOND_LINES:,} lines, {3 * 20 + 2} abstract components, 20 deep; "
            f"{runs} processes): best {best:.3f} s, median {median:.3f} s (cpu {cpu:.3f} s), "
            f"peak "
            f"{max(r.peak_mb for r in results):.0f} MB, {_status(results[0])}",
            f"goal diamond {DIAMOND_LINES:,} lines < {GOAL_DIAMOND_SECONDS} s (median, "
            f"start-up included): {verdict}"]


def large_lines(folder: Path) -> list[str]:
    """The large inputs' figures: one process each, wall time and peak memory."""
    out: list[str] = []
    for name, text in (("long_sum.rdsl", long_sum(SUM_BYTES)),
                       ("many_moves.rdsl", many_moves(MOVES))):
        path = _program_file(folder, name, text)
        run = check_process(path)
        met = run.wall < GOAL_LARGE_SECONDS and run.peak_mb < GOAL_LARGE_MB
        out.append(f"large {name} ({len(text.encode()) / 1e6:.1f} MB, "
                   f"{text.count(chr(10)):,} lines): {run.wall:.2f} s (cpu {run.cpu:.2f} s), "
                   f"peak {run.peak_mb:.0f} "
                   f"MB, {_status(run)}; goal < {GOAL_LARGE_SECONDS:.0f} s and < "
                   f"{GOAL_LARGE_MB:.0f} MB: {'met' if met else 'NOT met'}")
    return out


def process_lines(startup_runs: int, diamond_runs: int, large: bool,
                  folder: Path | None = None) -> Sequence[str]:
    """Every process-level figure, printed as measured."""
    with tempfile.TemporaryDirectory(prefix="rdsl-bench-") as tmp:
        where = folder or Path(tmp)
        out: list[str] = []
        for part in (lambda: startup_lines(where, startup_runs),
                     lambda: diamond_lines(where, diamond_runs),
                     *([lambda: large_lines(where)] if large else [])):
            lines = part()
            for line in lines:
                print(line, flush=True)
            out += lines
        return out
