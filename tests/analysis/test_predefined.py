"""The predefined functions as a nonterminal attribute (analysis/predefined.py, A7)."""

from __future__ import annotations

from rdsl.analysis import function_lookup, language, predefined, robot
from rdsl.ast_spec.rdsl_nodes import Call, Compilation, PredefinedFunc
from tests.analysis.helpers import analysed
from tests.robot_models import model


def texts(root: Compilation) -> list[str]:
    return [f"{f.return_type.name} {function_lookup.signature_text(function_lookup.signature(f))}"
            f" {f.kind}" for f in predefined.predefined(root)]


def test_the_yumi_predefined_functions_of_part_a() -> None:
    assert [t for t in texts(analysed("")) if t.split()[-1] in predefined.KINDS[:4]] == [
        "float length(CVector) length",
        "void left_arm.moveTo(JVector) move-joints",
        "void left_arm.moveTo(CVector) move-pose",
        "void left_arm.home() state",
        "void left_arm.ready() state",
        "void right_arm.moveTo(JVector) move-joints",
        "void right_arm.moveTo(CVector) move-pose",
        "void right_arm.home() state",
        "void right_arm.ready() state",
        "void left_gripper.moveTo(JVector) move-joints",
        "void left_gripper.open() state",
        "void left_gripper.close() state",
        "void right_gripper.moveTo(JVector) move-joints",
        "void right_gripper.open() state",
        "void right_gripper.close() state",
        "void both_arms.moveTo(JVector) move-joints",  # not a chain: no moveTo(CVector)
        "void both_arms.home() state",
        "void both_arms.ready() state",
    ]


def test_the_part_b_predefined_functions() -> None:
    found = texts(analysed(""))
    assert found[1:7] == [
        "Object box(CVector, float, float, float) object",
        "Object cylinder(CVector, float, float) object",
        "Object fixedBox(CVector, float, float, float) object",
        "Object fixedCylinder(CVector, float, float) object",
        "CVector locate(Object) locate", "void print() print"]
    right_arm = [t for t in found if ".right_arm." in f".{t.split()[1]}"
                 and t.split()[-1] in predefined.PART_B_KINDS]
    assert right_arm == [
        "JVector right_arm.getJoints() getter", "void right_arm.setSpeed(float) setter",
        "void right_arm.moveLinear(CVector) motion",
        "void right_arm.moveVia(CVector, CVector) motion",
        "void right_arm.moveArc(CVector, CVector) motion",
        "void right_arm.moveRelative(CVector) motion",
        "void right_arm.contactMove(CVector) motion",
        "void right_arm.contactMove(CVector, float) motion",
        "CVector right_arm.getPosition() getter", "bool right_arm.contact() getter",
        "void right_arm.setMaxForce(float) setter", "void right_arm.setTool(CVector) setter"]
    gripper = [t for t in found if "left_gripper." in t and t.split()[-1] == "getter"]
    assert gripper == ["JVector left_gripper.getJoints() getter",
                       "bool left_gripper.holding() getter"]
    assert not any("both_arms.moveLinear" in t or "both_arms.holding" in t for t in found)


def test_get_joints_returns_a_jvector_typed_for_its_component() -> None:
    root = analysed("")
    get_joints = next(f for f in predefined.predefined(root) if f.name == "getJoints")
    assert function_lookup.return_type(get_joints) == "JVector<left_arm>"


def test_the_panda_arm_hand_contains_exactly_one_chain_so_it_has_moveto_cvector() -> None:
    found = texts(analysed("", "panda"))
    assert "void panda_arm_hand.moveTo(CVector) move-pose" in found
    assert "void panda_hand.moveTo(CVector) move-pose" not in found
    assert [t for t in found if t.endswith("state")] == [
        "void panda_arm.ready() state", "void panda_arm.extended() state",
        "void panda_hand.open() state", "void panda_hand.close() state",
        "void panda_arm_hand.ready() state"]


def test_every_group_and_state_of_the_model_has_its_declaration() -> None:
    for name in ("yumi", "panda"):
        signatures = {function_lookup.signature(f)
                      for f in predefined.predefined(analysed("", name))}
        for group_name, group in model(name).groups.items():
            assert (group_name, "moveTo", ("JVector",)) in signatures
            assert ((group_name, "moveTo", ("CVector",)) in signatures) == group.is_chain
            assert all((group_name, s, ()) in signatures for s in group.states)


def test_the_nta_is_part_of_the_tree_but_not_of_the_parsed_children() -> None:
    root = analysed("left_arm.home()\n")
    decls = predefined.predefined(root)
    assert predefined.predefined(root) is decls  # memoised
    assert decls.parent is root
    assert all(isinstance(f, PredefinedFunc) and f.root() is root for f in decls)
    with_receiver = next(f for f in decls if f.receiver is not None)
    assert robot.robot_model(with_receiver.receiver) is model("yumi")  # inherited attributes reach
    assert not any(isinstance(n, PredefinedFunc) for n in root.walk())


def test_lookup_finds_predefined_declarations_like_user_ones() -> None:
    root = analysed("float d = length([1, 2, 3, 0, 0, 0])\nleft_gripper.open()\n")
    calls = [n for n in root.program.walk() if isinstance(n, Call)]
    found = [function_lookup.resolve(c) for c in calls]
    decls = list(predefined.predefined(root))
    assert found == [decls[0], next(f for f in decls if f.receiver is not None
                                    and f.receiver.name == "left_gripper" and f.name == "open")]
    assert [predefined.predefined_kind(f) for f in found if f is not None] == [
        predefined.LENGTH, predefined.STATE]
    assert not language.diagnostics(root)


def test_building_is_pure() -> None:
    first = predefined.build_predefined(model("yumi"))
    second = predefined.build_predefined(model("yumi"))
    assert first is not second and first.tree_equal(second)
    assert all(f.span is None and len(f.body.stmt_list) == 0 for f in first)
