"""The PyBullet executor: plan with the reference interpreter, then simulate (`physics`).

This is how a Part A program runs. A program that uses Part B (objects, getters, `locate`,
conditions on them, contactMove, ...) needs values only the simulation has while it runs, so
it runs online instead (`online.py`, docs/decisions.md "PyBullet: Part B"): the same
interpreter and trace-model recorder plan each motion when it is issued, and the simulation,
stepped on demand, answers every getter and `locate` and decides grasps and contacts.
`execute` sends a Part B program there; the steps below are those of Part A.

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
links and the time, and a message naming, for each link, its component and the motion moving
it (its line), or the motion that last moved it, or that no component moves it (the base).
`on_collision="stop"` (the default) ends the run with a RunError at the line of the first
issued motion involved (the trace so far attached); "warn" adds a warning and goes on (the
links pass through each other: see `simulator.py`).

Pictures (the `--record` GIF, build's final.png): `Pictures.framed` places one camera before
the run on the workspace of the moving components, and every picture gets the floor grid,
the base axes and the targets' frames drawn in (`camera.py`, `recording.py`). A run-time
error that stops the run at a motion names it as the trace's `failure` (for the timeline).

A motion that has not settled `settle_timeout` seconds after its trajectory ended is taken
as finished and recorded as a `not-settled` event (it does not happen with the library
robots; it would mean the controller cannot hold the target).
"""

from __future__ import annotations

import math
import time as wallclock
from collections.abc import Callable, Iterator, Mapping
from contextlib import contextmanager
from pathlib import Path

import attrs
import numpy as np
import numpy.typing as npt

from rdsl.ast_spec.source import Diagnostic, Span, error, warning
from rdsl.backends.errors import RunError, RunInterrupted
from rdsl.backends.planning.model_planner import ModelPlanner, model_planner_for
from rdsl.backends.planning.planner import PlanningError
from rdsl.backends.planning.trajectory import trajectory_for
from rdsl.backends.pybullet.camera import Camera, frame_camera
from rdsl.backends.pybullet.paths import TimedPath
from rdsl.backends.pybullet.recording import (
    GRID_SPACING,
    GifFrames,
    Label,
    Overlay,
    Picture,
    axes,
    write_gif,
    write_png,
)
from rdsl.backends.pybullet.simulator import (
    CollisionChecker,
    PyBulletError,
    Simulation,
    SimulationConfig,
)
from rdsl.backends.registry import RunOptions
from rdsl.backends.result import RunResult
from rdsl.backends.trace.runner import run_trace
from rdsl.backends.trace_format import Trace, TraceEvent, TraceFailure, TraceMotion, TraceSync
from rdsl.ir.poses import matrix_to_si, rpy_to_matrix
from rdsl.ir.program import Loc, Program
from rdsl.ir.walk import first_part_b
from rdsl.robots.model import RobotModel

FrameSink = Callable[[Picture], None]


@attrs.frozen
class ExecutorSettings:
    """Tuning of the simulated execution; the defaults are what `rdsl run` uses."""

    settle_position: float = 1e-4  # rad or m: a joint this close to its target has arrived
    settle_velocity: float = 1e-2  # rad/s or m/s
    settle_timeout: float = 2.0  # s after the trajectory's end
    collision_every: int = 4  # steps between two collision checks (1/60 s at 240 Hz)
    frame_interval: float = 0.1  # s of simulated time between recorded frames
    simulation: SimulationConfig = attrs.field(factory=SimulationConfig)


