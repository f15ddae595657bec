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

from rdsl.aspects.memo import entries

if TYPE_CHECKING:
    from rdsl.aspects.aspect import Attribute

ProfileRow = tuple[str, int, int, float]
"""(attribute qualified name, evaluations, cache hits, seconds)."""


Event = tuple[str, str, str, float]
"""(kind, attribute qualified name, node type, perf_counter seconds); kind is "start",
"end", "error" (an equation ran), "hit" (a memoised value was reused) or "fixpoint" (a
circle finished: the node type field then says how many iterations, as text)."""


class Profile:
    """The counters of one `profiling()` block. Read them with `table()`, the fixpoint
    iteration counts with `fixpoints()`, and (with `profiling(events=True)`) the events with
    `events`."""

    __slots__ = ("_counts", "_child_seconds", "_starts", "_fixpoints", "events", "log")

    def __init__(self, events: bool = False) -> None:
        self._counts: dict[Attribute, list[float]] = {}
        """attribute -> [evaluations, hits, self seconds]"""
        self._child_seconds: list[float] = []
        """Per running equation, the seconds its demanded equations took (to subtract)."""
        self._starts: list[tuple[float, str, Attribute]] = []
        """Per running equation: when it started, the type name of its host, its attribute."""
        self._fixpoints: dict[Attribute, list[int]] = {}
        """circular attribute that drove a circle -> the iteration count of each circle."""
        self.log: Callable[[Any], None] | None = None
        """A dependency recorder's log append, which the engine writes run and hit events
        to directly (see incremental.Recorder); None for a profile: it is told through
        `enter`, `leave` and `hit`."""
        self.events: list[Event] | None = [] if events else None
        """The events in order (None unless asked for: they cost memory per demand)."""

    def _row(self, attribute: Attribute) -> list[float]:
        row = self._counts.get(attribute)
        if row is None:
            row = self._counts[attribute] = [0, 0, 0.0]
        return row

    def hit(self, attribute: Attribute, node: Any = None, key: Any = None) -> None:
        """Count a demand answered from the memo table (`key` on `node`)."""
        self._row(attribute)[1] += 1
        if self.events is not None:
            self.events.append(("hit", attribute.qualified_name, type(node).__name__,
                                perf_counter()))

    def fixpoint(self, attribute: Attribute, iterations: int) -> None:
        """A circle driven by `attribute` finished after `iterations` iterations."""
        self._fixpoints.setdefault(attribute, []).append(iterations)
        if self.events is not None:
            self.events.append(("fixpoint", attribute.qualified_name, str(iterations),
                                perf_counter()))

    def fixpoints(self) -> dict[str, list[int]]:
        """Per circular attribute that drove circles, the iteration count of each."""
        return {a.qualified_name: list(c) for a, c in self._fixpoints.items()}

    def enter(self, attribute: Attribute, node: Any, args: tuple[Any, ...],
              host: Any) -> None:
        """An equation of `attribute` starts running for `node` (on `host`: the node
        itself, or the ancestor whose inherited equation answers). The engine calls this
        and `leave` around every equation run while a profile (or recorder) is active."""
        self._row(attribute)[0] += 1
        self._child_seconds.append(0.0)
        node_type = type(host).__name__
        start = perf_counter()
        self._starts.append((start, node_type, attribute))
        if self.events is not None:
            self.events.append(("start", attribute.qualified_name, node_type, start))

    def leave(self, ok: bool) -> None:
        """The equation `enter` announced last returned (`ok`) or raised: count its self
        time."""
        end = perf_counter()
        start, node_type, attribute = self._starts.pop()
        elapsed = end - start
        children = self._child_seconds
        self._row(attribute)[2] += elapsed - children.pop()
        if children:
            children[-1] += elapsed
        if self.events is not None:
            self.events.append(("end" if ok else "error", attribute.qualified_name, node_type,
                                end))

    def table(self) -> list[ProfileRow]:
        """One row per attribute demanded in the block, the most expensive first."""
        rows = [(a.qualified_name, int(c[0]), int(c[1]), c[2]) for a, c in self._counts.items()]
        rows.sort(key=lambda r: (-r[3], r[0]))
        return rows


_ACTIVE: ContextVar[Profile | None] = ContextVar("rdsl_aspects_profile", default=None)

active_profile = _ACTIVE.get
"""The profile of the current context, or None (the engine's hot path calls this)."""


@contextmanager
def profiling(*, events: bool = False) -> Iterator[Profile]:
    """Count and time attribute evaluations inside the block; nested blocks each get their
    own profile (the inner one hides the outer one while it runs). With `events=True` the
    profile also keeps every start, end, hit and fixpoint event in order (`events`)."""
    profile = Profile(events)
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


def dump(node: Any, *attributes: Callable[..., Any]) -> str:
    """The subtree of `node` like `Node.pretty`, plus its NTA values (marked `/name/`, the
    ones memoised so far) and, on each node of a type an attribute is declared on, the
    values of the chosen parameterless `attributes` (evaluated on demand: `name=value`).
    For debugging and teaching: which NTAs exist and what an attribute says where."""
    from rdsl.ast_spec.node import List, Opt  # noqa: PLC0415 - the node base imports nothing

    lines: list[str] = []
    stack: list[tuple[Any, int, str]] = [(node, 0, "")]
    while stack:
        current, depth, label = stack.pop()
        parts = [current._pretty_head(False)]
        for accessor in attributes:
            record = getattr(accessor, "attribute", None)
            if record is not None and isinstance(current, record.on):
                parts.append(f"{record.name}={accessor(current)!r}")
        lines.append("  " * depth + label + " ".join(parts))
        kids: list[tuple[Any, str]] = []
        transparent = isinstance(current, List | Opt)
        for i, kid in enumerate(current._kids):
            kids.append((kid, "" if transparent else current._kid_specs[i].accessor + ": "))
        for attribute, args, value in entries(current):
            if hasattr(value, "_kids") and value.parent is current and \
                    not any(value is k for k in current._kids):
                kids.append((value, f"/{_label(attribute.name, args)}/: "))
        for kid, kid_label in reversed(kids):
            stack.append((kid, depth + 1, kid_label))
    return "\n".join(lines)


def _label(name: str, args: tuple[Any, ...] | None) -> str:
    if args is not None:
        return f"{name}({', '.join(repr(a) for a in args)})"
    return name
