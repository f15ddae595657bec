"""Component types, `JVector<C>` and the conversions between types (docs/language.md B2).

Analysis names a type by a string: a keyword type (`int float CVector JVector
Transformation void bool Object`), `string` (a print argument), `error` (already reported),
a component name (a component type: `left_arm`, `Arm`), or `JVector<C>`. Keywords cannot be
component names, so the forms never collide.

A value of type `actual` converts to `expected` (`conversion`) when:
- the types are equal, or `actual` is `error`;
- `int` to `float` (A3: one widening);
- a component type X to a component type Y that X is or inherits from (B2);
- a plain `JVector` to `JVector<C>` (its length is checked where it is known: types.py) and
  `JVector<C>` to the plain `JVector` (its supertype);
- `JVector<A>` to `JVector<B>` when B is A or inherits from A (a JVector for every Arm is one
  for `left_arm`, not the other way round).

`more_specific` orders overload candidates (B2): a component type is more specific than what
it inherits from, `JVector<C>` more specific than `JVector`; the fewest widenings decide after
that (function_lookup).
"""

from __future__ import annotations

from typing import Final

from rdsl.analysis import components as components_
from rdsl.ast_spec.rdsl_nodes import Compilation

ERROR: Final = "error"
KEYWORD_TYPES: Final = frozenset({"void", "int", "float", "CVector", "JVector",
                                  "Transformation", "bool", "Object", "string", ERROR})


def jvector_component(type_name: str) -> str | None:
    """C of a `JVector<C>` type, None for any other type."""
    if type_name.startswith("JVector<") and type_name.endswith(">"):
        return type_name[len("JVector<"):-1]
    return None


def is_component_type(type_name: str) -> bool:
    """Whether a type name is a component type (a component's name)."""
    return type_name not in KEYWORD_TYPES and jvector_component(type_name) is None


def is_jvector(type_name: str) -> bool:
    """`JVector` or some `JVector<C>`."""
    return type_name == "JVector" or jvector_component(type_name) is not None


def is_known(root: Compilation, type_name: str) -> bool:
    """Whether the components a type names exist (an unknown one is reported where the type
    is written, and the type then counts as `error`)."""
    component = jvector_component(type_name)
    if component is None and is_component_type(type_name):
        component = type_name
    return component is None or component in components_.components(root)


def conversion(root: Compilation, expected: str, actual: str) -> int | None:
    """How many int-to-float widenings make `actual` fit `expected` (0 or 1); None if it
    does not convert (see the module docs)."""
    if actual == expected or actual == ERROR or expected == ERROR:
        return 0
    if actual == "int" and expected == "float":
        return 1
    if is_component_type(actual) and is_component_type(expected):
        return 0 if components_.inherits(root, actual, expected) else None
    of_actual, of_expected = jvector_component(actual), jvector_component(expected)
    if of_actual is not None and expected == "JVector":
        return 0
    if actual == "JVector" and of_expected is not None:
        return 0
    if of_actual is not None and of_expected is not None:
        return 0 if components_.inherits(root, of_expected, of_actual) else None
    return None


def converts(root: Compilation, expected: str, actual: str) -> bool:
    return conversion(root, expected, actual) is not None


def _below(root: Compilation, a: str, b: str) -> bool:
    """`a` is strictly more specific than `b` (one parameter position)."""
    if a == b:
        return False
    if is_component_type(a) and is_component_type(b):
        return components_.inherits(root, a, b)
    of_a, of_b = jvector_component(a), jvector_component(b)
    if of_a is not None and b == "JVector":
        return True
    return of_a is not None and of_b is not None and components_.inherits(root, of_a, of_b)


def more_specific(root: Compilation, a: tuple[str, ...], b: tuple[str, ...]) -> bool:
    """Parameter list `a` is more specific than `b`: no position less specific, one more."""
    if len(a) != len(b):
        return False
    return all(x == y or _below(root, x, y) for x, y in zip(a, b, strict=True)) \
        and any(_below(root, x, y) for x, y in zip(a, b, strict=True))
