"""Setter arguments out of range, where they are constants (docs/language.md B3, B6: "an
argument out of range is an error, static where known").

- `C.setSpeed(f)`: 0 < f <= 1, a scale of the velocity limits (`speed-out-of-range`);
- `C.setMaxForce(n)` and the force of `C.contactMove(p, force)`: newtons > 0
  (`force-not-positive`).

Only calls that resolve to the predefined functions are checked (function_lookup), with the
argument folded by constants.py; other values are checked by the back ends at run time.
"""

from __future__ import annotations

from rdsl.analysis import constants as constants_
from rdsl.analysis import function_lookup as function_lookup_
from rdsl.analysis import receivers as receivers_
from rdsl.analysis.diagnostics import span_of
from rdsl.aspects import Aspect
from rdsl.ast_spec.rdsl_nodes import Call, Expr, PredefinedFunc
from rdsl.ast_spec.source import Diagnostic, error

aspect = Aspect(__name__)

CHECKED = frozenset({"setSpeed", "setMaxForce", "contactMove"})
"""The predefined functions with a ranged number argument."""


def _argument(call: Call, index: int) -> tuple[Expr, float] | None:
    """Argument `index` of the call and its constant value, if it has one."""
    if len(call.arg_list) <= index:
        return None
    arg = call.arg_list[index]
    value = constants_.const_value(arg)
    return (arg, float(value)) if constants_.is_number(value) else None


def setting_problems(call: Call) -> list[Diagnostic]:
    """The out-of-range constant argument of a setter or contact move, if any."""
    if not isinstance(function_lookup_.resolve(call), PredefinedFunc):
        return []
    receiver = receivers_.receiver_text(call)
    if call.name == "setSpeed":
        found = _argument(call, 0)
        if found is not None and not 0 < found[1] <= 1:
            return [error(span_of(found[0]), "speed-out-of-range",
                          f"{receiver}.setSpeed needs a factor f with 0 < f <= 1, found "
                          f"{found[1]:g}",
                          "it scales the velocity limits of the later motions: 1 is full "
                          "speed, 0.5 half speed")]
    elif call.name == "setMaxForce" or (call.name == "contactMove" and len(call.arg_list) == 2):
        found = _argument(call, 0 if call.name == "setMaxForce" else 1)
        if found is not None and found[1] <= 0:
            what = "a contact force" if call.name == "setMaxForce" else "its force"
            return [error(span_of(found[0]), "force-not-positive",
                          f"{receiver}.{call.name} needs {what} greater than 0 newtons, found "
                          f"{found[1]:g}",
                          "the motion stops at the first contact whose force reaches it")]
    return []


@aspect.contribute("problems", on=Call, when=lambda c: c.name in CHECKED, each=True)
def _setting_problems(call: Call) -> list[Diagnostic]:
    return setting_problems(call)