@attrs.define
class _Running:
    """A motion being simulated: its plan, its trajectory and its measured start."""

    plan: TraceMotion
    trajectory: TimedPath  # a JointTrajectory for a Part A motion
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
    pictures: Pictures | None = None  # the camera and what is drawn over its images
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
        """Report two links that started touching: an event, and a warning or (under
        "stop") a RunError, naming each link's component, the motion moving it (its line)
        or the motion that last moved it, and a link that no component moves as such."""
        sides = sorted((self.involved(link) for link in pair), key=_Side.order)
        moving = [s.running for s in sides if s.running is not None]
        primary = moving[0].plan if moving else None
        loc = Loc(primary.line, primary.col) if primary is not None else Loc(1, 1)
        message = (f"collision at t = {self.sim.time:.3f} s between "
                   f"{sides[0].describe()} and {sides[1].describe()}")
        notes = tuple(f"{r.plan.component} moves here: line {r.plan.line}:{r.plan.col}"
                      for r in moving[1:] if r.plan.id != moving[0].plan.id)
        self.events.append(TraceEvent(self.sim.time, "collision", loc.line, pair, message))
        if self.options.on_collision == "stop":
            raise RunError(error(Span.point(self.program.file, loc.line, loc.col),
                                 "collision", message, *notes), self.trace())
        self.warnings.append(warning(Span.point(self.program.file, loc.line, loc.col),
                                     "collision", message, *notes))

    def involved(self, link: str) -> _Side:
        """Who `link` belongs to at this instant: the running motion that moves it through
        the joint nearest to it, else the component owning that joint and the finished
        motion that last moved it, else nobody (a fixed part such as the base)."""
        path = _joints_above(self.model, link)
        for joint in path:
            for run in sorted(self.running.values(), key=lambda r: r.plan.id):
                if joint in run.plan.joints:
                    return _Side(link, run.plan.component, run, None)
        actuated = next((j for j in path if self.model.joints[j].is_actuated), None)
        if actuated is None:
            return _Side(link, None, None, None)
        owners = [g for g in self.model.groups.values() if actuated in g.joints]
        owner = min(owners, key=lambda g: len(g.joints)).name if owners else None
        done = [m for m in self.finished.values() if set(m.joints) & set(path)]
        last = max(done, key=lambda m: (m.end, m.id)) if done else None
        return _Side(link, owner, None, last)

    def end_step(self, gui: bool, wall_start: float) -> None:
        """After a step: a GUI window plays in real time (the simulated clock is held to the
        wall clock since `wall_start`); motions left waiting for motions that never run are
        an internal error, not a hang."""
        if gui:
            ahead = self.sim.time - (wallclock.perf_counter() - wall_start)
            if ahead > 0:
                wallclock.sleep(ahead)
        if not self.running and self.pending:
            raise RuntimeError("motions wait for motions that never run: "
                               f"{[m.id for m in self.pending]}")

    # --- output --------------------------------------------------------------------------

    def frame(self, force: bool = False) -> None:
        if self.frame_sink is None or self.pictures is None:
            return
        if force or self.sim.time + 1e-9 >= self.next_frame:
            self.frame_sink(self.pictures.take(self.sim))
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


@attrs.frozen
class _Side:
    """One link of a collision: its component (None: no component moves it), the running
    motion moving it, or else the finished motion that last moved it."""

    link: str
    component: str | None
    running: _Running | None
    last: TraceMotion | None

    def order(self) -> tuple[int, int, str]:
        """Moving links first (in the order their motions were issued), fixed parts last."""
        if self.running is not None:
            return (0, self.running.plan.id, self.link)
        return (1 if self.component is not None else 2, 0, self.link)

    def describe(self) -> str:
        if self.component is None:
            return f"{self.link} (a fixed part of the robot: no component moves it)"
        if self.running is not None:
            plan = self.running.plan
            return f"{self.component} (link {self.link}, moving: line {plan.line})"
        since = ("at its start state" if self.last is None
                 else f"at rest after line {self.last.line}")
        return f"{self.component} (link {self.link}, {since})"


def _joints_above(model: RobotModel, link: str) -> list[str]:
    """The non-fixed joints on the path from `link` up to the root, nearest first; a mimic
    joint is replaced by the joint it mimics (a motion drives that one)."""
    parent_of = {j.child_link: j for j in model.joints.values()}
    path: list[str] = []
    current = parent_of.get(link)
    while current is not None:
        if current.type != "fixed":
            name = current.mimic if current.mimic in model.joints else current.name
            assert name is not None
            path.append(name)
        current = parent_of.get(current.parent_link)
    return path


def _measured_sync(sync: TraceSync, motions: tuple[TraceMotion, ...]) -> TraceSync:
    """A sync released when the motions it covers finished in simulation.

    The covered motions are those of its components that were planned to end by its
    planned release (a motion issued after the sync starts at or after it, so only one of
    zero duration could be counted wrongly, and it ends when it starts).
    """
    covered = [m.end for m in motions
               if m.component in sync.components and m.planned_end <= sync.time + 1e-9]
    return attrs.evolve(sync, time=max(covered, default=0.0))


def _stopped_at(err: RunError, run: _Execution) -> Trace | None:
    """The trace of a run an error stopped while motions ran, naming as its `failure` the
    running motion at the error's line (the earliest issued one), cut at the stop."""
    trace = err.trace
    line = err.diagnostic.span.line
    stopped = sorted((r for r in run.running.values() if r.plan.line == line),
                     key=lambda r: r.plan.id)
    if trace is None or not stopped:
        return trace
    plan = stopped[0].plan
    return attrs.evolve(trace, failure=TraceFailure(
        plan.component, plan.line, plan.col, run.sim.time, err.diagnostic.code,
        err.diagnostic.message, plan.calls, plan.after))


