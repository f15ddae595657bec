"""The trace back end as a registry entry: the reference interpreter with a time model."""

from __future__ import annotations

from pathlib import Path

from rdsl.backends.planning.planner import MotionPlanner, unit_planner_for
from rdsl.backends.registry import BuildOptions, BuildUnsupported, RunOptions
from rdsl.backends.result import RunResult
from rdsl.backends.trace.runner import run_trace
from rdsl.ir.program import Program
from rdsl.robots.model import RobotModel


def planner_for(model: RobotModel, time_model: str,
                start_state: str | None = None) -> MotionPlanner:
    """`unit`: every motion takes 1 s; `model`: the planned trajectory duration (ruckig).
    Both solve Cartesian targets by IK, the redundant joints pulled toward `start_state`."""
    if time_model == "unit":
        return unit_planner_for(model, start_state)
    from rdsl.backends.planning.model_planner import model_planner_for

    return model_planner_for(model, start_state)


class TraceBackend:
    name = "trace"

    def run(self, program: Program, model: RobotModel, options: RunOptions) -> RunResult:
        planner = planner_for(model, options.time_model, options.start_state)
        start = model.start_configuration(options.start_state)
        return run_trace(program, planner, options.max_time, start_joints=start, robot=model)

    def build(self, program: Program, model: RobotModel, out_dir: Path,
              options: BuildOptions) -> RunResult | None:
        raise BuildUnsupported("the trace back end builds nothing; use rdsl run --backend "
                               "trace --trace OUT.json, or build --backend cpp|pybullet")
