"""Lowering of Part B (docs/language.md B1-B7) to the IR of ir/program.py."""

from __future__ import annotations

import pytest

from rdsl.ir import program as ir
from rdsl.ir.transformation import Transformation
from rdsl.ir.vectors import ComponentValue, CVectorValue, ObjectValue
from tests.analysis.test_lowering import lowered
from tests.robot_models import model

ARMS = "left_arm is Arm\nright_arm is Arm\n"
P = "CVector p = [0.4, 0.2, 0.25, 180, 0, 90]\n"


def last(program: ir.Program) -> ir.Stmt:
    return program.body[-1]


def test_if_else_if_else_is_one_list_of_branches() -> None:
    program = lowered("int n = 2\nn = n + 1\nif n > 3\n    left_arm.home()\nelse if n == 2\n"
                      "    right_arm.home()\nelse if !(n < 0)\n    left_arm.ready()\nelse\n"
                      "    print(\"none\")\n")
    stmt = last(program)
    assert isinstance(stmt, ir.If)
    ops = [type(c).__name__ for c, _ in stmt.branches]
    assert ops == ["Compare", "Compare", "Not"]
    assert [b[0].state for _, b in stmt.branches if isinstance(b[0], ir.Motion)] == [
        "home", "home", "ready"]
    (printed,) = stmt.orelse
    assert isinstance(printed, ir.Print)
    assert printed.arguments == (ir.Const("none", "string", printed.arguments[0].loc),)


def test_while_logic_and_fields() -> None:
    program = lowered(P + "p = p + up\nbool go = true\nwhile go && p.z > 0.1 || go == false\n"
                      "    go = false\n")
    stmt = last(program)
    assert isinstance(stmt, ir.While)
    cond = stmt.condition
    assert isinstance(cond, ir.Logic) and cond.op == "||"
    inner = cond.left
    assert isinstance(inner, ir.Logic) and inner.op == "&&"
    compare = inner.right
    assert isinstance(compare, ir.Compare) and compare.op == ">"
    field = compare.left
    assert isinstance(field, ir.Field) and field.field == "z" and field.type == "float"
    assert isinstance(field.target, ir.VarRef) and field.target.name == "p"


def test_known_conditions_fold_to_bool_constants() -> None:
    program = lowered("bool b = 1 < 2 && !false\n")
    (declare,) = program.body
    assert isinstance(declare, ir.Declare) and declare.type == "bool"
    assert declare.init == ir.Const(True, "bool", declare.init.loc)


def test_prelude_directions_and_pose_literals_fold_but_variables_stay() -> None:
    """A known value is folded unless it reads a variable: generated code keeps the
    variable the source wrote (issue 13, "generated code people can edit")."""
    program = lowered(P + "CVector q = p + 5 cm * down\nTransformation t = Pose p\n"
                      "CVector down = [0, 0, 2, 0, 0, 0]\nCVector r = down\n"
                      "Transformation u = Pose [0.4, 0.2, 0.25, 180, 0, 90]\n")
    q, t, r, u = program.body[1], program.body[2], program.body[4], program.body[5]
    assert isinstance(q, ir.Declare) and isinstance(q.init, ir.Binary)
    assert isinstance(q.init.left, ir.VarRef) and q.init.left.name == "p"
    offset = q.init.right  # `5 cm * down`: no variable, folded
    assert isinstance(offset, ir.Const) and isinstance(offset.value, CVectorValue)
    assert offset.value.values == pytest.approx((0, 0, -0.05, 0, 0, 0))
    assert isinstance(t, ir.Declare) and isinstance(t.init, ir.MakeTransformation)
    assert t.init.kind == "Pose" and isinstance(t.init.argument, ir.VarRef)
    assert isinstance(u, ir.Declare) and isinstance(u.init, ir.Const)
    assert isinstance(u.init.value, Transformation)
    assert isinstance(r, ir.Declare) and isinstance(r.init, ir.VarRef)  # shadowed by the user


def test_pose_of_an_unknown_frame_is_a_constructor() -> None:
    program = lowered("transform Pose left_arm.getPosition()\n    left_arm.home()\n")
    stmt = last(program)
    assert isinstance(stmt, ir.Transform)
    make = stmt.transformation
    assert isinstance(make, ir.MakeTransformation) and make.kind == "Pose"
    assert isinstance(make.argument, ir.Getter) and make.argument.kind == "getPosition"


def test_the_new_motion_kinds_carry_vias_and_force() -> None:
    program = lowered(P + "left_arm.moveLinear(p)\nleft_arm.moveVia(p + up, p + down, p)\n"
                      "left_arm.moveArc(p + up, p)\nleft_arm.moveRelative(5 cm * up)\n"
                      "left_arm.contactMove(p)\nleft_arm.contactMove(p, 3)\n")
    motions = [s for s in program.body if isinstance(s, ir.Motion)]
    assert [m.kind for m in motions] == ["moveLinear", "moveVia", "moveArc", "moveRelative",
                                         "contactMove", "contactMove"]
    assert all(m.component == "left_arm" and m.joints == model("yumi").groups["left_arm"].joints
               for m in motions)
    assert len(motions[1].vias) == 2 and len(motions[2].vias) == 1
    assert motions[4].force is None
    assert isinstance(motions[5].force, ir.Const) and motions[5].force.value == 3


