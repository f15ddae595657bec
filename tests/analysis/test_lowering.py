"""Lowering: resolved calls, monomorphised functions, motions with their joints, units."""

from __future__ import annotations

import pytest

from rdsl.analysis.lowering import lower, number_value
from rdsl.api import check_source
from rdsl.ast_spec import rdsl_nodes as ast
from rdsl.ir import program as ir
from rdsl.ir.vectors import CVectorValue
from tests.robot_models import model


def lowered(source: str, robot: str = "yumi") -> ir.Program:
    result = check_source(source, model(robot), "t.rdsl")
    assert result.ok, [d.message for d in result.diagnostics]
    assert result.compilation is not None
    return lower(result.compilation)


def motions(stmts: tuple[ir.Stmt, ...]) -> list[ir.Motion]:
    return [s for s in stmts if isinstance(s, ir.Motion)]


def test_function_on_abstract_component_is_monomorphised_per_receiver() -> None:
    program = lowered(
        "left_arm is Arm\nright_arm is Arm\n"
        "void Arm.up()\n    Arm.home()\n"
        "left_arm.up()\nright_arm.up()\nleft_arm.up()\n")
    calls = [s for s in program.body if isinstance(s, ir.Call)]
    assert [c.function for c in calls] == ["up@left_arm()", "up@right_arm()", "up@left_arm()"]
    assert set(program.functions) == {"up@left_arm()", "up@right_arm()"}
    for fid, component in (("up@left_arm()", "left_arm"), ("up@right_arm()", "right_arm")):
        (motion,) = motions(program.functions[fid].body)
        assert (motion.component, motion.kind, motion.state) == (component, "state", "home")
        assert motion.joints == model("yumi").groups[component].joints


def test_subgroup_function_runs_on_the_subgroup() -> None:
    program = lowered(
        "// robot: panda\npanda_hand is Hand\nvoid Hand.half()\n    Hand.moveTo(<0.02>)\n"
        "panda_arm_hand.half()\npanda_arm_hand.open()\n", robot="panda")
    call, state = program.body
    assert isinstance(call, ir.Call) and call.function == "half@panda_hand()"
    (move,) = motions(program.functions["half@panda_hand()"].body)
    assert move.component == "panda_hand" and len(move.joints) == 1
    assert isinstance(state, ir.Motion) and state.component == "panda_hand"


def test_units_are_converted_to_metres_and_degrees() -> None:
    program = lowered("CVector c = [25 mm, 2 cm, 0.5, 1.5707963267948966 rad, 0, 90 deg]\n")
    (declare,) = program.body
    assert isinstance(declare, ir.Declare) and isinstance(declare.init, ir.Const)
    value = declare.init.value
    assert isinstance(value, CVectorValue)
    assert value.values == pytest.approx((0.025, 0.02, 0.5, 90.0, 0.0, 90.0))


@pytest.mark.parametrize(("text", "is_int", "unit", "value"), [
    ("42", True, "", 42), ("1.5", False, "", 1.5), ("10", True, "cm", 0.1),
    ("25", True, "mm", 0.025), ("90", True, "deg", 90.0)])
def test_number_values(text: str, is_int: bool, unit: str, value: float) -> None:
    result = number_value(ast.NumLit(text, is_int, unit))
    assert result == pytest.approx(value) and type(result) is type(value)


def test_variables_get_unique_ids_and_calls_keep_their_structure() -> None:
    program = lowered(
        "float f(float x)\n    float y = x * 2\n    return y\n"
        "float x = 1\nrepeat (2)\n    x = f(x)\n")
    declare, repeat = program.body
    assert isinstance(declare, ir.Declare) and isinstance(repeat, ir.Repeat)
    (assign,) = repeat.body
    assert isinstance(assign, ir.Assign) and assign.var == declare.var
    assert isinstance(assign.value, ir.CallValue) and assign.value.function == "f(float)"
    param = program.functions["f(float)"].params[0]
    assert param.var != declare.var and param.name == "x"


def test_transform_blocks_and_syncs_lower_to_their_forms() -> None:
    program = lowered(
        "left_arm is Arm\nvoid Arm.go(CVector p)\n    Arm.moveTo(p)\n    sync [Arm left_gripper]\n"
        "Transformation t = RotateZ 30 << MirrorY\ntransform t\n"
        "    left_arm.go([0.4, 0.2, 0.2, 180, 0, 90])\n")
    _, block = program.body
    assert isinstance(block, ir.Transform)
    body = program.functions["go@left_arm(CVector)"].body
    assert isinstance(body[1], ir.Sync) and body[1].components == ("left_arm", "left_gripper")


def test_a_sum_of_thousands_of_terms_lowers_without_recursion() -> None:
    program = lowered("void f(float a)\n    float s = a" + " + a" * 3000 + "\nf(1)\n")
    (declare,) = program.functions["f(float)"].body
    assert isinstance(declare, ir.Declare)
    depth, node = 0, declare.init
    while isinstance(node, ir.Binary):
        depth, node = depth + 1, node.left
    assert depth == 3000 and isinstance(node, ir.VarRef)
