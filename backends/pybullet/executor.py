"""The PyBullet executor: plan with the reference interpreter, then simulate (`physics`).

1. Plan: `run_trace(program, model_planner, max_time, start_joints=...)` gives every motion
   in program order with its joint targets, its planned start and end under the `model`
   time model and its `after` list (the motions it waits for by A9: the previous motion on
   overlapping joints and the motions covered by the syncs before it). The time limit and
   `repeat` forever are decided there.
2. Simulate: all components are driven in one PyBullet simulation, stepped at a fixed time
   step. A motion starts at the first step at which every motion of its `after` list has
   finished in simulation; it follows a ruckig trajectory (all its joints arriving
   together) from the measured joint state to its target, and finishes when the trajectory
   has ended and every one of its joints has settled (within `settle_position` of the target
   and slower than `settle_velocity`). Motions of different components run at the same time.
3. Record: measured `start`/`end`, the planned times as `planned_start`/`planned_end`,
   `reached_pose` (forward kinematics of the simulated joints, metres and radians) for every
   motion of a group with a tool centre point, and a sync's `time` when the motions it
   covers have finished in simulation.

Collisions between robot links (the SRDF's disabled pairs and adjacent links excepted) are
checked every `collision_every` steps; a pair that starts touching is an event with the two
links, the time and the source line of the running motion that moves one of them.
`on_collision="stop"` ends the run with a RunError (the trace so far attached); "warn" adds
a warning and goes on (the links pass through each other: see `simulator.py`).

A motion that has not settled `settle_timeout` seconds after its trajectory ended is taken
as finished and recorded as a `not-settled` event (it does not happen with the library
robots; it would mean the controller cannot hold the target).
"""

from __future__ import annotations

import time as wallclock
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from pathlib import Path

import attrs
import numpy as np
import numpy.typing as npt

from rdsl.ast_spec.source import Diagnostic, Span, error, warning
from rdsl.backends.errors import RunError, RunInterrupted, run_error
from rdsl.backends.planning.model_planner import ModelPlanner, model_planner_for
from rdsl.backends.planning.planner import PlanningError
from rdsl.backends.planning.trajectory import JointTrajectory, trajectory_for
from rdsl.backends.pybullet.simulator import (
    CollisionChecker,
    PyBulletError,
    Simulation,
    SimulationConfig,
)
from rdsl.backends.registry import RunOptions
from rdsl.backends.result import RunResult
from rdsl.backends.trace.runner import run_trace
from rdsl.backends.trace_format import Trace, TraceEvent, TraceMotion, TraceSync
from rdsl.ir.poses import matrix_to_si
from rdsl.ir.program import Loc, Program
from rdsl.robots.model import RobotModel

FrameSink = Callable[[npt.NDArray[np.uint8]], None]


@attrs.frozen
class ExecutorSettings:
    """Tuning of the simulated execution; the defaults are what `rdsl run` uses."""

    settle_position: float = 1e-4  # rad or m: a joint this close to its target has arrived
    settle_velocity: float = 1e-2  # rad/s or m/s
    settle_timeout: float = 2.0  # s after the trajectory's end
    collision_every: int = 4  # steps between two collision checks (1/60 s at 240 Hz)
    frame_interval: float = 0.1  # s of simulated time between recorded frames
    frame_size: tuple[int, int] = (320, 240)
    simulation: SimulationConfig = attrs.field(factory=SimulationConfig)


@attrs.define
class _Running:
    """A motion being simulated: its plan, its trajectory and its measured start."""

    plan: TraceMotion
    trajectory: JointTrajectory
    start: float
    slots: npt.NDArray[np.intp]  # the motion's joints in the simulation's command vectors
    mimicked: bool  # some of its joints have mimic joints (a gripper)


