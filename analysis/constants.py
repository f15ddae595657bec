"""Constant folding: the value of every statically known expression (docs/language.md A3-A5).

`const_value(e)` is the value of `e` when it is known before the program runs, else None:
- numbers: an `int` for an int-typed expression, else a `float`, in the language's user
  units after unit conversion (metres for `m cm mm`, degrees for `deg rad`);
- vectors: `CVectorValue` (six numbers: metres, degrees) and `JVectorValue` (degrees or
  metres per joint) of `rdsl.ir.program`, when every element is known;
- Transformations: the folded `rdsl.ir.transformation.Transformation` of a literal or
  a composition of known ones;
- a variable, when it is declared with an initialiser and assigned nowhere in the program
  (a global read in a function, too: if the function runs before the declaration did, the
  run time reports it; otherwise the value is the initialiser's);
- calls: never (functions run at run time);
- operators on known operands, with the typing rules of types.py (`int / int` is a float).
- Part B (B2): `true`/`false`; comparisons, `&& || !` of known operands (`false && x` and
  `true || x` are known whatever x is, as the run time short-circuits); a field of a known
  CVector; `Pose p` of a known p; a prelude direction; a concrete component named in an
  expression (a `ComponentValue`).
An expression whose type is `error` has no value. A result that is not finite, or an int
beyond 2**63 - 1, has none either (an overflow is left to the run time).

Problems found while folding: `Scale s` with a known `s <= 0` (`scale-not-positive`,
A5), a division by a known zero (`division-by-zero`), and `repeat (n)` with a known
`n < 0` (`negative-repeat-count`, A9: n >= 0).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import TypeAlias, TypeGuard

from rdsl.analysis import components as components_
from rdsl.analysis import name_binding as name_binding_
from rdsl.analysis import prelude as prelude_
from rdsl.analysis import types as types_
from rdsl.analysis.diagnostics import span_of
from rdsl.aspects import Aspect
from rdsl.ast_spec.rdsl_nodes import (
    Add,
    And,
    BoolLit,
    Compare,
    Compose,
    CVectorLit,
    Div,
    Eq,
    Expr,
    Field,
    Ge,
    Gt,
    JVectorLit,
    Le,
    Logic,
    Lt,
    MirrorLit,
    MirrorXLit,
    MirrorYLit,
    Mul,
    Ne,
    Neg,
    Not,
    NumLit,
    PoseLit,
    Repeat,
    RotateLit,
    RotateXLit,
    RotateYLit,
    ScaleLit,
    Sub,
    TranslateLit,
    VarDecl,
    VarUse,
)
from rdsl.ast_spec.source import Diagnostic, error
from rdsl.ir import transformation as transformation_
from rdsl.ir import values as values_
from rdsl.ir.transformation import Transformation
from rdsl.ir.units import factor_of
from rdsl.ir.values import Value
from rdsl.ir.vectors import ComponentValue, CVectorValue, JVectorValue

aspect = Aspect(__name__)

Number: TypeAlias = int | float

def is_number(value: object) -> TypeGuard[int | float]:
    return isinstance(value, int | float) and not isinstance(value, bool)


INT_LIMIT = values_.INT_MAX
"""The largest int magnitude folded: a larger one is left to the run time (and every folded
int converts to a float without overflow)."""


def _finite(value: Value) -> Value | None:
    """The value, or None if some number in it is not finite (inf, nan) or an int beyond
    `INT_LIMIT`."""
    if isinstance(value, CVectorValue | JVectorValue):
        return value if all(math.isfinite(v) for v in value.values) else None
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, int) and abs(value) > INT_LIMIT:
        return None
    return value


def literal_value(text: str, is_int: bool, unit: str) -> Number | None:
    """The value of a number literal in user units (None if it does not fit a float)."""
    try:
        if is_int and unit == "":
            number = int(text)
            return number if abs(number) <= INT_LIMIT else None
        value = float(text) * factor_of(unit)  # rdsl.ir.units: metres, degrees
    except (ValueError, OverflowError):
        return None
    return value if math.isfinite(value) else None


Known: TypeAlias = Value | ComponentValue
"""A statically known value: a run-time value of rdsl.ir.values, or a component (B2)."""


@aspect.syn(Expr)
def const_value(e: Expr) -> Known | None:
    """The statically known value of `e`, or None (see the module docs)."""
    return None


def _typed(e: Expr) -> bool:
    return types_.type_of(e) != types_.ERROR


@const_value.equation(NumLit)
def _number(e: NumLit) -> Value | None:
    return literal_value(e.text, e.is_int, e.unit)


def value_of(e: Expr) -> Known | None:
    """`const_value(e)`, with a number literal's read off its tokens (its equation) without
    a memo entry: literals are most of the nodes of a file of motions, and a memo dict on
    each is most of the memory its check takes (`analysis/types.py` does the same for
    types, `units.py` for units)."""
    if isinstance(e, NumLit):
        return literal_value(e.text, e.is_int, e.unit)
    return const_value(e)


@const_value.equation(VarUse)
def _variable(e: VarUse) -> Known | None:
    declaration = name_binding_.decl(e)
    if declaration is None and _typed(e):
        if name_binding_.names_component(e):
            component = components_.components(components_.compilation_of(e))[e.name]
            return ComponentValue(e.name) if component.is_concrete else None
        return prelude_.DIRECTIONS.get(e.name)
    if (not isinstance(declaration, VarDecl) or declaration.init is None
            or name_binding_.is_assigned(declaration) or not _typed(e)
            or not types_.accepts_at(e, (name_binding_.declared_type(declaration),),
                                     types_.type_of(declaration.init))):
        return None
    if declaration.type.name == "Object":
        return None  # an object's value is its identity; lowering reads Program.objects
    value = const_value(declaration.init)
    if declaration.type.name == "float" and isinstance(value, int):
        return float(value)  # int widens to float (A3)
    return value


def _elements(e: CVectorLit | JVectorLit) -> list[float] | None:
    values = [value_of(x) for x in e.element_list]
    numbers = [float(v) for v in values if is_number(v)]
    return numbers if len(numbers) == len(values) else None


@const_value.equation(CVectorLit)
def _cvector(e: CVectorLit) -> Value | None:
    values = _elements(e)
    if values is None or len(values) != types_.CVECTOR_SIZE:
        return None
    x, y, z, roll, pitch, yaw = values
    return CVectorValue((x, y, z, roll, pitch, yaw))


@const_value.equation(JVectorLit)
def _jvector(e: JVectorLit) -> Value | None:
    values = _elements(e)
    return None if values is None else JVectorValue(tuple(values))


# ---------------------------------------------------------------- arithmetic


def _operands(e: Add | Sub | Mul | Div | Compose) -> tuple[Value, Value] | None:
    if not _typed(e):
        return None
    left, right = value_of(e.left), value_of(e.right)
    if left is None or right is None or isinstance(left, ComponentValue) \
            or isinstance(right, ComponentValue):
        return None
    return left, right


def _folded(compute: Callable[[], Value]) -> Value | None:
    """The value the run time computes (the one implementation of A3/A5 arithmetic,
    `rdsl.ir.values`), or None where the run time would report an error (overflow, a
    mistyped operand) or the result is not finite: such cases are left to the run time.
    (Everything folds in plain Python floats: an overflow gives inf, refused here.)"""
    try:
        return _finite(compute())
    except (values_.EvaluationError, ValueError, OverflowError):
        return None


def _binary(e: Add | Sub | Mul | Div | Compose, op: str) -> Value | None:
    both = _operands(e)
    return None if both is None else _folded(lambda: values_.binary(op, *both))


@const_value.equation(Add)
def _add(e: Add) -> Value | None:
    return _binary(e, "+")


@const_value.equation(Sub)
def _sub(e: Sub) -> Value | None:
    return _binary(e, "-")


@const_value.equation(Mul)
def _mul(e: Mul) -> Value | None:
    return _binary(e, "*")


def divides_by_zero(e: Div) -> bool:
    """The divisor is known to be zero (and the division is well typed)."""
    divisor = value_of(e.right) if _typed(e) else None
    return is_number(divisor) and divisor == 0


@const_value.equation(Div)
def _div(e: Div) -> Value | None:
    return None if divides_by_zero(e) else _binary(e, "/")


@const_value.equation(Neg)
def _neg(e: Neg) -> Value | None:
    value = value_of(e.operand) if _typed(e) else None
    if value is None or isinstance(value, ComponentValue):
        return None
    return _folded(lambda: values_.negate(value))


@const_value.equation(Compose)
def _compose(e: Compose) -> Value | None:
    return _binary(e, "<<")


# ---------------------------------------------------------------- Transformations


def _transformation(build: Callable[[], Transformation]) -> Transformation | None:
    """A folded Transformation, or None when its numbers leave the float range (the
    algebra refuses a non-finite value with ValueError; the run time reports it)."""
    try:
        return build()
    except (ValueError, OverflowError):
        return None


def scale_factor(e: ScaleLit) -> float | None:
    """The known factor of a `Scale` literal, or None."""
    factor = const_value(e.factor) if types_.type_of(e.factor) in types_.NUMBERS else None
    return float(factor) if is_number(factor) else None


@const_value.equation(ScaleLit)
def _scale(e: ScaleLit) -> Value | None:
    factor = scale_factor(e)
    if factor is None or factor <= 0:
        return None
    return _transformation(lambda: transformation_.scale(factor))


@const_value.equation(TranslateLit)
def _translate(e: TranslateLit) -> Value | None:
    offset = const_value(e.offset)
    if not isinstance(offset, CVectorValue):
        return None
    return _transformation(lambda: transformation_.translate(offset))


@const_value.equation(RotateLit)
def _rotate(e: RotateLit) -> Value | None:
    angle = const_value(e.angle) if types_.type_of(e.angle) in types_.NUMBERS else None
    if not is_number(angle):
        return None
    degrees = float(angle)
    if isinstance(e, RotateXLit):
        return _transformation(lambda: transformation_.rotate_x(degrees))
    if isinstance(e, RotateYLit):
        return _transformation(lambda: transformation_.rotate_y(degrees))
    return _transformation(lambda: transformation_.rotate_z(degrees))


@const_value.equation(MirrorLit)
def _mirror(e: MirrorLit) -> Value | None:
    if isinstance(e, MirrorXLit):
        return transformation_.mirror_x()
    if isinstance(e, MirrorYLit):
        return transformation_.mirror_y()
    return transformation_.mirror_z()


# ---------------------------------------------------------------- problems


def _non_positive_scale(e: ScaleLit) -> bool:
    factor = scale_factor(e)
    return factor is not None and factor <= 0


@aspect.contribute("problems", on=ScaleLit, when=_non_positive_scale, each=True)
def _scale_problem(e: ScaleLit) -> list[Diagnostic]:
    factor = scale_factor(e)
    return [error(span_of(e.factor), "scale-not-positive",
                  f"Scale needs a factor greater than 0, found {factor:g}",
                  "a scale of 0 collapses every pose to the origin; a negative one is a "
                  "point reflection: use MirrorX/Y/Z")]


@aspect.contribute("problems", on=Div, when=divides_by_zero, each=True)
def _division_problem(e: Div) -> list[Diagnostic]:
    return [error(span_of(e.right), "division-by-zero", "division by zero")]


def _negative_count(r: Repeat) -> bool:
    count = const_value(r.count) if r.count is not None else None
    return isinstance(count, int) and count < 0


@aspect.contribute("problems", on=Repeat, when=_negative_count, each=True)
def _negative_count_problem(r: Repeat) -> list[Diagnostic]:
    assert r.count is not None
    return [error(span_of(r.count), "negative-repeat-count",
                  f"repeat runs its block n >= 0 times, found n = {const_value(r.count)}")]


# ---------------------------------------------------------------- Part B: bool, fields, Pose


@const_value.equation(BoolLit)
def _bool(e: BoolLit) -> Value | None:
    return bool(e.value)


_ORDER: dict[type, Callable[[float, float], bool]] = {
    Lt: lambda a, b: a < b, Le: lambda a, b: a <= b,
    Gt: lambda a, b: a > b, Ge: lambda a, b: a >= b,
}


def compare_values(e: Compare, left: object, right: object) -> bool | None:
    """The value of a comparison of two known operands (numbers compare as floats; bools
    and components by equality), None where it is not defined."""
    if isinstance(e, Eq | Ne):
        if is_number(left) and is_number(right):
            same = float(left) == float(right)
        elif type(left) is type(right):
            same = left == right
        else:
            return None
        return same if isinstance(e, Eq) else not same
    if is_number(left) and is_number(right):
        return _ORDER[type(e)](float(left), float(right))
    return None


@const_value.equation(Compare)
def _compare(e: Compare) -> Value | None:
    if not _typed(e):
        return None
    left, right = value_of(e.left), value_of(e.right)
    if left is None or right is None:
        return None
    return compare_values(e, left, right)


@const_value.equation(Logic)
def _logic(e: Logic) -> Value | None:
    if not _typed(e):
        return None
    left = value_of(e.left)
    if not isinstance(left, bool):
        return None
    deciding = not isinstance(e, And)  # `true || x`, `false && x`: x is never evaluated
    if left is deciding:
        return left
    right = value_of(e.right)
    return right if isinstance(right, bool) else None


@const_value.equation(Not)
def _not(e: Not) -> Value | None:
    operand = value_of(e.operand) if _typed(e) else None
    return (not operand) if isinstance(operand, bool) else None


@const_value.equation(Field)
def _field(e: Field) -> Value | None:
    target = value_of(e.target) if _typed(e) else None
    if not isinstance(target, CVectorValue):
        return None
    return float(target.values[types_.CVECTOR_SLOTS.index(e.name)])


@const_value.equation(PoseLit)
def _pose(e: PoseLit) -> Value | None:
    frame = value_of(e.frame)
    if not isinstance(frame, CVectorValue):
        return None
    return _transformation(lambda: transformation_.pose_frame(frame))