def _measured_failure(plan: Trace, simulated: Trace) -> Trace:
    """The simulated trace of a plan that failed at a motion, with that failure at its
    measured time: when the motions it waited for finished in simulation."""
    failure = plan.failure
    if failure is None:
        return simulated
    ends = {m.id: m.end for m in simulated.motions}
    time = max((ends[a] for a in failure.after if a in ends), default=0.0)
    return attrs.evolve(simulated, failure=attrs.evolve(failure, time=time))


@attrs.frozen
class Pictures:
    """The camera of a run's pictures and what is drawn over them (`recording.Overlay`).

    The camera is placed once, before the run (so frames line up), on the robot's base and
    the workspace of the components that move: the bounding boxes of their links in the
    start state, at every planned target and on the way there (joint-space interpolation,
    sampled), and the Cartesian targets. Nothing moves: the whole robot."""

    camera: Camera
    overlay: Overlay

    SAMPLES_PER_MOTION = 4  # configurations looked at on the way to each target
    MAX_CONFIGURATIONS = 1500  # at most about this many (then targets only, of every k-th)

    @classmethod
    def framed(cls, sim: Simulation, plan: Trace, start: Mapping[str, float], view: str,
               size: tuple[int, int], extra: npt.NDArray[np.float64] | None = None
               ) -> Pictures:
        """Frame the camera (see the class docstring); `extra` points (n x 3, m: the
        objects' centres) are framed too. Moves the simulated joints: call it before the
        simulation is reset to its start."""
        configurations = _configurations(plan, start, cls.SAMPLES_PER_MOTION,
                                         cls.MAX_CONFIGURATIONS)
        moving = {j for m in plan.motions for j in m.joints}
        links = sim.links_moved_by(moving) if moving else None
        base_box = sim.link_points([start], [-1])
        targets = _targets(plan)
        moved = sim.link_points(configurations, links)
        positions = np.array([t[:3] for t in targets]).reshape(-1, 3)
        everything = np.concatenate([moved, base_box, positions,
                                     np.zeros((0, 3)) if extra is None else extra])
        size_m = max(float(np.ptp(everything, axis=0).max()), 0.2)
        axis_length = float(np.clip(0.2 * size_m, 0.1, 0.3))
        target_length = float(np.clip(0.05 * size_m, 0.025, 0.06))
        base_axes = axes((0.0, 0.0, 0.0), np.eye(3), axis_length, width=3.0)
        points = np.concatenate([everything, [s.end for s in base_axes]])
        camera = frame_camera(points, view, *size)
        floor_z = float(base_box[:, 2].min())
        # the grid: under everything framed and as far as the picture shows the floor, but
        # not on toward the horizon
        low, high = points[:, :2].min(axis=0), points[:, :2].max(axis=0)
        spread = max(0.2, 0.25 * size_m)
        seen = camera.floor_seen(floor_z)
        if seen is not None:
            low = np.maximum(np.minimum(low - spread, seen[0]), low - size_m)
            high = np.minimum(np.maximum(high + spread, seen[1]), high + size_m)
        low = np.floor(low / GRID_SPACING) * GRID_SPACING
        high = np.ceil(high / GRID_SPACING) * GRID_SPACING
        segments = list(base_axes)
        for pose in targets:
            segments.extend(axes(pose[:3], rpy_to_matrix(*pose[3:]), target_length, width=2.0))
        labels = [Label(s.end, name, s.colour) for s, name in zip(base_axes, "xyz",
                                                                     strict=True)]
        overlay = Overlay(camera, floor_z=floor_z,
                          extent=(float(low[0]), float(high[0]), float(low[1]), float(high[1])),
                          segments=segments, labels=labels,
                          caption=f"{view} view, grid {GRID_SPACING * 100:g} cm")
        return cls(camera, overlay)

    def take(self, sim: Simulation) -> Picture:
        """A picture of the simulation now, with the overlay and the simulated time."""
        rgb, depth, background = sim.snapshot(self.camera)
        return Picture(self.overlay.draw(rgb, depth, background, sim.time), ~background)


def _configurations(plan: Trace, start: Mapping[str, float], samples: int,
                    limit: int) -> list[dict[str, float]]:
    """The joint values at the start and after each planned motion, in issue order, with
    `samples` - 1 joint-space interpolations on the way to each target; of more motions
    than `limit`, only the targets of every k-th, so that at most about `limit` are kept."""
    motions = [m for m in sorted(plan.motions, key=lambda m: m.id)
               if m.target_joints is not None]
    steps = samples if len(motions) * samples <= limit else 1
    stride = max(1, math.ceil(len(motions) / limit))
    now = dict(start)
    found = [dict(now)]
    for index, m in enumerate(motions):
        assert m.target_joints is not None
        before = [now.get(j, q) for j, q in zip(m.joints, m.target_joints, strict=True)]
        for k in range(1, steps + 1):
            s = k / steps
            now.update({j: a + s * (b - a)
                        for j, a, b in zip(m.joints, before, m.target_joints, strict=True)})
            if index % stride == 0 or index == len(motions) - 1:
                found.append(dict(now))
    return found


