"""The simulated run of a Part B program: `OnlineExecution`, stepped on demand (online.py).

It is `executor._Execution` (scheduling by `after` lists, brakes, settling, robot
collisions) plus what Part B needs: motions handed over one by one while the program runs,
groups (a `together` step, a master with its follower) started and finished at one step,
the timed paths of `paths.py`, the world's rules (world.py: grasp, release, contact by
force, collisions with objects, B5), the getters' and `locate`'s answers, and the measured
`samples` of every chain motion. The design is in online.py's docstring.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import TYPE_CHECKING, Any, cast

import attrs
import numpy as np

from rdsl.ast_spec.source import Span, error, warning
from rdsl.backends.errors import RunError
from rdsl.backends.planning.motions import PATH_KINDS
from rdsl.backends.planning.planner import PlannedMotion, PlanningError
from rdsl.backends.planning.trajectory import JointTrajectory
from rdsl.backends.pybullet.executor import (
    _Execution,
    _joints_above,
    _measured_sync,
    _Running,
)
from rdsl.backends.pybullet.paths import (
    CARTESIAN_KINDS,
    MotionLimits,
    TimedPath,
    motion_limits,
    timed_follow,
    timed_path,
    timed_via,
    together,
)
from rdsl.backends.pybullet.refine import refine_follow, refine_path
from rdsl.backends.pybullet.tracking import HoldTrajectory, StartBlend
from rdsl.backends.pybullet.world import SimWorld
from rdsl.backends.trace.events import GetterRequest, LocateRequest
from rdsl.backends.trace.recorder import Pending, Recorder
from rdsl.backends.trace_format import Trace, TraceEvent, TraceMotion
from rdsl.ir import transformation as tf
from rdsl.ir.poses import Matrix, matrix_to_cvector, matrix_to_si
from rdsl.ir.vectors import CVectorValue, JVectorValue
from rdsl.robots.collision_matrix import CONTACT_DEPTH

if TYPE_CHECKING:
    from rdsl.backends.pybullet.online import SimRecorder

DEFAULT_CONTACT_FORCE_N = 5.0
"""A contactMove's force when neither its argument nor setMaxForce gives one (B3)."""
SAMPLE_INTERVAL_S = 0.05
"""A chain motion's measured TCP pose is recorded at least this often (trace `samples`)."""
SETTLE_S = 1.0
"""After the last motion: at most this long for free objects to come to rest."""
HELD_TOLERANCE_M = 2e-3
"""A held object penetrating an object deeper than this is a collision (B5): a held object
set down onto a surface touches it as the motion ends, and the path's tracking error (B3
allows 1 mm), the grasp constraint and gravity put it up to about 1 mm into it."""
RELEASE_M = 1e-3
"""Two bodies that touched are apart again once this far apart (no flicker of contacts)."""
WORLD_KINDS = frozenset({"grasp", "release", "contact", "no-contact", "locate"})
"""The trace model's events the simulation decides itself (not copied from the plan)."""


@attrs.frozen(eq=False)
class MotionInfo:
    """What the simulation needs of a placed motion beyond its trace record."""

    pending: Pending
    group: tuple[int, ...]  # the ids that start together (a together step, master+follower)
    tool: Matrix | None  # the chain's tool offset when it was issued
    closes: bool | None  # a gripper motion: closes (True), opens (False)
    force: float | None  # a contactMove's force threshold, N
    full: PlannedMotion | None  # a contactMove: its whole straight path, no obstacles
    speed: float = 1.0  # the component's setSpeed factor when it was issued


@attrs.define
class _Contact:
    """A running contactMove's force watch: the links it touches with, the bodies touched
    at its start (ignored), its threshold."""

    links: list[int]
    ignored: set[int]
    force: float
    first: Matrix | None = None  # the TCP's position at the first touch


