"""IK benchmark: rdsl's pinocchio IK against `pybullet.calculateInverseKinematics`.

For each arm, N random reachable targets (the TCP pose, by pinocchio FK, of configurations
drawn uniformly within the joint limits from a seeded generator) are solved

- by `rdsl.robots.kinematics.ChainKinematics.ik`, seeded (a) with the robot's start state
  (`home` for the YuMi, `ready` for the Panda) and (b) near the answer: the configuration
  that produced the target plus Gaussian noise (sigma 0.1 rad), clamped into the limits, as
  when a program's previous target seeds the next one; `rest` is the start state;
- by PyBullet's IK (DIRECT), from the same two seeds (set with resetJointState), with its
  own options, in two variants: `pybullet` (DLS solver, 200 iterations, residual threshold
  1e-6) and `pybullet-ns` (the same plus its null-space options: joint limits, ranges and
  the start state as rest pose, the only way to make it respect limits).

Every answer is judged the same way, by pinocchio FK of the returned joints (checked equal
to PyBullet's FK in tests/robots/test_fk_pybullet.py): success is position error < 0.1 mm,
orientation error < 0.1 degree and every joint within its limits. Times are wall-clock per
call. Run: `python bench/ik_bench.py [--n 1000] [--seed 0] [--robots yumi,panda]`.
"""

from __future__ import annotations

import argparse
import math
import statistics
import sys
import time
from collections.abc import Callable, Sequence

import attrs
import numpy as np
import pinocchio as pin
import pybullet

from rdsl.robots.kinematics import (
    ORIENTATION_TOLERANCE_RAD,
    POSITION_TOLERANCE_M,
    ChainKinematics,
    FloatArray,
)
from rdsl.robots.library import load_robot
from rdsl.robots.model import RobotModel

ARMS: dict[str, tuple[str, ...]] = {"yumi": ("left_arm", "right_arm"), "panda": ("panda_arm",)}
NEAR_SIGMA_RAD = 0.1

Solver = Callable[[FloatArray, FloatArray], FloatArray]


@attrs.frozen
class Row:
    """One line of the result table."""

    arm: str
    solver: str
    seed: str
    n: int
    success: float
    mean_position_mm: float
    max_position_mm: float
    mean_orientation_deg: float
    max_orientation_deg: float
    median_ms: float
    mean_ms: float


def _judge(kin: ChainKinematics, q: FloatArray, target: FloatArray) -> tuple[float, float, bool]:
    reached = kin.fk(q)
    position = float(np.linalg.norm(reached[:3, 3] - target[:3, 3]))
    angle = float(np.linalg.norm(pin.log3(reached[:3, :3].T @ target[:3, :3])))
    inside = bool(np.all(q >= kin.lower - 1e-9) and np.all(q <= kin.upper + 1e-9))
    ok = position < POSITION_TOLERANCE_M and angle < ORIENTATION_TOLERANCE_RAD and inside
    return position, angle, ok


def _run(
    arm: str, solver: str, seed_name: str, kin: ChainKinematics, solve: Solver,
    targets: Sequence[FloatArray], seeds: Sequence[FloatArray],
) -> Row:
    positions, angles, times, successes = [], [], [], 0
    for target, seed in zip(targets, seeds, strict=True):
        t0 = time.perf_counter()
        q = solve(target, seed)
        times.append(time.perf_counter() - t0)
        position, angle, ok = _judge(kin, q, target)
        positions.append(position)
        angles.append(angle)
        successes += ok
    n = len(targets)
    return Row(arm, solver, seed_name, n, successes / n,
               1e3 * statistics.fmean(positions), 1e3 * max(positions),
               math.degrees(statistics.fmean(angles)), math.degrees(max(angles)),
               1e3 * statistics.median(times), 1e3 * statistics.fmean(times))


