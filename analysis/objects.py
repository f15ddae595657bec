"""World objects as variables (docs/language.md B2, B5).

An `Object` variable names one object of the scene, which exists before the program runs:
- it is declared at top level (`object-not-top-level`), never in a block or function body;
  `Object` parameters are allowed (they name an object declared at top level);
- it is initialised by an object constructor, `box(...)`, `cylinder(...)`, `fixedBox(...)`
  or `fixedCylinder(...)` (`object-not-constructed`: no initialiser, or another expression);
- the constructor's arguments are constants (`object-argument-not-constant`, folded by
  constants.py) and its sizes (box: sx sy sz; cylinder: radius height) are > 0
  (`object-size-not-positive`);
- it is never assigned (`object-assigned`);
- a constructor is called nowhere else (`object-constructor-misplaced`): an object made in
  an expression would belong to no variable of the scene.
"""

from __future__ import annotations

from rdsl.analysis import components as components_
from rdsl.analysis import constants as constants_
from rdsl.analysis import function_lookup as function_lookup_
from rdsl.analysis import name_binding as name_binding_
from rdsl.analysis import placement as placement_
from rdsl.analysis.diagnostics import span_of
from rdsl.aspects import Aspect
from rdsl.ast_spec.rdsl_nodes import Assign, Call, PredefinedFunc, VarDecl
from rdsl.ast_spec.source import Diagnostic, error

aspect = Aspect(__name__)

OBJECT = "Object"
SIZES: dict[str, tuple[str, ...]] = {
    "box": ("sx", "sy", "sz"),
    "fixedBox": ("sx", "sy", "sz"),
    "cylinder": ("radius", "height"),
    "fixedCylinder": ("radius", "height"),
}
"""The object constructors (B5) and the names of their size parameters (after the pose)."""
CONSTRUCTORS = frozenset(SIZES)


def is_constructor_call(call: Call) -> bool:
    """A call of an object constructor (they take no receiver)."""
    return call.receiver is None and call.receiver_expr is None and call.name in CONSTRUCTORS


def is_object_variable(decl: VarDecl) -> bool:
    return decl.type.name == OBJECT


def constructor_of(decl: VarDecl) -> Call | None:
    """The constructor call that initialises an Object variable, or None."""
    init = decl.init
    return init if isinstance(init, Call) and is_constructor_call(init) else None


def declaration_problems(decl: VarDecl) -> list[Diagnostic]:
    """The problems of one Object variable declaration."""
    problems = []
    if not placement_.is_top_level(decl):
        problems.append(error(span_of(decl), "object-not-top-level",
                              f"Object variable '{decl.name}' is declared inside a block",
                              "objects are part of the scene: declare them at top level "
                              "(an Object parameter can pass one to a function)"))
    constructor = constructor_of(decl)
    if constructor is None:
        found = "has no initialiser" if decl.init is None else "is not initialised by an " \
            "object constructor"
        problems.append(error(span_of(decl.init if decl.init is not None else decl),
                              "object-not-constructed",
                              f"Object variable '{decl.name}' {found}",
                              "initialise it with box(...), cylinder(...), fixedBox(...) or "
                              "fixedCylinder(...)"))
        return problems
    if not isinstance(function_lookup_.resolve(constructor), PredefinedFunc):
        return problems  # wrong arguments: no-matching-overload says so (function_lookup)
    sizes = SIZES[constructor.name]
    for index, arg in enumerate(constructor.arg_list):
        value = constants_.const_value(arg)
        role = "pose" if index == 0 else sizes[index - 1]
        if value is None:
            problems.append(error(span_of(arg), "object-argument-not-constant",
                                  f"the {role} of {constructor.name} for '{decl.name}' is not "
                                  "a constant",
                                  "objects exist before the program runs: their poses and "
                                  "sizes are numbers and constants known statically"))
        elif index > 0 and constants_.is_number(value) and value <= 0:
            problems.append(error(span_of(arg), "object-size-not-positive",
                                  f"the {role} of {constructor.name} for '{decl.name}' must "
                                  f"be greater than 0, found {value:g} m",
                                  "sizes are full extents along the object's axes, in metres "
                                  "unless a unit says otherwise"))
    return problems


@aspect.contribute("problems", on=VarDecl, when=is_object_variable, each=True)
def _declaration_problems(decl: VarDecl) -> list[Diagnostic]:
    return declaration_problems(decl)


def _assigns_object(stmt: Assign) -> bool:
    target = name_binding_.decl(stmt.target)
    return isinstance(target, VarDecl) and is_object_variable(target)


@aspect.contribute("problems", on=Assign, when=_assigns_object)
def _object_assigned(stmt: Assign) -> Diagnostic:
    target = name_binding_.decl(stmt.target)
    assert target is not None and target.span is not None
    return error(span_of(stmt), "object-assigned",
                 f"Object variable '{stmt.target.name}' cannot be assigned",
                 f"it names the object declared at line {target.span.line} for the whole "
                 "program; declare another Object for another object")


def _misplaced_constructor(call: Call) -> bool:
    if not is_constructor_call(call):
        return False
    holder = components_.context_of(call)
    return not (isinstance(holder, VarDecl) and holder.init is call
                and is_object_variable(holder))


@aspect.contribute("problems", on=Call, when=_misplaced_constructor)
def _constructor_misplaced(call: Call) -> Diagnostic:
    return error(span_of(call), "object-constructor-misplaced",
                 f"{call.name}(...) makes an object only as the initialiser of an Object "
                 "variable",
                 f"declare it at top level: `Object name = {call.name}(...)`")
