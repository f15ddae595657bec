"""Builders of lowered programs for the trace back end's tests (a YuMi-like component set).

The joint names are the YuMi's; the limits are the published YuMi IRB 14000 joint ranges
(degrees: 1 and 7 +-168.5, 2 -143.5..43.5, 3 -123.5..80, 4 +-290, 5 -88..138, 6 +-229),
converted to radians; grippers are prismatic 0..25 mm. Arms list their joints in chain order
1, 2, 7, 3, 4, 5, 6, as the YuMi's URDF does.
"""

from __future__ import annotations

import math
from typing import Literal, cast

from rdsl.backends.planning.planner import JointSpec, UnitPlanner
from rdsl.ir import program as ir
from rdsl.ir.program import Loc, TypeName
from rdsl.ir.transformation import Transformation
from rdsl.ir.vectors import CVectorValue, JVectorValue

FILE = "test.rdsl"
ORDER = (1, 2, 7, 3, 4, 5, 6)  # the YuMi's chain order of its joints, base to flange
LEFT = tuple(f"yumi_joint_{i}_l" for i in ORDER)
RIGHT = tuple(f"yumi_joint_{i}_r" for i in ORDER)
COMPONENT_JOINTS: dict[str, tuple[str, ...]] = {
    "left_arm": LEFT,
    "right_arm": RIGHT,
    "left_gripper": ("gripper_l_joint",),
    "right_gripper": ("gripper_r_joint",),
    "both_arms": LEFT + RIGHT,
}
COMPONENTS = tuple(COMPONENT_JOINTS)
_ARM_LIMITS_DEG = {1: (-168.5, 168.5), 2: (-143.5, 43.5), 3: (-123.5, 80.0), 4: (-290.0, 290.0),
                   5: (-88.0, 138.0), 6: (-229.0, 229.0), 7: (-168.5, 168.5)}
JOINT_SPECS: dict[str, JointSpec] = {
    **{f"yumi_joint_{i}_{side}": JointSpec(f"yumi_joint_{i}_{side}", "revolute",
                                           math.radians(lo), math.radians(hi))
       for i, (lo, hi) in _ARM_LIMITS_DEG.items() for side in "lr"},
    "gripper_l_joint": JointSpec("gripper_l_joint", "prismatic", 0.0, 0.025),
    "gripper_r_joint": JointSpec("gripper_r_joint", "prismatic", 0.0, 0.025),
}
STATES = {
    "left_gripper": {"open": {"gripper_l_joint": 0.025}, "close": {"gripper_l_joint": 0.0}},
    "right_gripper": {"open": {"gripper_r_joint": 0.025}, "close": {"gripper_r_joint": 0.0}},
}


def unit_planner() -> UnitPlanner:
    return UnitPlanner(JOINT_SPECS, STATES)


def at(line: int, col: int = 1) -> Loc:
    return Loc(line, col)


def num(value: int | float, line: int = 1) -> ir.Const:
    return ir.Const(value, "int" if isinstance(value, int) else "float", at(line))


def cv(*values: float, line: int = 1) -> ir.Const:
    assert len(values) == 6
    six = cast(tuple[float, float, float, float, float, float], tuple(float(v) for v in values))
    return ir.Const(CVectorValue(six), "CVector", at(line))


def jv(*values: float, line: int = 1) -> ir.Const:
    return ir.Const(JVectorValue(tuple(float(v) for v in values)), "JVector", at(line))


def const_t(value: Transformation, line: int = 1) -> ir.Const:
    return ir.Const(value, "Transformation", at(line))


TransformKind = Literal["Translate", "Scale", "RotateX", "RotateY", "RotateZ", "MirrorX",
                        "MirrorY", "MirrorZ"]
BinaryOp = Literal["+", "-", "*", "/", "<<"]
KINDS: tuple[TransformKind, ...] = ("Translate", "Scale", "RotateX", "RotateY", "RotateZ",
                                    "MirrorX", "MirrorY", "MirrorZ")


def make_t(
    kind: TransformKind, argument: ir.Expr | None = None, line: int = 1
) -> ir.MakeTransformation:
    return ir.MakeTransformation(kind, argument, at(line))


def var(name: str, type_: TypeName, declared_line: int, line: int = 1) -> ir.VarRef:
    return ir.VarRef(f"{name}@{declared_line}", name, type_, at(line))


def declare(name: str, type_: TypeName, init: ir.Expr | None, line: int) -> ir.Declare:
    return ir.Declare(f"{name}@{line}", name, type_, init, at(line))


def assign(name: str, declared_line: int, value: ir.Expr, line: int = 1) -> ir.Assign:
    return ir.Assign(f"{name}@{declared_line}", name, value, at(line))


def binary(
    op: BinaryOp, left: ir.Expr, right: ir.Expr, type_: TypeName, line: int = 1
) -> ir.Binary:
    return ir.Binary(op, left, right, type_, at(line))


def move(component: str, target: ir.Expr, line: int, col: int = 1) -> ir.Motion:
    return ir.Motion(component, "moveTo", target, None, COMPONENT_JOINTS[component],
                     at(line, col))


def state(component: str, name: str, line: int) -> ir.Motion:
    return ir.Motion(component, "state", None, name, COMPONENT_JOINTS[component], at(line))


def sync(*components: str, line: int) -> ir.Sync:
    return ir.Sync(tuple(components), at(line))


def repeat(count: ir.Expr | None, *body: ir.Stmt, line: int) -> ir.Repeat:
    return ir.Repeat(count, tuple(body), at(line))


def transform(transformation: ir.Expr, *body: ir.Stmt, line: int) -> ir.Transform:
    return ir.Transform(transformation, tuple(body), at(line))


def call(function: str, *arguments: ir.Expr, line: int = 1) -> ir.Call:
    return ir.Call(function, tuple(arguments), at(line))


def function(fid: str, component: str | None, params: tuple[tuple[str, TypeName], ...],
             return_type: TypeName, *body: ir.Stmt, line: int = 1) -> ir.Function:
    """`params` are (name, type); their VarIds are `name@line` of the function."""
    return ir.Function(fid, fid.split("@")[0].split("(")[0], component,
                       tuple(ir.Param(f"{n}@{line}", n, t) for n, t in params), return_type,
                       tuple(body), at(line))


def program(*body: ir.Stmt, functions: tuple[ir.Function, ...] = ()) -> ir.Program:
    return ir.Program(FILE, "yumi", COMPONENTS, COMPONENT_JOINTS,
                      {f.id: f for f in functions}, tuple(body))
