"""The framework benchmark: PicoJava name analysis in rdsl and in pASTadd, on one tree.

    python bench/framework_bench.py [--uses N] [--seed S] [--repeat R] [--no-pastadd]

What it measures: a seeded PicoJava program (`picojava_tree.generate`, at least
`--uses` variable uses) is built as a tree and fully evaluated — every IdUse's `decl` and the
program's error collection — in rdsl (`examples/picojava`, in this process) and in pASTadd
(the Python RAG peer on PyPI, which needs Python 3.13: `pastadd_picojava.py` in a subprocess
of a venv the bench makes, `bench/.venv-pastadd`). Each side reports the median of `--repeat`
runs of build time and evaluation time, as CPU time of the process (`time.process_time`):
the machine is shared, and wall time there counts other people's jobs. Finding the uses in
the built tree is timed by neither side. pASTadd runs once per fresh interpreter (it keeps
every node in a module-level registry); rdsl drops its tree and collects garbage between
runs.

Before any time is printed both sides must agree with each other and with a framework-free
oracle (`picojava_tree.resolve`) on the number of uses, resolved uses and errors, so the two
measure the same work. rdsl also runs with dependency recording on
(`rdsl.aspects.recording()`, per-token reads included), alternating with the runs without,
and the report says what recording costs (goal: at most +30%). The last line printed is
exactly `speedup over pASTadd: X.Yx`
(pASTadd's evaluation time over rdsl's). Exit status: 0 ok, 1 the sides disagree, 2 the
environment is unusable (no Python 3.13, pastadd not installable).
"""

from __future__ import annotations

import argparse
import contextlib
import gc
import json
import os
import shutil
import statistics
import subprocess
import sys
import tempfile
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from picojava_tree import Resolution, Spec, count_variable_uses, dumps, generate, resolve

BENCH_DIR = Path(__file__).resolve().parent
REPO_DIR = BENCH_DIR.parent
PASTADD_VENV = BENCH_DIR / ".venv-pastadd"
PASTADD_REQUIREMENT = "pastadd==0.1.3"
"""Pinned so that figures from different days compare the same peer."""
PASTADD_SCRIPT = BENCH_DIR / "pastadd_picojava.py"


class BenchError(Exception):
    """The environment cannot run the bench; the message says why (exit status 2)."""


@dataclass(frozen=True)
class Run:
    """One build-and-evaluate of one framework, and the counts it produced."""

    build_seconds: float
    eval_seconds: float
    uses: int
    resolved: int
    errors: int

    @property
    def counts(self) -> tuple[int, int, int]:
        """(uses, resolved, errors): what the sides must agree on."""
        return (self.uses, self.resolved, self.errors)


@dataclass(frozen=True)
class Summary:
    """Medians over the runs of one framework; `counts` is the same in every run."""

    name: str
    build_seconds: float
    eval_seconds: float
    counts: tuple[int, int, int]


def summarize(name: str, runs: Sequence[Run]) -> Summary:
    """Median times of `runs`; raises BenchError if the runs counted differently."""
    counts = {run.counts for run in runs}
    if len(counts) != 1:
        raise BenchError(f"{name}: runs disagree with each other: {sorted(counts)}")
    return Summary(
        name,
        statistics.median(run.build_seconds for run in runs),
        statistics.median(run.eval_seconds for run in runs),
        counts.pop(),
    )


# ---------------------------------------------------------------- the rdsl half


def rdsl_run(spec: Spec, record: bool = False) -> Run:
    """Build the rdsl PicoJava tree for `spec` and evaluate it once, timed; with `record`,
    inside `rdsl.aspects.recording()` (dependency recording for incremental evaluation)."""
    if str(REPO_DIR) not in sys.path:
        sys.path.insert(0, str(REPO_DIR))  # `examples` is a folder of the checkout
    try:
        from examples.picojava import build_tree, decl, errors, id_uses
    except ImportError as missing:
        raise BenchError(f"cannot import rdsl's PicoJava (examples/picojava): {missing}") from None

    gc.collect()
    start = time.process_time()
    program = build_tree(spec)
    built = time.process_time()
    uses = id_uses(program)
    from rdsl.aspects import recording  # noqa: PLC0415 - after the sys.path set-up above

    evaluating = time.process_time()
    with recording() if record else contextlib.nullcontext():
        resolved = sum(1 for use in uses if decl(use) is not None)
        error_count = len(errors(program))
    done = time.process_time()
    return Run(built - start, done - evaluating, len(uses), resolved, error_count)