MAX_TARGET_FRAMES = 500


def _targets(plan: Trace) -> list[tuple[float, ...]]:
    """The Cartesian targets of the plan's motions (metres, radians), each once."""
    seen: dict[tuple[float, ...], None] = {}
    for m in plan.motions:
        if m.target_pose is not None and len(seen) < MAX_TARGET_FRAMES:
            seen.setdefault(tuple(round(v, 6) for v in m.target_pose), None)
    return list(seen)


@attrs.frozen
class Simulated:
    """A simulated run: its result, the measured joint values at the end (SI, by name) and
    the camera its pictures were taken with (None: no pictures were asked for)."""

    result: RunResult
    final_joints: dict[str, float]
    camera: Camera | None = None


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
        pictures = None if frame_sink is None and final_frame is None else \
            Pictures.framed(sim, plan, planner.start, options.view, options.record_size)
        sim.reset(planner.start)  # after framing, which moved the joints
        run = _Execution(program, model, planner, sim, checker, options, settings, plan,
                         sorted(plan.motions, key=lambda m: m.id), frame_sink, pictures)
        try:
            _run_loop(run, sim, plan, options, settings)
        except RunError as err:  # a collision under "stop": the motion it stopped, in red
            raise RunError(err.diagnostic, _stopped_at(err, run)) from None
        except RunInterrupted:
            raise
        except KeyboardInterrupt:  # Ctrl-C: keep what was simulated so far
            raise RunInterrupted(run.trace()) from None
        finally:  # also when a collision stops the run: show where it stopped
            if final_frame is not None and pictures is not None:
                final_frame(pictures.take(sim))
        final_joints, _ = sim.joint_state()
        return Simulated(RunResult(run.trace(), tuple(run.warnings)), final_joints,
                         None if pictures is None else pictures.camera)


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
            run.end_step(options.gui, wall_start)
    run.check_collisions()
    if run.frame_sink is not None:
        run.frame(force=True)


def start_configuration(program: Program, model: RobotModel, options: RunOptions
                        ) -> dict[str, float]:
    """The joints the run starts from (`--start-state`); an unknown state is a usage error
    at the program's first line."""
    try:
        return model.start_configuration(options.start_state)
    except KeyError as err:
        raise RunError(error(Span.point(program.file, 1, 1), "usage", str(err.args[0]))
                       ) from None


def execute(program: Program, model: RobotModel, options: RunOptions,
            settings: ExecutorSettings | None = None,
            final_image: Path | None = None) -> RunResult:
    """Plan and simulate `program`; write `options.record` (GIF) and `final_image` (PNG).

    Raises RunError for a run-time error of the plan (an unreachable pose, ...: the motions
    planned before it are simulated and their trace attached) or a collision under "stop".
    """
    if first_part_b(program) is not None:  # objects, getters, ...: online (online.py)
        from rdsl.backends.pybullet.online import execute_online

        return execute_online(program, model, options, settings, final_image)
    start = start_configuration(program, model, options)
    settings = settings or ExecutorSettings()
    planner = model_planner_for(model, options.start_state)
    frames = GifFrames()
    finals: list[Picture] = []
    sink = frames.add if options.record is not None else None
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
        raise RunError(planning_error.diagnostic, _measured_failure(plan, result.trace))
    return RunResult(result.trace, (*plan_warnings, *result.warnings))


def _write_images(file: str, trace: Trace | None, record: Path | None, frames: GifFrames,
                  interval: float, final_image: Path | None, finals: list[Picture]) -> None:
    """Write the GIF and the final image; an unwritable path is a RunError naming it."""
    jobs: list[tuple[Path, Callable[[Path], None]]] = []
    if record is not None and frames:
        jobs.append((record, lambda path: write_gif(path, frames, interval)))
    if final_image is not None and finals:
        jobs.append((final_image, lambda path: write_png(path, finals[-1].image)))
    for path, write in jobs:
        try:
            write(path)
        except OSError as err:
            raise RunError(error(Span.point(file, 1, 1), "cannot-write",
                                 f"cannot write {path}: {err.strerror or err}"),
                           trace) from None