@attrs.define
class OnlineExecution(_Execution):
    """The simulated run of a Part B program (module docstring); the Part A machinery of
    `executor._Execution` (scheduling, brakes, settling, robot collisions) plus the world."""

    world: SimWorld | None = None
    recorder: SimRecorder | None = None
    info: dict[int, MotionInfo] = attrs.field(factory=dict)
    clock: float = 0.0
    contacts: dict[int, _Contact] = attrs.field(factory=dict)
    contact_result: dict[str, bool] = attrs.field(factory=dict)
    samples: dict[int, list[tuple[float, ...]]] = attrs.field(factory=dict)
    object_touching: dict[tuple[str, str], tuple[int, int, int]] = attrs.field(factory=dict)
    resting: dict[str, set[int]] = attrs.field(factory=dict)  # held object -> bodies at start
    stopped: RunError | None = None
    moved_links: dict[str, frozenset[int]] = attrs.field(factory=dict)
    hand_link_cache: dict[str, list[int]] = attrs.field(factory=dict)
    touched: dict[int, tuple[int, Matrix]] = attrs.field(factory=dict)  # contact events
    unsettled: set[int] = attrs.field(factory=set)  # motions reported not settled
    closed: list[TraceMotion] = attrs.field(factory=list)  # closes waiting to grasp together
    started: dict[int, float] = attrs.field(factory=dict)  # motion id -> measured start
    wall_start: float = 0.0
    progress: Callable[[float], None] = lambda _t: None

    # --- from the recorder ----------------------------------------------------------------

    def add(self, rec: SimRecorder, motion: TraceMotion, pending: Pending,
            group: tuple[int, ...]) -> None:
        """A motion the recorder placed: it joins the pending ones."""
        c = motion.component
        closes = None
        if c in rec.robot.grippers:
            closes = rec.robot.closes(c, pending.event.joints, pending.start_joints,
                                      pending.planned.target_joints)
        force = full = None
        if motion.kind == "contactMove":
            force = pending.event.force or rec.max_force.get(c, DEFAULT_CONTACT_FORCE_N)
            request = rec.requests[motion.id]
            try:
                full = self.planner.plan(attrs.evolve(request, obstacles=(), held=()))
            except PlanningError:  # the whole path leaves the workspace: up to the contact
                full = pending.planned
        speed = rec.requests[motion.id].speed if motion.id in rec.requests else 1.0
        self.info[motion.id] = MotionInfo(pending, group, rec.tool(c), closes, force, full,
                                          speed)
        self.pending.append(motion)
        self.changed = True

    def getter(self, rec: SimRecorder, request: GetterRequest, model_value: object) -> object:
        """Wait in simulation for the component's motions, set the clock, read (B6)."""
        c, kind = request.component, request.kind
        joints = set(self.program.component_joints.get(c, ()))
        self.advance(lambda: not any(set(m.joints) & joints for m in self._unfinished()))
        self.clock = max(self.clock, self.sim.time)
        positions, _ = self.sim.joint_state()
        for j in joints:  # later motions start where the simulation is (B3's moveRelative)
            if j in positions:
                rec.joints_now[j] = positions[j]
        try:
            if kind == "getPosition":
                pose = tf.apply_pose(request.transformation.inverse(), self.tcp(rec, c))
                return CVectorValue(cast(Any, tuple(matrix_to_cvector(pose))))
            if kind == "getJoints":
                order = self.program.component_joints.get(c, ())
                return JVectorValue(rec.robot.user_joints(order, dict(positions)))
        except PlanningError as err:
            raise rec._error(request.loc, err.code, f"{c}.{kind}(): {err.message}") from None
        if kind == "contact":
            return self.contact_result.get(c, False)
        assert self.world is not None
        return bool(self.world.held_by(c)) if isinstance(model_value, bool) else model_value

    def locate(self, rec: SimRecorder, request: LocateRequest) -> object:
        """Wait for every motion in simulation, set the clock, read the body's pose (B5)."""
        assert self.world is not None
        self.advance(lambda: not self._unfinished())
        self.clock = max(self.clock, self.sim.time)
        self.events.append(TraceEvent(self.clock, "locate", request.loc.line,
                                      object=request.object))
        pose = self.world.pose(request.object)
        values = matrix_to_cvector(tf.apply_pose(request.transformation.inverse(), pose))
        return CVectorValue(cast(Any, tuple(values)))

    def _unfinished(self) -> list[TraceMotion]:
        return [*self.pending, *(r.plan for r in self.running.values())]

    def tcp(self, rec: Recorder, chain: str, tool: Matrix | None = None,
            positions: dict[str, float] | None = None) -> Matrix:
        """The chain's TCP (4x4) at the measured joints, its tool offset (default: its
        current one) included."""
        if positions is None:
            positions, _ = self.sim.joint_state()
        kin = self.planner.kinematics(chain)
        pose: Matrix = kin.fk(kin.joint_vector(positions))
        tool = rec.tool(chain) if tool is None else tool
        return pose if tool is None else pose @ tool

    # --- stepping -------------------------------------------------------------------------

    def advance(self, done: Callable[[], bool]) -> None:
        """Step the simulation until `done()` (checked after each step) or nothing runs."""
        s, sim = self.settings, self.sim
        self.start_ready()
        while not done() and (self.pending or self.running):
            self.command()
            assert self.world is not None
            self.world.apply_gravity()
            sim.step()
            self.watch_contacts()
            self.finish_arrived()
            self.start_ready()
            if self.hold_pending:
                self.hold_pending = False
                self.hold_idle()
            if sim.steps % s.collision_every == 0:
                self.check_collisions()
            if sim.steps % self.sample_every == 0:
                self.sample()
            if self.frame_sink is not None:
                self.frame()
            if sim.steps % 24 == 0:
                self.progress(sim.time)
            self.end_step(self.options.gui, self.wall_start)

    def settle(self) -> None:
        """Step on (at most SETTLE_S) until no free object moves."""
        assert self.world is not None
        end = self.sim.time + SETTLE_S
        while self.world.moving() and self.sim.time < end:
            self.command()
            self.world.apply_gravity()
            self.sim.step()
            if self.frame_sink is not None:
                self.frame()

    @property
    def sample_every(self) -> int:
        return max(1, math.floor(SAMPLE_INTERVAL_S / self.sim.config.time_step + 1e-9))

    # --- motions --------------------------------------------------------------------------

    def start_ready(self) -> None:
        """Start the pending motions whose `after` motions have finished, a group (a
        together step, a master with its follower) only all at once."""
        if not self.changed:
            return
        self.changed = False
        self.hold_pending = True
        ready = {m.id for m in self.pending if all(a in self.finished for a in m.after)}
        starting = [m for m in self.pending if m.id in ready
                    and all(g in ready for g in self.info[m.id].group)]
        if not starting:
            return
        positions, _ = self.sim.joint_state()
        timed = self._timed(starting)
        for plan in starting:
            self.pending.remove(plan)
            start = [positions[j] for j in plan.joints]
            trajectory: TimedPath = timed[plan.id]
            # a path starts where it was planned; blend from the measured joints when they
            # are further from there than a settled joint can be
            if plan.joints and not isinstance(trajectory, JointTrajectory) and max(
                    abs(a - b) for a, b in zip(start, trajectory.sample(0.0)[0],
                                               strict=True)) > 2 * self.settings.settle_position:
                trajectory = StartBlend(trajectory, start)
            slots = self.sim.slots(plan.joints)
            self.sim.release(self.sim.branches(slots))
            self.running[plan.id] = _Running(plan, trajectory, self.sim.time, slots,
                                             self.sim.drives_mimics(slots))
            self.started[plan.id] = self.sim.time
            self._started(plan, positions)
        self.next_due = min(r.start + r.trajectory.duration for r in self.running.values())

    def _limits(self, plan: TraceMotion) -> MotionLimits:
        return motion_limits(self.model, plan.joints, plan.kind, self.info[plan.id].speed)

    def _timed(self, starting: list[TraceMotion]) -> dict[int, TimedPath]:
        """The trajectories of motions starting now: a master with its follower along one
        time law, the members of a group (a together step) slowed to the longest."""
        positions, velocities = self.sim.joint_state()
        timed: dict[int, TimedPath] = {}
        by_id = {m.id: m for m in starting}
        for plan in starting:
            if plan.kind != "follow" or plan.master not in by_id:
                continue
            master = by_id[plan.master]
            mp, fp = self.info[master.id].pending.planned, self.info[plan.id].pending.planned
            if mp.joint_path and fp.joint_path and len(mp.joint_path) == len(fp.joint_path):
                master_path, master_tcp = mp.joint_path, mp.tcp_path
                follower_path, follower_tcp = fp.joint_path, fp.tcp_path
                if master_tcp and follower_tcp and master.kind in CARTESIAN_KINDS:
                    # denser samples where a joint moves fast (paths stay rigid between)
                    offset = np.linalg.inv(master_tcp[0]) @ follower_tcp[0]
                    master_path, master_tcp, follower_path, follower_tcp = refine_follow(
                        self.planner.kinematics(master.component), master_path, master_tcp,
                        self.planner.kinematics(plan.component), follower_path, offset,
                        self.info[master.id].tool, self.info[plan.id].tool)
                timed[master.id], timed[plan.id] = timed_follow(
                    master_path, master_tcp, self._limits(master),
                    follower_path, follower_tcp, self._limits(plan))
        for plan in starting:
            if plan.id not in timed:
                timed[plan.id] = self._single(plan, positions, velocities)
        for group in {self.info[m.id].group for m in starting}:
            members = [g for g in group if g in timed]
            if len(members) > 1:
                for g, path in zip(members, together([timed[g] for g in members]),
                                   strict=True):
                    timed[g] = path
        return timed

    def _single(self, plan: TraceMotion, positions: dict[str, float],
                velocities: dict[str, float]) -> TimedPath:
        """One motion's trajectory: its timed planned path (a contactMove's whole straight
        line), a moveVia through its vias, ruckig for a joint motion."""
        info = self.info[plan.id]
        planned = info.full if info.full is not None else info.pending.planned
        limits = self._limits(plan)
        if planned.joint_path and plan.kind == "moveVia" and planned.tcp_path and \
                planned.via_poses:  # through the vias' IK solutions, not stopping there
            kin, tool = self.planner.kinematics(plan.component), info.tool

            def tcp(q: Any) -> Matrix:
                pose: Matrix = kin.fk(q)
                return pose if tool is None else pose @ tool

            try:
                return timed_via(planned.joint_path, planned.tcp_path, planned.via_poses,
                                 limits, tcp)
            except ValueError:  # no via found on the planned path: along the path
                pass
        if planned.joint_path and plan.kind in PATH_KINDS:
            joint_path, tcp_path = planned.joint_path, planned.tcp_path
            if tcp_path and plan.kind in CARTESIAN_KINDS:  # denser where a joint moves fast
                joint_path, tcp_path = refine_path(self.planner.kinematics(plan.component),
                                                   joint_path, tcp_path, info.tool)
            return timed_path(joint_path, tcp_path, limits)
        start = [positions[j] for j in plan.joints]
        target = start if plan.target_joints is None else list(plan.target_joints)
        return JointTrajectory(list(limits.scaled_joints()), start, target,
                               [velocities[j] for j in plan.joints])

    def _started(self, plan: TraceMotion, positions: dict[str, float]) -> None:
        """What the world does when a motion starts: a gripper opening lets go, a closing
        one stops pushing what is near; a contactMove starts watching forces; a chain
        holding objects notes what they rest on; the first sample."""
        assert self.world is not None and self.recorder is not None
        info, c, rec = self.info[plan.id], plan.component, self.recorder
        if info.closes is False:
            links_of = {g: self.sim.joint_index[self.last_joint(ch)]
                        for g, ch in rec.robot.grippers.items()}
            for name, new in self.world.release(c, links_of):
                self.events.append(TraceEvent(
                    self.sim.time, "release", plan.line, component=c, object=name,
                    message=None if new is None else f"now held by {new}"))
        elif info.closes:
            links = self.hand_links(rec.robot.grippers[c])
            for name in self.world.near(links):
                self.world.ignore(links, name)
                self.world.keep.setdefault(self.world.bodies[name].body, set()).add(c)
        gripper = rec.robot.gripper_of(c)
        if gripper is not None:
            for name in self.world.held_by(gripper):
                self.resting[name] = self.world.nearby(name, RELEASE_M)
        if plan.kind == "contactMove":
            links = self.hand_links(c)
            held = [] if gripper is None else self.world.held_by(gripper)
            bodies = {o for link in links for o, _, _ in
                      self.world.touching(self.sim.body, link)}
            bodies |= {o for n in held for o, _, _ in
                       self.world.touching(self.world.bodies[n].body)}
            self.contacts[plan.id] = _Contact(links, bodies, info.force or
                                              DEFAULT_CONTACT_FORCE_N)
            self.world.push_fixed(links, True)
        if rec.robot.has_tcp(c):
            self.samples[plan.id] = [self._sample(plan, positions)]

    def links_moved_by(self, joints: tuple[str, ...]) -> set[int]:
        """The simulation's links these joints move (cached per joint)."""
        found: set[int] = set()
        for joint in joints:
            links = self.moved_links.get(joint)
            if links is None:
                links = self.moved_links[joint] = frozenset(self.sim.links_moved_by([joint]))
            found |= links
        return found

    def last_joint(self, chain: str) -> str:
        """The chain's joint nearest its TCP."""
        group = self.model.groups[chain]
        assert group.tcp_link is not None
        return next(j for j in _joints_above(self.model, group.tcp_link) if j in group.joints)

    def hand_links(self, chain: str) -> list[int]:
        """The simulation's link indices beyond the chain's last arm joint (cached: called
        several times per collision check)."""
        found = self.hand_link_cache.get(chain)
        if found is None:
            found = self.hand_link_cache[chain] = self.sim.links_moved_by(
                [self.last_joint(chain)])
        return list(found)

    def _sample(self, plan: TraceMotion, positions: dict[str, float]) -> tuple[float, ...]:
        assert self.recorder is not None
        pose = self.tcp(self.recorder, plan.component, self.info[plan.id].tool, positions)
        return (self.sim.time, *matrix_to_si(pose))

    def sample(self) -> None:
        if not self.samples:
            return
        positions, _ = self.sim.joint_state()
        for run in self.running.values():
            found = self.samples.get(run.plan.id)
            if found is not None:
                found.append(self._sample(run.plan, positions))

    def finish_arrived(self) -> None:
        """Finish the running motions whose trajectory ended and whose joints settled (as
        `_Execution.finish_arrived`), the members of a group (a together step, a master with
        its follower) at the same step, once all of them have."""
        now, s = self.sim.time, self.settings
        if now < self.next_due - 1e-12:
            return
        due = [r for r in self.running.values() if now - r.start >= r.trajectory.duration]
        if not due:
            return
        positions, velocities = self.sim.joint_state()
        arrived: dict[int, _Running] = {}
        for run in due:
            settled = all(
                abs(positions[j] - q) <= s.settle_position and abs(velocities[j])
                <= s.settle_velocity for j, q in zip(run.plan.joints, run.trajectory.target,
                                                     strict=True))
            late = now - run.start > run.trajectory.duration + s.settle_timeout
            if late and not settled and run.plan.id not in self.unsettled:
                self.unsettled.add(run.plan.id)
                self.events.append(TraceEvent(
                    now, "not-settled", run.plan.line,
                    message=f"{run.plan.component} did not settle at its target within "
                            f"{s.settle_timeout:g} s"))
            if settled or late:
                arrived[run.plan.id] = run
        for motion_id in sorted(arrived):
            group = [g for g in self.info[motion_id].group if g in self.running]
            if any(g not in arrived for g in group):
                continue  # the rest of its group is still on its way
            run = arrived[motion_id]
            self.finished[motion_id] = self.measured(run, now, positions)
            del self.running[motion_id]
            self.changed = True
            self._ended(self.finished[motion_id])
        self.next_due = min((r.start + r.trajectory.duration for r in self.running.values()),
                            default=now)

    def _ended(self, plan: TraceMotion) -> None:
        """What the world does when a motion ends: a closing gripper grasps (B5), a
        contactMove that touched nothing says so; the last sample."""
        assert self.world is not None and self.recorder is not None
        info, c = self.info[plan.id], plan.component
        positions, _ = self.sim.joint_state()
        if info.closes:
            self.closed.append(plan)
            # grippers that closed at the same time grasp in program order (B5): the closes
            # that started at one step are decided together once all of them have ended
            if not any(self.info[r.plan.id].closes and abs(r.start - self.started[plan.id])
                       < 1e-9 for r in self.running.values() if r.plan.id != plan.id):
                batch = sorted(self.closed, key=lambda m: m.id)
                self.closed = []
                for closing in batch:
                    self._grasp(closing, positions)
        watch = self.contacts.pop(plan.id, None)
        if plan.kind == "contactMove":
            links = self.hand_links(c)
            self.world.push_fixed(links, False)
            # what the hand touched on purpose stays touching (check_collisions) until apart
            for link, body, _ in self.world.overlaps(-RELEASE_M):
                if link in links:
                    pair = (self.sim.link_names[link], self.world.by_body[body])
                    self.object_touching.setdefault(pair, (self.sim.body, link, body))
        touched = self.touched.pop(plan.id, None)
        if touched is not None:  # where the arm came to rest, past the first touch
            index, first = touched
            past = float(np.linalg.norm(self.tcp(self.recorder, c, info.tool, positions)
                                        [:3, 3] - first))
            event = self.events[index]
            self.events[index] = attrs.evolve(event, message=f"{event.message}, stopped "
                                              f"{past * 1000:.2f} mm past the first touch")
        if watch is not None:
            self.contact_result[c] = False
            what = info.pending.event.describe()
            self.events.append(TraceEvent(self.sim.time, "no-contact", plan.line,
                                          component=c, message=f"{what} touched nothing"))

    def _grasp(self, plan: TraceMotion, positions: dict[str, float]) -> None:
        """A closing motion of a gripper ended: it grasps the object its chain's TCP lies in
        (B5), which its links then keep out of."""
        assert self.world is not None and self.recorder is not None
        c, rec = plan.component, self.recorder
        for grippers in self.world.keep.values():
            grippers.discard(c)
        chain = rec.robot.grippers[c]
        try:
            tcp = self.tcp(rec, chain, None, positions)
        except PlanningError:
            return  # no kinematics: nothing to grasp with
        name = self.world.grasp_target(c, tcp)
        if name is not None:
            self.world.ignore(self.hand_links(chain), name)
            self.world.grasp(c, name, self.sim.joint_index[self.last_joint(chain)])
            self.events.append(TraceEvent(self.sim.time, "grasp", plan.line, component=c,
                                          object=name))

    def watch_contacts(self) -> None:
        """Stop every running contactMove whose contact force reached its threshold."""
        if not self.contacts:
            return
        assert self.world is not None and self.recorder is not None
        for motion_id, watch in list(self.contacts.items()):
            run = self.running.get(motion_id)
            if run is None:
                continue
            c = run.plan.component
            gripper = self.recorder.robot.gripper_of(c)
            points = [p for link in watch.links for p in self.world.touching(self.sim.body, link)]
            for name in [] if gripper is None else self.world.held_by(gripper):
                points += self.world.touching(self.world.bodies[name].body)
            points = [p for p in points if p[0] not in watch.ignored]
            if points and watch.first is None:
                watch.first = self.tcp(self.recorder, c, self.info[motion_id].tool)[:3, 3]
            total = sum(f for _, f, _ in points)
            if total < watch.force or not points:
                continue
            assert watch.first is not None
            body, _, point = max(points, key=lambda p: p[1])
            name = self.world.by_body.get(body, "?")
            positions, _ = self.sim.joint_state()
            run.trajectory = HoldTrajectory([positions[j] for j in run.plan.joints])
            run.start = self.sim.time
            self.next_due = self.sim.time
            del self.contacts[motion_id]
            self.world.push_fixed(watch.links, False)
            self.contact_result[c] = True
            self.touched[motion_id] = (len(self.events), watch.first)
            self.events.append(TraceEvent(
                self.sim.time, "contact", run.plan.line, component=c, object=name,
                point=tuple(float(v) for v in point), force=float(total),
                message=f"{self.info[motion_id].pending.event.describe()} touched {name} "
                        f"with {total:.1f} N"))

    # --- collisions -----------------------------------------------------------------------

    def check_collisions(self) -> None:
        """Robot links (the executor's checker) and, by B5, a robot link or a held object
        penetrating an object: a pair that starts touching is a collision, unless it is an
        intended contact (the links beyond a chain's last arm joint and what it holds during
        its contactMove; a gripper's links and the object it closes on or holds; a held
        object and what it rested on when its chain's motion started). A pair touches from
        when it penetrates (deeper than CONTACT_DEPTH, a held object HELD_TOLERANCE_M)
        until it is RELEASE_M apart, so a contact that stays (a hand that pressed a parcel
        down and holds it there) is reported once, or never if it began as intended."""
        self.check_robot()
        self.check_objects()

    def check_robot(self) -> None:
        """The robot's links (`_Execution.check_collisions`)."""
        try:
            super().check_collisions()
        except RunError as err:  # robot links under "stop": the run ends here
            self.stopped = err
            raise

    def check_objects(self) -> None:
        """The objects (B5, see `check_collisions`); sleeping objects touched wake up."""
        assert self.world is not None and self.recorder is not None
        world = self.world
        world.restore_clear()
        world.wake_touched()
        self.grasp_supports()
        touching: dict[tuple[str, str], tuple[int, int, int]] = {}
        reported: dict[tuple[str, str], int | None] = {}
        # a contactMove that stopped on contact holds there until its end: still that
        # contactMove (B5), so its hand touching what it pressed on is intended
        pressing_runs = [r for r in self.running.values() if r.plan.kind == "contactMove"]
        in_contact_move = {link for w in self.contacts.values() for link in w.links}
        in_contact_move |= {link for r in pressing_runs
                            for link in self.hand_links(r.plan.component)}
        moving: set[int] = set()
        for run in self.running.values():
            moving |= self.links_moved_by(run.plan.joints)
        for link, body, _ in world.overlaps(CONTACT_DEPTH, moving):
            pair = (self.sim.link_names[link], world.by_body[body])
            touching[pair] = (self.sim.body, link, body)
            if link not in in_contact_move and not world.ignored(link, body):
                reported[pair] = link
        pressing = {n for r in pressing_runs for n in self._held_by_chain(r.plan.component)}
        for name, b in world.bodies.items():
            if not b.holders:
                continue
            for other in world.object_overlaps(name, HELD_TOLERANCE_M):
                pair = (f"the held {name}", world.by_body[other])
                touching[pair] = (b.body, -1, other)
                if name not in pressing and other not in self.resting.get(name, set()):
                    reported[pair] = None
        for pair, (body_a, link, body_b) in self.object_touching.items():
            if pair not in touching and world.within(body_a, link, body_b, RELEASE_M):
                touching[pair] = (body_a, link, body_b)
        for pair in sorted(set(reported) - set(self.object_touching)):
            self.object_collision(pair, reported[pair])
        self.object_touching = touching

    def grasp_supports(self) -> None:
        """B5's grasp contact made precise for a hand holding an object: where the held
        object touches (within HELD_TOLERANCE_M) another object it rests on or is pressed
        against, the holding hand's links touching that same object are part of the grasp
        (a finger pinching a flap laid flat on the parcel is in the parcel's top: real card
        gives). Those links stop pushing that object (as they do the held one) and their
        contact is intended; once the links and the object are apart (after the release
        too), they collide again (`SimWorld.restore_clear`). A hand touching an object its
        held object does not touch is still a collision."""
        assert self.world is not None and self.recorder is not None
        world, robot = self.world, self.recorder.robot
        for name, b in world.bodies.items():
            if not b.holders:
                continue
            held = {h.body for h in world.bodies.values() if h.holders}
            supports = world.nearby(name, HELD_TOLERANCE_M) - held
            for gripper in b.holders:
                links = self.hand_links(robot.grippers[gripper])
                for other in supports:
                    near = [link for link in links
                            if not world.ignored(link, other)
                            and world.within(self.sim.body, link, other, RELEASE_M)]
                    if near:
                        world.ignore(near, world.by_body[other])

    def _held_by_chain(self, chain: str) -> list[str]:
        assert self.world is not None and self.recorder is not None
        gripper = self.recorder.robot.gripper_of(chain)
        return [] if gripper is None else self.world.held_by(gripper)

    def object_collision(self, pair: tuple[str, str], link: int | None) -> None:
        """A robot link or a held object touching an object (B5): event, warning or error."""
        what, obstacle = pair
        side = self.involved(what) if link is not None else None
        primary = side.running.plan if side is not None and side.running is not None else None
        if primary is None and self.running:
            primary = min(self.running.values(), key=lambda r: r.plan.id).plan
        line, col = (primary.line, primary.col) if primary is not None else (1, 1)
        who = side.describe() if side is not None else what
        message = f"collision at t = {self.sim.time:.3f} s between {who} and the object " \
                  f"{obstacle}"
        self.events.append(TraceEvent(self.sim.time, "collision", line, (what, obstacle),
                                      message, object=obstacle))
        diagnostic = Span.point(self.program.file, line, col)
        if self.options.on_collision == "stop":
            self.stopped = RunError(error(diagnostic, "collision", message), None)
            raise self.stopped
        self.warnings.append(warning(diagnostic, "collision", message))

    # --- output ---------------------------------------------------------------------------

    def reached_pose(self, plan: TraceMotion, positions: dict[str, float]
                     ) -> tuple[float, ...] | None:
        if self.recorder is None or not self.recorder.robot.has_tcp(plan.component):
            return None
        try:
            return matrix_to_si(self.tcp(self.recorder, plan.component,
                                         self.info[plan.id].tool, positions))
        except PlanningError:
            return None

    def measured(self, run: _Running, end: float, positions: dict[str, float]) -> TraceMotion:
        motion = super().measured(run, end, positions)
        found = self.samples.get(run.plan.id)
        if found is None:
            return motion
        if found[-1][0] < end - 1e-12:  # the end, measured
            found.append(self._sample(run.plan, positions))
        return attrs.evolve(motion, samples=tuple(found))

    def trace(self) -> Trace:
        """The physics trace so far (running motions cut at the current time)."""
        rec = self.recorder
        assert rec is not None and self.world is not None
        positions, _ = self.sim.joint_state()
        motions = dict(self.finished)
        for run in self.running.values():
            motions[run.plan.id] = self.measured(run, self.sim.time, positions)
        ordered = tuple(motions[i] for i in sorted(motions))
        syncs = tuple(_measured_sync(s, ordered) for s in rec.syncs)
        planned = [e for e in rec.events if e.kind not in WORLD_KINDS]
        events = sorted([*planned, *self.events], key=lambda e: e.time)
        return Trace(self.program.robot, "physics", max((m.end for m in ordered), default=0.0),
                     ordered, syncs, tuple(events), None, self.world.trace_objects())


__all__ = ["DEFAULT_CONTACT_FORCE_N", "MotionInfo", "OnlineExecution"]
