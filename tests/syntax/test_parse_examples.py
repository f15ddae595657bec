"""The example program of docs/language.md and every code example of the thesis (chapters 3 and
5) that is valid under docs/language.md parse cleanly, to the expected trees.

Adaptations (docs/language.md wins over the thesis): placeholders such as `[some position]` are
real vectors; `Transform` is the keyword `transform`; Part B constructs (`bool`, `if`,
comparisons, `A sync B`, `sync` without a list, components as fields) are left out of the
Part A examples that contain them; the examples that consist of them are parsed as Part B
(docs/language.md B1) in `PART_B_EXAMPLES`.
"""

from __future__ import annotations

import pytest

from tests.language_md import LANGUAGE_MD_EXAMPLE
from tests.syntax.sexpr import parse_ok, stmts


def test_language_md_example() -> None:
    assert stmts(LANGUAGE_MD_EXAMPLE) == [
        "(IsStmt @left_arm @Arm)",
        "(IsStmt @right_arm @Arm)",
        "(VarDecl above :CVector (CVectorLit [0.40 0.20 0.25 180 0 90]))",
        "(VarDecl table :CVector (Sub above (CVectorLit [0 0 0.15 0 0 0])))",
        "(FuncDecl reach :void @Arm [(Param at :CVector)] (Block ["
        "(CallStmt (Call moveTo @Arm [(Add at (CVectorLit [0 0 0.10 0 0 0]))])) "
        "(CallStmt (Call moveTo @Arm [at]))]))",
        "(CallStmt (Call open @left_gripper []))",
        "(CallStmt (Call open @right_gripper []))",
        "(CallStmt (Call reach @left_arm [table]))",
        "(TransformBlock False (MirrorYLit) (Block [(CallStmt (Call reach @right_arm [table]))]))",
        "(Sync [@left_arm @left_gripper @right_arm @right_gripper])",
        "(CallStmt (Call close @left_gripper []))",
        "(CallStmt (Call close @right_gripper []))",
        "(Sync [@left_arm @left_gripper @right_arm @right_gripper])",
        "(Repeat 3 (Block [(CallStmt (Call moveTo @left_arm [above])) "
        "(CallStmt (Call moveTo @right_arm [(JVectorLit [0 (Neg 130) (Neg 135) 30 0 40 0])]))]))",
    ]


# Thesis section 3.1, "Code example" (2-space indentation as in the thesis).
THESIS_3_1 = """\
CVector x = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0]
JVector y = <1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0>

left_arm.moveTo(x)
left_arm.moveTo(y)

left_arm is Arm

float Arm.f()
  Arm.moveTo(x)
  Arm.moveTo(y)
  return 1.0

left_arm.f()
"""

# Thesis section 3.3.1, sync.
THESIS_3_3_1 = """\
left_arm.moveTo(A)
right_arm.moveTo(B)
sync [left_arm right_arm]
left_arm.moveTo(C)
right_arm.moveTo(D)
"""

# Thesis section 3.3.2, Transformation values and composition.
THESIS_3_3_2_VALUES = """\
Transformation F = MirrorX
Transformation G = RotateY 45
Transformation H = F << G
Transformation X = H << F << Scale 0.75
"""

# Thesis section 3.3.2, the two forms of transformed blocks.
THESIS_3_3_2_BLOCKS = """\
left_arm.moveTo(A)
left_arm.moveTo(B)
MirrorX
    left_arm.moveTo(A)
    left_arm.moveTo(B)

Transformation F = MirrorX
transform (F << RotateY 45)
    left_arm.moveTo(A)
    left_arm.moveTo(B)
"""

# Thesis section 5.2.2, shakeFlask (its `panra_arm` typo is a name error, not a syntax one).
THESIS_5_2_2 = """\
void shakeFlask(CVector position, int amount)
    CVector aboveTable = position + [0 0.2 0 0 0 0]
    CVector deltaX = [0.03 0 0 0 0 0]

    panda_hand.open()
    panda_arm.moveTo(position)
    panda_arm.moveTo(aboveTable)
    repeat (amount)
        panda_arm.moveTo(aboveTable + deltaX)
        panra_arm.moveTo(aboveTable)
    panda_arm.moveTo(position)
    panda_hand.open()
"""

