"""Memory of the attribute engine on one long sum: bytes per memoised value, and the rest.

    python bench/engine_memory.py [--terms 100000]

The input is the worst case the lead measured (issue 10: a 4 MB file holding one long sum,
3.3 GB to check): `float x = 1.5 + 1.5 + ...`, a left-leaning chain of `--terms` additions
that the analysis walks as one deep chain of attribute demands. The program is parsed, the
collector paused (as `rdsl check` does), and the full analysis run; the bench prints
- the memo layout's cost: how many values are memoised, the bytes of the memos that hold
  them (`sys.getsizeof` of each node's `_cache` list and of its `Table`s) and so the bytes
  per memoised value;
- the resident set: its growth over the analysis (what stays) and the peak during it (the
  deep chain's frames, the helper threads of deep.py), per node of the tree;
- the most helper threads alive at once.
"""

from __future__ import annotations

import argparse
import gc
import resource
import sys
import threading
import time
from collections.abc import Sequence
from typing import Any

from rdsl.analysis.language import analyse, diagnostics, language
from rdsl.aspects import deep
from rdsl.aspects.memo import Table, entries
from rdsl.robots.library import load_robot
from rdsl.syntax.parse import parse_program


def resident_mb() -> float:
    """The current resident set (Linux /proc), MB."""
    with open("/proc/self/statm", encoding="ascii") as statm:
        return int(statm.read().split()[1]) * resource.getpagesize() / 1e6


def peak_mb() -> float:
    """The peak resident set so far, MB."""
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def memo_bytes(root: Any) -> tuple[int, int, int]:
    """(nodes, memoised values, bytes of the memos) of the tree under `root`: each node's
    memo list and the `Table`s of its attributes with parameters (aspects/memo.py)."""
    nodes = values = size = 0
    for node in root.walk():
        nodes += 1
        cache = node._cache
        if cache:
            values += len(entries(node))
            size += sys.getsizeof(cache)
            for held in cache:
                if held.__class__ is Table:
                    size += sys.getsizeof(held) + (sys.getsizeof(held.more) if held.more else 0)
    return nodes, values, size


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--terms", type=int, default=100_000)
    args = parser.parse_args(argv)
    model = load_robot("yumi")
    language()
    source = "float x = " + " + ".join(["1.5"] * args.terms) + "\n"
    program = parse_program(source, "<sum>").program
    assert program is not None
    most_threads = [threading.active_count()]
    fresh_thread = deep._in_fresh_thread

    def counting(*a: Any) -> Any:
        most_threads[0] = max(most_threads[0], threading.active_count() + 1)
        return fresh_thread(*a)

    deep._in_fresh_thread = counting  # type: ignore[assignment]
    gc.collect()
    gc.disable()
    before, start = resident_mb(), time.perf_counter()
    found = len(diagnostics(analyse(program, model, "<sum>")))
    seconds, after, peak = time.perf_counter() - start, resident_mb(), peak_mb()
    deep._in_fresh_thread = fresh_thread  # type: ignore[assignment]
    nodes, values, size = memo_bytes(program)
    print(f"one long sum of {args.terms:,} terms ({len(source) / 1e6:.1f} MB): {nodes:,} nodes, "
          f"analysis {seconds:.1f} s, {found} diagnostics")
    print(f"memoised values: {values:,} in {size / 1e6:.1f} MB of memo tables: "
          f"{size / values:.0f} bytes per memoised value")
    print(f"resident set: +{after - before:.0f} MB over the analysis "
          f"({(after - before) * 1e6 / nodes:.0f} bytes per node), peak {peak:.0f} MB; "
          f"at most {most_threads[0]} threads alive")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
