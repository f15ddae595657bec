"""Motion benchmark: Part B motions tracked in PyBullet in joint space (issue 12).

The motions are planned by the trace model's `model` planner (IK at the samples of the TCP
path, B3/B4), refined where a joint moves more than 2 degrees between two samples
(`rdsl.backends.pybullet.refine`) and timed by `rdsl.backends.pybullet.paths`; a real
PyBullet simulation of the YuMi (`simulator.Simulation`, the back end's position controller
at 1/240 s) tracks the timed joint path, and the TCP is measured by forward kinematics of
the simulated joints after every step. It prints

- paths: the worst deviation from the ideal straight path over `--lines` random feasible
  moveLinear motions per arm, and from the ideal circle arc over as many random feasible
  moveArc motions per arm (random start poses in front of the robot, tool down; random
  ends 5-25 cm away, turned up to 30 degrees; arcs bulging 2-8 cm), for the timed path
  itself at 5 ms intervals and as simulated at every step;
- follows: the worst follower error, position and angle of pose(S) against pose(M)·X at
  every step, over `--follows` random motions of the left arm (lines and arcs) followed by
  the right arm (X fixed at the start, the arms 10-30 cm apart);
- vias: the worst distance at which random two-via moveVia motions pass their vias, the
  lowest joint speed there, and how far the TCP strays from the planner's path (the FK of
  the joint-space polyline through the vias);
- together: the start and end skew, in simulation steps, of steps of two motions (one per
  arm, different durations) time-scaled to the longest (`paths.together`); a start is the
  first step at which a joint has moved at all (1e-9 rad), an end the first step, once the
  paths have ended, with every joint within 1e-4 rad of the target (and, as the executor
  takes a motion as finished, also slower than 0.01 rad/s: `path_checks.finished_step`);
- speed: both arms moving lines together, tracked (sampling the paths, commanding, stepping)
  as simulated seconds per wall-clock second, and as a fraction of bare
  `stepSimulation` of the same bodies (motors on, same step) timed in the same run.

- world (`--world`, on by default): contact overshoot at three approach speeds and the speed
  of the handover and of Stenmark programs with objects, end to end, as `bench/world_bench.py`
  (the executor's bench, wt-pybworld) measures them: its functions, run from here.

Run: `python bench/motion_bench.py [--lines 200] [--follows 100] [--vias 50] [--seed 1]`.
"""

from __future__ import annotations

import argparse
import math
import sys
import time
from collections.abc import Sequence
from pathlib import Path

import attrs
import numpy as np

from rdsl.backends.planning.model_planner import ModelPlanner, model_planner_for
from rdsl.backends.planning.paths import CartesianPath, arc_path, joint_line, straight_path
from rdsl.backends.planning.planner import PlannedMotion, PlanningError, PlanRequest
from rdsl.backends.pybullet.path_checks import (
    Motion,
    closest_approach,
    distance_from_path,
    finished_step,
    pose_error,
    track,
)
from rdsl.backends.pybullet.paths import (
    MotionLimits,
    motion_limits,
    timed_follow,
    timed_path,
    timed_via,
    together,
)
from rdsl.backends.pybullet.refine import refine_follow, refine_path
from rdsl.backends.pybullet.simulator import Simulation, pybullet
from rdsl.ir.poses import Matrix, cvector_to_matrix, matrix_to_cvector
from rdsl.ir.vectors import CVectorValue
from rdsl.robots.library import load_robot
from rdsl.robots.model import RobotModel

ARMS = ("left_arm", "right_arm")
DENSE_DT = 0.005
"""Seconds between two checks of the timed path itself (before simulation)."""
MOVED = 1e-9
"""A joint further than this from where it was reset (rad) has started moving (an arm at
rest under its motors does not move at all: the start is the first step that moves it)."""


def cvector(pose: Matrix) -> CVectorValue:
    return CVectorValue(matrix_to_cvector(pose))


