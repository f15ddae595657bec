"""The velocity, acceleration and jerk limits of every joint, per robot (SI units).

Motion planning (`rdsl.backends.planning`) times every trajectory within them.

Limits, per joint (SI: rad/s, rad/s^2, rad/s^3; m/s, m/s^2, m/s^3 for prismatic joints):
- velocity: the URDF `<limit velocity>` (a missing or non-positive one counts as 1.0);
- acceleration and jerk: per robot, below. Neither robot's URDF has them.
  - `panda`: Franka Emika's published joint limits ("Robot and interface specifications",
    Franka Control Interface docs): acceleration 15, 7.5, 10, 12.5, 15, 20, 20 rad/s^2 and
    jerk 7500, 3750, 5000, 6250, 7500, 10000, 10000 rad/s^3 for joints 1..7; the fingers
    (not in that table) 0.5 m/s^2 and 5 m/s^3.
  - `yumi`: ABB publishes no joint acceleration or jerk limits for the IRB 14000. Chosen
    here: every arm joint reaches its URDF velocity in 0.5 s (acceleration = 2 x velocity:
    6.28 rad/s^2 for joints 1, 2, 7, 3 and 13.96 rad/s^2 for the wrist joints 4, 5, 6) and
    its acceleration in 0.1 s (jerk = 10 x acceleration); the grippers 0.5 m/s^2 and
    5 m/s^3 (25 mm open or close in about 0.5 s, as the real SmartGripper takes).
  - any other robot (`--urdf`/`--srdf`): the YuMi rule, acceleration = 2 x velocity and
    jerk = 10 x acceleration, for every joint.

Cartesian limits of a chain's tool centre point (docs/language.md B3; m/s, scaled by the
component's `setSpeed` factor), per robot (`cartesian_speed_limit`, `approach_speed`):
- TCP speed: `yumi` 1.5 m/s (ABB's IRB 14000 product specification, maximum TCP velocity),
  `panda` 1.7 m/s (Franka's "Robot and interface specifications", Cartesian translation
  velocity limit), any other robot 1.0 m/s (chosen).
- approach speed of a `contactMove` (the speed a guarded move travels at until it touches):
  0.05 m/s for every robot (chosen: a careful search speed, as RAPID programs give SearchL;
  neither vendor publishes one).
"""

from __future__ import annotations

import math

import attrs

from rdsl.robots.model import RobotModel

ACCELERATION_PER_VELOCITY = 2.0
"""Default acceleration limit per unit of velocity limit (1/s): full speed in 0.5 s."""
JERK_PER_ACCELERATION = 10.0
"""Default jerk limit per unit of acceleration limit (1/s): full acceleration in 0.1 s."""
GRIPPER_ACCELERATION = 0.5
GRIPPER_JERK = 5.0

PANDA_LIMITS: dict[str, tuple[float, float]] = {
    "panda_joint1": (15.0, 7500.0),
    "panda_joint2": (7.5, 3750.0),
    "panda_joint3": (10.0, 5000.0),
    "panda_joint4": (12.5, 6250.0),
    "panda_joint5": (15.0, 7500.0),
    "panda_joint6": (20.0, 10000.0),
    "panda_joint7": (20.0, 10000.0),
    "panda_finger_joint1": (GRIPPER_ACCELERATION, GRIPPER_JERK),
    "panda_finger_joint2": (GRIPPER_ACCELERATION, GRIPPER_JERK),
}
"""Panda joint -> (acceleration, jerk), Franka's published figures (fingers: chosen)."""

YUMI_GRIPPER_JOINTS = frozenset(
    {"gripper_l_joint", "gripper_r_joint", "gripper_l_joint_m", "gripper_r_joint_m"})


@attrs.frozen
class JointLimits:
    """The kinematic limits of one joint that a trajectory respects (SI, all > 0)."""

    velocity: float
    acceleration: float
    jerk: float


def joint_limits(model: RobotModel) -> dict[str, JointLimits]:
    """The trajectory limits of every non-fixed joint of a robot (see the module docstring)."""
    limits: dict[str, JointLimits] = {}
    for name, joint in model.joints.items():
        if joint.type == "fixed":
            continue
        velocity = joint.velocity if math.isfinite(joint.velocity) and joint.velocity > 0 else 1.0
        if model.name == "panda" and name in PANDA_LIMITS:
            acceleration, jerk = PANDA_LIMITS[name]
        elif model.name == "yumi" and name in YUMI_GRIPPER_JOINTS:
            acceleration, jerk = GRIPPER_ACCELERATION, GRIPPER_JERK
        else:
            acceleration = ACCELERATION_PER_VELOCITY * velocity
            jerk = JERK_PER_ACCELERATION * acceleration
        limits[name] = JointLimits(velocity, acceleration, jerk)
    return limits


CARTESIAN_SPEED_LIMITS: dict[str, float] = {"yumi": 1.5, "panda": 1.7}
"""Robot name -> the vendor's maximum TCP speed, m/s (module docstring)."""
DEFAULT_CARTESIAN_SPEED_LIMIT = 1.0
"""The TCP speed limit of a robot not in `CARTESIAN_SPEED_LIMITS`, m/s (chosen)."""
APPROACH_SPEED = 0.05
"""The TCP speed of a contactMove until it touches, m/s, every robot (module docstring)."""


def cartesian_speed_limit(model: RobotModel) -> float:
    """The TCP speed limit of the robot's chains, m/s, before setSpeed scales it."""
    return CARTESIAN_SPEED_LIMITS.get(model.name, DEFAULT_CARTESIAN_SPEED_LIMIT)


def approach_speed(model: RobotModel) -> float:
    """The TCP speed of the robot's contactMoves, m/s, before setSpeed scales it."""
    return APPROACH_SPEED
