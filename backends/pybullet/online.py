"""Part B in the simulator: the program runs online against the simulation (B7).

Design (docs/decisions.md, "PyBullet: Part B"): the reference interpreter and the trace
model's `Recorder` still plan every motion when it is issued (targets by IK, sampled joint
paths, A9/B4 placement: `after` lists, `together` steps, a master with its follower), but
the values the program *reads* come from the simulation. `SimRecorder` is the trace
recorder with its requests answered by `OnlineExecution`:
- a motion the recorder places is handed to the simulation at once (`add`) and starts
  there when the motions of its `after` list have finished in simulation (the members of
  one `together` step or a master with its follower start at the same step, with the same
  duration, so they end together);
- a getter (`getPosition`, `getJoints`, `contact`, `holding`) or `locate` steps the
  simulation until what it waits for (B6, B5) has finished there, sets the program's clock
  to that simulated time and reads the simulated state: the measured joints, the body's
  pose, the contact and grasp outcomes of the simulation; a component's planned joints are
  then reset to the measured ones, so the next motion (a `moveRelative`, B3) starts there;
- `print` stamps its line with that clock;
- the world is the simulation's (world.py): grasps by the B5 rule at the measured TCP and
  body poses, releases, contacts by measured force. The trace model's own world decisions
  still steer its planning (the obstacles of a contactMove), and they are not written.

After the program has issued everything, the remaining motions are simulated, then the
simulation runs on (at most `SETTLE_S`) until every free object is at rest, so that final
poses are where objects settle.

contactMove: the simulated motion follows the straight path toward its written target
(planned without obstacles, so past the trace model's contact point) at the approach speed
(`rdsl.robots.limits.APPROACH_SPEED`, 5 cm/s, scaled by setSpeed: 0.2 mm per 1/240 s step),
and stops at the first step at which the summed normal force between the links beyond the
chain's last arm joint (and the objects it holds) and any other body reaches the motion's
force (its argument, else setMaxForce, else `DEFAULT_CONTACT_FORCE_N`): a `contact` event
with the measured force, the contact point with the largest force and the object touched;
else `no-contact` at its end. Bodies it touches at its start do not count (B5).
"""

from __future__ import annotations

import io
import time as wallclock
from pathlib import Path
from typing import Any

import attrs
import numpy as np

from rdsl.ast_spec.source import Span, error
from rdsl.backends.errors import RunError, RunInterrupted
from rdsl.backends.planning.model_planner import ModelPlanner, model_planner_for
from rdsl.backends.planning.planner import PlannedMotion, PlanRequest
from rdsl.backends.pybullet.executor import (
    ExecutorSettings,
    FrameSink,
    Pictures,
    _progress,
    _stopped_at,
    _write_images,
    start_configuration,
)
from rdsl.backends.pybullet.online_execution import OnlineExecution
from rdsl.backends.pybullet.recording import GifFrames, Picture
from rdsl.backends.pybullet.simulator import CollisionChecker, PyBulletError, Simulation
from rdsl.backends.pybullet.world import SimWorld
from rdsl.backends.registry import RunOptions
from rdsl.backends.result import RunResult
from rdsl.backends.trace.events import GetterRequest, LocateRequest, MotionEvent, PrintEvent
from rdsl.backends.trace.printing import clock_prefix
from rdsl.backends.trace.recorder import Pending, Recorder
from rdsl.backends.trace.runner import run_trace
from rdsl.backends.trace_format import Trace, TraceEvent
from rdsl.ir.program import Program
from rdsl.robots.model import RobotModel


