"""Programs the editor-server tests open."""

ARMS = """left_arm is Arm
right_arm is Arm

CVector table = [0.40, 0.20, 0.10, 180, 0, 90]

// Reach a point from above,
// then go down to it.
void Arm.reach(CVector at)
    CVector above = at + [0, 0, 0.10, 0, 0, 0]
    Arm.moveTo(above)
    Arm.moveTo(at)

left_arm.reach(table)
right_arm.reach(table * 2)
left_gripper.open()
float d = length(table)
"""
