"""The example program of docs/language.md, verbatim, shared by the tests that parse and run it.

(`examples/language_tour.rdsl` is the same program as a runnable example file.)
"""

LANGUAGE_MD_EXAMPLE = """\
// pick with the left arm while the right arm does the mirror image, then move on
left_arm is Arm
right_arm is Arm

CVector above = [0.40, 0.20, 0.25, 180, 0, 90]
CVector table = above - [0, 0, 0.15, 0, 0, 0]

void Arm.reach(CVector at)
    Arm.moveTo(at + [0, 0, 0.10, 0, 0, 0])
    Arm.moveTo(at)

left_gripper.open()
right_gripper.open()
left_arm.reach(table)
MirrorY
    right_arm.reach(table)          // the mirror image, at the same time
sync [left_arm left_gripper right_arm right_gripper]
left_gripper.close()                // only after the arms have arrived
right_gripper.close()
sync [left_arm left_gripper right_arm right_gripper]
repeat (3)
    left_arm.moveTo(above)
    right_arm.moveTo(<0, -130, -135, 30, 0, 40, 0>)   // joint order 1, 2, 7, 3, 4, 5, 6
"""
