"""What a call receiver or a coordination member denotes (docs/language.md B1, B2).

Part A receivers are component names. In Part B a receiver (and a member of `sync`, `sync
... after`, `follows`, `together`) may be a component value instead: a variable of a
component type (`Arm other` ... `other.moveTo(p)`), or any expression of a component type
(`Arm.gripper().open()`, the `ReceiverExpr` of a `Call`). Such a receiver is evaluated at run
time, and the call dispatches on the concrete component it holds; statically, the call needs
the function to be available on its static type (A7).

`call_receiver(call)` and `member_receiver(use)` give a `Receiver`: the static component (a
component name, concrete or abstract) and whether the receiver is a value. None means no
receiver, or one that is already reported: an unknown name (components.py), an ill-typed
expression, or `receiver-not-component` (here) for a value that is not a component.
"""

from __future__ import annotations

import attrs

from rdsl.analysis import component_types as component_types_
from rdsl.analysis import components as components_
from rdsl.analysis import name_binding as name_binding_
from rdsl.analysis import types as types_
from rdsl.analysis.diagnostics import span_of
from rdsl.aspects import Aspect
from rdsl.ast_spec.rdsl_nodes import Call, CompUse, Expr
from rdsl.ast_spec.source import Diagnostic, error

aspect = Aspect(__name__)


@attrs.frozen
class Receiver:
    """A receiver's static component and how it is given: by name (`is_value` False: the
    component itself, or inside a function on it the one the call runs on), or as a value
    (a variable `variable`, or an expression `expr`), dispatched at run time."""

    component: str
    is_value: bool
    variable: name_binding_.Declaration | None = None
    expr: Expr | None = None


def _of_type(type_name: str, node: CompUse | Call) -> str | None:
    """The component a type names, if it is a known component type (else None)."""
    root = components_.compilation_of(node)
    if not component_types_.is_component_type(type_name) \
            or type_name not in components_.components(root):
        return None
    return type_name


@aspect.syn(CompUse)
def member_receiver(use: CompUse) -> Receiver | None:
    """A receiver or coordination member written as a name: a variable of a component type
    (a value), else the component of that name; None when it is neither."""
    variable = name_binding_.comp_use_variable(use)
    if variable is not None:
        component = _of_type(name_binding_.declared_type(variable), use)
        return None if component is None else Receiver(component, True, variable)
    found = components_.component_of(use)
    return None if found is None else Receiver(found.name, False)


@aspect.syn(Call)
def call_receiver(call: Call) -> Receiver | None:
    """The receiver of a call, None without one (or when it is reported elsewhere)."""
    if call.receiver is not None:
        return member_receiver(call.receiver)
    if call.receiver_expr is None:
        return None
    component = _of_type(types_.type_of(call.receiver_expr), call)
    return None if component is None else Receiver(component, True, None, call.receiver_expr)


def has_receiver(call: Call) -> bool:
    return call.receiver is not None or call.receiver_expr is not None


def receiver_text(call: Call) -> str:
    """How the receiver reads in a message: its name, else its static type."""
    if call.receiver is not None:
        return call.receiver.name
    found = call_receiver(call)
    return found.component if found is not None else "(expression)"


# ---------------------------------------------------------------- problems


def _not_a_component_variable(use: CompUse) -> bool:
    variable = name_binding_.comp_use_variable(use)
    return variable is not None and member_receiver(use) is None \
        and component_types_.is_known(components_.compilation_of(use),
                                      name_binding_.declared_type(variable))


@aspect.contribute("problems", on=CompUse, when=_not_a_component_variable)
def _variable_not_component(use: CompUse) -> Diagnostic:
    variable = name_binding_.comp_use_variable(use)
    assert variable is not None
    written = name_binding_.declared_type(variable)
    return error(span_of(use), "receiver-not-component",
                 f"'{use.name}' is a {written} variable, not a component",
                 "a receiver or a sync/follows/together member is a component or a "
                 "variable of a component type (B2)")


def _expression_not_component(call: Call) -> bool:
    if call.receiver_expr is None:
        return False
    found = types_.type_of(call.receiver_expr)
    return found != types_.ERROR and call_receiver(call) is None


@aspect.contribute("problems", on=Call, when=_expression_not_component)
def _expression_receiver(call: Call) -> Diagnostic:
    assert call.receiver_expr is not None
    return error(span_of(call.receiver_expr), "receiver-not-component",
                 f"the receiver of '{call.name}' is a "
                 f"{types_.type_of(call.receiver_expr)}, not a component",
                 "a call receiver is a component or an expression of a component type (B2)")


def call_receiver_is_value(call: Call) -> bool:
    """Whether the call's receiver is a component value (dispatched at run time)."""
    found = call_receiver(call)
    return found is not None and found.is_value
