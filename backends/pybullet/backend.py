"""The PyBullet back end as a registry entry (`rdsl run --backend pybullet`, the default)."""

from __future__ import annotations

from rdsl.backends.pybullet.executor import execute
from rdsl.backends.registry import RunOptions
from rdsl.backends.trace.runner import TraceResult
from rdsl.ir.program import Program
from rdsl.robots.model import RobotModel


class PyBulletBackend:
    """Plans with the `model` time model, then simulates in PyBullet (time model `physics`).

    `options.gui` opens a window, `options.record` writes an animated GIF,
    `options.on_collision` is "warn" or "stop", `options.progress` shows a progress bar;
    `options.time_model` is ignored (the simulation measures the times).
    """

    name = "pybullet"

    def run(self, program: Program, model: RobotModel, options: RunOptions) -> TraceResult:
        """Run the program in simulation; RunError (with the trace so far) on a run-time
        error or, under "stop", a collision."""
        return execute(program, model, options)