@attrs.define
class _Execution:
    """The mutable state of one simulated run (local to `simulate`)."""

    program: Program
    model: RobotModel
    planner: ModelPlanner
    sim: Simulation
    checker: CollisionChecker
    options: RunOptions
    settings: ExecutorSettings
    plan: Trace
    pending: list[TraceMotion]
    frame_sink: FrameSink | None = None
    running: dict[int, _Running] = attrs.field(factory=dict)
    finished: dict[int, TraceMotion] = attrs.field(factory=dict)
    events: list[TraceEvent] = attrs.field(factory=list)
    warnings: list[Diagnostic] = attrs.field(factory=list)
    touching: set[tuple[str, str]] = attrs.field(factory=set)
    next_frame: float = 0.0
    changed: bool = True  # a motion finished since the last look at the pending ones
    hold_pending: bool = True  # which branches are idle may have changed
    next_due: float = 0.0  # no running motion's trajectory ends before this time

    # --- scheduling ----------------------------------------------------------------------

    def start_ready(self) -> None:
        """Start every pending motion whose `after` motions have all finished."""
        if not self.changed:
            return
        self.changed = False
        self.hold_pending = True
        ready = [m for m in self.pending if all(a in self.finished for a in m.after)]
        if not ready:
            return
        positions, velocities = self.sim.joint_state()
        for plan in ready:
            self.pending.remove(plan)
            start = [positions[j] for j in plan.joints]
            target = start if plan.target_joints is None else list(plan.target_joints)
            trajectory = trajectory_for(self.planner.limits, plan.joints, start, target,
                                        [velocities[j] for j in plan.joints])
            slots = self.sim.slots(plan.joints)
            self.sim.release(self.sim.branches(slots))
            self.running[plan.id] = _Running(plan, trajectory, self.sim.time, slots,
                                             self.sim.drives_mimics(slots))
        self.next_due = min(r.start + r.trajectory.duration for r in self.running.values())

    def hold_idle(self) -> None:
        """Put the brakes on every branch of the robot that no running motion moves."""
        busy: set[int] = set()
        for run in self.running.values():
            busy |= self.sim.branches(run.slots)
        idle = self.sim.all_branches - busy - self.sim.held_branches()
        if idle:
            self.sim.hold(idle)

    def command(self) -> None:
        """Set every running motion's reference for the end of the coming step."""
        t_next = self.sim.time + self.sim.config.time_step
        for run in self.running.values():
            positions, velocities = run.trajectory.sample(t_next - run.start)
            self.sim.command_slots(run.slots, positions, velocities, run.mimicked)

    def finish_arrived(self) -> None:
        """Finish the running motions whose trajectory ended and whose joints settled."""
        now, s = self.sim.time, self.settings
        if now < self.next_due - 1e-12:
            return
        due = [r for r in self.running.values() if now - r.start >= r.trajectory.duration]
        if not due:
            return
        positions, velocities = self.sim.joint_state()
        for run in due:
            settled = all(
                abs(positions[j] - q) <= s.settle_position and abs(velocities[j])
                <= s.settle_velocity for j, q in zip(run.plan.joints, run.trajectory.target,
                                                     strict=True))
            late = now - run.start > run.trajectory.duration + s.settle_timeout
            if not (settled or late):
                continue
            if late and not settled:
                self.events.append(TraceEvent(
                    now, "not-settled", run.plan.line,
                    message=f"{run.plan.component} did not settle at its target within "
                            f"{s.settle_timeout:g} s"))
            self.finished[run.plan.id] = self.measured(run, now, positions)
            del self.running[run.plan.id]
            self.changed = True
        self.next_due = min((r.start + r.trajectory.duration for r in self.running.values()),
                            default=now)

    def measured(self, run: _Running, end: float, positions: dict[str, float]) -> TraceMotion:
        """The trace record of a motion that ran from `run.start` to `end`."""
        return attrs.evolve(run.plan, start=run.start, end=end,
                            reached_pose=self.reached_pose(run.plan, positions))

    def reached_pose(self, plan: TraceMotion, positions: dict[str, float]
                     ) -> tuple[float, ...] | None:
        group = self.model.groups.get(plan.component)
        if group is None or group.tcp_link is None or not group.is_chain:
            return None
        try:
            kin = self.planner.kinematics(plan.component)
        except PlanningError:  # no kinematics for it (a planned CVector motion reports why)
            return None
        return matrix_to_si(kin.fk(kin.joint_vector(positions)))

    # --- collisions ----------------------------------------------------------------------

    def check_collisions(self) -> None:
        positions, _ = self.sim.joint_state()
        now = self.checker.contacts(positions)
        for pair in sorted(now - self.touching):
            self.collision(pair)
        self.touching = now

    def collision(self, pair: tuple[str, str]) -> None:
        run = self.culprit(pair)
        loc = Loc(run.plan.line, run.plan.col) if run is not None else Loc(1, 1)
        what = "" if run is None else f" while {run.plan.component} (line {loc.line}) moves"
        message = (f"links {pair[0]} and {pair[1]} collide at t = {self.sim.time:.3f} s"
                   f"{what}")
        self.events.append(TraceEvent(self.sim.time, "collision", loc.line, pair, message))
        if self.options.on_collision == "stop":
            raise RunError(run_error(self.program.file, loc, "collision", message).diagnostic,
                           self.trace())
        diagnostic = warning(Span.point(self.program.file, loc.line, loc.col), "collision",
                             message)
        self.warnings.append(diagnostic)

    def culprit(self, pair: tuple[str, str]) -> _Running | None:
        """The running motion that moves one of the links (the earliest issued one)."""
        moved = [r for r in sorted(self.running.values(), key=lambda r: r.plan.id)
                 if any(_moves(self.model, r.plan.joints, link) for link in pair)]
        if moved:
            return moved[0]
        return max(self.running.values(), key=lambda r: r.start, default=None)

    # --- output --------------------------------------------------------------------------

    def frame(self, force: bool = False) -> None:
        if self.frame_sink is None:
            return
        if force or self.sim.time + 1e-9 >= self.next_frame:
            width, height = self.settings.frame_size
            self.frame_sink(self.sim.render(width, height))
            self.next_frame += self.settings.frame_interval

    def trace(self) -> Trace:
        """The physics trace so far: finished motions, running ones cut at the current time."""
        plan = self.plan
        positions, _ = self.sim.joint_state()
        motions = dict(self.finished)
        for run in self.running.values():
            motions[run.plan.id] = self.measured(run, self.sim.time, positions)
        ordered = tuple(motions[i] for i in sorted(motions))
        syncs = tuple(_measured_sync(s, ordered) for s in plan.syncs)
        events = sorted([*plan.events, *self.events], key=lambda e: e.time)
        return Trace(self.program.robot, "physics", max((m.end for m in ordered), default=0.0),
                     ordered, syncs, tuple(events))


