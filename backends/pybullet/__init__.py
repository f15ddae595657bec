"""The PyBullet back end: plan (`model` time model), then simulate (`physics` time model); a
Part B program runs online, the simulation answering its getters (`online.py`).

Public API:
- `PyBulletBackend` (registry entry `pybullet`): `run(program, model, options) -> RunResult`;
- `build_pybullet(program, model, out_dir, options, force=False) -> RunResult` (`build.py`);
- `execute(program, model, options, settings=None, final_image=None)` and `simulate(...)`
  (`executor.py`);
- `execute_online(...)` (`online.py`), `SimWorld` (`world.py`: the program's objects);
- `Simulation`, `CollisionChecker` (`simulator.py`).
It plans with `rdsl.backends.planning` (`model_planner_for`, `JointTrajectory`), which needs no
simulator. Modules are imported on use: importing this package does not start PyBullet.
"""
