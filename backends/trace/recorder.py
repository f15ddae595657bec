"""The state of one trace run and what each event does to it (`runner.run_trace` drives it).

- Motions are planned when they are issued (program order, from where the previous motion of
  those joints ended) and placed on the schedule at once, except inside a `together` block,
  whose listed components' motions wait for the block's end to be placed step by step (B4).
- The program clock (B6) starts at 0; a getter or `locate` sets it to when what it waits for
  has finished; a motion issued at clock c starts no earlier than c; `print` stamps it.
- Settings (B6) per component: `setSpeed` (passed to the planner, which scales the `model`
  durations), `setMaxForce` (kept; the trace model does not model forces, B5), `setTool`
  (per chain: the TCP link, so groups containing the chain share it).
- The world (B5, `scene.Scene`): a gripper's closing motion grasps at its end (the chain's
  TCP where it is at that instant: a chain still moving is interpolated along its joint
  path, evenly in time, so a close without a `sync` before it grasps nothing), an opening
  one releases at its start; objects attached to a gripper follow its chain's TCP at the end
  of every motion of that chain; `contactMove` records `contact` or `no-contact`.
"""

from __future__ import annotations

import math
from typing import TextIO, cast

import attrs
import numpy as np

from rdsl.ast_spec.source import Diagnostic
from rdsl.backends.errors import RunError, run_error
from rdsl.backends.planning.planner import (
    MotionPlanner,
    PlannedMotion,
    PlanningError,
    PlanRequest,
    RequestKind,
)
from rdsl.backends.trace.events import (
    BlockEvent,
    GetterRequest,
    LocateRequest,
    MotionEvent,
    PrintEvent,
    SetterEvent,
)
from rdsl.backends.trace.printing import clock_prefix
from rdsl.backends.trace.robot_state import RobotState
from rdsl.backends.trace.scene import Scene
from rdsl.backends.trace.schedule import (
    ScheduleState,
    all_finished,
    earliest_start,
    finished,
    place_motion,
    place_sync,
)
from rdsl.backends.trace_format import Trace, TraceEvent, TraceFailure, TraceMotion, TraceSync
from rdsl.backends.world.objects import WorldObject
from rdsl.ir import transformation as tf
from rdsl.ir.poses import Matrix, cvector_to_matrix, matrix_to_cvector
from rdsl.ir.program import Loc, MotionKind, Program
from rdsl.ir.vectors import CVectorValue, JVectorValue


@attrs.define
class Pending:
    """A planned motion waiting to be placed: `id` is its issue number, `kind` its trace
    kind, `start_joints` where it starts (SI), `joints_after` every joint's value once it
    has ended (program order), `companions` the derived motions placed with it (the
    follower's motion of a `follows` block)."""

    id: int
    event: MotionEvent
    kind: str
    planned: PlannedMotion
    start_joints: tuple[float | None, ...]
    joints_after: dict[str, float | None]
    not_before: float
    master: int | None = None
    companions: list[Pending] = attrs.field(factory=list)


@attrs.frozen
class _Placed:
    """Where a placed motion's joints are between its start and end (for `joints_at`)."""

    joints: tuple[str, ...]
    start: float
    end: float
    start_joints: tuple[float | None, ...]
    path: tuple[tuple[float, ...], ...]  # SI samples from start to end, evenly in time

    def at(self, t: float) -> tuple[float, ...] | None:
        """The joints at time t (start <= t <= end), interpolated along the path."""
        if not self.path:
            return None
        if self.end <= self.start or len(self.path) == 1:
            return self.path[-1]
        x = min(max((t - self.start) / (self.end - self.start), 0.0), 1.0) * (len(self.path) - 1)
        i = min(int(x), len(self.path) - 2)
        a, b, f = self.path[i], self.path[i + 1], x - i
        return tuple(u + (v - u) * f for u, v in zip(a, b, strict=True))


@attrs.define
class _Follows:
    follower: str
    master: str
    offset: Matrix  # X = pose(M)^-1 · pose(S)
    loc: Loc


@attrs.define
class _Together:
    components: tuple[str, ...]
    loc: Loc
    queued: dict[str, list[Pending]]


def _six(values: tuple[float, ...]) -> CVectorValue:
    return CVectorValue(cast(tuple[float, float, float, float, float, float], values))


