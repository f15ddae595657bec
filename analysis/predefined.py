"""The predefined functions (docs/language.md A7), built from the robot model as part of the tree.

`predefined(root)` is a nonterminal attribute of the `Compilation` root: a `List` of
`PredefinedFunc` declaration nodes (a `FuncDecl` subclass with an empty body and a `Kind`),
so that function lookup finds them exactly like user declarations, by receiver, name and
parameter types:

- `float length(CVector v)`                  kind "length"
- `void C.moveTo(JVector pose)`  for every component C (SRDF group)       "move-joints"
- `void C.moveTo(CVector pose)`  for every C that is a chain (`Group.is_chain`)  "move-pose"
- `void C.s()`  for every SRDF group_state s of group C                   "state"

Part B (B3, B5, B6, B7), after those, so the Part A order is unchanged:

- global: `Object box(CVector pose, float sx, float sy, float sz)`, `cylinder(CVector pose,
  float radius, float height)`, `fixedBox`, `fixedCylinder` ("object"), `CVector
  locate(Object o)` ("locate"), `void print(...)` ("print", variadic: any arguments);
- per group C in SRDF order: `JVector<C> C.getJoints()` ("getter"), `void C.setSpeed(float)`
  ("setter"); for a chain C also `moveLinear(CVector)`, `moveVia(CVector, CVector ...)`
  (variadic: at least two), `moveArc(CVector, CVector)`, `moveRelative(CVector)`,
  `contactMove(CVector)`, `contactMove(CVector, float)` ("motion"), `CVector getPosition()`,
  `bool contact()` ("getter"), `setMaxForce(float)`, `setTool(CVector)` ("setter"); for a
  gripper (the group of an SRDF end effector) `bool holding()` ("getter").

Order: `length`, the Part B globals, then per group in SRDF order its moveTo(JVector),
moveTo(CVector) and states in SRDF order, then its Part B functions. The nodes have no span
(they are not in the source); being an NTA they are not part of the parsed tree, so no
diagnostic is ever collected from them.
"""

from __future__ import annotations

from typing import Final

from rdsl.analysis import robot as robot_
from rdsl.aspects import Aspect
from rdsl.ast_spec.node import List
from rdsl.ast_spec.rdsl_nodes import (
    Block,
    Compilation,
    CompUse,
    FuncDecl,
    JVectorTypeUse,
    Param,
    PredefinedFunc,
    TypeUse,
)
from rdsl.robots.model import RobotModel

aspect = Aspect(__name__)

LENGTH: Final = "length"
MOVE_JOINTS: Final = "move-joints"
MOVE_POSE: Final = "move-pose"
STATE: Final = "state"
MOTION: Final = "motion"
OBJECT: Final = "object"
LOCATE: Final = "locate"
GETTER: Final = "getter"
SETTER: Final = "setter"
PRINT: Final = "print"
KINDS: Final = (LENGTH, MOVE_JOINTS, MOVE_POSE, STATE, MOTION, OBJECT, LOCATE, GETTER, SETTER,
                PRINT)
"""The values of `PredefinedFunc.kind`."""
PART_B_KINDS: Final = frozenset({MOTION, OBJECT, LOCATE, GETTER, SETTER, PRINT})

CHAIN_ONLY: Final = frozenset({"moveLinear", "moveVia", "moveArc", "moveRelative",
                               "contactMove", "getPosition", "contact", "setMaxForce",
                               "setTool"})
"""The Part B functions that need a tool centre point: only chains offer them."""
GRIPPER_ONLY: Final = frozenset({"holding"})
"""The Part B functions only grippers offer."""
VARIADIC_MINIMUM: Final = {"moveVia": 2, "print": 0}
"""Variadic predefined functions: the fewest arguments. `moveVia`'s are all CVectors (its
declaration lists two); `print` takes any number of any type."""

