"""Motion planning shared by the back ends: no simulator needed.

- `planner`: the planner protocol of the trace interpreter (`MotionPlanner`, `PlanRequest`,
  `PlannedMotion`, `PlanningError`), joint specifications and the `unit` time model;
- `model_planner`: the `model` time model (inverse kinematics with pinocchio, trajectory
  durations with ruckig), also what the PyBullet back end plans with;
- `trajectory`: time-optimal, synchronised joint trajectories (ruckig).
"""