@attrs.define
class Bench:
    """The robot, its planner and one simulation, shared by every measurement."""

    model: RobotModel
    planner: ModelPlanner
    sim: Simulation
    rng: np.random.Generator
    start: dict[str, float]

    def joints(self, arm: str) -> tuple[str, ...]:
        return tuple(self.model.groups[arm].joints)

    def limits(self, arm: str, kind: str) -> MotionLimits:
        return motion_limits(self.model, self.joints(arm), kind)

    def plan(self, arm: str, kind: str, start: Sequence[float], target: Matrix | None,
             **fields: object) -> PlannedMotion:
        request = PlanRequest(arm, kind, self.joints(arm), tuple(start),  # type: ignore[arg-type]
                              None if target is None else cvector(target), **fields)  # type: ignore[arg-type]
        return self.planner.plan(request)

    def random_start(self, arm: str) -> tuple[tuple[float, ...], Matrix]:
        """Joints and TCP pose of a random reachable pose of the arm, tool down."""
        side = 1.0 if arm == "left_arm" else -1.0
        while True:
            x, y, z = (self.rng.uniform(0.30, 0.50), side * self.rng.uniform(0.08, 0.35),
                       self.rng.uniform(0.08, 0.35))
            yaw = side * 90.0 + self.rng.uniform(-30.0, 30.0)
            pose = cvector_to_matrix((x, y, z, 180.0, self.rng.uniform(-15.0, 15.0), yaw))
            home = tuple(self.start[j] for j in self.joints(arm))
            try:
                planned = self.plan(arm, "moveTo", home, pose)
            except PlanningError:
                continue
            assert planned.target_joints is not None
            return planned.target_joints, pose

    def random_end(self, pose: Matrix, low: float = 0.05, high: float = 0.25,
                   turn: float = 30.0) -> Matrix:
        """A pose `low`-`high` m from `pose` in a random direction, turned up to `turn` deg."""
        direction = self.rng.normal(size=3)
        direction /= np.linalg.norm(direction)
        end = pose.copy()
        end[:3, 3] += direction * self.rng.uniform(low, high)
        axis = self.rng.normal(size=3)
        axis /= np.linalg.norm(axis)
        angle = math.radians(self.rng.uniform(0.0, turn))
        import pinocchio as pin

        end[:3, :3] = pin.exp3(axis * angle) @ pose[:3, :3]
        return end

    def feasible(self, arm: str, kind: str) -> tuple[PlannedMotion, tuple[float, ...],
                                                     CartesianPath]:
        """A random feasible moveLinear or moveArc of the arm: the plan, its start joints and
        the ideal path."""
        while True:
            start, pose = self.random_start(arm)
            end = self.random_end(pose)
            try:
                if kind == "moveLinear":
                    planned = self.plan(arm, kind, start, end)
                    ideal = straight_path(pose, end)
                else:
                    middle = 0.5 * (pose[:3, 3] + end[:3, 3])
                    chord = end[:3, 3] - pose[:3, 3]
                    side = np.cross(chord, self.rng.normal(size=3))
                    side /= np.linalg.norm(side)
                    via = middle + side * self.rng.uniform(0.02, 0.08)
                    planned = self.plan(arm, kind, start, end,
                                        vias=(CVectorValue((*via, 0.0, 0.0, 0.0)),))
                    ideal = arc_path(pose, via, end)
            except PlanningError:
                continue
            return planned, start, ideal

    def reset(self, values: dict[str, tuple[float, ...]]) -> None:
        """The simulation at the start state with the arms' joints at `values`."""
        state = dict(self.start)
        for arm, q in values.items():
            state.update(zip(self.joints(arm), q, strict=True))
        self.sim.reset(state)


def paths(bench: Bench, count: int) -> list[str]:
    """Worst deviation from the ideal straight and arc paths, timed and simulated."""
    lines = []
    for kind in ("moveLinear", "moveArc"):
        for arm in ARMS:
            kin = bench.planner.kinematics(arm)
            worst_timed = worst_sim = 0.0
            durations = []
            for _ in range(count):
                planned, start, ideal = bench.feasible(arm, kind)
                assert planned.joint_path is not None and planned.tcp_path is not None
                joint_path, tcp_path = refine_path(kin, planned.joint_path, planned.tcp_path)
                timed = timed_path(joint_path, tcp_path, bench.limits(arm, kind))
                durations.append(timed.duration)
                for t in np.arange(0.0, timed.duration + DENSE_DT, DENSE_DT):
                    worst_timed = max(worst_timed, distance_from_path(
                        ideal, kin.fk(timed.sample(float(t))[0])[:3, 3]))
                bench.reset({arm: start})
                tracked = track(bench.sim, [Motion(bench.joints(arm), timed)], extra=0.05)
                for q in tracked.positions[0]:
                    worst_sim = max(worst_sim, distance_from_path(ideal, kin.fk(q)[:3, 3]))
            lines.append(f"  {kind:<10} {arm:<9}: worst deviation {worst_timed * 1000:6.3f} mm "
                         f"timed, {worst_sim * 1000:6.3f} mm simulated over {count} paths "
                         f"(durations {min(durations):.2f}-{max(durations):.2f} s)")
    return lines


