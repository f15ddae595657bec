"""`run_trace`: the trace back end's entry point, wiring interpreter, planner and schedule.

It pulls the interpreter's events in program order, asks the planner for each motion's
targets and duration (starting from where the previous motion of those joints ended),
places the motion by the A9 rules (`schedule`), and records the trace. A motion the planner
rejects is thrown back into the interpreter at that motion, so its error gets the same
call-chain notes as the interpreter's own run-time errors; the trace attached to the error
names that motion as its `failure`, at the time it would have started.

Time limit: a motion that would start at or after `max_time`, and a sync releasing after
it, are not executed (a `time-limit` event records the first motion not run). A `repeat`
forever, or one with more than `LONG_LOOP` iterations still to come, ends the run once one
of its iterations issued motions and none of them ran (later ones only start later still;
statements after such a loop are not run either). A `repeat` forever also ends the run
after `MAX_IDLE_ITERATIONS` iterations that issued no motion (an `idle-loop` event).
Without `max_time`, a program containing a `repeat` forever is limited to
`DEFAULT_FOREVER_LIMIT` seconds.
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import attrs

from rdsl.ast_spec.source import Diagnostic
from rdsl.backends.errors import RunError, RunInterrupted, run_error
from rdsl.backends.planning.planner import MotionPlanner, PlannedMotion, PlanningError, PlanRequest
from rdsl.backends.result import RunResult
from rdsl.backends.trace.interpreter import (
    IterationEvent,
    MotionEvent,
    SyncEvent,
    WarningEvent,
    program_events,
)
from rdsl.backends.trace.schedule import ScheduleState, place_motion, place_sync
from rdsl.backends.trace_format import Trace, TraceEvent, TraceFailure, TraceMotion, TraceSync
from rdsl.ir.program import Loc, Program
from rdsl.ir.walk import has_forever_repeat

DEFAULT_FOREVER_LIMIT = 60.0
"""Seconds after which a `repeat` forever is cut when no `max_time` is given."""
MAX_IDLE_ITERATIONS = 10_000
LONG_LOOP = 1_000
"""A `repeat` with more iterations still to come than this is watched for the time limit."""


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
    failure: TraceFailure | None = None  # the motion that could not be planned

    def _runs(self, time: float) -> bool:
        return self.limit is None or time < self.limit

    def trace(self) -> Trace:
        makespan = max((m.end for m in self.motions), default=0.0)
        return Trace(self.program.robot, self.planner.time_model, makespan,
                     tuple(self.motions), tuple(self.syncs), tuple(self.events), self.failure)

    def _plan(self, event: MotionEvent) -> PlannedMotion:
        request = PlanRequest(event.component, event.kind, event.joints,
                              tuple(self.joints_now.get(j) for j in event.joints),
                              event.target, event.state)
        try:
            planned = self.planner.plan(request)
        except PlanningError as err:
            message = f"{event.describe()}: {err.message}"
            self.failed(event, err.code, message)
            raise run_error(self.program.file, event.loc, err.code, message) from None
        if not (math.isfinite(planned.duration) and planned.duration >= 0):
            message = f"{event.describe()}: the planner gave the duration {planned.duration}"
            self.failed(event, "planning-failed", message)
            raise run_error(self.program.file, event.loc, "planning-failed", message)
        return planned

    def failed(self, event: MotionEvent, code: str, message: str) -> None:
        """Record the motion that could not be planned, at the time it would have started
        (after the motions it waits for by A9)."""
        placement, _ = place_motion(self.schedule, self.issued, event.component, event.joints,
                                    0.0)
        recorded = {m.id for m in self.motions}
        self.failure = TraceFailure(
            event.component, event.loc.line, event.loc.col, placement.start, code, message,
            event.calls, tuple(a for a in placement.after if a in recorded))

    def motion(self, event: MotionEvent) -> None:
        """Plan and place one motion; record it if it starts before the time limit."""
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
            return
        self.motions.append(TraceMotion(
            id=motion_id, component=event.component, kind=event.kind, line=event.loc.line,
            col=event.loc.col, joints=event.joints, target_joints=targets,
            target_pose=planned.target_pose, reached_pose=None, start=placement.start,
            end=placement.end, after=placement.after, planned_start=placement.start,
            planned_end=placement.end, calls=event.calls))

    def sync(self, event: SyncEvent) -> None:
        time, self.schedule = place_sync(self.schedule, event.components)
        if self._runs(time):
            self.syncs.append(TraceSync(event.loc.line, event.components, time))

    def stop(self, kind: str, loc: Loc, message: str) -> None:
        time = self.limit if self.limit is not None else max(
            (m.end for m in self.motions), default=0.0)
        self.events.append(TraceEvent(time, kind, loc.line, message=message))


@attrs.define
class _LoopWatch:
    """Watches the iterations of one long `repeat`, to end the run when it can do no more.

    After a whole iteration that issued motions of which none started before the time
    limit, the next iterations cannot run anything either (every queue only grows later):
    "past the limit". After MAX_IDLE_ITERATIONS iterations issuing no motion: "idle" (only
    for a `repeat` forever: a counted loop without motions ends by itself).
    """

    issued_at_start: int = 0
    ran_at_start: int = 0
    idle: int = 0
    seen: bool = False  # an earlier iteration of this loop was watched

    def iteration(self, event: IterationEvent, issued: int, ran: int) -> str:
        """The verdict at the start of an iteration: "go on", "past the limit" or "idle"."""
        verdict = "go on"
        if event.index == 0 or not self.seen:  # a new run of this loop: start watching
            self.idle = 0
        else:
            issued_in_body, ran_in_body = issued - self.issued_at_start, ran - self.ran_at_start
            self.idle = self.idle + 1 if issued_in_body == 0 else 0
            if issued_in_body and not ran_in_body:
                verdict = "past the limit"
            elif self.idle >= MAX_IDLE_ITERATIONS and event.forever:
                verdict = "idle"
        self.issued_at_start, self.ran_at_start, self.seen = issued, ran, True
        return verdict


def run_trace(
    program: Program,
    planner: MotionPlanner,
    max_time: float | None = None,
    *,
    start_joints: Mapping[str, float] | None = None,
) -> RunResult:
    """Run `program` under `planner`'s time model; raise RunError (with the trace so far).

    `start_joints` are the SI joint values of the start state (A9: `--start-state`); joints
    not listed start unknown (None in the planner's requests).
    """
    limit = max_time
    if limit is None and has_forever_repeat(program):
        limit = DEFAULT_FOREVER_LIMIT
    rec = _Recorder(program, planner, limit, dict(start_joints or {}))
    events = program_events(program)
    loops: dict[Loc, _LoopWatch] = {}
    try:
        for event in events:
            if isinstance(event, MotionEvent):
                try:
                    rec.motion(event)
                except RunError as err:  # thrown back in at the motion, the interpreter
                    events.throw(err)    # adds the calls it was issued in and re-raises it
                    raise
            elif isinstance(event, SyncEvent):
                rec.sync(event)
            elif isinstance(event, WarningEvent):
                if event.diagnostic not in rec.warnings:
                    rec.warnings.append(event.diagnostic)
            elif isinstance(event, IterationEvent) and event.remaining > LONG_LOOP:
                watch = loops.setdefault(event.loc, _LoopWatch())
                verdict = watch.iteration(event, rec.issued, len(rec.motions))
                if verdict == "idle":
                    rec.stop("idle-loop", event.loc, f"stopped a repeat that issued no motion "
                                                     f"in {MAX_IDLE_ITERATIONS} iterations")
                if verdict != "go on":
                    break
    except RunError as err:
        if rec.failure is not None:  # the message as the user sees it, call notes aside
            rec.failure = attrs.evolve(rec.failure, message=err.diagnostic.message)
        raise RunError(err.diagnostic, rec.trace()) from None
    except RunInterrupted:
        raise
    except KeyboardInterrupt:
        raise RunInterrupted(rec.trace()) from None
    finally:
        events.close()
    return RunResult(rec.trace(), tuple(rec.warnings))
