"""Bools and conditions (docs/language.md B2): the typing of `true false`, comparisons,
`&& || !`, and what the condition of an `if` or a `while` expects.

- `true`/`false` are `bool`;
- `< <= > >=` compare numbers (an int widens to float); `==`/`!=` compare numbers, two
  bools, or two component values (any two: the answer is a run-time matter); each is a bool;
- `&&`, `||` and `!` take bools and give a bool;
- an `if`/`while` condition expects a bool (`non-bool-condition`, reported by types.py's
  context check): nothing converts to bool.

These are equations of types.py's attributes (`typing`, `expectation`); folding is
constants.py's.
"""

from __future__ import annotations

from collections.abc import Mapping
from types import MappingProxyType

from rdsl.analysis import component_types as component_types_
from rdsl.analysis.types import (
    ERROR,
    NUMBERS,
    Expectation,
    Typing,
    expectation,
    operator_mismatch,
    plain,
    type_of,
    typing,
)
from rdsl.aspects import Aspect
from rdsl.ast_spec.node import Node
from rdsl.ast_spec.rdsl_nodes import BoolLit, Compare, Eq, If, Logic, Ne, Not, While

aspect = Aspect(__name__)

_IF_CONDITION = Expectation(("bool",), "the condition of if", code="non-bool-condition")
_WHILE_CONDITION = Expectation(("bool",), "the condition of while", code="non-bool-condition")


@typing.equation(BoolLit)
def _bool(e: BoolLit) -> Typing:
    return plain("bool")


@typing.equation(Compare)
def _compare(e: Compare) -> Typing:
    left, right = type_of(e.left), type_of(e.right)
    if ERROR in (left, right):
        return plain(ERROR)
    if left in NUMBERS and right in NUMBERS:
        return plain("bool")
    if isinstance(e, Eq | Ne) and (
            left == right == "bool"
            or (component_types_.is_component_type(left)
                and component_types_.is_component_type(right))):
        return plain("bool")
    return operator_mismatch(e, _COMPARE_SYMBOL[type(e).__name__], left, right)


_COMPARE_SYMBOL: Mapping[str, str] = MappingProxyType({
    "Eq": "==", "Ne": "!=", "Lt": "<", "Le": "<=", "Gt": ">", "Ge": ">="})


@typing.equation(Logic)
def _logic(e: Logic) -> Typing:
    left, right = type_of(e.left), type_of(e.right)
    if ERROR in (left, right):
        return plain(ERROR)
    if left == right == "bool":
        return plain("bool")
    return operator_mismatch(e, "&&" if type(e).__name__ == "And" else "||", left, right)


@typing.equation(Not)
def _not(e: Not) -> Typing:
    operand = type_of(e.operand)
    if operand in (ERROR, "bool"):
        return plain(operand)
    return operator_mismatch(e, "!", operand)


@expectation.equation(If)
def _if_condition(s: If, child: Node) -> Expectation | None:
    return _IF_CONDITION


@expectation.equation(While)
def _while_condition(s: While, child: Node) -> Expectation | None:
    return _WHILE_CONDITION