def test_getters_setters_locate_and_objects() -> None:
    program = lowered(
        "Object brick = box([0.4, 0.2, 0.05, 0, 0, 90], 4 cm, 20 mm, 0.02)\n"
        "Object table = fixedCylinder([0.4, 0, -0.01, 0, 0, 0], 0.5, 2 cm)\n"
        "CVector at = locate(brick)\nleft_arm.setSpeed(0.5)\nleft_arm.setTool(up)\n"
        "bool held = left_gripper.holding()\nJVector<left_arm> j = left_arm.getJoints()\n"
        "left_arm.getPosition()\n")
    brick, table = program.objects
    assert (brick.name, brick.shape, brick.fixed) == ("brick", "box", False)
    assert brick.pose == (0.4, 0.2, 0.05, 0.0, 0.0, 90.0)
    assert brick.size == pytest.approx((0.04, 0.02, 0.02))
    assert (table.shape, table.fixed, table.size) == ("cylinder", True, pytest.approx((0.5, 0.02)))
    declare_brick, _, at, speed, tool, held, joints, discarded = program.body
    assert isinstance(declare_brick, ir.Declare) and declare_brick.var == brick.var
    assert declare_brick.init == ir.Const(ObjectValue("brick"), "Object", declare_brick.init.loc)
    assert isinstance(at, ir.Declare) and isinstance(at.init, ir.Locate)
    assert isinstance(at.init.object, ir.VarRef) and at.init.object.var == brick.var
    assert isinstance(speed, ir.Setter) and (speed.component, speed.kind) == ("left_arm",
                                                                              "setSpeed")
    assert isinstance(tool, ir.Setter) and tool.kind == "setTool"
    assert isinstance(held, ir.Declare) and held.init == ir.Getter(
        "left_gripper", "holding", held.init.loc, "bool")
    assert isinstance(joints, ir.Declare) and joints.type == "JVector"
    assert isinstance(joints.init, ir.Getter) and joints.init.type == "JVector"
    # a getter whose value is unused still waits: a hidden declaration
    assert isinstance(discarded, ir.Declare) and isinstance(discarded.init, ir.Getter)


def test_syncs_after_and_of_every_component() -> None:
    program = lowered("sync [left_arm right_arm] after [left_gripper]\nsync\n")
    one_way, every = program.body
    assert isinstance(one_way, ir.Sync)
    assert (one_way.components, one_way.after) == (("left_arm", "right_arm"), ("left_gripper",))
    assert isinstance(every, ir.Sync)
    assert every.components == every.after == tuple(model("yumi").groups)


def test_follows_and_together() -> None:
    program = lowered(P + "right_arm follows left_arm\n    left_arm.moveLinear(p)\n"
                      "together [left_arm right_arm]\n    left_arm.moveTo(p)\n"
                      "    right_arm.moveTo(p)\n")
    follows, together = program.body[1:]
    assert isinstance(follows, ir.Follows)
    assert (follows.follower, follows.master) == ("right_arm", "left_arm")
    assert [m.kind for m in follows.body if isinstance(m, ir.Motion)] == ["moveLinear"]
    assert isinstance(together, ir.Together)
    assert together.components == ("left_arm", "right_arm") and len(together.body) == 2


def test_a_call_on_a_component_value_dispatches_over_every_member_in_srdf_order() -> None:
    program = lowered(ARMS + P + "void Arm.reach(CVector at)\n    Arm.moveLinear(at)\n"
                      "Arm worker = right_arm\nworker.reach(p)\nworker.moveTo(p)\n"
                      "CVector q = worker.getPosition()\n")
    declare, call, move, getter = program.body[1:]
    assert isinstance(declare, ir.Declare) and declare.type == "Component"
    assert declare.init == ir.Const(ComponentValue("right_arm"), "Component",
                                    declare.init.loc)
    assert isinstance(call, ir.Dispatch) and isinstance(call.receiver, ir.VarRef)
    assert call.receiver.var == declare.var
    assert [(name, stmts[0].function) for name, stmts in call.cases
            if isinstance(stmts[0], ir.Call)] == [
        ("left_arm", "reach@left_arm(CVector)"), ("right_arm", "reach@right_arm(CVector)")]
    assert isinstance(move, ir.Dispatch)
    assert [(n, s[0].component) for n, s in move.cases if isinstance(s[0], ir.Motion)] == [
        ("left_arm", "left_arm"), ("right_arm", "right_arm")]
    assert isinstance(getter, ir.Declare) and isinstance(getter.init, ir.DispatchValue)
    assert [(n, e.component) for n, e in getter.init.cases if isinstance(e, ir.Getter)] == [
        ("left_arm", "left_arm"), ("right_arm", "right_arm")]