# ---------------------------------------------------------------- the pASTadd half


def python313_candidates() -> list[str]:
    """Where Python 3.13 may be: $RDSL_BENCH_PYTHON313, `python3.13` on PATH, pyenv's builds.

    A pyenv shim on PATH fails unless 3.13 is an active pyenv version, hence the direct
    paths under $PYENV_ROOT (default ~/.pyenv) as well.
    """
    candidates = [os.environ.get("RDSL_BENCH_PYTHON313", ""), "python3.13"]
    versions = Path(os.environ.get("PYENV_ROOT", "~/.pyenv")).expanduser() / "versions"
    candidates += sorted(str(p) for p in versions.glob("3.13*/bin/python3.13"))
    return [c for c in candidates if c]


def find_python313() -> str:
    """The first candidate that runs and is Python 3.13, or BenchError."""
    probe = "import sys; print(sys.version_info[:2] == (3, 13))"
    for candidate in python313_candidates():
        found = shutil.which(candidate)
        if found is None:
            continue
        try:
            result = subprocess.run(
                [found, "-c", probe], capture_output=True, text=True, check=False, timeout=60
            )
        except (OSError, subprocess.TimeoutExpired):
            continue
        if result.returncode == 0 and result.stdout.strip() == "True":
            return found
    raise BenchError(
        "pASTadd needs Python 3.13 and none runs here (tried: "
        f"{', '.join(python313_candidates())}); set RDSL_BENCH_PYTHON313 to one"
    )


SUBPROCESS_TIMEOUT = 900.0
"""Seconds before a venv step or a pASTadd run is given up (it takes ~10 s normally)."""


def _check(command: Sequence[str], what: str) -> subprocess.CompletedProcess[str]:
    """Run `command`; BenchError with its stderr if it fails or hangs."""
    try:
        result = subprocess.run(
            command, capture_output=True, text=True, check=False, timeout=SUBPROCESS_TIMEOUT
        )
    except subprocess.TimeoutExpired:
        raise BenchError(f"{what} did not finish in {SUBPROCESS_TIMEOUT:.0f} s") from None
    if result.returncode != 0:
        raise BenchError(f"{what} failed ({' '.join(command)}):\n{result.stderr.strip()}")
    return result


def ensure_pastadd(venv: Path = PASTADD_VENV) -> Path:
    """The venv's interpreter, after creating the venv and installing pastadd if missing."""
    python = venv / "bin" / "python"
    if not python.exists():
        _check([find_python313(), "-m", "venv", str(venv)], "creating the pASTadd venv")
    probe = [str(python), "-c", "import pastadd"]
    if subprocess.run(probe, capture_output=True, check=False).returncode != 0:
        _check(
            [str(python), "-m", "pip", "install", "-q", PASTADD_REQUIREMENT],
            f"installing {PASTADD_REQUIREMENT}",
        )
    return python


def pastadd_version(python: Path) -> str:
    """The installed pastadd version, as the venv's pip metadata says."""
    code = "import importlib.metadata as m; print(m.version('pastadd'))"
    return _check([str(python), "-c", code], "reading pastadd's version").stdout.strip()


def pastadd_run(python: Path, spec_file: Path) -> Run:
    """One build-and-evaluate of pASTadd, in a fresh interpreter."""
    result = _check([str(python), str(PASTADD_SCRIPT), str(spec_file)], "the pASTadd run")
    report: dict[str, Any] = json.loads(result.stdout.strip().splitlines()[-1])
    return Run(
        report["build_seconds"],
        report["eval_seconds"],
        report["uses"],
        report["resolved"],
        report["errors"],
    )


# ---------------------------------------------------------------- the report


