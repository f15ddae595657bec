"""Units (docs/language.md A4): a unit of the other kind in a known slot is an error, units that
fit and slots that are unknown are accepted; JVector slots follow the receiver's joints."""

from __future__ import annotations

import pytest

from rdsl.analysis import units
from tests.analysis.helpers import checked


@pytest.mark.parametrize(("statement", "message"), [
    ("CVector x = [1 deg, 0, 0, 0, 0, 0]", "element 1 (x) of a CVector is a length, found an "
                                           "angle"),
    ("CVector x = [0, 0, 0, 0, 0, 2 mm]", "element 6 (yaw) of a CVector is an angle, found a "
                                          "length"),
    ("CVector x = [0, 0, -(2 * 3 rad), 0, 0, 0]",
     "element 3 (z) of a CVector is a length, found an angle"),
    ("Transformation x = RotateZ 1 m", "RotateZ is an angle, found a length"),
    ("Transformation x = Scale 90 deg", "Scale is a plain factor, found an angle"),
    ("float x = 1 m - 1 rad", "operator '-' mixes a length and an angle"),
    ("float d = 5 cm\nCVector x = [0, 0, 0, d, 0, 0]",
     "element 4 (roll) of a CVector is an angle, found a length"),
    ("left_arm.moveTo(<0, 0, 0, 0, 0, 1 mm, 0>)",
     "element 6 of the JVector (joint 6) is an angle, found a length"),
    ("left_gripper.moveTo(<0.0001 rad>)",
     "element 1 of the JVector (joint 1) is a length, found an angle"),
])
def test_a_unit_of_the_other_kind_in_a_known_slot_is_an_error(statement: str,
                                                               message: str) -> None:
    _, diagnostics = checked(statement + "\n")
    assert [(d.code, d.message) for d in diagnostics] == [("unit-mismatch", message)]


@pytest.mark.parametrize("statement", [
    "CVector x = [400 mm, 20 cm, 0.25 m, 1 rad, 0 deg, 90]",
    "Transformation x = RotateX 1.5 rad << Scale 2",
    "float x = 1 m + 2 mm",
    "float d = 5 cm\nd = 1 deg\nCVector x = [0, 0, 0, d, 0, 0]",  # assigned: kind unknown
    "JVector j = <1 mm, 2 deg>",                                   # no receiver: slots unknown
    "left_arm.moveTo(<0 deg, -130, 2 rad, 30, 0, 40, 0>)",
])
def test_units_that_fit_or_slots_that_are_unknown_are_accepted(statement: str) -> None:
    _, diagnostics = checked(statement + "\n")
    assert diagnostics == []


def test_jvector_slots_follow_the_receivers_joint_types() -> None:
    root, _ = checked("// robot: panda\npanda_arm_hand.moveTo(<0, 0, 0, -90, 0, 90, 45, "
                       "20 mm>)\n", robot="panda")
    (vector,) = [n for n in root.walk() if type(n).__name__ == "JVectorLit"]
    assert units.joint_kinds(vector) == ("angle",) * 7 + ("length",)
    line = "panda_arm_hand.moveTo(<0, 0, 0, -90, 0, 90, 45 mm, 0.01 deg>)"
    _, diagnostics = checked(line + "\n", robot="panda")
    assert [(d.code, d.span.col) for d in diagnostics] == [
        ("unit-mismatch", line.index("45 mm") + 1), ("unit-mismatch", line.index("0.01") + 1)]


def test_jvector_slots_of_an_abstract_receiver_are_its_members_joints_when_they_agree() -> None:
    arms = ("left_arm is Arm\nright_arm is Arm\nvoid Arm.bend()\n"
            "    Arm.moveTo(<0, 0, 0, 0, 0, 1 mm, 0>)\n")
    _, diagnostics = checked(arms)
    assert [(d.code, d.span.line) for d in diagnostics] == [("unit-mismatch", 4)]
    mixed = ("left_arm is Part\nleft_gripper is Part\nvoid Part.poke()\n"
             "    Part.moveTo(<1 mm>)\n")
    root, _ = checked(mixed)
    (vector,) = [n for n in root.walk() if type(n).__name__ == "JVectorLit"]
    assert units.joint_kinds(vector) is None  # 7 revolute or 1 prismatic: unknown


def test_a_user_function_taking_a_jvector_has_unknown_slots() -> None:
    _, diagnostics = checked("void left_arm.wiggle(JVector j)\n    left_arm.moveTo(j)\n"
                              "left_arm.wiggle(<0, 0, 0, 0, 0, 1 mm, 0>)\n")
    assert [d.code for d in diagnostics if d.code == "unit-mismatch"] == []
