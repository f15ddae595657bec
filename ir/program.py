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
`rdsl.ir.transformation.Transformation`; Part B adds `bool`, `str` (print arguments only),
`ComponentValue` and `ObjectValue` (rdsl.ir.vectors).

Part B (docs/language.md B1-B7) in this form:
- calls on a component-typed expression are resolved by lowering into `Dispatch` (a statement)
  or `DispatchValue` (an expression): the receiver is evaluated at run time and the case of
  its concrete component runs; every case is ordinary monomorphised IR. So every `Motion`,
  `Getter`, `Setter`, `Sync`, `Follows` and `Together` names concrete components only (a
  member that is a component-valued variable becomes a `Dispatch` around the statement);
- world objects are `Program.objects` (constant, top level); an Object variable's value is
  `ObjectValue(name)`; prelude directions are folded to `Const`.

Back ends convert to SI (metres, radians) at the motion, where the joint types are known.

Plain frozen data: back ends pattern-match on the classes.
"""

from __future__ import annotations

from typing import Literal, TypeAlias

import attrs

from rdsl.ir.transformation import TransformationKind

TypeName: TypeAlias = Literal[
    "void", "int", "float", "CVector", "JVector", "Transformation",
    # Part B (docs/language.md B2): a `JVector<C>` is "JVector" here (its length was checked);
    # "Component" is any component-typed value (`ComponentValue`), "Object" a world object
    # (`ObjectValue`), "string" only an argument of `Print`.
    "bool", "Component", "Object", "string",
]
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

    kind: TransformationKind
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


CompareOp: TypeAlias = Literal["==", "!=", "<", "<=", ">", ">="]


@attrs.frozen
class Compare:
    """A comparison (B2): numbers (int widens to float), or `==`/`!=` of bools or components."""

    op: CompareOp
    left: Expr
    right: Expr
    loc: Loc
    type: TypeName = "bool"


@attrs.frozen
class Logic:
    """`&&` / `||`, short-circuit: `right` is evaluated only when `left` does not decide."""

    op: Literal["&&", "||"]
    left: Expr
    right: Expr
    loc: Loc
    type: TypeName = "bool"


@attrs.frozen
class Not:
    operand: Expr
    loc: Loc
    type: TypeName = "bool"


CVectorField: TypeAlias = Literal["x", "y", "z", "roll", "pitch", "yaw"]


@attrs.frozen
class Field:
    """`p.x` ... `p.yaw` of a CVector: metres or degrees, as the value holds them (B2)."""

    target: Expr
    field: CVectorField
    loc: Loc
    type: TypeName = "float"


GetterKind: TypeAlias = Literal["getPosition", "getJoints", "contact", "holding"]


@attrs.frozen
class Getter:
    """A getter of one concrete component (B6): it waits for the component's queued motions,
    sets the program clock, then reads. getPosition gives E⁻¹(TCP pose) under the current
    transformation (a CVector), getJoints a JVector, contact/holding a bool."""

    component: str
    kind: GetterKind
    loc: Loc
    type: TypeName


@attrs.frozen
class Locate:
    """`locate(o)` (B5): waits for every queued motion, gives E⁻¹(o's current pose)."""

    object: Expr  # of type Object
    loc: Loc
    type: TypeName = "CVector"


@attrs.frozen
class DispatchValue:
    """A call on a component-typed expression used as a value: `receiver` is evaluated once;
    the expression of its concrete component's case is the value. `cases` lists every concrete
    component the receiver's static type admits, in SRDF order."""

    receiver: Expr
    cases: tuple[tuple[str, Expr], ...]
    type: TypeName
    loc: Loc


Expr: TypeAlias = (
    Const | VarRef | Unary | Binary | MakeCVector | MakeJVector | MakeTransformation
    | CallValue | Length
    | Compare | Logic | Not | Field | Getter | Locate | DispatchValue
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


MotionKind: TypeAlias = Literal[
    "moveTo", "state", "moveLinear", "moveVia", "moveArc", "moveRelative", "contactMove",
]


@attrs.frozen
class Motion:
    """A queued motion of one concrete component (A9, B3): it does not wait.

    kind "moveTo": `target` is a CVector (Cartesian: mapped by the current Transformation) or
    a JVector (joint target, unchanged by transformations). kind "state": `state` names an
    SRDF group_state of `component`; `target` is None. Part B kinds (CVector targets, mapped
    by the current Transformation unless said otherwise):
    - "moveLinear": straight line to `target`;
    - "moveVia": `vias` are v1..vn (n >= 1), `target` the end;
    - "moveArc": `vias` is the one via point, `target` the end;
    - "moveRelative": `target` is the tool-frame displacement d, *not* mapped (B3 defines the
      end as E(E⁻¹(T)·d));
    - "contactMove": straight line toward `target`; `force` newtons, None for the component's
      `setMaxForce` value.
    """

    component: str
    kind: MotionKind
    target: Expr | None
    state: str | None
    joints: tuple[str, ...]  # the component's joints in SRDF/URDF group order
    loc: Loc
    vias: tuple[Expr, ...] = ()
    force: Expr | None = None


@attrs.frozen
class Sync:
    """`sync [A B]` (`after` None: the same as `components`), `sync [A B] after [C D]` (a
    one-way sync: motions of A, B issued later wait for those of C, D issued before), or `sync`
    alone (`components` and `after` both list every concrete component)."""

    components: tuple[str, ...]  # concrete components, in source order
    loc: Loc
    after: tuple[str, ...] | None = None


@attrs.frozen
class If:
    """`if c1 b1 else if c2 b2 ... else e`: the first branch whose condition holds runs."""

    branches: tuple[tuple[Expr, tuple[Stmt, ...]], ...]
    orelse: tuple[Stmt, ...]
    loc: Loc


@attrs.frozen
class While:
    condition: Expr
    body: tuple[Stmt, ...]
    loc: Loc


@attrs.frozen
class Follows:
    """`follower follows master` + block (B4): concrete chains sharing no joints."""

    follower: str
    master: str
    body: tuple[Stmt, ...]
    loc: Loc


@attrs.frozen
class Together:
    """`together [A B ...]` + block (B4): the k-th motions of the components form step k."""

    components: tuple[str, ...]
    body: tuple[Stmt, ...]
    loc: Loc


SetterKind: TypeAlias = Literal["setSpeed", "setMaxForce", "setTool"]


@attrs.frozen
class Setter:
    """`C.setSpeed(f)`, `C.setMaxForce(n)`, `C.setTool(t)` (B6): queued like a motion, no time.
    `value` is a float (fraction, newtons) or a CVector (the tool offset, user units)."""

    component: str
    kind: SetterKind
    value: Expr
    loc: Loc


@attrs.frozen
class Print:
    """`print(e1, e2, ...)` (B7): arguments of any type, strings as `Const(type="string")`."""

    arguments: tuple[Expr, ...]
    loc: Loc


@attrs.frozen
class Dispatch:
    """A statement on a component-typed expression (a call, a motion, a setter, a sync member):
    `receiver` is evaluated once and the statements of its concrete component's case run."""

    receiver: Expr
    cases: tuple[tuple[str, tuple[Stmt, ...]], ...]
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


Stmt: TypeAlias = (
    Declare | Assign | Call | Motion | Sync | Repeat | Transform | Return
    | If | While | Follows | Together | Setter | Print | Dispatch
)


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
class ObjectDecl:
    """A world object (B5), declared at top level with constant arguments. `var` is its
    Object variable (whose value is `ObjectValue(name)`); `name` is the variable's name, used
    in the trace and as the object's name in every back end. `pose` places the object's
    centre and axes in the base frame (metres, degrees); `size` is (sx, sy, sz) for a box,
    (radius, height) for a cylinder, metres."""

    var: VarId
    name: str
    shape: Literal["box", "cylinder"]
    fixed: bool
    pose: tuple[float, float, float, float, float, float]
    size: tuple[float, ...]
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
    objects: tuple[ObjectDecl, ...] = ()
