"""The lowered program form: the one backend-neutral program every back end consumes.

Lowering (`rdsl.analysis.lowering`) produces it from the analysed AST. Everything that needs
analysis is already decided here, so no back end redoes it:
- every call is resolved to one `Function` (functions on abstract components are
  monomorphised: one copy per concrete component, the receiver replaced by that component);
- every motion names its concrete component, its joints and its kind;
- every variable use names its unique declaration (`VarId`);
- unit suffixes are applied: numbers are in the language's user units (metres for lengths,
  degrees for angles), so a CVector value is `(x, y, z, roll, pitch, yaw)` in metres and
  degrees, and a JVector value is degrees (revolute) or metres (prismatic) per joint;
- statically known Transformations are folded to `Const` values of `Transformation`.

Run-time values (`Value`): `int`, `float`, `CVectorValue`, `JVectorValue`, and
`rdsl.robots.transformation.Transformation`. Back ends convert to SI (metres, radians) at
the motion, where the joint types are known.

Plain frozen data: back ends pattern-match on the classes.
"""

from __future__ import annotations

from typing import Literal, TypeAlias

import attrs

TypeName: TypeAlias = Literal["void", "int", "float", "CVector", "JVector", "Transformation"]
VarId: TypeAlias = str
"""Unique per declaration in the whole program, e.g. `"x@12:5"`; readable in generated code."""
FunctionId: TypeAlias = str
"""Unique per (monomorphised) function, e.g. `"reach@left_arm(CVector)"`."""


@attrs.frozen
class Loc:
    """Source position of a lowered construct (1-based), for traces and run-time errors."""

    line: int
    col: int
    end_line: int = 0
    end_col: int = 0


@attrs.frozen
class CVectorValue:
    """A Cartesian pose `[x y z roll pitch yaw]`: metres and degrees (docs/language.md A4)."""

    values: tuple[float, float, float, float, float, float]


@attrs.frozen
class JVectorValue:
    """One value per joint, degrees for revolute and metres for prismatic joints."""

    values: tuple[float, ...]


# --- expressions -------------------------------------------------------------------------


@attrs.frozen
class Const:
    value: object  # a Value: int | float | CVectorValue | JVectorValue | Transformation
    type: TypeName
    loc: Loc


@attrs.frozen
class VarRef:
    var: VarId
    name: str  # the source name, for messages ("variable 'x' is read before ...")
    type: TypeName
    loc: Loc


@attrs.frozen
class Unary:
    op: Literal["-"]
    operand: Expr
    type: TypeName
    loc: Loc


BinaryOp: TypeAlias = Literal["+", "-", "*", "/", "<<"]
TransformKind: TypeAlias = Literal[
    "Translate", "Scale", "RotateX", "RotateY", "RotateZ", "MirrorX", "MirrorY", "MirrorZ"
]


@attrs.frozen
class Binary:
    """`+ - * /` on numbers and vectors, `<<` on Transformations (A3, A5)."""

    op: BinaryOp
    left: Expr
    right: Expr
    type: TypeName
    loc: Loc


@attrs.frozen
class MakeCVector:
    elements: tuple[Expr, ...]  # six numbers, already in metres / degrees
    loc: Loc
    type: TypeName = "CVector"


@attrs.frozen
class MakeJVector:
    elements: tuple[Expr, ...]
    loc: Loc
    type: TypeName = "JVector"


@attrs.frozen
class MakeTransformation:
    """A transformation constructor whose argument is not statically known."""

    kind: TransformKind
    argument: Expr | None  # CVector for Translate, number for Scale/Rotate*, None for Mirror*
    loc: Loc
    type: TypeName = "Transformation"


@attrs.frozen
class CallValue:
    """A call of a non-void user function used as an expression."""

    function: FunctionId
    arguments: tuple[Expr, ...]
    type: TypeName
    loc: Loc


@attrs.frozen
class Length:
    """The predefined `float length(CVector v)`: the norm of the position part, metres."""

    argument: Expr
    loc: Loc
    type: TypeName = "float"


Expr: TypeAlias = (
    Const | VarRef | Unary | Binary | MakeCVector | MakeJVector | MakeTransformation
    | CallValue | Length
)


# --- statements --------------------------------------------------------------------------


@attrs.frozen
class Declare:
    """A variable declaration; `init` None leaves it without a value until assigned."""

    var: VarId
    name: str
    type: TypeName
    init: Expr | None
    loc: Loc


@attrs.frozen
class Assign:
    var: VarId
    name: str
    value: Expr
    loc: Loc


@attrs.frozen
class Call:
    """A call statement of a user function (its value, if any, is discarded)."""

    function: FunctionId
    arguments: tuple[Expr, ...]
    loc: Loc


@attrs.frozen
class Motion:
    """A queued motion of one concrete component (A9): it does not wait.

    kind "moveTo": `target` is a CVector (Cartesian: mapped by the current Transformation) or
    a JVector (joint target, unchanged by transformations). kind "state": `state` names an
    SRDF group_state of `component`; `target` is None.
    """

    component: str
    kind: Literal["moveTo", "state"]
    target: Expr | None
    state: str | None
    joints: tuple[str, ...]  # the component's joints in SRDF/URDF group order
    loc: Loc


@attrs.frozen
class Sync:
    components: tuple[str, ...]  # concrete components, in source order
    loc: Loc


@attrs.frozen
class Repeat:
    """`repeat (count)` block; `count` None repeats forever (a simulator stops at its limit)."""

    count: Expr | None
    body: tuple[Stmt, ...]
    loc: Loc


@attrs.frozen
class Transform:
    """Run `body` under `transformation` composed inside the current one (outer << inner)."""

    transformation: Expr
    body: tuple[Stmt, ...]
    loc: Loc


@attrs.frozen
class Return:
    value: Expr
    loc: Loc


Stmt: TypeAlias = Declare | Assign | Call | Motion | Sync | Repeat | Transform | Return


# --- program -----------------------------------------------------------------------------


@attrs.frozen
class Param:
    var: VarId
    name: str
    type: TypeName


@attrs.frozen
class Function:
    """One monomorphised function: `component` is the concrete receiver (None for global)."""

    id: FunctionId
    name: str
    component: str | None
    params: tuple[Param, ...]
    return_type: TypeName
    body: tuple[Stmt, ...]
    loc: Loc


@attrs.frozen
class Program:
    """A whole lowered program: top-level statements in order, and every reachable function."""

    file: str
    robot: str
    components: tuple[str, ...]  # every concrete component (SRDF group), SRDF order
    component_joints: dict[str, tuple[str, ...]] = attrs.field(hash=False)
    functions: dict[FunctionId, Function] = attrs.field(hash=False)
    body: tuple[Stmt, ...] = ()
