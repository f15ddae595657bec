"""The predefined functions (docs/language.md A7), built from the robot model as part of the tree.

`predefined(root)` is a nonterminal attribute of the `Compilation` root: a `List` of
`PredefinedFunc` declaration nodes (a `FuncDecl` subclass with an empty body and a `Kind`),
so that function lookup finds them exactly like user declarations, by receiver, name and
parameter types:

- `float length(CVector v)`                  kind "length"
- `void C.moveTo(JVector pose)`  for every component C (SRDF group)       "move-joints"
- `void C.moveTo(CVector pose)`  for every C that is a chain (`Group.is_chain`)  "move-pose"
- `void C.s()`  for every SRDF group_state s of group C                   "state"

Order: `length`, then per group in SRDF order its moveTo(JVector), moveTo(CVector) and states
in SRDF order. The nodes have no span (they are not in the source); being an NTA they are not
part of the parsed tree, so no diagnostic is ever collected from them.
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
KINDS: Final = (LENGTH, MOVE_JOINTS, MOVE_POSE, STATE)
"""The values of `PredefinedFunc.kind`."""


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
    for name, group in model.groups.items():
        declarations.append(
            _declaration("void", name, "moveTo", (("JVector", "pose"),), MOVE_JOINTS))
        if group.is_chain:
            declarations.append(
                _declaration("void", name, "moveTo", (("CVector", "pose"),), MOVE_POSE))
        declarations.extend(_declaration("void", name, state, (), STATE)
                            for state in group.states)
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
