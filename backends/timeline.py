"""The `--timeline` SVG of a trace: a row per moving component, a bar per motion, syncs,
events and the motion the run failed at.

- A legend at the top names what the marks mean: motions, syncs, collisions, other events
  (time limit, not settled, ...) and a failed motion.
- Rows only for the components that move in the trace (those with motions, and the one the
  run failed at); a component that only takes part in syncs gets no row.
- Each motion is a `<g class="motion">` holding a `<rect class="motion">` from its start to
  its end and a two-line label clipped to the bar: its call chain (`L18 ← L30`: the
  motion's line, then the lines of the calls it was issued in, innermost first) and its
  duration (`1.026 s`); the tooltip (`<title>`) has all of it, untruncated, with the id,
  kind, times and `after`.
- Each sync is a dashed vertical `<line class="sync">` at its release time across the rows
  of the components it names.
- Collisions are red vertical lines (`class="event collision"`), other events purple dotted
  ones (`class="event"`), both with `data-kind`.
- Part B (docs/language.md B4, B7): each `together` step is a bracket (`<g class="step">`,
  labelled `step k`) around the bars of its motions; a follow motion's bar says `follows #id`
  and a `<line class="follow-link">` joins it to its master's bar; grasp, release, contact,
  no-contact, locate and print events are labelled diamonds (`<g class="event-mark">`) on
  their component's row (print and locate above the rows).
- The failure (`trace.failure`, a RunError's trace): a red `<rect class="failed">` at the
  time the motion failed on its component's row, labelled `✗ L18 ← L30: code`; a motion
  stopped while running (cut at that time, same line) is drawn red as well.

Times in seconds, printed with 3 decimals as in the terminal summary. Pure text output.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from pathlib import Path
from xml.sax.saxutils import escape, quoteattr

from rdsl.backends.trace_format import Trace, TraceEvent, TraceMotion

ROW_HEIGHT = 40
BAR_HEIGHT = 32
LABEL_WIDTH = 130
LEGEND_Y = 26  # top of the legend row
TOP = 52  # top of the first component row
RIGHT_MARGIN = 40
CHAR_WIDTH = 6.0  # px, a generous average advance of the 10 px sans-serif labels
PALETTE = ("#4e79a7", "#f28e2b", "#59a14f", "#b07aa1", "#76b7b2", "#9c755f", "#7f7f7f")
"""Bar colours per row; no red, which means a failure or a collision."""
FAILED = "#d62728"
COLLISION = "#d00000"
OTHER_EVENT = "#7b3294"
FAILED_WIDTH = 8.0  # px, the mark of a motion that failed before it could run
MAX_CHAIN = 4  # calls shown in a label; the middle of a longer chain is an ellipsis


def _tick_step(span: float) -> float:
    """A round tick spacing (1, 2, 5, 10, 20, 50, ... seconds) giving at most 10 ticks."""
    exponent = 0
    while True:
        for mantissa in (1, 2, 5):
            step = float(mantissa * 10**exponent)
            if span / step <= 10:
                return step
        exponent += 1


def call_chain(line: int, calls: Sequence[int]) -> str:
    """`L18 ← L30 ← L41`: a motion's line and the lines of the calls it was issued in,
    innermost first; a chain of more than MAX_CHAIN calls keeps the first ones and the
    outermost, with `…` between them."""
    parts = [f"L{c}" for c in calls]
    if len(parts) > MAX_CHAIN:
        parts = [*parts[:MAX_CHAIN - 1], "…", parts[-1]]
    return " ← ".join([f"L{line}", *parts])


def moving_components(trace: Trace, components: Sequence[str] | None = None) -> list[str]:
    """The rows: components with motions (and the failed one), in the order of
    `components` where given, else in order of appearance."""
    moving = [m.component for m in trace.motions]
    if trace.failure is not None:
        moving.append(trace.failure.component)
    wanted = set(moving)
    rows = [c for c in (components or ()) if c in wanted]
    for name in moving:
        if name not in rows:
            rows.append(name)
    return rows


def _is_cut(m: TraceMotion, trace: Trace) -> bool:
    """Whether `m` is the motion the run was stopped at while it ran."""
    f = trace.failure
    return f is not None and (m.component, m.line, m.col) == (f.component, f.line, f.col) \
        and abs(m.end - f.time) <= 1e-9


def _legend(x0: float) -> list[str]:
    """The legend row: a sample of each mark and what it means."""
    y, mid = LEGEND_Y, LEGEND_Y + 7
    items = [
        (f'<rect x="0" y="{y}" width="22" height="14" rx="3" fill="{PALETTE[0]}"/>',
         "motion: line ← calling lines, duration"),
        (f'<line x1="11" y1="{y - 2}" x2="11" y2="{y + 16}" stroke="#222" stroke-width="2" '
         'stroke-dasharray="4 3"/>', "sync"),
        (f'<line x1="11" y1="{y - 2}" x2="11" y2="{y + 16}" stroke="{COLLISION}" '
         'stroke-width="1.5"/>', "collision"),
        (f'<line x1="11" y1="{y - 2}" x2="11" y2="{y + 16}" stroke="{OTHER_EVENT}" '
         'stroke-width="1.5" stroke-dasharray="1 2"/>', "other event"),
        (f'<rect x="7" y="{y}" width="{FAILED_WIDTH}" height="14" fill="{FAILED}"/>',
         "failed motion"),
    ]
    out = ['<g class="legend">']
    x = x0
    for mark, text in items:
        out.append(f'<g class="legend-item" transform="translate({x:.0f},0)">{mark}'
                   f'<text x="28" y="{mid + 4}">{escape(text)}</text></g>')
        x += 28 + CHAR_WIDTH * len(text) + 18
    out.append("</g>")
    return out


LEGEND_WIDTH = 4 + sum(28 + CHAR_WIDTH * len(t) + 18 for t in (
    "motion: line ← calling lines, duration", "sync", "collision", "other event",
    "failed motion"))


def timeline_svg(trace: Trace, components: Sequence[str] | None = None,
                 pixels_per_second: float = 120.0) -> str:
    """The SVG text. `components` fixes the row order of the components that move
    (default: order of appearance); the others get no row."""
    rows = moving_components(trace, components)
    row_of = {name: i for i, name in enumerate(rows)}
    failure = trace.failure
    span = max(trace.makespan, max((s.time for s in trace.syncs), default=0.0),
               max((e.time for e in trace.events), default=0.0),
               0.0 if failure is None else failure.time, 1.0)
    scale = pixels_per_second if span * pixels_per_second <= 4000 else 4000 / span
    failure_label = "" if failure is None else \
        f"✗ {call_chain(failure.line, failure.calls)}: {failure.code}"
    extra = 0.0 if failure is None else FAILED_WIDTH + 6 + CHAR_WIDTH * len(failure_label)
    width = int(max(LABEL_WIDTH + span * scale + max(RIGHT_MARGIN, extra + 10), LEGEND_WIDTH))
    part_b = _part_b_legend(trace, TOP + ROW_HEIGHT * max(len(rows), 1) + 44)
    height = TOP + ROW_HEIGHT * max(len(rows), 1) + 30 + (20 if part_b else 0)

    def x(t: float) -> float:
        return LABEL_WIDTH + t * scale

    def row_y(name: str) -> float:
        return TOP + row_of[name] * ROW_HEIGHT + (ROW_HEIGHT - BAR_HEIGHT) / 2

    title = (f"{trace.robot}: {len(trace.motions)} motions, makespan {trace.makespan:.3f} s "
             f"({trace.time_model} time)" + ("" if failure is None else
                                             f", failed at {failure.time:.3f} s"))
    out = [
        '<svg xmlns="http://www.w3.org/2000/svg" '
        f'width="{width}" height="{height}" viewBox="0 0 {width} {height}" '
        'font-family="sans-serif" font-size="11">',
        f"<title>{escape(title)}</title>",
        f'<text x="4" y="16" font-size="13">{escape(title)}</text>',
        *_legend(4),
        *part_b,
    ]
    if any(m.master is not None for m in trace.motions):
        out.append('<defs><marker id="arrow" viewBox="0 0 6 6" refX="5" refY="3" '
                   'markerWidth="6" markerHeight="6" orient="auto"><path d="M0,0 L6,3 L0,6 z" '
                   'fill="#222"/></marker></defs>')
    for i, name in enumerate(rows):
        y = TOP + i * ROW_HEIGHT
        out.append(f'<text class="component" x="4" y="{y + ROW_HEIGHT / 2 + 4}">'
                   f'{escape(name)}</text>')
        out.append(f'<line x1="{LABEL_WIDTH}" y1="{y + ROW_HEIGHT}" x2="{width - 20}" '
                   f'y2="{y + ROW_HEIGHT}" stroke="#ddd"/>')
    step, axis_y = _tick_step(span), TOP + ROW_HEIGHT * max(len(rows), 1) + 14
    for k in range(int(span / step) + 1):
        out.append(f'<text x="{x(k * step):.1f}" y="{axis_y}" text-anchor="middle" '
                   f'fill="#666">{k * step:g} s</text>')
    for m in trace.motions:
        out.append(_motion_bar(m, x(m.start), row_y(m.component),
                               max((m.end - m.start) * scale, 1.0),
                               FAILED if _is_cut(m, trace)
                               else PALETTE[row_of[m.component] % len(PALETTE)],
                               _is_cut(m, trace)))
    for s in trace.syncs:
        named = [row_of[c] for c in s.components if c in row_of]
        if not named:
            continue
        y1, y2 = TOP + min(named) * ROW_HEIGHT, TOP + (max(named) + 1) * ROW_HEIGHT
        tip = f"sync line {s.line} [{' '.join(s.components)}] releases at {s.time:.3f} s"
        out.append(
            f'<line class="sync" x1="{x(s.time):.2f}" y1="{y1}" x2="{x(s.time):.2f}" '
            f'y2="{y2}" stroke="#222" stroke-width="2" stroke-dasharray="4 3">'
            f"<title>{escape(tip)}</title></line>")
    out.extend(_steps(trace, x, row_of))
    out.extend(_follow_links(trace, x, row_y))
    for e in trace.events:
        if e.kind in MARKED_EVENTS:
            out.append(_event_mark(e, x(e.time), row_y(e.component) if e.component in row_of
                                   else TOP - 12))
            continue
        tip = f"{e.kind} at {e.time:.3f} s, line {e.line}" + (
            f": {e.message}" if e.message else "")
        style = (f'class="event collision" stroke="{COLLISION}" stroke-width="1.5"'
                 if e.kind == "collision" else
                 f'class="event" stroke="{OTHER_EVENT}" stroke-width="1.5" '
                 'stroke-dasharray="1 2"')
        out.append(f'<line {style} x1="{x(e.time):.2f}" y1="{TOP - 2}" '
                   f'x2="{x(e.time):.2f}" y2="{height - 26}" '
                   f'data-kind={quoteattr(e.kind)}><title>{escape(tip)}</title></line>')
    if failure is not None:
        fy = row_y(failure.component)
        tip = (f"failed: {failure.component} line {failure.line}"
               + _called(failure.calls)
               + f" at {failure.time:.3f} s [{failure.code}]: {failure.message}")
        out.append(
            f'<g class="failed" data-line="{failure.line}"><title>{escape(tip)}</title>'
            f'<rect class="failed" x="{x(failure.time):.2f}" y="{fy:.1f}" '
            f'width="{FAILED_WIDTH}" height="{BAR_HEIGHT}" fill="{FAILED}" stroke="#800"/>'
            f'<text x="{x(failure.time) + FAILED_WIDTH + 4:.2f}" y="{fy + 20:.1f}" '
            f'fill="{FAILED}" font-weight="bold">{escape(failure_label)}</text></g>')
    out.append("</svg>")
    return "\n".join(out) + "\n"


MARKED_EVENTS = {"grasp": "#2ca02c", "release": "#8c564b", "contact": "#d62728",
                 "no-contact": "#999999", "locate": "#17becf", "print": "#444444"}
"""Part B events (B7), drawn as a labelled diamond on their component's row (or above the
rows for `print` and `locate`), colour per kind."""
MAX_EVENT_LABEL = 24  # characters of a print's text shown beside its mark


def event_label(kind: str, obj: str | None, text: str | None) -> str:
    """The short label of a marked event: `grasp lego`, `print "done"`, `no contact`."""
    if kind == "print":
        shown = text or ""
        if len(shown) > MAX_EVENT_LABEL:
            shown = shown[:MAX_EVENT_LABEL - 1] + "…"
        return f'print "{shown}"'
    name = kind.replace("-", " ")
    return name if obj is None else f"{name} {obj}"


def _event_mark(e: TraceEvent, left: float, top: float) -> str:
    color = MARKED_EVENTS[e.kind]
    label = event_label(e.kind, e.object, e.text)
    tip = f"{e.kind} at {e.time:.3f} s, line {e.line}" + "".join(
        f", {k} {v}" for k, v in (("component", e.component), ("object", e.object))
        if v is not None) + (f": {e.text}" if e.text is not None else "") + (
        f": {e.message}" if e.message else "")
    y = top + 6
    return (f'<g class="event-mark" data-kind={quoteattr(e.kind)}><title>{escape(tip)}</title>'
            f'<path d="M{left:.2f},{y - 5:.1f} l5,5 l-5,5 l-5,-5 z" fill="{color}" '
            f'stroke="#fff"/><text class="event-label" x="{left + 7:.2f}" y="{y + 4:.1f}" '
            f'font-size="9" fill="{color}">{escape(label)}</text></g>')


def _part_b_legend(trace: Trace, y: float) -> list[str]:
    """A second legend row, at the bottom, for the Part B marks the trace has (none for a
    Part A trace, whose timeline stays as it was)."""
    items = []
    if any(m.step is not None for m in trace.motions):
        items.append(('<rect x="0" y="-9" width="22" height="12" fill="none" stroke="#222" '
                      'rx="3"/>', "together step"))
    if any(m.master is not None for m in trace.motions):
        items.append(('<line x1="11" y1="-10" x2="11" y2="4" stroke="#222" '
                      'stroke-width="1.5"/>', "follow link to the master"))
    kinds = [k for k in MARKED_EVENTS if any(e.kind == k for e in trace.events)]
    for kind in kinds:
        items.append((f'<path d="M11,-9 l5,5 l-5,5 l-5,-5 z" fill="{MARKED_EVENTS[kind]}"/>',
                      kind))
    if not items:
        return []
    out = ['<g class="legend part-b">']
    x = 4.0
    for mark, text in items:
        out.append(f'<g class="legend-item" transform="translate({x:.0f},{y:.0f})">{mark}'
                   f'<text x="28" y="0">{escape(text)}</text></g>')
        x += 28 + CHAR_WIDTH * len(text) + 18
    out.append("</g>")
    return out


def _steps(trace: Trace, x: Callable[[float], float], row_of: dict[str, int]) -> list[str]:
    """`together` steps (B4): a bracket around the bars of each step, labelled `step k`."""
    groups: dict[tuple[int, float, float], list[TraceMotion]] = {}
    for m in trace.motions:
        if m.step is not None:
            groups.setdefault((m.step, m.start, m.end), []).append(m)
    out = []
    for (step, start, end), members in groups.items():
        rows = [row_of[m.component] for m in members]
        y1, y2 = TOP + min(rows) * ROW_HEIGHT + 1, TOP + (max(rows) + 1) * ROW_HEIGHT - 1
        ids = " ".join(str(m.id) for m in members)
        tip = (f"together step {step}: motions {ids} from {start:.3f} to {end:.3f} s "
               f"({', '.join(m.component for m in members)})")
        out.append(
            f'<g class="step" data-step="{step}" data-motions="{ids}"><title>{escape(tip)}'
            f'</title><rect x="{x(start) - 2:.2f}" y="{y1}" width="{x(end) - x(start) + 4:.2f}" '
            f'height="{y2 - y1}" fill="none" stroke="#222" stroke-width="1" rx="4"/>'
            f'<text x="{x(start):.2f}" y="{y1 - 1}" font-size="9" fill="#222">step {step}'
            f'</text></g>')
    return out


def _follow_links(trace: Trace, x: Callable[[float], float],
                  row_y: Callable[[str], float]) -> list[str]:
    """A follow motion (B4) linked to its master's bar: a line between the two bars."""
    by_id = {m.id: m for m in trace.motions}
    out = []
    for m in trace.motions:
        master = by_id.get(m.master) if m.master is not None else None
        if master is None:
            continue
        mid = x((m.start + m.end) / 2)
        y1, y2 = row_y(master.component) + BAR_HEIGHT / 2, row_y(m.component) + BAR_HEIGHT / 2
        tip = f"#{m.id} {m.component} follows #{master.id} {master.component}"
        out.append(f'<line class="follow-link" data-motion="{m.id}" data-master="{master.id}" '
                   f'x1="{mid:.2f}" y1="{y1:.1f}" x2="{mid:.2f}" y2="{y2:.1f}" stroke="#222" '
                   f'stroke-width="1.5" marker-end="url(#arrow)"><title>{escape(tip)}</title>'
                   '</line>')
    return out