def follows(bench: Bench, count: int) -> list[str]:
    """Worst follower error against pose(M)·X at every step (left master, right follower)."""
    master, follower = ARMS
    kin_m, kin_s = (bench.planner.kinematics(a) for a in ARMS)
    worst_p = worst_a = timed_p = timed_a = sampled_p = 0.0
    done = 0
    while done < count:
        start_m, pose_m = bench.random_start(master)
        pose_s = pose_m.copy()
        pose_s[1, 3] -= bench.rng.uniform(0.10, 0.30)
        pose_s[:3, :3] = cvector_to_matrix((0, 0, 0, 180.0, 0.0, -90.0))[:3, :3]
        home = tuple(bench.start[j] for j in bench.joints(follower))
        try:
            placed = bench.plan(follower, "moveTo", home, pose_s)
            assert placed.target_joints is not None
            start_s = placed.target_joints
            offset = np.linalg.inv(kin_m.fk(start_m)) @ kin_s.fk(start_s)
            end = bench.random_end(pose_m, 0.03, 0.15, 15.0)
            kind = "moveLinear" if done % 2 == 0 else "moveArc"
            fields: dict[str, object] = {}
            if kind == "moveArc":
                via = 0.5 * (pose_m[:3, 3] + end[:3, 3]) + np.array([0.0, 0.0, 0.03])
                fields["vias"] = (CVectorValue((*via, 0.0, 0.0, 0.0)),)
            planned_m = bench.plan(master, kind, start_m, end, **fields)
            planned_s = bench.plan(follower, "follow", start_s, None,
                                   master_path=planned_m.tcp_path, offset=offset,
                                   master_duration=planned_m.duration)
        except PlanningError:
            continue
        assert planned_m.joint_path is not None and planned_s.joint_path is not None
        assert planned_m.tcp_path is not None
        path_m, tcp_m, path_s, tcp_s = refine_follow(kin_m, planned_m.joint_path,
                                                     planned_m.tcp_path, kin_s,
                                                     planned_s.joint_path, offset)
        timed_m, timed_s = timed_follow(path_m, tcp_m, bench.limits(master, kind),
                                        path_s, tcp_s, bench.limits(follower, "follow"))
        for qm, qs in zip(planned_m.joint_path, planned_s.joint_path, strict=True):
            sampled_p = max(sampled_p, pose_error(kin_s.fk(qs), kin_m.fk(qm) @ offset)[0])
        for t in np.arange(0.0, timed_m.duration + DENSE_DT, DENSE_DT):
            p, a = pose_error(kin_s.fk(timed_s.sample(float(t))[0]),
                              kin_m.fk(timed_m.sample(float(t))[0]) @ offset)
            timed_p, timed_a = max(timed_p, p), max(timed_a, a)
        bench.reset({master: start_m, follower: start_s})
        tracked = track(bench.sim, [Motion(bench.joints(master), timed_m),
                                    Motion(bench.joints(follower), timed_s)], extra=0.05)
        for qm, qs in zip(*tracked.positions, strict=True):
            p, a = pose_error(kin_s.fk(qs), kin_m.fk(qm) @ offset)
            worst_p, worst_a = max(worst_p, p), max(worst_a, a)
        done += 1
    return [f"  follows: worst follower error {timed_p * 1000:.3f} mm, "
            f"{math.degrees(timed_a):.3f} deg timed; {worst_p * 1000:.3f} mm, "
            f"{math.degrees(worst_a):.3f} deg simulated over {count} motions (at the "
            f"planner's samples, its IK solutions: up to {sampled_p * 1000:.3f} mm)"]