class _Bullet:
    """PyBullet's IK for one group of one robot, in its own DIRECT client."""

    def __init__(self, robot: RobotModel, kin: ChainKinematics, rest: FloatArray) -> None:
        self.client = pybullet.connect(pybullet.DIRECT)
        self.body = pybullet.loadURDF(robot.urdf_path, useFixedBase=True,
                                      physicsClientId=self.client)
        index: dict[str, int] = {}
        movable: list[int] = []
        for i in range(pybullet.getNumJoints(self.body, physicsClientId=self.client)):
            info = pybullet.getJointInfo(self.body, i, physicsClientId=self.client)
            index[info[1].decode()] = i
            index["link:" + info[12].decode()] = i
            if info[2] != pybullet.JOINT_FIXED:
                movable.append(i)
        self.joint_index = [index[j] for j in kin.joint_names]
        self.tcp = index["link:" + kin.tcp_link]
        # calculateInverseKinematics works on every movable joint, in joint-index order.
        position = {i: k for k, i in enumerate(movable)}
        self.columns = [position[i] for i in self.joint_index]
        start = robot.start_configuration()
        names = {i: n for n, i in index.items() if not n.startswith("link:")}
        lower, upper, rests = [], [], []
        for i in movable:
            j = robot.joints[names[i]]
            lower.append(j.lower)
            upper.append(j.upper)
            rests.append(start.get(j.name, 0.0))
        for col, value in zip(self.columns, rest, strict=True):
            rests[col] = float(value)
        self.lower, self.upper, self.rests = lower, upper, rests
        self.ranges = [u - lo for lo, u in zip(lower, upper, strict=True)]

    def solve(self, target: FloatArray, seed: FloatArray) -> FloatArray:
        """Plain DLS from `seed`."""
        return self._solve(target, seed, null_space=False)

    def solve_null_space(self, target: FloatArray, seed: FloatArray) -> FloatArray:
        """DLS from `seed` with PyBullet's null-space options (limits, ranges, rest pose)."""
        return self._solve(target, seed, null_space=True)

    def _solve(self, target: FloatArray, seed: FloatArray, null_space: bool) -> FloatArray:
        for i, value in zip(self.joint_index, seed, strict=True):
            pybullet.resetJointState(self.body, i, float(value), physicsClientId=self.client)
        x, y, z, w = (float(c) for c in pin.Quaternion(target[:3, :3]).coeffs())
        options: dict[str, object] = {}
        if null_space:
            options = {"lowerLimits": self.lower, "upperLimits": self.upper,
                       "jointRanges": self.ranges, "restPoses": self.rests}
        result = pybullet.calculateInverseKinematics(
            self.body, self.tcp, target[:3, 3].tolist(), [x, y, z, w],
            maxNumIterations=200, residualThreshold=1e-6, physicsClientId=self.client,
            **options,
        )
        return np.array([result[c] for c in self.columns])

    def close(self) -> None:
        pybullet.disconnect(self.client)


def bench_arm(robot: RobotModel, group: str, n: int, rng: np.random.Generator) -> list[Row]:
    kin = ChainKinematics(robot, group)
    start_values = robot.start_configuration()
    start = np.array([start_values[j] for j in kin.joint_names])
    truths = [rng.uniform(kin.lower, kin.upper) for _ in range(n)]
    targets = [kin.fk(q) for q in truths]
    near = [kin.clamp(q + rng.normal(0.0, NEAR_SIGMA_RAD, kin.dof)) for q in truths]
    starts = [start] * n
    ours: Solver = lambda target, seed: kin.ik(target, seed, start).q  # noqa: E731
    bullet = _Bullet(robot, kin, start)
    try:
        label = f"{robot.name}.{group}"
        return [
            _run(label, "rdsl", "start", kin, ours, targets, starts),
            _run(label, "rdsl", "near", kin, ours, targets, near),
            _run(label, "pybullet", "start", kin, bullet.solve, targets, starts),
            _run(label, "pybullet", "near", kin, bullet.solve, targets, near),
            _run(label, "pybullet-ns", "start", kin, bullet.solve_null_space, targets, starts),
            _run(label, "pybullet-ns", "near", kin, bullet.solve_null_space, targets, near),
        ]
    finally:
        bullet.close()


def render(rows: Sequence[Row]) -> str:
    head = ("arm", "solver", "seed", "n", "success", "pos mean mm", "pos max mm",
            "ori mean deg", "ori max deg", "median ms", "mean ms")
    body = [(r.arm, r.solver, r.seed, str(r.n), f"{100 * r.success:.1f}%",
             f"{r.mean_position_mm:.4f}", f"{r.max_position_mm:.3g}",
             f"{r.mean_orientation_deg:.4f}", f"{r.max_orientation_deg:.3g}",
             f"{r.median_ms:.3f}", f"{r.mean_ms:.3f}") for r in rows]
    widths = [max(len(row[i]) for row in (head, *body)) for i in range(len(head))]
    line = lambda cells: "  ".join(c.rjust(w) for c, w in zip(cells, widths, strict=True))  # noqa: E731
    rule = "  ".join("-" * w for w in widths)
    return "\n".join([line(head), rule, *(line(b) for b in body)])


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=1000, help="targets per arm (default 1000)")
    parser.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    parser.add_argument("--robots", default="yumi", help="comma-separated: yumi,panda")
    args = parser.parse_args(argv)
    rng = np.random.default_rng(args.seed)
    rows: list[Row] = []
    for name in args.robots.split(","):
        robot = load_robot(name)
        for group in ARMS[name]:
            rows.extend(bench_arm(robot, group, args.n, rng))
    print(f"IK benchmark: {args.n} random reachable targets per arm, seed {args.seed}; "
          f"success = position < {POSITION_TOLERANCE_M * 1e3:g} mm, orientation < "
          f"{math.degrees(ORIENTATION_TOLERANCE_RAD):g} deg, joints within limits; "
          f"'near' = true joints + N(0, {NEAR_SIGMA_RAD} rad)")
    print(render(rows))
    ours = [r for r in rows if r.solver == "rdsl"]
    goal = all(r.success >= 0.995 and r.median_ms < 0.5 for r in ours)
    print(f"goal (rdsl: success >= 99.5 %, median < 0.5 ms, both seeds): "
          f"{'met' if goal else 'NOT met'}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