def test_a_call_on_a_call_returning_a_component_dispatches_on_its_value() -> None:
    program = lowered(ARMS + "Hand left_arm.hand()\n    return left_gripper\n"
                      "Hand right_arm.hand()\n    return right_gripper\n"
                      "left_gripper is Hand\nright_gripper is Hand\n"
                      "void Arm.grip()\n    Arm.hand().close()\n    print(Arm)\n"
                      "right_arm.grip()\n")
    body = program.functions["grip@right_arm()"].body
    dispatch, printed = body
    assert isinstance(dispatch, ir.Dispatch)
    assert isinstance(dispatch.receiver, ir.CallValue)
    assert dispatch.receiver.function == "hand@right_arm()"
    assert [n for n, _ in dispatch.cases] == ["left_gripper", "right_gripper"]
    assert isinstance(printed, ir.Print)
    assert printed.arguments[0] == ir.Const(ComponentValue("right_arm"), "Component",
                                            printed.arguments[0].loc)
    assert program.functions["hand@right_arm()"].return_type == "Component"
    assert "hand@left_arm()" not in program.functions  # only what is reachable


def test_component_valued_members_become_dispatches_around_the_statement() -> None:
    program = lowered(ARMS + P + "Arm a = left_arm\nArm b = right_arm\nsync [a left_gripper]\n"
                      "b follows a\n    a.moveLinear(p)\n")
    sync, follows = program.body[3:]
    assert isinstance(sync, ir.Dispatch)
    inner = {n: s[0] for n, s in sync.cases}
    assert isinstance(inner["left_arm"], ir.Sync)
    assert inner["left_arm"].components == ("left_arm", "left_gripper")
    assert isinstance(inner["right_arm"], ir.Sync)
    assert inner["right_arm"].components == ("right_arm", "left_gripper")
    assert isinstance(follows, ir.Dispatch) and isinstance(follows.receiver, ir.VarRef)
    assert follows.receiver.name == "b"  # the follower's dispatch is the outer one
    pairs = []
    for follower, (nested,) in follows.cases:
        assert isinstance(nested, ir.Dispatch)
        for master, (stmt,) in nested.cases:
            assert isinstance(stmt, ir.Follows)
            pairs.append((stmt.follower, stmt.master, follower, master))
    assert pairs == [(f, m, f, m) for f in ("left_arm", "right_arm")
                     for m in ("left_arm", "right_arm")]


def test_overload_specificity_picks_the_typed_jvector_and_the_sub_component() -> None:
    program = lowered(ARMS + "void Arm.pose(JVector j)\n    Arm.home()\n"
                      "void Arm.pose(JVector<Arm> j)\n    Arm.ready()\n"
                      "void greet(Arm a)\n    print(\"arm \", a)\n"
                      "void greet(left_arm a)\n    print(\"left \", a)\n"
                      "left_arm.pose(<0 -130 -135 30 0 40 0>)\ngreet(left_arm)\n"
                      "greet(right_arm)\n")
    pose, left, right = program.body
    assert isinstance(pose, ir.Call) and pose.function == "pose@left_arm(JVector<Arm>)"
    assert isinstance(left, ir.Call) and left.function == "greet(left_arm)"
    assert isinstance(right, ir.Call) and right.function == "greet(Arm)"
    assert program.functions["greet(Arm)"].params[0].type == "Component"


def test_get_joints_on_an_abstract_receiver_is_a_getter_of_the_running_component() -> None:
    program = lowered(ARMS + "void Arm.back()\n    JVector<Arm> start = Arm.getJoints()\n"
                      "    Arm.moveTo(start)\nright_arm.back()\n")
    declare, move = program.functions["back@right_arm()"].body
    assert isinstance(declare, ir.Declare) and declare.type == "JVector"
    assert declare.init == ir.Getter("right_arm", "getJoints", declare.init.loc, "JVector")
    assert isinstance(move, ir.Motion) and move.component == "right_arm"


def test_a_variable_shadows_the_component_of_its_name_as_a_receiver_and_member() -> None:
    program = lowered(ARMS + "Arm left_arm = right_arm\nleft_arm.home()\nsync [left_arm]\n")
    declare, call, sync = program.body
    assert isinstance(declare, ir.Declare) and declare.type == "Component"
    assert isinstance(call, ir.Dispatch) and isinstance(call.receiver, ir.VarRef)
    assert call.receiver.var == declare.var
    assert isinstance(sync, ir.Dispatch) and [n for n, _ in sync.cases] == ["left_arm",
                                                                            "right_arm"]
