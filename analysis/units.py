"""Units in slots (docs/language.md A4): which numbers are lengths and which angles, and where
the other kind is an error.

A number literal's unit makes it a length (`m cm mm`) or an angle (`deg rad`): the table is
`rdsl.ir.units`. The kind flows through `-`, `+ -` (mixing the kinds is an error), `*` and
`/` by a plain number, and a variable whose value is its initialiser. Where the slot is
known, the other kind is an error (`unit-mismatch`): CVector elements 1-3 are lengths and
4-6 angles, `RotateX/Y/Z` takes an angle, `Scale` a plain factor, and a JVector given to a
concrete component's `moveTo` has one slot per joint (angle for revolute, length for
prismatic; for an abstract receiver, its concrete members' joints when they agree).
"""

from __future__ import annotations

from collections.abc import Iterator

from rdsl.analysis import components as components_
from rdsl.analysis import function_lookup as function_lookup_
from rdsl.analysis import name_binding as name_binding_
from rdsl.analysis import predefined as predefined_
from rdsl.analysis import robot as robot_
from rdsl.analysis import types as types_
from rdsl.analysis.diagnostics import span_of
from rdsl.aspects import Aspect
from rdsl.ast_spec.rdsl_nodes import (
    Add,
    Binary,
    Call,
    CVectorLit,
    Div,
    Expr,
    JVectorLit,
    Mul,
    Neg,
    NumLit,
    RotateLit,
    ScaleLit,
    Sub,
    VarDecl,
    VarUse,
)
from rdsl.ast_spec.source import Diagnostic, error
from rdsl.ir.units import UnitKind, kind_of

aspect = Aspect(__name__)


def _a(kind: UnitKind) -> str:
    return f"an {kind}" if kind == "angle" else f"a {kind}"


@aspect.syn(Expr)
def unit_kind(e: Expr) -> UnitKind | None:
    """Whether the number `e` is written as a length or an angle (a unit suffix somewhere
    in it), or None: plain numbers take the kind of the slot they fill."""
    return None


@unit_kind.equation(NumLit)
def _literal_kind(e: NumLit) -> UnitKind | None:
    return kind_of(e.unit)


def kind_of_expr(e: Expr) -> UnitKind | None:
    """`unit_kind(e)`, with a number literal's read off its unit without a memo entry (as
    `constants.value_of` does for values)."""
    if isinstance(e, NumLit):
        return kind_of(e.unit)
    return unit_kind(e)


@unit_kind.equation(Neg)
def _negated_kind(e: Neg) -> UnitKind | None:
    return kind_of_expr(e.operand)


def _sum_kind(e: Add | Sub) -> UnitKind | None:
    left, right = kind_of_expr(e.left), kind_of_expr(e.right)
    return left if right is None else right if left is None or left == right else None


@unit_kind.equation(Add)
def _add_kind(e: Add) -> UnitKind | None:
    return _sum_kind(e)


@unit_kind.equation(Sub)
def _sub_kind(e: Sub) -> UnitKind | None:
    return _sum_kind(e)


@unit_kind.equation(Mul)
def _mul_kind(e: Mul) -> UnitKind | None:
    left, right = kind_of_expr(e.left), kind_of_expr(e.right)
    return left if right is None else right if left is None else None


@unit_kind.equation(Div)
def _div_kind(e: Div) -> UnitKind | None:
    return kind_of_expr(e.left) if kind_of_expr(e.right) is None else None


@unit_kind.equation(VarUse)
def _variable_kind(e: VarUse) -> UnitKind | None:
    declaration = name_binding_.decl(e)
    if (isinstance(declaration, VarDecl) and declaration.init is not None
            and not name_binding_.is_assigned(declaration)):
        return unit_kind(declaration.init)
    return None


def _mixed_units(e: Expr) -> bool:
    if not isinstance(e, Add | Sub) or types_.type_of(e) not in types_.NUMBERS:
        return False
    left, right = kind_of_expr(e.left), kind_of_expr(e.right)
    return left is not None and right is not None and left != right