def _motion_bar(m: TraceMotion, left: float, top: float, width: float, color: str,
                failed: bool) -> str:
    """One motion: its bar, and its label (call chain; duration) clipped to the bar."""
    duration = m.end - m.start
    chain = call_chain(m.line, m.calls)
    if m.master is not None:
        chain = f"{chain} follows #{m.master}"
    called = _called(m.calls)
    tip = (f"#{m.id} {m.component} {m.kind} line {m.line}{called}: {m.start:.3f}-"
           f"{m.end:.3f} s ({duration:.3f} s), after {list(m.after)}"
           + (" — stopped here by the error" if failed else ""))
    cls = "motion failed" if failed else "motion"
    clip = f"clip-motion-{m.id}"
    return (
        f'<g class="{cls}" data-id="{m.id}"><title>{escape(tip)}</title>'
        f'<clipPath id="{clip}"><rect x="{left:.2f}" y="{top:.1f}" width="{width:.2f}" '
        f'height="{BAR_HEIGHT}"/></clipPath>'
        f'<rect class="motion" x="{left:.2f}" y="{top:.1f}" width="{width:.2f}" '
        f'height="{BAR_HEIGHT}" rx="3" fill="{color}" stroke="#fff"/>'
        f'<text class="chain" clip-path="url(#{clip})" x="{left + 3:.2f}" y="{top + 13:.1f}" '
        f'font-size="10" fill="#fff">{escape(chain)}</text>'
        f'<text class="duration" clip-path="url(#{clip})" x="{left + 3:.2f}" '
        f'y="{top + 26:.1f}" font-size="10" fill="#fff">{duration:.3f} s</text></g>')


def write_timeline(trace: Trace, path: str | Path,
                   components: Sequence[str] | None = None) -> None:
    Path(path).write_text(timeline_svg(trace, components), encoding="utf-8")


def _called(calls: tuple[int, ...] | list[int]) -> str:
    """` (called at line 29)`, ` (called at lines 29, 12)`, or "" outside any call."""
    if not calls:
        return ""
    word = "line" if len(calls) == 1 else "lines"
    return f" (called at {word} {', '.join(map(str, calls))})"
