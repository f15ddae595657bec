"""The terminal summary of a run (rich): one row per component, then the totals.

Per component: motions, busy time (sum of durations), first start, last end and the share of
the makespan it was moving — the figure that shows whether the arms really moved together.
The caption counts motions, syncs and events, and the world objects that moved (B5).
"""

from __future__ import annotations

import io

from rich.console import Console
from rich.table import Table

from rdsl.backends.trace_format import Trace


def summary_table(trace: Trace) -> Table:
    """The rich Table of the summary (for a caller that prints to its own console)."""
    table = Table(title=f"{trace.robot} — {trace.time_model} time model, "
                        f"makespan {trace.makespan:.3f} s")
    for header in ("component", "motions", "busy (s)", "first start (s)", "last end (s)",
                   "busy share"):
        table.add_column(header, justify="left" if header == "component" else "right")
    components: list[str] = []
    for m in trace.motions:
        if m.component not in components:
            components.append(m.component)
    for name in components:
        mine = [m for m in trace.motions if m.component == name]
        busy = sum(m.end - m.start for m in mine)
        share = busy / trace.makespan if trace.makespan > 0 else 0.0
        table.add_row(name, str(len(mine)), f"{busy:.3f}", f"{min(m.start for m in mine):.3f}",
                      f"{max(m.end for m in mine):.3f}", f"{share:.0%}")
    objects = f", {objects_moved(trace)}" if trace.objects else ""
    table.caption = (f"{len(trace.motions)} motions, {len(trace.syncs)} syncs, "
                     f"{len(trace.events)} events{objects}"
                     + "".join(f"; {item}" for item in event_lines(trace)))
    return table


MOVED_TOLERANCE = 1e-9  # metres / radians: an object that moved less stayed where it was


def objects_moved(trace: Trace) -> str:
    """`2 of 3 objects moved (lego, cup)`: the world objects (B5) whose final pose differs
    from their initial pose."""
    moved = [o.name for o in trace.objects if any(
        abs(a - b) > MOVED_TOLERANCE for a, b in zip(o.initial_pose, o.final_pose,
                                                     strict=True))]
    names = f" ({', '.join(moved)})" if moved else ""
    return f"{len(moved)} of {len(trace.objects)} objects moved{names}"


MAX_EVENT_LINES = 10
"""At most this many kinds of event are listed; the caption counts the rest."""


def event_lines(trace: Trace) -> list[str]:
    """The events as the summary lists them: identical ones (same kind, links, line and time
    to the millisecond) once with a count, in order of first occurrence, so that the listed
    counts add up to the number of events."""
    counts: dict[tuple[str, tuple[str, ...], int, str], int] = {}
    for e in trace.events:
        key = (e.kind, e.links or ((e.object,) if e.object else ()), e.line, f"{e.time:.3f}")
        counts[key] = counts.get(key, 0) + 1
    lines = []
    for (kind, links, line, time), count in counts.items():
        between = f" {' - '.join(links)}" if links else ""
        repeat = f" (x{count})" if count > 1 else ""
        lines.append(f"{kind}{between} at {time} s (line {line}){repeat}")
    if len(lines) > MAX_EVENT_LINES:
        hidden = sum(list(counts.values())[MAX_EVENT_LINES:])
        lines = [*lines[:MAX_EVENT_LINES], f"{hidden} more events"]
    return lines


def render_summary(trace: Trace, width: int = 100) -> str:
    """The summary as plain text (no colour codes), e.g. for logs and tests."""
    buffer = io.StringIO()
    Console(file=buffer, width=width, color_system=None, force_terminal=False).print(
        summary_table(trace))
    return buffer.getvalue()


def print_summary(trace: Trace, console: Console | None = None) -> None:
    """Print the summary on `console` (default: a rich Console on stdout)."""
    (console or Console()).print(summary_table(trace))