# Thesis section 5.2.3, moveTowards (getPosition is a Part B function: a call like any).
THESIS_5_2_3 = """\
void Arm.moveTowards(CVector target, float amount)
    CVector delta = target - Arm.getPosition()
    CVector deltaNorm = delta * (1/length(delta))
    Arm.moveTo(Arm.getPosition() + delta*amount)
"""

# Thesis section 5.3.1, the symmetric-sync version of the sandwich loop.
THESIS_5_3_1 = """\
repeat (5)
  left_arm.prepare_sandwich()
  sync [left_arm right_arm]
  right_arm.place_sandwich_in_box()
"""

# Thesis section 5.4.1, Solution 1 with a real position and without `Arm.hand` (a field).
THESIS_5_4_1 = """\
left_arm is Arm
right_arm is Arm
left_hand is Hand
right_hand is Hand

void Hand.grab()
    Hand.close()

void Arm.pickUp()
    Arm.moveTo([0.4 0.1 0.2 180 0 0])
    Arm.moveTo([0.4 0.1 0.3 180 0 0])

left_arm.pickUp()
right_arm.pickUp()
"""

# Thesis section 5.5, the stateful alternative: syntactically just calls.
THESIS_5_5_STATEFUL = """\
arm.moveTo(x)
beginMirrored()
arm.moveTo(y)
arm.moveTo(x)
endMirrored()
arm.moveTo(x)
"""

# Thesis section 5.5.4, without the `if` (Part B); `Transform` is `transform`.
THESIS_5_5_4_VARIABLES = """\
Transformation Id = Translate([0 0 0 0 0 0])
Transformation f = Id
Transformation g = RotateY(-30)

transform f
  arm.doSomeAction()
"""

THESIS_5_5_4_FUNCTION = """\
Transformation MirrorXWithOffset(float offset)
  Transformation translate = Translate([offset 0 0 0 0 0])
  return translate << MirrorX << translate
"""

THESIS_5_5_4_FROM_FUNCTION = """\
CVector f(CVector x)
  return 2*x + [0 1 0.5 0 0 0]

Transformation F = FromFunction(f)

transform F
  arm.doStuff()
"""

VALID_EXAMPLES = {
    "3.1": THESIS_3_1,
    "3.3.1": THESIS_3_3_1,
    "3.3.2 values": THESIS_3_3_2_VALUES,
    "3.3.2 blocks": THESIS_3_3_2_BLOCKS,
    "5.2.2": THESIS_5_2_2,
    "5.2.3": THESIS_5_2_3,
    "5.3.1": THESIS_5_3_1,
    "5.4.1": THESIS_5_4_1,
    "5.5 stateful": THESIS_5_5_STATEFUL,
    "5.5.4 variables": THESIS_5_5_4_VARIABLES,
    "5.5.4 function": THESIS_5_5_4_FUNCTION,
    "5.5.4 from function": THESIS_5_5_4_FROM_FUNCTION,
}


@pytest.mark.parametrize("section", sorted(VALID_EXAMPLES))
def test_thesis_example_parses_cleanly(section: str) -> None:
    parse_ok(VALID_EXAMPLES[section])


def test_thesis_3_1_tree() -> None:
    assert stmts(THESIS_3_1) == [
        "(VarDecl x :CVector (CVectorLit [1.0 2.0 3.0 4.0 5.0 6.0]))",
        "(VarDecl y :JVector (JVectorLit [1.0 2.0 3.0 4.0 5.0 6.0 7.0]))",
        "(CallStmt (Call moveTo @left_arm [x]))",
        "(CallStmt (Call moveTo @left_arm [y]))",
        "(IsStmt @left_arm @Arm)",
        "(FuncDecl f :float @Arm [] (Block [(CallStmt (Call moveTo @Arm [x])) "
        "(CallStmt (Call moveTo @Arm [y])) (Return 1.0)]))",
        "(CallStmt (Call f @left_arm []))",
    ]


