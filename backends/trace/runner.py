"""`run_trace`: the trace back end's entry point, wiring interpreter, planner and schedule.

It pulls the interpreter's events in program order, asks the planner for each motion's
targets and duration (starting from where the previous motion of those joints ended),
places the motion by the A9 rules (`schedule`), and records the trace. Time limit: a motion
that would start at or after `max_time`, and a sync releasing after it, are not executed;
once a whole `repeat` iteration issued motions and none of them ran, the program is past the
limit and the run stops (a `time-limit` event records it). A `repeat` forever without
`max_time` is cut at `DEFAULT_FOREVER_LIMIT` seconds; a forever loop that issues no motion
for `MAX_IDLE_ITERATIONS` iterations is stopped too (an `idle-loop` event).
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import attrs
from rdsl.ast_spec.source import Diagnostic
from rdsl.backends.lowered import Loc, Program
from rdsl.backends.trace.errors import RunError, run_error
from rdsl.backends.trace.interpreter import (
    IterationEvent,
    MotionEvent,
    SyncEvent,
    WarningEvent,
    has_forever_repeat,
    program_events,
)
from rdsl.backends.trace.planner import MotionPlanner, PlannedMotion, PlanningError, PlanRequest
from rdsl.backends.trace.schedule import ScheduleState, place_motion, place_sync
from rdsl.backends.trace.trace_format import Trace, TraceEvent, TraceMotion, TraceSync

DEFAULT_FOREVER_LIMIT = 60.0
"""Seconds after which a `repeat` forever is cut when no `max_time` is given."""
MAX_IDLE_ITERATIONS = 10_000


@attrs.frozen
class TraceResult:
    """A finished run: the trace and the run-time warnings (A10 diagnostics)."""

    trace: Trace
    warnings: tuple[Diagnostic, ...] = ()


@attrs.define
class _Recorder:
    """The mutable state of one run, local to `run_trace`."""

    program: Program
    planner: MotionPlanner
    limit: float | None
    joints_now: dict[str, float | None]
    schedule: ScheduleState = attrs.field(factory=ScheduleState)
    issued: int = 0
    motions: list[TraceMotion] = attrs.field(factory=list)
    syncs: list[TraceSync] = attrs.field(factory=list)
    events: list[TraceEvent] = attrs.field(factory=list)
    warnings: list[Diagnostic] = attrs.field(factory=list)

    def _runs(self, time: float) -> bool:
        return self.limit is None or time < self.limit

    def trace(self) -> Trace:
        makespan = max((m.end for m in self.motions), default=0.0)
        return Trace(self.program.robot, self.planner.time_model, makespan,
                     tuple(self.motions), tuple(self.syncs), tuple(self.events))

    def _plan(self, event: MotionEvent) -> PlannedMotion:
        request = PlanRequest(event.component, event.kind, event.joints,
                              tuple(self.joints_now.get(j) for j in event.joints),
                              event.target, event.state)
        try:
            planned = self.planner.plan(request)
        except PlanningError as err:
            raise run_error(self.program.file, event.loc, err.code,
                            f"{event.describe()}: {err.message}") from None
        if not (math.isfinite(planned.duration) and planned.duration >= 0):
            raise run_error(self.program.file, event.loc, "planning-failed",
                            f"{event.describe()}: the planner gave the duration "
                            f"{planned.duration}")
        return planned

    def motion(self, event: MotionEvent) -> bool:
        """Plan and place one motion; True if it runs (starts before the time limit)."""
        planned = self._plan(event)
        motion_id = self.issued
        self.issued += 1
        placement, self.schedule = place_motion(self.schedule, motion_id, event.component,
                                                event.joints, planned.duration)
        targets = planned.target_joints
        for i, joint in enumerate(event.joints):
            self.joints_now[joint] = None if targets is None else targets[i]
        if not self._runs(placement.start):
            if not any(e.kind == "time-limit" for e in self.events):
                self.stop("time-limit", event.loc,
                          f"{event.describe()} and later motions start after the time limit "
                          f"and were not run")
            return False
        self.motions.append(TraceMotion(
            id=motion_id, component=event.component, kind=event.kind, line=event.loc.line,
            col=event.loc.col, joints=event.joints, target_joints=targets,
            target_pose=planned.target_pose, reached_pose=None, start=placement.start,
            end=placement.end, after=placement.after, planned_start=placement.start,
            planned_end=placement.end))
        return True

    def sync(self, event: SyncEvent) -> None:
        time, self.schedule = place_sync(self.schedule, event.components)
        if self._runs(time):
            self.syncs.append(TraceSync(event.loc.line, event.components, time))

    def stop(self, kind: str, loc: Loc, message: str) -> None:
        time = self.limit if self.limit is not None else max(
            (m.end for m in self.motions), default=0.0)
        self.events.append(TraceEvent(time, kind, loc.line, message=message))


def run_trace(
    program: Program,
    planner: MotionPlanner,
    max_time: float | None = None,
    *,
    start_joints: Mapping[str, float] | None = None,
) -> TraceResult:
    """Run `program` under `planner`'s time model; raise RunError (with the trace so far).

    `start_joints` are the SI joint values of the start state (A9: `--start-state`); joints
    not listed start unknown (None in the planner's requests).
    """
    limit = max_time
    if limit is None and has_forever_repeat(program):
        limit = DEFAULT_FOREVER_LIMIT
    rec = _Recorder(program, planner, limit, dict(start_joints or {}))
    events = program_events(program)
    issued_in_iteration = ran_in_iteration = idle_iterations = 0
    try:
        for event in events:
            if isinstance(event, MotionEvent):
                issued_in_iteration += 1
                ran_in_iteration += rec.motion(event)
            elif isinstance(event, SyncEvent):
                rec.sync(event)
            elif isinstance(event, WarningEvent):
                if event.diagnostic not in rec.warnings:
                    rec.warnings.append(event.diagnostic)
            elif isinstance(event, IterationEvent):
                if issued_in_iteration and not ran_in_iteration:
                    break  # past the time limit: nothing more can run
                idle_iterations = idle_iterations + 1 if issued_in_iteration == 0 else 0
                if event.forever and idle_iterations > MAX_IDLE_ITERATIONS:
                    rec.stop("idle-loop", event.loc,
                             f"stopped a repeat that issued no motion in "
                             f"{MAX_IDLE_ITERATIONS} iterations")
                    break
                issued_in_iteration = ran_in_iteration = 0
    except RunError as err:
        raise RunError(err.diagnostic, rec.trace()) from None
    finally:
        events.close()
    return TraceResult(rec.trace(), tuple(rec.warnings))
