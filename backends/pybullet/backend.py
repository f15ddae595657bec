"""The PyBullet back end as a registry entry (`rdsl run --backend pybullet`, the default)."""

from __future__ import annotations

from pathlib import Path

from rdsl.backends.pybullet.executor import execute
from rdsl.backends.registry import BuildOptions, RunOptions
from rdsl.backends.result import RunResult
from rdsl.ir.program import Program
from rdsl.robots.model import RobotModel


class PyBulletBackend:
    """Plans with the `model` time model, then simulates in PyBullet (time model `physics`);
    a Part B program runs online against the simulation (`online.py`).

    `options.gui` opens a window, `options.record` writes an animated GIF,
    `options.on_collision` is "stop" (the default: a collision ends the run) or "warn",
    `options.progress` shows a progress bar;
    `options.time_model` is ignored (the simulation measures the times).
    """

    name = "pybullet"

    def run(self, program: Program, model: RobotModel, options: RunOptions) -> RunResult:
        """Run the program in simulation; RunError (with the trace so far) on a run-time
        error or, under "stop" (the default), a collision."""
        return execute(program, model, options)

    def build(self, program: Program, model: RobotModel, out_dir: Path,
              options: BuildOptions) -> RunResult | None:
        """Simulate and write trace.json, timeline.svg and final.png into `out_dir`."""
        from rdsl.backends.pybullet.build import build_pybullet

        return build_pybullet(program, model, out_dir, options.run, force=options.force)