@aspect.contribute("problems", on=Binary, when=_mixed_units, each=True)
def _mixed_units_problem(e: Binary) -> list[Diagnostic]:
    symbol = "+" if isinstance(e, Add) else "-"
    left, right = kind_of_expr(e.left), kind_of_expr(e.right)
    assert left is not None and right is not None
    return [error(span_of(e), "unit-mismatch",
                  f"operator '{symbol}' mixes {_a(left)} and {_a(right)}")]


def _joint_kind(joint_type: str) -> UnitKind:
    """A JVector value's kind for a URDF joint type: metres for prismatic, else degrees."""
    return "length" if joint_type == "prismatic" else "angle"


@aspect.syn(JVectorLit)
def joint_kinds(v: JVectorLit) -> tuple[UnitKind, ...] | None:
    """The kind of each slot of a JVector literal given directly to a predefined
    `C.moveTo(JVector)` (angle for a revolute joint, length for a prismatic one): C's
    joints, or for an abstract C those of its concrete members when they all agree; else
    None (unknown)."""
    call = v.parent.parent if v.parent is not None else None
    if not isinstance(call, Call) or call.receiver is None:
        return None
    func = function_lookup_.resolve(call)
    if func is None or predefined_.predefined_kind(func) != "move-joints":
        return None
    model = robot_.robot_model(call)
    members = components_.concrete_members(components_.compilation_of(call),
                                           call.receiver.name)
    found = {tuple(_joint_kind(t) for t in model.group_joint_types(member))
             for member in members if member in model.groups}
    if len(found) != 1:
        return None
    (kinds,) = found
    return kinds


def _slots(container: Expr) -> Iterator[tuple[Expr, UnitKind | None, str]]:
    """(element, the kind its slot takes or None for a plain number, slot name) of each
    element whose slot is known."""
    if isinstance(container, CVectorLit):
        for i, element in enumerate(container.element_list):
            if i < types_.CVECTOR_SIZE:
                kind: UnitKind = "length" if i < 3 else "angle"
                slot = types_.CVECTOR_SLOTS[i]
                yield element, kind, f"element {i + 1} ({slot}) of a CVector"
    elif isinstance(container, JVectorLit):
        kinds = joint_kinds(container)
        for i, element in enumerate(container.element_list):
            if kinds is not None and i < len(kinds):
                yield element, kinds[i], f"element {i + 1} of the JVector (joint {i + 1})"
    elif isinstance(container, RotateLit):
        yield container.angle, "angle", type(container).__name__.removesuffix("Lit")
    elif isinstance(container, ScaleLit):
        yield container.factor, None, "Scale"


def unit_problems(container: Expr) -> list[Diagnostic]:
    """The unit mismatches of the elements of a vector literal or the argument of a
    Rotate/Scale literal (other aspects may skip value checks where there are some)."""
    found: list[Diagnostic] = []
    for element, slot, name in _slots(container):
        kind = kind_of_expr(element)
        if kind is None or kind == slot or types_.type_of(element) not in types_.NUMBERS:
            continue
        wanted = "a plain factor" if slot is None else _a(slot)
        found.append(error(span_of(element), "unit-mismatch",
                           f"{name} is {wanted}, found {_a(kind)}"))
    return found


@aspect.contribute("problems", on=CVectorLit, each=True)
def _cvector_units(v: CVectorLit) -> list[Diagnostic]:
    return unit_problems(v)


@aspect.contribute("problems", on=JVectorLit, each=True)
def _jvector_units(v: JVectorLit) -> list[Diagnostic]:
    return unit_problems(v)


@aspect.contribute("problems", on=RotateLit, each=True)
def _rotate_units(t: RotateLit) -> list[Diagnostic]:
    return unit_problems(t)


@aspect.contribute("problems", on=ScaleLit, each=True)
def _scale_units(t: ScaleLit) -> list[Diagnostic]:
    return unit_problems(t)
