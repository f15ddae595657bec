"""Properties of the executor over random programs (real PyBullet, few examples: each is a
whole simulated run)."""

from __future__ import annotations

import math

import attrs
import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from rdsl.backends.planning.model_planner import model_planner_for
from rdsl.backends.pybullet.executor import execute
from rdsl.backends.registry import RunOptions
from rdsl.ir.poses import matrix_to_si
from tests.backends.programs import Builder, jv, pose_errors
from tests.robot_models import model

YUMI = model("yumi")


def arm_targets(arm: str) -> st.SearchStrategy[tuple[float, ...]]:
    """JVectors (degrees) inside the middle 80 % of each joint's range."""
    ranges = [(YUMI.joints[j].lower, YUMI.joints[j].upper) for j in YUMI.groups[arm].joints]
    return st.tuples(*(st.floats(math.degrees(lo + 0.1 * (hi - lo)),
                                 math.degrees(hi - 0.1 * (hi - lo))) for lo, hi in ranges))


@settings(max_examples=6, deadline=None, derandomize=True)
@given(arm_targets("left_arm"), arm_targets("right_arm"))
def test_random_joint_targets_are_reached_in_about_the_planned_time(
        left: tuple[float, ...], right: tuple[float, ...]) -> None:
    b = Builder(YUMI)
    program = b.program(b.move("left_arm", jv(*left), 2), b.move("right_arm", jv(*right), 3),
                        b.sync("left_arm", "right_arm", line=4),
                        b.state("left_arm", "home", 5))
    # random targets may make the arms collide: this property is about accuracy and timing
    trace = execute(program, YUMI, RunOptions(on_collision="warn")).trace
    kin = model_planner_for(YUMI).kinematics("left_arm")
    first = trace.motions[0]
    expected = matrix_to_si(kin.fk(np.radians(left)))
    assert first.reached_pose is not None
    position, angle = pose_errors(attrs.evolve(first, target_pose=expected))
    assert position < 1e-3 and angle < math.radians(0.5)
    assert trace.motions[2].start >= max(trace.motions[0].end, trace.motions[1].end)
    for m in trace.motions:
        planned = m.planned_end - m.planned_start
        assert planned <= m.end - m.start <= planned + 0.05


def test_a_run_is_deterministic() -> None:
    b = Builder(YUMI)
    program = b.program(b.state("left_gripper", "open", 2),
                        b.move("left_arm", jv(10, -100, 120, 20, 10, 30, 5), 3),
                        b.move("right_arm", jv(-10, -100, -120, 20, -10, 30, -5), 4))
    first = execute(program, YUMI, RunOptions()).trace
    assert execute(program, YUMI, RunOptions()).trace == first
