"""The trace back end: the reference interpreter of docs/language.md A9 (docs/design.md, back ends).

Public API: `run_trace(program, planner, max_time=None, *, start_joints=None) -> TraceResult`,
`RunError`, the planner protocol (`MotionPlanner`, `PlanRequest`, `PlannedMotion`,
`PlanningError`, `JointSpec`, `UnitPlanner`, `jvector_to_si`, `joint_specs(model)`,
`unit_planner_for(model)`), the trace format
(`Trace`, `write_trace`, `read_trace`, ...), `timeline_svg`, `render_summary` and
`trace_differences` (how another back end is compared with this oracle).
"""

from rdsl.backends.trace.compare import trace_differences
from rdsl.backends.trace.errors import RunError
from rdsl.backends.trace.planner import (
    JointSpec,
    MotionPlanner,
    PlannedMotion,
    PlanningError,
    PlanRequest,
    UnitPlanner,
    joint_specs,
    jvector_to_si,
    unit_planner_for,
)
from rdsl.backends.trace.runner import TraceResult, run_trace
from rdsl.backends.trace.summary import print_summary, render_summary
from rdsl.backends.trace.timeline import timeline_svg, write_timeline
from rdsl.backends.trace.trace_format import (
    Trace,
    TraceEvent,
    TraceFormatError,
    TraceMotion,
    TraceSync,
    dumps,
    loads,
    read_trace,
    write_trace,
)

__all__ = [
    "JointSpec", "MotionPlanner", "PlanRequest", "PlannedMotion", "PlanningError", "RunError",
    "Trace", "TraceEvent", "TraceFormatError", "TraceMotion", "TraceResult", "TraceSync",
    "UnitPlanner", "dumps", "joint_specs", "jvector_to_si", "loads", "print_summary",
    "read_trace", "render_summary", "run_trace", "timeline_svg", "trace_differences",
    "unit_planner_for",
    "write_timeline", "write_trace",
]