_CHAIN_FUNCTIONS: Final = (
    ("void", "moveLinear", (("CVector", "target"),), MOTION),
    ("void", "moveVia", (("CVector", "via"), ("CVector", "target")), MOTION),
    ("void", "moveArc", (("CVector", "via"), ("CVector", "target")), MOTION),
    ("void", "moveRelative", (("CVector", "displacement"),), MOTION),
    ("void", "contactMove", (("CVector", "target"),), MOTION),
    ("void", "contactMove", (("CVector", "target"), ("float", "force")), MOTION),
    ("CVector", "getPosition", (), GETTER),
    ("bool", "contact", (), GETTER),
    ("void", "setMaxForce", (("float", "newtons"),), SETTER),
    ("void", "setTool", (("CVector", "offset"),), SETTER),
)
_GLOBAL_FUNCTIONS: Final = (
    ("Object", "box", (("CVector", "pose"), ("float", "sx"), ("float", "sy"),
                       ("float", "sz")), OBJECT),
    ("Object", "cylinder", (("CVector", "pose"), ("float", "radius"), ("float", "height")),
     OBJECT),
    ("Object", "fixedBox", (("CVector", "pose"), ("float", "sx"), ("float", "sy"),
                            ("float", "sz")), OBJECT),
    ("Object", "fixedCylinder", (("CVector", "pose"), ("float", "radius"),
                                 ("float", "height")), OBJECT),
    ("CVector", "locate", (("Object", "o"),), LOCATE),
    ("void", "print", (), PRINT),
)


def _declaration(return_type: str, receiver: str | None, name: str,
                 params: tuple[tuple[str, str], ...], kind: str) -> PredefinedFunc:
    """One predefined declaration node: `return_type [receiver.]name(T p, ...)`, no body."""
    return PredefinedFunc(
        TypeUse(return_type),
        None if receiver is None else CompUse(receiver),
        name,
        [Param(TypeUse(type_name), param) for type_name, param in params],
        Block([]),
        kind,
    )


def build_predefined(model: RobotModel) -> List[PredefinedFunc]:
    """The predefined declarations of a robot, as a fresh subtree (pure)."""
    declarations = [_declaration("float", None, "length", (("CVector", "v"),), LENGTH)]
    declarations.extend(_declaration(r, None, n, p, k) for r, n, p, k in _GLOBAL_FUNCTIONS)
    grippers = {e.group for e in model.end_effectors}
    for name, group in model.groups.items():
        declarations.append(
            _declaration("void", name, "moveTo", (("JVector", "pose"),), MOVE_JOINTS))
        if group.is_chain:
            declarations.append(
                _declaration("void", name, "moveTo", (("CVector", "pose"),), MOVE_POSE))
        declarations.extend(_declaration("void", name, state, (), STATE)
                            for state in group.states)
        get_joints = _declaration("void", name, "getJoints", (), GETTER)
        get_joints.return_type = JVectorTypeUse("JVector", CompUse(name))
        declarations.append(get_joints)
        declarations.append(_declaration("void", name, "setSpeed", (("float", "fraction"),),
                                         SETTER))
        if group.is_chain:
            declarations.extend(_declaration(r, name, n, p, k) for r, n, p, k in _CHAIN_FUNCTIONS)
        if name in grippers:
            declarations.append(_declaration("bool", name, "holding", (), GETTER))
    return List(declarations)


@aspect.nta(Compilation)
def predefined(root: Compilation) -> List[PredefinedFunc]:
    """The predefined functions of the program's robot; their parent is the root."""
    return build_predefined(robot_.robot_model(root.program))


def is_predefined(decl: FuncDecl) -> bool:
    """Whether a declaration is one of the robot's predefined functions."""
    return isinstance(decl, PredefinedFunc)


def predefined_kind(decl: FuncDecl) -> str | None:
    """The kind of a predefined declaration (one of `KINDS`), None for a user function."""
    return decl.kind if isinstance(decl, PredefinedFunc) else None


def variadic_minimum(decl: FuncDecl) -> int | None:
    """The fewest arguments of a variadic predefined function, None for any other."""
    if not isinstance(decl, PredefinedFunc) or decl.kind not in (MOTION, PRINT):
        return None
    return VARIADIC_MINIMUM.get(decl.name)
