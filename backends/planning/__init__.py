"""Motion planning shared by the back ends: no simulator needed.

- `planner`: the planner protocol of the trace interpreter (`MotionPlanner`, `PlanRequest`,
  `PlannedMotion`, `PlanningError`), joint specifications and the `unit` time model;
- `model_planner`: the `model` time model (inverse kinematics with pinocchio, trajectory
  durations with ruckig), also what the PyBullet back end plans with;
- `trajectory`: time-optimal, synchronised joint trajectories (ruckig);
- `paths`: Part B's Cartesian paths (straight, arc), their samples, IK along them (MoveIt's
  feasible fraction), follower poses, moveVia's joint path, and sampled-path durations;
- `motions`: the geometry of every Part B motion kind for both time models (the TCP with its
  `setTool` offset, moveRelative under a transformation, contactMove against the world).
"""
