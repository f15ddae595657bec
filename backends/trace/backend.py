"""The trace back end as a registry entry: the reference interpreter with a time model."""

from __future__ import annotations

from rdsl.backends.registry import RunOptions
from rdsl.backends.trace.planner import MotionPlanner, unit_planner_for
from rdsl.backends.trace.runner import TraceResult, run_trace
from rdsl.ir.program import Program
from rdsl.robots.model import RobotModel


def planner_for(model: RobotModel, time_model: str,
                start_state: str | None = None) -> MotionPlanner:
    """`unit`: every motion takes 1 s; `model`: the planned trajectory duration (IK + ruckig,
    the redundant joints pulled toward `start_state`)."""
    if time_model == "unit":
        return unit_planner_for(model)
    from rdsl.backends.pybullet.planning import model_planner_for

    return model_planner_for(model, start_state)


class TraceBackend:
    name = "trace"

    def run(self, program: Program, model: RobotModel, options: RunOptions) -> TraceResult:
        planner = planner_for(model, options.time_model, options.start_state)
        start = model.start_configuration(options.start_state)
        return run_trace(program, planner, options.max_time, start_joints=start)
