"""World benchmark: Part B programs run online in PyBullet (issue 12, the executor's half).

Prints
- contact: how far the TCP went past the first touch before a contactMove stopped on its
  force (5 N), pressing the closed hand down onto a fixed block at three approach speeds
  (`setSpeed` 1, 0.5, 0.25 of the 5 cm/s approach speed), with the measured force;
- speed: the handover example (Part A) and Stenmark programs with objects and Cartesian
  moves, end to end (`PyBulletBackend.run`, set-up included, program already checked), as
  simulated seconds per wall-clock second and as a fraction of bare `stepSimulation` of the
  same bodies (the robot with its motors on and the program's objects, same step) timed in
  the same run: the limit of this design.

Run: `python bench/world_bench.py [--programs bagge,WorkspaceMajLego] [--repeat 2]`.
"""

from __future__ import annotations

import argparse
import re
import sys
import tempfile
import time
from collections.abc import Sequence
from pathlib import Path

from rdsl.backends.pybullet.simulator import Simulation
from rdsl.backends.pybullet.world import SimWorld
from rdsl.backends.registry import RunOptions, get_backend
from rdsl.ir.program import Program
from rdsl.robots.library import load_robot
from rdsl.robots.model import RobotModel
from rdsl.running import compile_program

ROOT = Path(__file__).resolve().parents[1]
PRESS = """left_arm is Arm
Object block = fixedBox([0.40, 0.15, 0.03, 0, 0, 0], 0.06, 0.06, 0.06)
left_gripper.close()
left_arm.moveTo([0.40, 0.15, 0.12, 180, 0, 0])
left_arm.setSpeed({speed})
left_arm.contactMove([0.40, 0.15, 0.02, 180, 0, 0], 5)
"""


def compiled(path: Path, model: RobotModel) -> Program:
    result, program = compile_program(path, model)
    if program is None:
        raise SystemExit(f"{path}: does not check: {result.diagnostics[:1]}")
    return program


def contact(model: RobotModel) -> list[str]:
    lines = []
    with tempfile.TemporaryDirectory() as folder:
        for speed in (1.0, 0.5, 0.25):
            path = Path(folder) / "press.rdsl"
            path.write_text(PRESS.format(speed=speed), encoding="utf-8")
            trace = get_backend("pybullet").run(compiled(path, model), model,
                                                RunOptions(start_state="ready")).trace
            (event,) = [e for e in trace.events if e.kind == "contact"]
            found = re.search(r"([\d.]+) mm past", event.message or "")
            past = float(found.group(1)) if found else float("nan")
            lines.append(f"contact at {5 * speed:.2f} cm/s: {past:.2f} mm past the first "
                         f"touch, {event.force:.1f} N")
    return lines


def bare_step_seconds(model: RobotModel, program: Program, steps: int) -> float:
    """Seconds per bare stepSimulation of the robot (motors on) and the program's objects."""
    with Simulation(model) as sim:
        sim.reset(model.start_configuration())
        SimWorld(sim, program.objects)
        from rdsl.backends.pybullet.simulator import pybullet

        sim.step()  # the motors on, as the executor leaves them
        start = time.perf_counter()
        for _ in range(steps):
            pybullet.stepSimulation(physicsClientId=sim.client)
        return (time.perf_counter() - start) / steps


def speed(model: RobotModel, name: str, path: Path, repeat: int) -> str:
    program = compiled(path, model)
    options = RunOptions(on_collision="warn")
    best = bare = float("inf")
    trace = None
    for _ in range(repeat):  # run and bare stepping in turn, the best of each (a busy machine)
        start = time.perf_counter()
        trace = get_backend("pybullet").run(program, model, options).trace
        best = min(best, time.perf_counter() - start)
        steps = round(trace.makespan * 240)
        bare = min(bare, bare_step_seconds(model, program, max(steps, 240)))
    assert trace is not None
    return (f"{name}: {trace.makespan:.1f} s simulated in {best:.2f} s: "
            f"{trace.makespan / best:.1f}x real time; bare stepping {1 / (240 * bare):.1f}x; "
            f"fraction {steps * bare / best:.2f}")


def main(argv: Sequence[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--programs", default="bagge,WorkspaceMajLego,give")
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args(argv)
    model = load_robot("yumi")
    for line in contact(model):
        print(line)
    print(speed(model, "handover", ROOT / "examples" / "handover.rdsl", args.repeat))
    for name in args.programs.split(","):
        print(speed(model, name, ROOT / "examples" / "stenmark" / f"{name}.rdsl", args.repeat))
    return 0


if __name__ == "__main__":
    sys.exit(main())
