"""Simulation benchmark: simulated seconds per wall-clock second of the PyBullet back end.

The program (default `examples/handover.rdsl`, YuMi) is checked and lowered once, then run
`--repeat` times headless (DIRECT), without recording and without a progress bar, exactly as
`rdsl run` runs it (`PyBulletBackend.run`: plan with the `model` time model, then simulate
at the default fixed time step). For each run it measures

- end to end: the makespan of the measured trace over the wall-clock time of the whole run
  (planning, starting PyBullet, loading the robot, simulating);
- simulation only: the makespan over the wall-clock time of the simulation (the same run's
  plan handed to `executor.simulate`);
- CPU: the same ratio over the process's CPU time, which is what the figure would be on an
  otherwise idle machine (wall-clock time also counts waiting for a shared core).

It prints each run and the best and median figures; the goal is at least 50x real time.
`--time-step` runs at another fixed time step than the default (1/240 s), to show the
trade-off between step rate and speed.
Run: `python bench/sim_bench.py [--program FILE] [--robot yumi|panda] [--repeat 5]
[--time-step SECONDS]`.
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from collections.abc import Sequence
from pathlib import Path

import attrs

from rdsl.backends.planning.model_planner import model_planner_for
from rdsl.backends.pybullet.executor import ExecutorSettings, execute, simulate
from rdsl.backends.pybullet.simulator import TIME_STEP, SimulationConfig
from rdsl.backends.registry import RunOptions
from rdsl.backends.trace.runner import run_trace
from rdsl.ir.program import Program
from rdsl.robots.library import load_robot
from rdsl.robots.model import RobotModel
from rdsl.running import compile_program

ROOT = Path(__file__).resolve().parent.parent
GOAL = 50.0


@attrs.frozen
class Measurement:
    """One run: simulated seconds, and the seconds it took (wall end to end, wall of the
    simulation alone, CPU of the simulation alone)."""

    simulated: float
    wall_total: float
    wall_simulation: float
    cpu_simulation: float

    @property
    def end_to_end(self) -> float:
        return self.simulated / self.wall_total

    @property
    def simulation_only(self) -> float:
        return self.simulated / self.wall_simulation

    @property
    def cpu(self) -> float:
        return self.simulated / self.cpu_simulation


def settings_for(time_step: float) -> ExecutorSettings:
    """The back end's settings at another time step (collisions still checked at ~60 Hz)."""
    return ExecutorSettings(collision_every=max(1, round(1 / 60 / time_step)),
                            simulation=SimulationConfig(time_step=time_step))


def measure(program: Program, model: RobotModel, settings: ExecutorSettings) -> Measurement:
    """Run once end to end, then simulate the same plan alone, timing both."""
    options = RunOptions()
    start = time.perf_counter()
    trace = execute(program, model, options, settings).trace
    wall_total = time.perf_counter() - start
    planner = model_planner_for(model)
    plan = run_trace(program, planner, options.max_time, start_joints=planner.start).trace
    wall0, cpu0 = time.perf_counter(), time.process_time()
    simulated = simulate(program, model, plan, planner, options, settings).result.trace
    wall_simulation, cpu_simulation = time.perf_counter() - wall0, time.process_time() - cpu0
    assert abs(simulated.makespan - trace.makespan) < 1e-9, "the simulation is deterministic"
    return Measurement(trace.makespan, wall_total, wall_simulation, cpu_simulation)


def report(name: str, runs: Sequence[Measurement], time_step: float) -> str:
    lines = [f"{name}: {runs[0].simulated:.3f} s simulated per run at a time step of "
             f"1/{1 / time_step:g} s, {len(runs)} runs"]
    for i, m in enumerate(runs, 1):
        lines.append(f"  run {i}: end to end {m.end_to_end:6.1f}x  simulation only "
                     f"{m.simulation_only:6.1f}x  CPU {m.cpu:6.1f}x real time")
    for label, values in (("end to end", [m.end_to_end for m in runs]),
                          ("simulation only", [m.simulation_only for m in runs]),
                          ("CPU (simulation)", [m.cpu for m in runs])):
        lines.append(f"{label:>17}: best {max(values):6.1f}x, median "
                     f"{statistics.median(values):6.1f}x real time")
    best = max(m.end_to_end for m in runs)
    verdict = "meets" if best >= GOAL else "misses"
    lines.append(f"simulated seconds per wall-clock second (end to end, best): {best:.1f} "
                 f"({verdict} the goal of {GOAL:g}x)")
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--program", type=Path, default=ROOT / "examples" / "handover.rdsl")
    parser.add_argument("--robot", default="yumi", choices=("yumi", "panda"))
    parser.add_argument("--repeat", type=int, default=5)
    parser.add_argument("--time-step", type=float, default=TIME_STEP)
    args = parser.parse_args(argv)
    settings = settings_for(args.time_step)
    model = load_robot(args.robot)
    _, program = compile_program(args.program, model)
    if program is None:
        print(f"{args.program}: the program has errors", file=sys.stderr)
        return 1
    measure(program, model, settings)  # warm up: imports, caches
    runs = [measure(program, model, settings) for _ in range(max(args.repeat, 1))]
    print(report(args.program.name, runs, args.time_step))
    return 0


if __name__ == "__main__":
    sys.exit(main())
