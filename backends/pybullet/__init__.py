"""The PyBullet back end: plan (`model` time model), then simulate (`physics` time model).

Public API:
- `PyBulletBackend` (registry entry `pybullet`): `run(program, model, options) -> TraceResult`;
- `build_pybullet(program, model, out_dir, options, force=False) -> TraceResult` (`build.py`);
- `execute(program, model, options, settings=None, final_image=None)` and `simulate(...)`
  (`executor.py`);
- `model_planner_for(model, start_state=None) -> ModelPlanner` (`planning.py`): the trace
  back end's `model` time model;
- `JointTrajectory`, `joint_limits(model)` (`trajectory.py`); `Simulation`,
  `CollisionChecker` (`simulator.py`).
Modules are imported on use: `import rdsl.backends.pybullet.planning` does not start PyBullet.
"""
