"""The `--timeline` SVG of a trace: a row per component, a bar per motion, sync barriers.

Each motion is a `<rect class="motion">` from its start to its end, labelled with its
source line (`L12`) and with a tooltip (`<title>`) giving id, kind, times and `after`. Each
sync is a dashed vertical `<line class="sync">` at its release time across the rows of the
components it names. Events (collisions, the time limit) are red ticks. Pure text output.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from xml.sax.saxutils import escape, quoteattr

from rdsl.backends.trace_format import Trace

ROW_HEIGHT = 28
BAR_HEIGHT = 18
LABEL_WIDTH = 130
TOP = 30
PALETTE = ("#4e79a7", "#f28e2b", "#59a14f", "#e15759", "#76b7b2", "#edc948", "#b07aa1")


def _tick_step(span: float) -> float:
    """A round tick spacing (1, 2, 5, 10, 20, 50, ... seconds) giving at most 10 ticks."""
    exponent = 0
    while True:
        for mantissa in (1, 2, 5):
            step = float(mantissa * 10**exponent)
            if span / step <= 10:
                return step
        exponent += 1


def _rows(trace: Trace, components: Sequence[str] | None) -> list[str]:
    seen = list(components or ())
    for name in [m.component for m in trace.motions] + [c for s in trace.syncs
                                                        for c in s.components]:
        if name not in seen:
            seen.append(name)
    return seen


def timeline_svg(trace: Trace, components: Sequence[str] | None = None,
                 pixels_per_second: float = 80.0) -> str:
    """The SVG text. `components` fixes the row order (default: order of appearance)."""
    rows = _rows(trace, components)
    row_of = {name: i for i, name in enumerate(rows)}
    span = max(trace.makespan, max((s.time for s in trace.syncs), default=0.0), 1.0)
    scale = pixels_per_second if span * pixels_per_second <= 4000 else 4000 / span
    width = int(LABEL_WIDTH + span * scale + 40)
    height = TOP + ROW_HEIGHT * max(len(rows), 1) + 30

    def x(t: float) -> float:
        return LABEL_WIDTH + t * scale

    title = f"{trace.robot}: {len(trace.motions)} motions, makespan {trace.makespan:g} s " \
            f"({trace.time_model} time)"
    out = [
        '<svg xmlns="http://www.w3.org/2000/svg" '
        f'width="{width}" height="{height}" viewBox="0 0 {width} {height}" '
        'font-family="sans-serif" font-size="11">',
        f"<title>{escape(title)}</title>",
        f'<text x="4" y="16" font-size="13">{escape(title)}</text>',
    ]
    for i, name in enumerate(rows):
        y = TOP + i * ROW_HEIGHT
        out.append(f'<text class="component" x="4" y="{y + 18}">{escape(name)}</text>')
        out.append(f'<line x1="{LABEL_WIDTH}" y1="{y + ROW_HEIGHT}" x2="{width - 20}" '
                   f'y2="{y + ROW_HEIGHT}" stroke="#ddd"/>')
    step, axis_y = _tick_step(span), TOP + ROW_HEIGHT * max(len(rows), 1) + 14
    for k in range(int(span / step) + 1):
        out.append(f'<text x="{x(k * step):.1f}" y="{axis_y}" text-anchor="middle" '
                   f'fill="#666">{k * step:g} s</text>')
    for m in trace.motions:
        bar_y = TOP + row_of[m.component] * ROW_HEIGHT + (ROW_HEIGHT - BAR_HEIGHT) / 2
        w = max((m.end - m.start) * scale, 1.0)
        color = PALETTE[row_of[m.component] % len(PALETTE)]
        tip = (f"#{m.id} {m.component} {m.kind} line {m.line}: {m.start:g}-{m.end:g} s, "
               f"after {list(m.after)}")
        out.append(
            f'<g class="motion" data-id="{m.id}"><title>{escape(tip)}</title>'
            f'<rect class="motion" x="{x(m.start):.2f}" y="{bar_y:.1f}" width="{w:.2f}" '
            f'height="{BAR_HEIGHT}" rx="3" fill="{color}" stroke="#fff"/>'
            f'<text x="{x(m.start) + w / 2:.2f}" y="{bar_y + 13:.1f}" text-anchor="middle" '
            f'fill="#fff">L{m.line}</text></g>')
    for s in trace.syncs:
        named = [row_of[c] for c in s.components]
        y1 = TOP + min(named, default=0) * ROW_HEIGHT
        y2 = TOP + (max(named, default=0) + 1) * ROW_HEIGHT
        tip = f"sync line {s.line} [{' '.join(s.components)}] releases at {s.time:g} s"
        out.append(
            f'<line class="sync" x1="{x(s.time):.2f}" y1="{y1}" x2="{x(s.time):.2f}" '
            f'y2="{y2}" stroke="#222" stroke-width="2" stroke-dasharray="4 3">'
            f"<title>{escape(tip)}</title></line>")
    for e in trace.events:
        tip = f"{e.kind} at {e.time:g} s, line {e.line}" + (f": {e.message}" if e.message else "")
        out.append(f'<line class="event" x1="{x(e.time):.2f}" y1="{TOP - 4}" '
                   f'x2="{x(e.time):.2f}" y2="{height - 26}" stroke="#d00" '
                   f'data-kind={quoteattr(e.kind)}><title>{escape(tip)}</title></line>')
    out.append("</svg>")
    return "\n".join(out) + "\n"


def write_timeline(trace: Trace, path: str | Path,
                   components: Sequence[str] | None = None) -> None:
    Path(path).write_text(timeline_svg(trace, components), encoding="utf-8")
