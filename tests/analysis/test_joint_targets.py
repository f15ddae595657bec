"""JVector targets fit the component's joint count and limits (analysis/joint_targets.py)."""

from __future__ import annotations

import math

from hypothesis import given, settings
from hypothesis import strategies as st

from rdsl.analysis import joint_targets, language
from tests.analysis.helpers import analysed
from tests.robot_models import model as robot


def found(source: str, robot_name: str = "yumi") -> list[tuple[int, int, str, str]]:
    return [(d.span.line, d.span.col, d.code, d.message)
            for d in language.diagnostics(analysed(source, robot_name))]


def limits_in_degrees(robot_name: str, group: str) -> list[tuple[float, float]]:
    return [(math.degrees(lo), math.degrees(hi)) for lo, hi in
            robot(robot_name).group_limits(group)]


HOME = "<0, -130, 135, 30, 0, 40, 0>"  # the left arm's home, joint order 1, 2, 7, 3, 4, 5, 6


def test_a_fitting_jvector_is_accepted() -> None:
    assert found(f"left_arm.moveTo({HOME})\nleft_gripper.moveTo(<0.02>)\n"
                 f"both_arms.moveTo(<0 -130 135 30 0 40 0 0 -130 -135 30 0 40 0>)\n") == []


def test_the_joint_count_must_match() -> None:
    assert found("left_arm.moveTo(<0, -130, 135, 30, 0, 40>)\nleft_gripper.moveTo(<0 0>)\n") == [
        (1, 17, "jvector-length", "left_arm has 7 joints, but the JVector has 6 values"),
        (2, 21, "jvector-length", "left_gripper has 1 joint, but the JVector has 2 values"),
    ]


def test_a_revolute_value_outside_its_limits_shows_the_limit_in_degrees() -> None:
    lower, upper = limits_in_degrees("yumi", "left_arm")[1]
    assert found("left_arm.moveTo(<0, 60, 135, 30, 0, 40, 0>)\n") == [
        (1, 21, "joint-limit",
         f"joint 2 of left_arm (yumi_joint_2_l) is 60 deg, outside its limits "
         f"[{lower:.1f}, {upper:.1f}] deg")]


def test_a_prismatic_value_is_in_metres() -> None:
    ((_, _, code, message),) = found("right_gripper.moveTo(<25 mm>)\n"
                                     "right_gripper.moveTo(<0.03>)\n")
    assert code == "joint-limit"
    assert message == ("joint 1 of right_gripper (gripper_r_joint) is 0.03 m, outside its "
                       "limits [0, 0.025] m")


def test_units_convert_before_the_limit_check() -> None:
    # 2.9 rad is 166.2 deg, inside +-168.5 deg; 3 rad is 171.9 deg, outside
    result = found("left_arm.moveTo(<2.9 rad, -130, 135, 30, 0, 40, 0>)\n"
                   "left_arm.moveTo(<3 rad, -130, 135, 30, 0, 40, 0>)\n")
    assert [(line, code) for line, _, code, _ in result] == [(2, "joint-limit")]
    assert "is 171.89 deg" in result[0][3]


def test_a_variable_with_a_known_value_is_checked_and_a_changing_one_is_not() -> None:
    result = found("JVector far = <0, -130, 135, 30, 0, 40, 300>\nleft_arm.moveTo(far)\n"
                   "JVector short = <0, 0>\nshort = <0, 0, 0, 0, 0, 0, 0>\n"
                   "left_arm.moveTo(short)\n")
    assert [(line, col, code) for line, col, code, _ in result] == [(2, 17, "joint-limit")]


def test_an_element_not_known_statically_is_skipped_but_the_length_is_checked() -> None:
    result = found("float a = 10\na = 20\nleft_arm.moveTo(<a, a>)\n"
                   "left_arm.moveTo(<a, 200, 135, 30, 0, 40, 0>)\n")
    assert [(line, col, code) for line, col, code, _ in result] == [
        (3, 17, "jvector-length"), (4, 21, "joint-limit")]


def test_an_abstract_receiver_is_checked_against_every_member() -> None:
    result = found("left_arm is Part\nleft_gripper is Part\n"
                   f"void Part.pose()\n    Part.moveTo({HOME})\n")
    assert [(line, code, message) for line, _, code, message in result] == [
        (4, "jvector-length", "left_gripper (a member of Part) has 1 joint, but the JVector "
                              "has 7 values")]


def test_panda_joint_limits() -> None:
    result = found("// robot: panda\npanda_arm.moveTo(<0, 0, 0, 10, 0, 90, 45>)\n"
                   "panda_arm_hand.moveTo(<0, 0, 0, -90, 0, 90, 45, 0.05>)\n", "panda")
    assert [(line, code) for line, _, code, _ in result] == [(2, "joint-limit"),
                                                            (3, "joint-limit")]
    assert "joint 8 of panda_arm_hand (panda_finger_joint1) is 0.05 m" in result[1][3]


def test_a_value_written_as_the_shown_limit_is_accepted() -> None:
    # 2.15548 rad is -123.4995 deg; the message shows -123.5, so -123.5 must be accepted
    assert found("left_arm.moveTo(<0, -130, 135, -123.5, 0, 40, 0>)\n") == []
    assert [code for _, _, code, _ in found(
        "left_arm.moveTo(<0, -130, 135, -123.51, 0, 40, 0>)\n")] == ["joint-limit"]


@settings(max_examples=50, deadline=None)
@given(st.integers(min_value=0, max_value=6), st.floats(min_value=-400, max_value=400,
                                                        allow_nan=False))
def test_a_value_is_rejected_exactly_when_it_lies_outside_the_urdf_limit(
        joint: int, value: float) -> None:
    values: list[float] = [0, -130, 135, 30, 0, 40, 0]
    values[joint] = round(value, 3)
    lower, upper = limits_in_degrees("yumi", "left_arm")[joint]
    tolerance = joint_targets.TOLERANCE["deg"]
    inside = lower - tolerance <= values[joint] <= upper + tolerance
    text = ", ".join(repr(v) for v in values)
    result = found(f"left_arm.moveTo(<{text}>)\n")
    assert (result == []) == inside
    if not inside:
        assert [code for _, _, code, _ in result] == ["joint-limit"]