def _moves(model: RobotModel, joints: tuple[str, ...], link: str) -> bool:
    """Whether moving `joints` moves `link` (one of them is on its path from the root)."""
    parent_of = {j.child_link: j for j in model.joints.values()}
    wanted = set(joints)
    current = parent_of.get(link)
    while current is not None:
        if current.name in wanted or (current.mimic is not None and current.mimic in wanted):
            return True
        current = parent_of.get(current.parent_link)
    return False


def _measured_sync(sync: TraceSync, motions: tuple[TraceMotion, ...]) -> TraceSync:
    """A sync released when the motions it covers finished in simulation.

    The covered motions are those of its components that were planned to end by its
    planned release (a motion issued after the sync starts at or after it, so only one of
    zero duration could be counted wrongly, and it ends when it starts).
    """
    covered = [m.end for m in motions
               if m.component in sync.components and m.planned_end <= sync.time + 1e-9]
    return attrs.evolve(sync, time=max(covered, default=0.0))


@attrs.frozen
class Simulated:
    """A simulated run: its result and the measured joint values at the end (SI, by name)."""

    result: RunResult
    final_joints: dict[str, float]


@contextmanager
def _progress(enabled: bool, total: float) -> Iterator[Callable[[float], None]]:
    """A rich progress bar over simulated seconds, or a no-op."""
    if not enabled:
        yield lambda _t: None
        return
    from rich.progress import BarColumn, Progress, TextColumn, TimeElapsedColumn

    columns = (TextColumn("simulating"), BarColumn(),
               TextColumn("{task.completed:.1f} / {task.total:.1f} s"), TimeElapsedColumn())
    with Progress(*columns, transient=True) as bar:
        task = bar.add_task("simulating", total=max(total, 1e-3))
        yield lambda t: bar.update(task, completed=min(t, total))


def simulate(program: Program, model: RobotModel, plan: Trace, planner: ModelPlanner,
             options: RunOptions, settings: ExecutorSettings | None = None,
             frame_sink: FrameSink | None = None,
             final_frame: FrameSink | None = None) -> Simulated:
    """Simulate a planned trace (step 2 and 3 of the module docstring).

    `frame_sink` receives a frame every `frame_interval` s of simulated time; `final_frame`
    an image of the final state. RunError on a collision when `on_collision` is "stop".
    """
    settings = settings or ExecutorSettings()
    with Simulation(model, gui=options.gui, config=settings.simulation) as sim, \
            CollisionChecker(model) as checker:
        sim.reset(planner.start)
        run = _Execution(program, model, planner, sim, checker, options, settings, plan,
                         sorted(plan.motions, key=lambda m: m.id), frame_sink)
        try:
            _run_loop(run, sim, plan, options, settings)
        except RunInterrupted:
            raise
        except KeyboardInterrupt:  # Ctrl-C: keep what was simulated so far
            raise RunInterrupted(run.trace()) from None
        finally:  # also when a collision stops the run: show where it stopped
            if final_frame is not None:
                width, height = settings.frame_size
                final_frame(sim.render(width * 2, height * 2))
        final_joints, _ = sim.joint_state()
        return Simulated(RunResult(run.trace(), tuple(run.warnings)), final_joints)