def vias(bench: Bench, count: int) -> list[str]:
    """moveVia: worst distance from the vias where they are passed, lowest speed there."""
    arm = "left_arm"
    kin = bench.planner.kinematics(arm)
    worst = worst_sim = worst_away = through = stopping = 0.0
    slowest = math.inf
    stops = 0
    done = 0
    while done < count:
        start, pose = bench.random_start(arm)
        first = bench.random_end(pose, 0.05, 0.15, 20.0)
        second = bench.random_end(first, 0.05, 0.15, 20.0)
        end = bench.random_end(second, 0.05, 0.15, 20.0)
        try:
            planned = bench.plan(arm, "moveVia", start, end,
                                 vias=(cvector(first), cvector(second)))
        except PlanningError:
            continue
        assert planned.joint_path is not None and planned.tcp_path is not None
        timed = timed_via(planned.joint_path, planned.tcp_path, planned.via_poses,
                          bench.limits(arm, "moveVia"), kin.fk)
        planned_tcp = np.array([p[:3, 3] for p in planned.tcp_path])
        for t in np.arange(0.0, timed.duration, DENSE_DT):
            away = closest_approach(planned_tcp, kin.fk(timed.sample(float(t))[0])[:3, 3])
            worst_away = max(worst_away, away)
        stretches = [joint_line(a, b) for a, b in zip(timed.waypoints, timed.waypoints[1:],
                                                      strict=False)]
        through += timed.duration
        stopping += sum(timed_path(q, [kin.fk(v) for v in q], bench.limits(arm, "moveVia"))
                        .duration for q in stretches)
        for t_via, via in zip(timed.via_times, (first, second), strict=True):
            position, velocity = timed.sample(t_via)
            worst = max(worst, float(np.linalg.norm(kin.fk(position)[:3, 3] - via[:3, 3])))
            speed = float(np.abs(velocity).max())
            slowest = min(slowest, speed)
            stops += speed < 1e-9
        bench.reset({arm: start})
        tracked = track(bench.sim, [Motion(bench.joints(arm), timed)], extra=0.05)
        tcp = np.array([kin.fk(q)[:3, 3] for q in tracked.positions[0]])
        for via in (first, second):
            worst_sim = max(worst_sim, closest_approach(tcp, via[:3, 3]))
        done += 1
    return [f"  moveVia: vias passed within {worst * 1000:.3f} mm timed, "
            f"{worst_sim * 1000:.3f} mm simulated (between steps), over {count} motions of "
            f"two vias; lowest fastest-joint speed at a via {slowest:.3f} rad/s "
            f"({stops} stops); the TCP at most {worst_away * 1000:.1f} mm from the planned "
            f"path; {through / stopping:.2f} of the time of stopping at the vias"]


def together_skew(bench: Bench, count: int) -> list[str]:
    """Start and end skew (steps) of together steps of a line per arm."""
    worst_start = worst_end = worst_settled = 0
    unsynchronised = 0
    for _ in range(count):
        plans = {arm: bench.feasible(arm, "moveLinear") for arm in ARMS}
        timed = {arm: timed_path(p.joint_path or (), p.tcp_path, bench.limits(arm, "moveLinear"))
                 for arm, (p, _, _) in plans.items()}
        scaled = together(list(timed.values()))
        bench.reset({arm: start for arm, (_, start, _) in plans.items()})
        tracked = track(bench.sim, [Motion(bench.joints(arm), path)
                                    for arm, path in zip(ARMS, scaled, strict=True)],
                        extra=0.3)
        starts, ends, settled = [], [], []
        end_step = math.ceil(scaled[0].duration / bench.sim.config.time_step - 1e-9) - 1
        for arm, positions, velocities in zip(ARMS, tracked.positions, tracked.velocities,
                                              strict=True):
            first = np.asarray(plans[arm][1])
            moved = np.flatnonzero(np.abs(positions - first).max(axis=1) > MOVED)
            starts.append(int(moved[0]) if len(moved) else 0)
            target = timed[arm].target
            ends.append(finished_step(positions, velocities, target, end_step, math.inf))
            settled.append(finished_step(positions, velocities, target, end_step))
        worst_start = max(worst_start, max(starts) - min(starts))
        worst_end = max(worst_end, max(ends) - min(ends))
        worst_settled = max(worst_settled, max(settled) - min(settled))
        durations = [p.duration for p in timed.values()]
        unsynchronised = max(unsynchronised, round(abs(durations[0] - durations[1])
                                                   / bench.sim.config.time_step))
    return [f"  together: over {count} steps of two lines, start skew at most {worst_start} "
            f"step(s), end skew at most {worst_end} step(s) (within 1e-4 rad of the target), "
            f"{worst_settled} step(s) with the executor's 0.01 rad/s settle criterion too "
            f"(unscaled the ends would be up to {unsynchronised} steps apart)"]


