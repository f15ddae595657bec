"""Profiling: per attribute, how often its equations ran, how often a memoised value was
reused, and how long its equations took (`rdsl check --profile` prints this table).

    with profiling() as profile:
        errors(program)
    print(format_table(profile.table()))

The active profile lives in a context variable (no global mutable state): a profile sees the
evaluations of its own context only, including those the engine continues in helper threads
for deep chains (they run in a copy of the context). When no profile is active the engine
pays one context-variable read per attribute demand and nothing else.

Times are *self* times: an equation's seconds exclude the time spent in the equations of the
attributes it demanded, so the column adds up to the total evaluation time.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator, Sequence
from contextlib import contextmanager
from contextvars import ContextVar
from time import perf_counter
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from rdsl.aspects.aspect import Attribute

ProfileRow = tuple[str, int, int, float]
"""(attribute qualified name, evaluations, cache hits, seconds)."""


class Profile:
    """The counters of one `profiling()` block. Read them with `table()`."""

    __slots__ = ("_counts", "_child_seconds")

    def __init__(self) -> None:
        self._counts: dict[Attribute, list[float]] = {}
        """attribute -> [evaluations, hits, self seconds]"""
        self._child_seconds: list[float] = []
        """Per running equation, the seconds its demanded equations took (to subtract)."""

    def _row(self, attribute: Attribute) -> list[float]:
        row = self._counts.get(attribute)
        if row is None:
            row = self._counts[attribute] = [0, 0, 0.0]
        return row

    def hit(self, attribute: Attribute, node: Any = None, key: Any = None) -> None:
        """Count a demand answered from the memo table (`key` on `node`)."""
        self._row(attribute)[1] += 1

    def timed(self, attribute: Attribute, equation: Callable[..., Any],
              call_args: tuple[Any, ...]) -> Any:
        """Run one equation of `attribute`, counting it and its self time."""
        row = self._row(attribute)
        row[0] += 1
        children = self._child_seconds
        children.append(0.0)
        start = perf_counter()
        try:
            return equation(*call_args)
        finally:
            elapsed = perf_counter() - start
            row[2] += elapsed - children.pop()
            if children:
                children[-1] += elapsed

    def table(self) -> list[ProfileRow]:
        """One row per attribute demanded in the block, the most expensive first."""
        rows = [(a.qualified_name, int(c[0]), int(c[1]), c[2]) for a, c in self._counts.items()]
        rows.sort(key=lambda r: (-r[3], r[0]))
        return rows


_ACTIVE: ContextVar[Profile | None] = ContextVar("rdsl_aspects_profile", default=None)

active_profile = _ACTIVE.get
"""The profile of the current context, or None (the engine's hot path calls this)."""


@contextmanager
def profiling() -> Iterator[Profile]:
    """Count and time attribute evaluations inside the block; nested blocks each get their
    own profile (the inner one hides the outer one while it runs)."""
    profile = Profile()
    token = _ACTIVE.set(profile)
    try:
        yield profile
    finally:
        _ACTIVE.reset(token)


def format_table(rows: Sequence[ProfileRow]) -> str:
    """The rows as an aligned text table with a header and a total line."""
    header = ("attribute", "evaluations", "cache hits", "seconds")
    body = [(name, f"{ev:,}", f"{hits:,}", f"{sec:.6f}") for name, ev, hits, sec in rows]
    total = ("total", f"{sum(r[1] for r in rows):,}", f"{sum(r[2] for r in rows):,}",
             f"{sum(r[3] for r in rows):.6f}")
    table = [header, *body, total]
    widths = [max(len(r[i]) for r in table) for i in range(4)]

    def line(r: tuple[str, str, str, str]) -> str:
        return "  ".join([r[0].ljust(widths[0]), *(r[i].rjust(widths[i]) for i in (1, 2, 3))])

    rule = "  ".join("-" * w for w in widths)
    return "\n".join([line(header), rule, *(line(r) for r in body), rule, line(total)])