def _run_loop(run: _Execution, sim: Simulation, plan: Trace, options: RunOptions,
              settings: ExecutorSettings) -> None:
    """Step until every motion of the plan has finished (see the module docstring)."""
    wall_start = wallclock.perf_counter()
    with _progress(options.progress, plan.makespan) as progress:
        run.start_ready()
        run.hold_idle()
        run.check_collisions()
        run.frame()
        while run.pending or run.running:
            run.command()
            sim.step()
            run.finish_arrived()
            run.start_ready()
            if run.hold_pending:
                run.hold_pending = False
                run.hold_idle()
            if sim.steps % settings.collision_every == 0:
                run.check_collisions()
            if run.frame_sink is not None:
                run.frame()
            if options.progress and sim.steps % 24 == 0:
                progress(sim.time)
            if options.gui:  # a window plays in real time
                ahead = sim.time - (wallclock.perf_counter() - wall_start)
                if ahead > 0:
                    wallclock.sleep(ahead)
            if not run.running and run.pending:
                raise RuntimeError("motions wait for motions that never run: "
                                   f"{[m.id for m in run.pending]}")
    run.check_collisions()
    if run.frame_sink is not None:
        run.frame(force=True)


def execute(program: Program, model: RobotModel, options: RunOptions,
            settings: ExecutorSettings | None = None,
            final_image: Path | None = None) -> RunResult:
    """Plan and simulate `program`; write `options.record` (GIF) and `final_image` (PNG).

    Raises RunError for a run-time error of the plan (an unreachable pose, ...: the motions
    planned before it are simulated and their trace attached) or a collision under "stop".
    """
    try:
        start = model.start_configuration(options.start_state)
    except KeyError as err:
        raise RunError(error(Span.point(program.file, 1, 1), "usage", str(err.args[0]))
                       ) from None
    settings = settings or ExecutorSettings()
    planner = model_planner_for(model, options.start_state)
    frames: list[npt.NDArray[np.uint8]] = []
    finals: list[npt.NDArray[np.uint8]] = []
    sink = frames.append if options.record is not None else None
    final = finals.append if final_image is not None else None
    planning_error: RunError | None = None
    try:
        planned = run_trace(program, planner, options.max_time, start_joints=start)
        plan, plan_warnings = planned.trace, planned.warnings
    except RunError as err:
        if err.trace is None:
            raise
        planning_error, plan, plan_warnings = err, err.trace, ()
    result: RunResult | None = None
    try:
        result = simulate(program, model, plan, planner, options, settings, sink, final).result
    except PyBulletError as err:
        raise RunError(error(Span.point(program.file, 1, 1), "simulator", str(err)),
                       plan) from None
    finally:
        _write_images(program.file, None if result is None else result.trace, options.record,
                      frames, settings.frame_interval, final_image, finals)
    if planning_error is not None:
        raise RunError(planning_error.diagnostic, result.trace)
    return RunResult(result.trace, (*plan_warnings, *result.warnings))


def _write_images(file: str, trace: Trace | None, record: Path | None,
                  frames: list[npt.NDArray[np.uint8]],
                  interval: float, final_image: Path | None,
                  finals: list[npt.NDArray[np.uint8]]) -> None:
    """Write the GIF and the final image; an unwritable path is a RunError naming it."""
    from rdsl.backends.pybullet.recording import write_gif, write_png

    jobs: list[tuple[Path, Callable[[Path], None]]] = []
    if record is not None and frames:
        jobs.append((record, lambda path: write_gif(path, frames, interval)))
    if final_image is not None and finals:
        jobs.append((final_image, lambda path: write_png(path, finals[-1])))
    for path, write in jobs:
        try:
            write(path)
        except OSError as err:
            raise RunError(error(Span.point(file, 1, 1), "cannot-write",
                                 f"cannot write {path}: {err.strerror or err}"),
                           trace) from None
