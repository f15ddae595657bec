"""`run_trace`: the trace back end's entry point, wiring interpreter, planner and schedule.

It runs the interpreter online (README.md, "The online protocol"): it takes the events in
program order, answers the getters and `locate` from the schedule and the world, asks the
planner for each motion's targets and duration (starting from where the previous motion of
those joints ended), places the motion by the A9/B4/B6 rules (`schedule`), applies the world
rules of B5 (`scene`) and records the trace. A motion the planner rejects is thrown back into
the interpreter at that motion, so its error gets the same call-chain notes as the
interpreter's own run-time errors; the trace attached to the error names that motion as its
`failure`, at the time it would have started.

Time limit: a motion that would start at or after `max_time`, and a sync releasing after
it, are not executed (a `time-limit` event records the first motion not run). A `repeat`
forever or a `while`, or a `repeat` with more than `LONG_LOOP` iterations still to come,
ends the run once one of its iterations issued motions and none of them ran (later ones only
start later still; statements after such a loop are not run either). A `repeat` forever or a
`while` also ends the run after `MAX_IDLE_ITERATIONS` iterations that issued no motion (an
`idle-loop` event). Without `max_time`, a program containing a `repeat` forever or a `while`
is limited to `DEFAULT_FOREVER_LIMIT` seconds.
"""

from __future__ import annotations

import sys
from collections.abc import Callable, Mapping
from typing import TextIO

import attrs

from rdsl.backends.errors import RunError, RunInterrupted
from rdsl.backends.planning.planner import MotionPlanner
from rdsl.backends.result import RunResult
from rdsl.backends.trace.events import (
    BlockEvent,
    GetterRequest,
    IterationEvent,
    LocateRequest,
    MotionEvent,
    PrintEvent,
    SetterEvent,
    SyncEvent,
    WarningEvent,
)
from rdsl.backends.trace.interpreter import program_events
from rdsl.backends.trace.recorder import Recorder
from rdsl.backends.trace.robot_state import RobotState
from rdsl.ir.program import Loc, Program
from rdsl.ir.walk import has_unbounded_loop
from rdsl.robots.model import RobotModel

DEFAULT_FOREVER_LIMIT = 60.0
"""Seconds after which a `repeat` forever (or a `while`) is cut when no `max_time` is given."""
MAX_IDLE_ITERATIONS = 10_000
LONG_LOOP = 1_000
"""A `repeat` with more iterations still to come than this is watched for the time limit."""


@attrs.define
class _LoopWatch:
    """Watches the iterations of one long loop, to end the run when it can do no more.

    After a whole iteration that issued motions of which none started before the time
    limit, the next iterations cannot run anything either (every queue only grows later):
    "past the limit". After MAX_IDLE_ITERATIONS iterations issuing no motion: "idle" (only
    for a `repeat` forever or a `while`: a counted loop without motions ends by itself).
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
    robot: RobotModel | None = None,
    stdout: TextIO | None = None,
    recorder: Callable[..., Recorder] = Recorder,
) -> RunResult:
    """Run `program` under `planner`'s time model; raise RunError (with the trace so far).

    `start_joints` are the SI joint values of the start state (A9: `--start-state`); joints
    not listed start unknown (None in the planner's requests). `robot` gives the kinematics
    and grippers that getters, `follows`, tools and grasping need (B4-B6); without it those
    are run-time errors. `print` writes its lines to `stdout` (default: `sys.stdout`).

    `recorder` makes the run's state (called as `Recorder` is): an executor that answers
    the requests itself passes a subclass (the PyBullet back end's `online.SimRecorder`
    answers getters and `locate` from the simulation, README.md "The online protocol").
    """
    limit = max_time
    if limit is None and has_unbounded_loop(program):
        limit = DEFAULT_FOREVER_LIMIT
    rec = recorder(program, planner, RobotState(robot, planner), limit, dict(start_joints or {}),
                   sys.stdout if stdout is None else stdout)
    events = program_events(program)
    loops: dict[Loc, _LoopWatch] = {}
    reply: object = None
    try:
        while True:
            try:
                event = events.send(reply)
            except StopIteration:
                break
            reply = None
            try:
                if isinstance(event, MotionEvent):
                    rec.motion(event)
                elif isinstance(event, SyncEvent):
                    rec.sync(event.components, event.loc, event.after)
                elif isinstance(event, SetterEvent):
                    rec.setter(event)
                elif isinstance(event, BlockEvent):
                    rec.block(event)
                elif isinstance(event, PrintEvent):
                    rec.print(event)
                elif isinstance(event, GetterRequest):
                    reply = rec.getter(event)
                elif isinstance(event, LocateRequest):
                    reply = rec.locate(event)
                elif isinstance(event, WarningEvent):
                    if event.diagnostic not in rec.warnings:
                        rec.warnings.append(event.diagnostic)
                elif isinstance(event, IterationEvent) and event.remaining > LONG_LOOP:
                    watch = loops.setdefault(event.loc, _LoopWatch())
                    verdict = watch.iteration(event, rec.issued, len(rec.motions))
                    if verdict == "idle":
                        rec.stop("idle-loop", event.loc,
                                 f"stopped a {event.loop} that issued no motion in "
                                 f"{MAX_IDLE_ITERATIONS} iterations")
                    if verdict != "go on":
                        break
            except RunError as err:  # thrown back in at the event: the interpreter adds
                events.throw(err)    # the calls it was issued in and re-raises it
                raise
        rec.finish()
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