def speed(bench: Bench, count: int, repeat: int = 3) -> list[str]:
    """Both arms tracking lines together vs bare stepSimulation of the same bodies: each
    measured `repeat` times, alternately, the best of each kept (the machine is shared)."""
    motions = []
    for _ in range(count):
        plans = {arm: bench.feasible(arm, "moveLinear") for arm in ARMS}
        scaled = together([timed_path(p.joint_path or (), p.tcp_path,
                                      bench.limits(arm, "moveLinear"))
                           for arm, (p, _, _) in plans.items()])
        motions.append(({arm: start for arm, (_, start, _) in plans.items()},
                        [Motion(bench.joints(arm), path)
                         for arm, path in zip(ARMS, scaled, strict=True)]))
    client = bench.sim.client
    best_tracked = best_bare = best_commanding = math.inf
    steps = 0
    for _ in range(repeat):
        wall, commanding, steps = 0.0, 0.0, 0
        for start, pair in motions:
            bench.reset(start)
            tracked = track(bench.sim, pair, record=False)
            wall += tracked.wall
            commanding += tracked.commanding
            steps += tracked.steps
        best_commanding = min(best_commanding, commanding)
        begin = time.perf_counter()
        for _ in range(steps):
            pybullet.stepSimulation(physicsClientId=client)
        best_bare = min(best_bare, time.perf_counter() - begin)
        best_tracked = min(best_tracked, wall)
    simulated = steps * bench.sim.config.time_step
    tracked_rate, bare_rate = simulated / best_tracked, simulated / best_bare
    return [f"  speed: tracking both arms {tracked_rate:.1f}x real time "
            f"({best_tracked / steps * 1e6:.1f} us a step), bare stepSimulation of the same "
            f"bodies {bare_rate:.1f}x ({best_bare / steps * 1e6:.1f} us a step): "
            f"{tracked_rate / bare_rate:.2f} of bare stepping ({steps} steps, best of "
            f"{repeat}); of a tracked step, sampling the paths and commanding take "
            f"{best_commanding / steps * 1e6:.1f} us"]


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--lines", type=int, default=200)
    parser.add_argument("--follows", type=int, default=100)
    parser.add_argument("--vias", type=int, default=50)
    parser.add_argument("--together", type=int, default=50)
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--world", default="bagge,WorkspaceMajLego,give",
                        help="Stenmark programs for the world figures ('' for none)")
    args = parser.parse_args(argv)
    model = load_robot("yumi")
    planner = model_planner_for(model)
    with Simulation(model) as sim:
        bench = Bench(model, planner, sim, np.random.default_rng(args.seed),
                      model.start_configuration())
        print("motion bench (YuMi, PyBullet at 1/240 s, joint-space tracking of timed paths)")
        parts = ((paths, args.lines), (follows, args.follows), (vias, args.vias),
                 (together_skew, args.together), (speed, args.together))
        for part, count in parts:
            if count > 0:
                print("\n".join(part(bench, count)), flush=True)
    if args.world:
        print("\n".join("  " + line for line in world(model, args.world.split(","))))
    return 0


def world(model: RobotModel, programs: Sequence[str]) -> list[str]:
    """The executor's figures (bench/world_bench.py, next to this file)."""
    import world_bench  # the bench folder is the script's (sys.path[0])

    root = Path(__file__).resolve().parent.parent
    lines = world_bench.contact(model)
    lines.append(world_bench.speed(model, "handover", root / "examples" / "handover.rdsl", 2))
    for name in programs:
        lines.append(world_bench.speed(model, name, root / "examples" / "stenmark"
                                       / f"{name}.rdsl", 2))
    return lines


if __name__ == "__main__":
    sys.exit(main())