class SimRecorder(Recorder):
    """The trace recorder whose requests the simulation answers (module docstring)."""

    online: OnlineExecution
    requests: dict[int, PlanRequest]

    def __init__(self, *args: Any, online: OnlineExecution, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self.online = online
        self.requests = {}

    def _pending(self, event: MotionEvent, kind: str, request: PlanRequest,
                 planned: PlannedMotion, master: int | None = None) -> Pending:
        pending = super()._pending(event, kind, request, planned, master)
        self.requests[pending.id] = request
        return pending

    def place(self, group: list[Pending], step: int | None = None) -> None:
        before = len(self.motions)
        super().place(group, step)
        members = {m.id: m for p in group for m in (p, *p.companions)}
        placed = self.motions[before:]
        ids = tuple(m.id for m in placed)
        for motion in placed:
            self.online.add(self, motion, members[motion.id], ids)

    def getter(self, request: GetterRequest) -> object:
        model_value = super().getter(request)
        return self.online.getter(self, request, model_value)

    def locate(self, request: LocateRequest) -> object:
        super().locate(request)
        return self.online.locate(self, request)

    def print(self, event: PrintEvent) -> None:
        clock = self.online.clock
        self.stdout.write(clock_prefix(clock) + event.text + "\n")
        self.events.append(TraceEvent(clock, "print", event.loc.line, text=event.text))


def _dry_plan(program: Program, planner: ModelPlanner, options: RunOptions,
              start: dict[str, float], model: RobotModel) -> Trace:
    """The trace model's plan of the program (for framing the pictures), printing nothing."""
    try:
        return run_trace(program, planner, options.max_time, start_joints=start, robot=model,
                         stdout=io.StringIO()).trace
    except (RunError, RunInterrupted) as err:
        return err.trace or Trace(program.robot, "model", 0.0)


def _object_points(program: Program) -> np.ndarray:
    """The centres of the program's objects (for framing the pictures)."""
    return np.array([d.pose[:3] for d in program.objects], dtype=float).reshape(-1, 3)


def execute_online(program: Program, model: RobotModel, options: RunOptions,
                   settings: ExecutorSettings | None = None,
                   final_image: Path | None = None) -> RunResult:
    """Run a Part B program online against the simulation (module docstring); write the
    GIF and the final image as `executor.execute` does."""
    start = start_configuration(program, model, options)
    settings = settings or ExecutorSettings()
    planner = model_planner_for(model, options.start_state)
    frames = GifFrames()
    finals: list[Picture] = []
    sink: FrameSink | None = frames.add if options.record is not None else None
    final: FrameSink | None = finals.append if final_image is not None else None
    result_trace: Trace | None = None
    try:
        with Simulation(model, gui=options.gui, config=settings.simulation) as sim, \
                CollisionChecker(model) as checker:
            pictures, plan = None, None
            if sink is not None or final is not None or options.progress:
                plan = _dry_plan(program, model_planner_for(model, options.start_state),
                                 options, dict(start), model)
            if plan is not None and (sink is not None or final is not None):
                pictures = Pictures.framed(sim, plan, planner.start, options.view,
                                           options.record_size, _object_points(program))
            sim.reset(planner.start)
            world = SimWorld(sim, program.objects)
            run = OnlineExecution(program, model, planner, sim, checker, options, settings,
                                  Trace(program.robot, "physics", 0.0), [], sink, pictures,
                                  world=world, wall_start=wallclock.perf_counter())
            try:
                result_trace, warnings = _run(program, model, options, planner, start, run,
                                              0.0 if plan is None else plan.makespan)
            finally:
                if final is not None and pictures is not None:
                    final(pictures.take(sim))
                if result_trace is None and run.recorder is not None:
                    result_trace = run.trace()
    except PyBulletError as err:
        raise RunError(error(Span.point(program.file, 1, 1), "simulator", str(err))) from None
    finally:
        _write_images(program.file, result_trace, options.record, frames,
                      settings.frame_interval, final_image, finals)
    return RunResult(result_trace, warnings)


def _run(program: Program, model: RobotModel, options: RunOptions, planner: ModelPlanner,
         start: dict[str, float], run: OnlineExecution,
         expected: float) -> tuple[Trace, tuple[Any, ...]]:
    """Drive the interpreter with the simulation answering; (trace, warnings)."""
    def recorder(*args: Any, **kwargs: Any) -> SimRecorder:
        made = SimRecorder(*args, online=run, **kwargs)
        run.recorder = made
        return made

    with _progress(options.progress, expected) as progress:
        run.progress = progress
        try:
            planned = run_trace(program, planner, options.max_time, start_joints=start,
                                robot=model, recorder=recorder)
        except RunError as err:
            if run.stopped is not None:  # a collision under "stop", raised in a getter
                raise RunError(err.diagnostic, _stopped_at(RunError(err.diagnostic,
                                                                    run.trace()), run)
                               ) from None
            _finish(run)  # a planning error: what was issued before it runs to its end
            trace = run.trace()
            failure = err.trace.failure if err.trace is not None else None
            if failure is not None:
                ends = {m.id: m.end for m in trace.motions}
                time = max((ends[a] for a in failure.after if a in ends), default=0.0)
                trace = attrs.evolve(trace, failure=attrs.evolve(failure, time=time))
            raise RunError(err.diagnostic, trace) from None
        except RunInterrupted:
            raise RunInterrupted(run.trace()) from None
        try:
            _finish(run)
        except RunError as err:
            raise RunError(err.diagnostic, _stopped_at(RunError(err.diagnostic, run.trace()),
                                                       run)) from None
        except KeyboardInterrupt:
            raise RunInterrupted(run.trace()) from None
    return run.trace(), (*planned.warnings, *run.warnings)


def _finish(run: OnlineExecution) -> None:
    """Simulate what is left, let the objects settle, check collisions a last time."""
    run.advance(lambda: False)
    run.check_collisions()
    run.settle()
    if run.frame_sink is not None:
        run.frame(force=True)


__all__ = ["SimRecorder", "execute_online"]