@attrs.define
class Recorder:
    """The mutable state of one run, local to `run_trace`."""

    program: Program
    planner: MotionPlanner
    robot: RobotState
    limit: float | None
    joints_now: dict[str, float | None]
    stdout: TextIO
    schedule: ScheduleState = attrs.field(factory=ScheduleState)
    issued: int = 0
    clock: float = 0.0
    motions: list[TraceMotion] = attrs.field(factory=list)
    syncs: list[TraceSync] = attrs.field(factory=list)
    events: list[TraceEvent] = attrs.field(factory=list)
    warnings: list[Diagnostic] = attrs.field(factory=list)
    failure: TraceFailure | None = None  # the motion that could not be planned
    speed: dict[str, float] = attrs.field(factory=dict)
    max_force: dict[str, float] = attrs.field(factory=dict)
    tools: dict[str, Matrix] = attrs.field(factory=dict)
    tool_values: dict[str, CVectorValue] = attrs.field(factory=dict)
    contact: dict[str, bool] = attrs.field(factory=dict)
    follows: list[_Follows] = attrs.field(factory=list)
    together: list[_Together] = attrs.field(factory=list)
    placed: list[_Placed] = attrs.field(factory=list)
    scene: Scene = attrs.field(init=False)

    def __attrs_post_init__(self) -> None:
        self.scene = Scene.of(self.program.objects)

    def _error(self, loc: Loc, code: str, message: str) -> RunError:
        return run_error(self.program.file, loc, code, message)

    def _runs(self, time: float) -> bool:
        return self.limit is None or time < self.limit

    def trace(self) -> Trace:
        makespan = max((m.end for m in self.motions), default=0.0)
        return Trace(self.program.robot, self.planner.time_model, makespan,
                     tuple(self.motions), tuple(self.syncs), tuple(self.events), self.failure,
                     self.scene.trace_objects())

    def finish(self) -> None:
        """The program ended: a `together` block left open by a `break` is placed."""
        while self.together:
            self._close_together(self.together[-1])

    # --- planning ------------------------------------------------------------------------

    def tool(self, component: str) -> Matrix | None:
        return self.tools.get(self.robot.tool_key(component))

    def _tcp(self, component: str, joints: dict[str, float | None] | None = None) -> Matrix:
        return self.robot.tcp(component, self.joints_now if joints is None else joints,
                              self.tool(component))

    def _request(self, event: MotionEvent, kind: RequestKind,
                 target: CVectorValue | JVectorValue | None, *,
                 follow: tuple[Pending, Matrix] | None = None) -> PlanRequest:
        """The one place a planner request is made, for every motion kind: the component's
        settings (tool, speed), the transformation of a moveRelative, the world of a
        contactMove, the master's path of a follow."""
        c = event.component
        obstacles: tuple[WorldObject, ...] = ()
        held: tuple[tuple[WorldObject, Matrix], ...] = ()
        if kind == "contactMove":
            gripper = self.robot.gripper_of(c)
            tcp = self._tcp(c) if gripper is not None and self.scene.held_by(gripper) else None
            obstacles, held = self.scene.obstacles_and_held(gripper, tcp)
        master_path = offset = master_duration = None
        if follow is not None:
            master, offset = follow
            master_path, master_duration = master.planned.tcp_path, master.planned.duration
        return PlanRequest(
            c, kind, event.joints, tuple(self.joints_now.get(j) for j in event.joints), target,
            event.state, vias=event.vias, tool=self.tool_values.get(self.robot.tool_key(c)),
            speed=self.speed.get(c, 1.0),
            transformation=event.transformation if kind == "moveRelative" else None,
            obstacles=obstacles, held=held, master_path=master_path, offset=offset,
            master_duration=master_duration)

    def _plan(self, event: MotionEvent, request: PlanRequest) -> PlannedMotion:
        try:
            planned = self.planner.plan(request)
        except PlanningError as err:
            raise self._failed(event, err.code, f"{event.describe()}: {err.message}") from None
        if not (math.isfinite(planned.duration) and planned.duration >= 0):
            raise self._failed(event, "planning-failed", f"{event.describe()}: the planner "
                               f"gave the duration {planned.duration}")
        return planned

    def _failed(self, event: MotionEvent, code: str, message: str) -> RunError:
        """Record the motion that could not be planned, at the time it would have started
        (after the motions it waits for by A9); the error to raise."""
        placement, _ = place_motion(self.schedule, self.issued, event.component, event.joints,
                                    0.0, self.clock)
        recorded = {m.id for m in self.motions}
        self.failure = TraceFailure(
            event.component, event.loc.line, event.loc.col, placement.start, code, message,
            event.calls, tuple(a for a in placement.after if a in recorded))
        return self._error(event.loc, code, message)

    def _pending(self, event: MotionEvent, kind: str, request: PlanRequest,
                 planned: PlannedMotion, master: int | None = None) -> Pending:
        """Issue a planned motion: its id, and the joints it leaves behind."""
        motion_id = self.issued
        self.issued += 1
        for i, joint in enumerate(event.joints):
            targets = planned.target_joints
            self.joints_now[joint] = None if targets is None else targets[i]
        return Pending(motion_id, event, kind, planned, request.start_joints,
                       dict(self.joints_now), self.clock, master)

    def motion(self, event: MotionEvent) -> None:
        """Plan one motion and place it (or queue it in its `together` step)."""
        for f in self.follows:
            overlap = set(event.joints) & set(self.program.component_joints.get(f.follower, ()))
            if overlap:
                raise self._error(event.loc, "follower-moved",
                                  f"{event.describe()} moves {f.follower}, which follows "
                                  f"{f.master} in the block at line {f.loc.line}")
        try:
            request = self._request(event, event.kind, event.target)
        except PlanningError as err:
            raise self._failed(event, err.code, f"{event.describe()}: {err.message}") from None
        pending = self._pending(event, event.kind, request, self._plan(event, request))
        for f in self.follows:
            if f.master == event.component:
                pending.companions.append(self._follower(f, event, pending))
        block = self.together[-1] if self.together else None
        if block is not None and event.component in block.components:
            block.queued[event.component].append(pending)
        else:
            self.place([pending])

    def _follower(self, f: _Follows, event: MotionEvent, master: Pending) -> Pending:
        """The derived motion of the follower S for a motion of the master M (B4): S ends at
        pose(M)·X where M ends."""
        joints = self.program.component_joints[f.follower]
        derived = MotionEvent(f.follower, cast(MotionKind, "follow"), joints, None, None,
                              tf.IDENTITY, None, event.loc, event.calls)
        try:
            request = self._request(derived, "follow", None, follow=(master, f.offset))
            planned = self.planner.plan(request)
        except PlanningError as err:
            raise self._failed(event, "follow-infeasible",
                               f"{f.follower} cannot follow {event.describe()}: "
                               f"{err.message}") from None
        return self._pending(derived, "follow", request, planned, master.id)

    # --- placing -------------------------------------------------------------------------

    def place(self, group: list[Pending], step: int | None = None) -> None:
        """Place motions that start together and end together (a `together` step, a master
        with its follower; one motion alone): the latest of their earliest starts, the
        longest duration."""
        # in issue order: grippers closing on one object at once grasp in program order (B5)
        members = sorted((m for p in group for m in (p, *p.companions)), key=lambda m: m.id)
        start = max(earliest_start(self.schedule, m.event.component, m.event.joints,
                                   m.not_before) for m in members)
        duration = max(m.planned.duration for m in members)
        for m in members:
            placement, self.schedule = place_motion(self.schedule, m.id, m.event.component,
                                                    m.event.joints, duration, start)
            if not self._runs(placement.start):
                if not any(e.kind == "time-limit" for e in self.events):
                    self.stop("time-limit", m.event.loc,
                              f"{m.event.describe()} and later motions start after the time "
                              f"limit and were not run")
                continue
            vias = m.planned.via_poses if m.kind == "moveVia" else ()
            self.motions.append(TraceMotion(
                id=m.id, component=m.event.component, kind=m.kind, line=m.event.loc.line,
                col=m.event.loc.col, joints=m.event.joints,
                target_joints=m.planned.target_joints, target_pose=m.planned.target_pose,
                reached_pose=None, start=placement.start, end=placement.end,
                after=placement.after, planned_start=placement.start,
                planned_end=placement.end, calls=m.event.calls, master=m.master, step=step,
                via_poses=vias or None))
            self.placed.append(_Placed(m.event.joints, placement.start, placement.end,
                                       m.start_joints, _path_of(m)))
            self._world(m, placement.start, placement.end)

    def _world(self, m: Pending, start: float, end: float) -> None:
        """The B5 rules for one placed motion: release, grasp, carried objects, contact."""
        component, loc = m.event.component, m.event.loc
        chain = self.robot.grippers.get(component)
        if chain is not None and self.scene.objects:
            closes = self.robot.closes(component, m.event.joints, m.start_joints,
                                       m.planned.target_joints)
            if closes is False:
                self._release(component, chain, start, loc, m.joints_after)
            elif closes:
                self._grasp(component, chain, end, loc, self.joints_at(end, m.joints_after))
        moved = set(m.event.joints)
        for gripper, holder_chain in self.robot.grippers.items():
            if self.scene.attached_to(gripper) and moved & set(
                    self.program.component_joints.get(holder_chain, ())):
                self.scene.carry(gripper, self._tcp(holder_chain, m.joints_after))
        if m.kind == "contactMove":
            hit = m.planned.contact
            self.contact[component] = hit is not None
            if hit is None:
                self.events.append(TraceEvent(end, "no-contact", loc.line, component=component,
                                              message=f"{m.event.describe()} touched nothing"))
            else:
                by = "" if hit.by == "tcp" else f" (with the held {hit.by})"
                self.events.append(TraceEvent(
                    end, "contact", loc.line, component=component, object=hit.object,
                    point=tuple(float(v) for v in np.asarray(hit.point).reshape(3)),
                    message=f"{m.event.describe()} touched {hit.object}{by}"))

    def joints_at(self, t: float, issued: dict[str, float | None]) -> dict[str, float | None]:
        """Every joint's value at time t: along the placed motion of that joint that runs at
        t (a chain still moving when a gripper closes is not yet where it is going, B5), the
        start of one that starts later, else `issued` (where the motions issued so far leave
        it)."""
        values = dict(issued)
        # a motion that starts at or after t has not moved its joints yet (the earliest wins)
        for p in sorted((p for p in self.placed if p.start >= t), key=lambda p: -p.start):
            values.update((j, v) for j, v in zip(p.joints, p.start_joints, strict=True)
                          if v is not None)
        for p in self.placed:
            if p.start < t < p.end:
                now = p.at(t)
                if now is not None:
                    values.update(zip(p.joints, now, strict=True))
        return values

    def _grasp(self, gripper: str, chain: str, time: float, loc: Loc,
               joints: dict[str, float | None]) -> None:
        try:
            tcp = self._tcp(chain, joints)
        except PlanningError:
            return  # no kinematics: nothing to grasp with
        name = self.scene.grasp_target(tcp[:3, 3], gripper)
        if name is not None:
            self.scene.grasp(gripper, name, tcp)
            self.events.append(TraceEvent(time, "grasp", loc.line, component=gripper,
                                          object=name))

    def _release(self, gripper: str, chain: str, time: float, loc: Loc,
                 joints: dict[str, float | None]) -> None:
        held = self.scene.held_by(gripper)
        if not held:
            return
        others = {h for n in held for h in self.scene.objects[n].holders if h != gripper}
        tcp_of = {h: self._tcp(self.robot.grippers[h], joints) for h in others}
        for name, new in self.scene.release(gripper, tcp_of):
            message = None if new is None else f"now held by {new}"
            self.events.append(TraceEvent(time, "release", loc.line, component=gripper,
                                          object=name, message=message))

    # --- other events --------------------------------------------------------------------

    def sync(self, components: tuple[str, ...], loc: Loc,
             after: tuple[str, ...] | None = None) -> None:
        time, self.schedule = place_sync(self.schedule, components, self.clock, after)
        if self._runs(time):
            one_way = None if after is None or set(after) == set(components) else after
            self.syncs.append(TraceSync(loc.line, components, time, one_way))

    def setter(self, event: SetterEvent) -> None:
        if event.kind == "setSpeed":
            self.speed[event.component] = float(cast(float, event.value))
        elif event.kind == "setMaxForce":
            self.max_force[event.component] = float(cast(float, event.value))
        else:
            assert isinstance(event.value, CVectorValue)
            key = self.robot.tool_key(event.component)
            self.tools[key] = cvector_to_matrix(event.value.values)
            self.tool_values[key] = event.value

    def block(self, event: BlockEvent) -> None:
        """Entry and exit of `follows` and `together` (B4): a sync of the members each time;
        on entering `follows`, the offset X is fixed; on leaving `together`, its steps are
        placed."""
        if event.kind == "together" and not event.entering:
            self._close_together(self.together[-1])
            return
        if event.kind == "follows" and not event.entering:
            self.follows.pop()
        self.sync(event.components, event.loc)
        if not event.entering:
            return
        if event.kind == "together":
            self.together.append(_Together(event.components, event.loc,
                                           {c: [] for c in event.components}))
            return
        follower, master = event.components
        try:
            offset = np.linalg.inv(self._tcp(master)) @ self._tcp(follower)
        except PlanningError as err:
            raise self._error(event.loc, "follow-infeasible",
                              f"{follower} follows {master}: {err.message}") from None
        self.follows.append(_Follows(follower, master, offset, event.loc))

    def _close_together(self, block: _Together) -> None:
        self.together.remove(block)
        counts = {c: len(q) for c, q in block.queued.items()}
        if len(set(counts.values())) > 1:
            listed = ", ".join(f"{c} {n}" for c, n in counts.items())
            raise self._error(block.loc, "together-count",
                              f"the components of this together block issued different "
                              f"numbers of motions ({listed}); each must issue the same")
        for k in range(max(counts.values(), default=0)):
            self.place([q[k] for q in block.queued.values()], step=k + 1)
        self.sync(block.components, block.loc)

    def print(self, event: PrintEvent) -> None:
        self.stdout.write(clock_prefix(self.clock) + event.text + "\n")
        self.events.append(TraceEvent(self.clock, "print", event.loc.line, text=event.text))

    def _no_getter_in_together(self, what: str, loc: Loc) -> None:
        if self.together:
            block = self.together[-1]
            raise self._error(loc, "getter-in-together",
                              f"{what} inside the together block at line {block.loc.line} "
                              "would wait for a step that is not complete")

    def getter(self, request: GetterRequest) -> object:
        """Wait for the component's queued motions, set the clock, read (B6)."""
        c, kind = request.component, request.kind
        self._no_getter_in_together(f"{c}.{kind}()", request.loc)
        joints = self.program.component_joints.get(c, ())
        self.clock = max(self.clock, finished(self.schedule, c, joints))
        try:
            if kind == "getPosition":
                pose = tf.apply_pose(request.transformation.inverse(), self._tcp(c))
                return _six(matrix_to_cvector(pose))
            if kind == "getJoints":
                return JVectorValue(self.robot.user_joints(joints, self.joints_now))
        except PlanningError as err:
            raise self._error(request.loc, err.code, f"{c}.{kind}(): {err.message}") from None
        if kind == "contact":
            return self.contact.get(c, False)
        return bool(self.scene.held_by(c))

    def locate(self, request: LocateRequest) -> object:
        """Wait for every queued motion, set the clock, read the object's pose (B5)."""
        self._no_getter_in_together(f"locate({request.object})", request.loc)
        self.clock = max(self.clock, all_finished(self.schedule))
        pose = self.scene.pose(request.object)
        if pose is None:
            raise self._error(request.loc, "internal", f"no object {request.object}")
        self.events.append(TraceEvent(self.clock, "locate", request.loc.line,
                                      object=request.object))
        return _six(matrix_to_cvector(tf.apply_pose(request.transformation.inverse(), pose)))

    def stop(self, kind: str, loc: Loc, message: str) -> None:
        time = self.limit if self.limit is not None else max(
            (m.end for m in self.motions), default=0.0)
        self.events.append(TraceEvent(time, kind, loc.line, message=message))



def _path_of(m: Pending) -> tuple[tuple[float, ...], ...]:
    """The SI joint samples of a planned motion, start to end (start and target where the
    planner gave no path; empty where either is unknown)."""
    if m.planned.joint_path:
        return m.planned.joint_path
    target = m.planned.target_joints
    if target is None or any(v is None for v in m.start_joints):
        return ()
    return (cast(tuple[float, ...], m.start_joints), target)
