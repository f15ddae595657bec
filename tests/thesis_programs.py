"""The code examples of the thesis (chapters 3 and 5) as programs that are valid under
LANGUAGE.md Part A: adapted to the YuMi's and the Panda's component names (a first line
`// robot: panda` says which robot) and completed with the declarations the thesis leaves
out. Examples that need Part B (`getPosition`, `if`, `FromFunction`) are not valid under Part
A and are not here.

`EXAMPLES` maps the thesis section to its program; tests/analysis/test_thesis_examples.py
checks that each checks clean. The syntax tests keep the examples as the thesis writes them
(typos and placeholders included) in tests/syntax/test_parse_examples.py.
"""

from __future__ import annotations

POSES = """\
CVector A = [0.40, 0.20, 0.25, 180, 0, 90]
CVector B = [0.40, -0.20, 0.25, 180, 0, -90]
CVector C = [0.35, 0.25, 0.20, 180, 0, 90]
CVector D = [0.35, -0.25, 0.20, 180, 0, -90]
"""

EXAMPLES = {
    # 3.1, as in the thesis (2-space indentation), but for x: the thesis's position
    # [1.0, 2.0, 3.0] is beyond the YuMi arm's reach (`unreachable-pose`, analysis/reach.py).
    "3.1": """\
CVector x = [0.4, 0.2, 0.3, 4.0, 5.0, 6.0]
JVector y = <1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0>

left_arm.moveTo(x)
left_arm.moveTo(y)

left_arm is Arm

float Arm.f()
  Arm.moveTo(x)
  Arm.moveTo(y)
  return 1.0

left_arm.f()
""",
    # 3.3.1, sync.
    "3.3.1": POSES + """\
left_arm.moveTo(A)
right_arm.moveTo(B)
sync [left_arm right_arm]
left_arm.moveTo(C)
right_arm.moveTo(D)
""",
    # 3.3.2, Transformation values and composition.
    "3.3.2 values": """\
Transformation F = MirrorX
Transformation G = RotateY 45
Transformation H = F << G
Transformation X = H << F << Scale 0.75
""",
    # 3.3.2, the two forms of transformed blocks.
    "3.3.2 blocks": POSES + """\
left_arm.moveTo(A)
left_arm.moveTo(B)
MirrorX
    left_arm.moveTo(A)
    left_arm.moveTo(B)

Transformation F = MirrorX
transform (F << RotateY 45)
    left_arm.moveTo(A)
    left_arm.moveTo(B)
""",
    # 5.2.2, shakeFlask on the Panda (the thesis's `panra_arm` typo fixed), and a call.
    "5.2.2": """\
// robot: panda
void shakeFlask(CVector position, int amount)
    CVector aboveTable = position + [0 0.2 0 0 0 0]
    CVector deltaX = [0.03 0 0 0 0 0]

    panda_hand.open()
    panda_arm.moveTo(position)
    panda_arm.moveTo(aboveTable)
    repeat (amount)
        panda_arm.moveTo(aboveTable + deltaX)
        panda_arm.moveTo(aboveTable)
    panda_arm.moveTo(position)
    panda_hand.open()

shakeFlask([0.5 0 0.2 180 0 0], 4)
""",
    # 5.3.1, the symmetric-sync sandwich loop, with the two functions it calls.
    "5.3.1": POSES + """\
void left_arm.prepare_sandwich()
  left_arm.moveTo(A)
  left_arm.moveTo(C)

void right_arm.place_sandwich_in_box()
  right_arm.moveTo(B)
  right_arm.moveTo(D)

repeat (5)
  left_arm.prepare_sandwich()
  sync [left_arm right_arm]
  right_arm.place_sandwich_in_box()
""",
    # 5.4.1, Solution 1 (hands are the YuMi's grippers).
    "5.4.1": """\
left_arm is Arm
right_arm is Arm
left_gripper is Hand
right_gripper is Hand

void Hand.grab()
    Hand.close()

void Arm.pickUp()
    Arm.moveTo([0.4 0.1 0.2 180 0 0])
    Arm.moveTo([0.4 0.1 0.3 180 0 0])

left_arm.pickUp()
right_arm.pickUp()
left_gripper.grab()
right_gripper.grab()
""",
    # 5.5.4, transform blocks from variables (`arm` is the YuMi's left arm).
    "5.5.4 variables": """\
void left_arm.doSomeAction()
  left_arm.moveTo([0.4 0.2 0.2 180 0 90])

Transformation Id = Translate([0 0 0 0 0 0])
Transformation f = Id
Transformation g = RotateY(-30)

transform f
  left_arm.doSomeAction()
transform g
  left_arm.doSomeAction()
""",
    # 5.5.4, a function returning a Transformation, used by a transform block.
    "5.5.4 function": """\
Transformation MirrorXWithOffset(float offset)
  Transformation translate = Translate([offset 0 0 0 0 0])
  return translate << MirrorX << translate

transform MirrorXWithOffset(0.1)
  left_arm.moveTo([0.4 0.2 0.2 180 0 90])
""",
}

