"""Run-time values and their arithmetic (docs/language.md A3), shared by interpreter and checks.

Values are `int`, `float`, `CVectorValue`, `JVectorValue` and `Transformation`. Operations
raise `EvaluationError` (with a diagnostic code) instead of Python exceptions, so the
interpreter can report them at the expression's source position. `int` is a 64-bit integer
as in the generated C++: a result outside that range is an error, not a silent bignum.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import TYPE_CHECKING, TypeAlias, cast

from rdsl.ir.transformation import Transformation
from rdsl.ir.vectors import CVectorValue, JVectorValue

if TYPE_CHECKING:  # annotations only: the program IR (40 classes) is not needed to fold
    from rdsl.ir.program import TypeName

Value: TypeAlias = int | float | CVectorValue | JVectorValue | Transformation
Vector: TypeAlias = CVectorValue | JVectorValue
INT_MIN, INT_MAX = -(2**63), 2**63 - 1


class EvaluationError(Exception):
    def __init__(self, message: str, code: str) -> None:
        super().__init__(message)
        self.message = message
        self.code = code


def value_type(value: object) -> TypeName | None:
    """The rdsl type of a value; None for anything that is not one (a bool, say)."""
    if isinstance(value, bool):
        return None
    if isinstance(value, int):
        return "int"
    if isinstance(value, float):
        return "float"
    if isinstance(value, CVectorValue):
        return "CVector"
    if isinstance(value, JVectorValue):
        return "JVector"
    if isinstance(value, Transformation):
        return "Transformation"
    return None


def type_of(value: Value) -> TypeName:
    """The rdsl type of a value; TypeError for an object that is not an rdsl value."""
    name = value_type(value)
    if name is None:
        raise TypeError(f"{value!r} is not an rdsl value")
    return name


def describe(value: Value) -> str:
    """A value as the language writes it, for messages: `1.5`, `[0.4 0.2 ...]`, `<10 20>`."""
    if isinstance(value, CVectorValue):
        return "[" + " ".join(f"{v:g}" for v in value.values) + "]"
    if isinstance(value, JVectorValue):
        return "<" + " ".join(f"{v:g}" for v in value.values) + ">"
    if isinstance(value, float):
        return f"{value:g}"
    return str(value) if isinstance(value, int) else repr(value)


def widen(value: Value, expected: TypeName) -> Value:
    """`int` widens to `float` where a float is expected (A3); nothing else converts."""
    if expected == "float" and isinstance(value, int):
        return float(value)
    return value


def _int(result: int) -> int:
    if not INT_MIN <= result <= INT_MAX:
        raise EvaluationError(f"int overflow: {result} does not fit in 64 bits", "int-overflow")
    return result


def _like(v: Vector, values: tuple[float, ...]) -> Vector:
    """A vector of the same kind as `v` with `values` (CVectors always have six)."""
    if isinstance(v, CVectorValue):
        return CVectorValue(cast(tuple[float, float, float, float, float, float], values))
    return JVectorValue(values)


def _map(v: Vector, f: Callable[[float], float]) -> Vector:
    return _like(v, tuple(f(x) for x in v.values))


def negate(v: Value) -> Value:
    if isinstance(v, int):
        return _int(-v)
    if isinstance(v, float):
        return -v
    if isinstance(v, CVectorValue | JVectorValue):
        return _map(v, lambda x: -x)
    raise EvaluationError(f"unary '-' does not apply to a {type_of(v)}", "type-mismatch")


def length(v: Value) -> float:
    """`length(CVector)`: the norm of the position part, metres."""
    if not isinstance(v, CVectorValue):
        raise EvaluationError(f"length needs a CVector, got a {type_of(v)}", "type-mismatch")
    return math.hypot(*v.values[:3])


def _numbers(op: str, a: int | float, b: int | float) -> int | float:
    if op == "/":
        if b == 0:
            raise _division_by_zero(a, b)
        return a / b
    if isinstance(a, int) and isinstance(b, int):
        return _int(a + b if op == "+" else a - b if op == "-" else a * b)
    x, y = float(a), float(b)
    return x + y if op == "+" else x - y if op == "-" else x * y


def compose(outer: Transformation, inner: Transformation) -> Transformation:
    """`outer << inner`; a composition whose scale or translation overflows is an error."""
    try:
        return outer << inner
    except ValueError as err:
        raise EvaluationError(f"the composed Transformation is not valid: {err}",
                              "bad-transformation") from None


def _division_by_zero(a: Value, b: Value) -> EvaluationError:
    return EvaluationError(f"division by zero: {describe(a)} / {describe(b)}", "division-by-zero")


def binary(op: str, a: Value, b: Value) -> Value:
    """`a op b` for `+ - * / <<` as A3 and A5 define them."""
    if op == "<<" and isinstance(a, Transformation) and isinstance(b, Transformation):
        return compose(a, b)
    if op != "<<" and isinstance(a, int | float) and isinstance(b, int | float):
        return _numbers(op, a, b)
    vectors = (CVectorValue, JVectorValue)
    if op in ("+", "-") and isinstance(a, vectors) and isinstance(b, vectors):
        if type(a) is type(b) and len(a.values) == len(b.values):
            sign = 1.0 if op == "+" else -1.0
            return _like(a, tuple(x + sign * y for x, y in zip(a.values, b.values, strict=True)))
        if type(a) is type(b):
            raise EvaluationError(
                f"{type_of(a)} lengths differ: {describe(a)} {op} {describe(b)}",
                "vector-length")
    if op == "*" and isinstance(a, int | float) and isinstance(b, vectors):
        factor = float(a)
        return _map(b, lambda x: factor * x)
    if op in ("*", "/") and isinstance(a, vectors) and isinstance(b, int | float):
        factor = float(b)
        if op == "*":
            return _map(a, lambda x: x * factor)
        if factor == 0:
            raise _division_by_zero(a, b)
        return _map(a, lambda x: x / factor)
    raise EvaluationError(
        f"'{op}' does not apply to a {type_of(a)} and a {type_of(b)}", "type-mismatch")
