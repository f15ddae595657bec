"""How much of `rdsl check`'s analysis time the attribute engine itself takes.

    python bench/engine_overhead.py [--lines 10000] [--seed 1] [--repeat 3]

A generated program (`check_bench.generate`, the same realistic YuMi program `rdsl check` is
benchmarked on) is parsed once; then its analysis (`rdsl.analysis.language.analyse` and
every diagnostic) runs on fresh copies of the tree:
- untraced, `--repeat` times: the analysis time (median, process CPU seconds);
- once under `cProfile`: the *engine share*, the self time (`tottime`) of every function
  defined in `aspects/` over the self time of all functions. That is the bookkeeping of the
  engine (memo lookups, the evaluation stack, dispatch, the inherited walk up) against the
  equations and everything they call. cProfile charges each call the same fixed cost, and
  the engine's functions are small and many, so the share is an upper bound of the share
  without the tracer; it is the figure to compare before and after a change.
Goal (issue 10): the engine's share at most 20% of analysis time.

For comparison it also prints the share on a workload that is almost all engine: the
PicoJava name analysis of `framework_bench.py` (`--no-picojava` skips it).
"""

from __future__ import annotations

import argparse
import cProfile
import gc
import pstats
import statistics
import sys
import time
from collections.abc import Sequence
from pathlib import Path

from check_bench import FILENAME, generate

import rdsl.aspects
from rdsl.analysis.language import analyse, diagnostics, language
from rdsl.robots.library import load_robot
from rdsl.syntax.parse import parse_program

ENGINE_DIR = Path(rdsl.aspects.__file__).resolve().parent
"""Where the engine that runs lives (aspects/, through rdsl/aspects)."""
GOAL_SHARE = 0.20


def is_engine(filename: str) -> bool:
    """Whether a profiled function is defined in the attribute engine (aspects/)."""
    try:
        return Path(filename).resolve().is_relative_to(ENGINE_DIR)
    except (OSError, ValueError):
        return False


def engine_share(stats: pstats.Stats) -> tuple[float, float, list[tuple[float, str]]]:
    """(engine self seconds, all self seconds, the engine's costliest functions)."""
    engine = total = 0.0
    rows: list[tuple[float, str]] = []
    for (filename, line, name), row in stats.stats.items():  # type: ignore[attr-defined]
        tottime = row[2]
        total += tottime
        if is_engine(filename):
            engine += tottime
            rows.append((tottime, f"{Path(filename).name}:{line} {name}"))
    rows.sort(reverse=True)
    return engine, total, rows[:8]


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--lines", type=int, default=10_000)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--no-picojava", action="store_true")
    args = parser.parse_args(argv)
    model = load_robot("yumi")
    language()  # weave once, outside the timings
    source = generate(args.lines, args.seed)
    parsed = parse_program(source, FILENAME)
    assert parsed.program is not None, "the generated program does not parse"
    tree = parsed.program

    def analysis() -> int:
        root = analyse(tree.copy(), model, FILENAME)
        return len(diagnostics(root))

    times: list[float] = []
    for _ in range(args.repeat):
        gc.collect()
        start = time.process_time()
        found = analysis()
        times.append(time.process_time() - start)
        assert found == 0, f"the generated program has {found} diagnostics"
    profiler = cProfile.Profile()
    gc.collect()
    profiler.enable()
    analysis()
    profiler.disable()
    engine, total, top = engine_share(pstats.Stats(profiler))
    share = engine / total
    print(f"analysis of {args.lines:,} generated lines: {statistics.median(times):.3f} s CPU "
          f"(median of {args.repeat})")
    print("costliest engine functions (cProfile self seconds):")
    for seconds, where in top:
        print(f"  {seconds:7.3f}  {where}")
    print(f"engine share of analysis (cProfile self time in aspects/): {share:.1%} "
          f"(goal at most {GOAL_SHARE:.0%})")
    if not args.no_picojava:
        print(f"engine share of PicoJava name analysis (framework_bench's workload): "
              f"{picojava_share():.1%}")
    return 0 if share <= GOAL_SHARE else 1


def picojava_share() -> float:
    """The engine's share of evaluating framework_bench's PicoJava tree."""
    from framework_bench import REPO_DIR  # noqa: PLC0415 - only for this figure
    from picojava_tree import generate as generate_picojava  # noqa: PLC0415

    if str(REPO_DIR) not in sys.path:
        sys.path.insert(0, str(REPO_DIR))
    from examples.picojava import build_tree, decl, errors, id_uses  # noqa: PLC0415

    program = build_tree(generate_picojava(min_uses=50_000, seed=2026))
    uses = id_uses(program)
    profiler = cProfile.Profile()
    profiler.enable()
    for use in uses:
        decl(use)
    errors(program)
    profiler.disable()
    engine, total, _ = engine_share(pstats.Stats(profiler))
    return engine / total


if __name__ == "__main__":
    raise SystemExit(main())