def agreement_problems(expected: Resolution, summaries: Sequence[Summary]) -> list[str]:
    """Why the sides do not measure the same work; empty when all agree with the oracle."""
    want = (expected.uses, expected.resolved, expected.errors)
    return [
        f"{s.name}: uses/resolved/errors {s.counts}, the oracle says {want}"
        for s in summaries
        if s.counts != want
    ]


def report_lines(
    spec: Spec, seed: int, repeat: int, expected: Resolution, summaries: Sequence[Summary]
) -> list[str]:
    """The printed report; with a pASTadd summary the last line is the speedup line."""
    lines = [
        f"PicoJava name analysis, seed {seed}: {expected.uses:,} IdUses "
        f"({count_variable_uses(spec):,} variable uses), {expected.errors:,} errors; "
        f"median of {repeat} runs",
        f"{'':<16}{'build':>10}{'evaluation':>14}",
    ]
    for s in summaries:
        lines.append(f"{s.name:<16}{s.build_seconds:>9.3f}s{s.eval_seconds:>13.3f}s")
    rdsl = summaries[0]
    per_use = rdsl.eval_seconds / expected.uses * 1e6
    lines.append(f"rdsl evaluation: {per_use:.2f} us per use")
    if len(summaries) > 1:
        peer = summaries[1]
        lines.append(f"build speedup over pASTadd: {peer.build_seconds / rdsl.build_seconds:.1f}x")
        lines.append(f"speedup over pASTadd: {peer.eval_seconds / rdsl.eval_seconds:.1f}x")
    return lines


def repeated(times: int, run: Callable[[], Run]) -> list[Run]:
    """`run` called `times` times, in order."""
    return [run() for _ in range(times)]


def main(argv: Sequence[str] | None = None) -> int:
    """Run the bench; print the report (or why it cannot run) and return the exit status."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--uses", type=int, default=50_000, help="minimum variable uses")
    parser.add_argument("--seed", type=int, default=2026)
    parser.add_argument("--repeat", type=int, default=3, help="runs per framework (median)")
    parser.add_argument("--no-pastadd", action="store_true", help="time rdsl only")
    args = parser.parse_args(argv)
    if args.uses < 1 or args.repeat < 1:
        parser.error("--uses and --repeat must be positive")

    spec = generate(min_uses=args.uses, seed=args.seed)
    expected = resolve(spec)
    try:
        # recording off and on alternate, so that both see the same load of the machine
        plain_runs: list[Run] = []
        recorded_runs: list[Run] = []
        for _ in range(args.repeat):
            plain_runs.append(rdsl_run(spec))
            recorded_runs.append(rdsl_run(spec, record=True))
        summaries = [summarize("rdsl", plain_runs)]
        recorded = summarize("rdsl, recording", recorded_runs)
        if not args.no_pastadd:
            python = ensure_pastadd()
            name = f"pASTadd {pastadd_version(python)}"
            with tempfile.TemporaryDirectory(prefix="rdsl-bench-") as scratch:
                spec_file = Path(scratch) / "spec.json"
                spec_file.write_text(dumps(spec), encoding="utf-8")
                runs = repeated(args.repeat, lambda: pastadd_run(python, spec_file))
            summaries.append(summarize(name, runs))
    except BenchError as problem:
        print(f"framework_bench: {problem}", file=sys.stderr)
        return 2
    disagreements = agreement_problems(expected, summaries)
    if disagreements:
        print("framework_bench: the sides do not compute the same analysis:", file=sys.stderr)
        for disagreement in disagreements:
            print(f"  {disagreement}", file=sys.stderr)
        return 1
    for disagreement in agreement_problems(expected, [recorded]):
        print(f"framework_bench: recording changed the analysis: {disagreement}",
              file=sys.stderr)
        return 1
    lines = report_lines(spec, args.seed, args.repeat, expected, summaries)
    cost = recorded.eval_seconds / summaries[0].eval_seconds - 1
    recording_line = (f"rdsl evaluation with dependency recording: {recorded.eval_seconds:.3f}s "
                      f"({cost:+.0%} over recording off)")
    if len(summaries) > 1:  # the speedup line stays last
        lines.insert(len(lines) - 1, recording_line)
    else:
        lines.append(recording_line)
    for line in lines:
        print(line)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