def test_thesis_3_3_2_composition_tree() -> None:
    assert stmts(THESIS_3_3_2_VALUES) == [
        "(VarDecl F :Transformation (MirrorXLit))",
        "(VarDecl G :Transformation (RotateYLit 45))",
        "(VarDecl H :Transformation (Compose F G))",
        "(VarDecl X :Transformation (Compose (Compose H F) (ScaleLit 0.75)))",
    ]


def test_thesis_5_2_2_tree_has_the_repeat_with_a_parameter() -> None:
    body = stmts(THESIS_5_2_2)[0]
    assert "(Param amount :int)" in body
    assert "(VarDecl aboveTable :CVector (Add position (CVectorLit [0 0.2 0 0 0 0])))" in body
    assert ("(Repeat amount (Block [(CallStmt (Call moveTo @panda_arm "
            "[(Add aboveTable deltaX)])) (CallStmt (Call moveTo @panra_arm [aboveTable]))]))"
            in body)


def test_thesis_5_5_4_trees() -> None:
    assert stmts(THESIS_5_5_4_FUNCTION) == [
        "(FuncDecl MirrorXWithOffset :Transformation _ [(Param offset :float)] (Block ["
        "(VarDecl translate :Transformation (TranslateLit (CVectorLit [offset 0 0 0 0 0]))) "
        "(Return (Compose (Compose translate (MirrorXLit)) translate))]))"]
    assert stmts(THESIS_5_5_4_FROM_FUNCTION)[0] == (
        "(FuncDecl f :CVector _ [(Param x :CVector)] (Block [(Return (Add (Mul 2 x) "
        "(CVectorLit [0 1 0.5 0 0 0])))]))")
    assert stmts(THESIS_5_5_4_VARIABLES)[2] == "(VarDecl g :Transformation (RotateYLit (Neg 30)))"


# Examples that are Part B in the thesis: they parse (docs/language.md B1). The thesis's
# `right_arm sync left_arm` is written `sync [right_arm] after [left_arm]` in rdsl (B4), and
# its placeholder `if ([condition])` is left out.
PART_B_EXAMPLES = {
    "5.2.3 bool and comparison": (
        "bool Arm.blockIsPresent(CVector position, float height)\n"
        "    Arm.moveTo(position + [0,1.5,0,0,0,0]*height)\n"
        "    Arm.contactMove(position)\n"
        "    return length(Arm.getPosition() - position) > height/2\n",
        ["(FuncDecl blockIsPresent :bool @Arm [(Param position :CVector) "
         "(Param height :float)] (Block [(CallStmt (Call moveTo @Arm [(Add position (Mul "
         "(CVectorLit [0 1.5 0 0 0 0]) height))])) (CallStmt (Call contactMove @Arm "
         "[position])) (Return (Gt (Call length _ [(Sub (Call getPosition @Arm []) "
         "position)]) (Div height 2)))]))"]),
    "5.3.1 asymmetric sync": (
        "repeat (5)\n  left_arm.prepare_sandwich()\n"
        "  sync [right_arm] after [left_arm]\n"
        "  right_arm.place_sandwich_in_box()\n",
        ["(Repeat 5 (Block [(CallStmt (Call prepare_sandwich @left_arm [])) "
         "(SyncAfter [@right_arm] [@left_arm]) "
         "(CallStmt (Call place_sandwich_in_box @right_arm []))]))"]),
    "5.3.1 universal sync": ("sync\n", ["(SyncAll)"]),
    "5.4.1 component field": (
        "void Arm.pickUp()\n    Arm.hand.grab()\n",
        ["(FuncDecl pickUp :void @Arm [] (Block [(CallStmt (Call grab _ [] "
         "(Field hand Arm)))]))"]),
}


@pytest.mark.parametrize("section", sorted(PART_B_EXAMPLES))
def test_part_b_examples_of_the_thesis_parse(section: str) -> None:
    text, trees = PART_B_EXAMPLES[section]
    assert stmts(text) == trees
