"""String literals (docs/language.md B1, B7): only as arguments of `print`.

The parser accepts a string wherever a primary may stand; every string that is not a
direct argument of the predefined `print` is `string-outside-print`.
"""

from __future__ import annotations

from rdsl.analysis import function_lookup as function_lookup_
from rdsl.analysis import predefined as predefined_
from rdsl.analysis.diagnostics import span_of
from rdsl.aspects import Aspect
from rdsl.ast_spec.node import List
from rdsl.ast_spec.rdsl_nodes import Call, StringLit
from rdsl.ast_spec.source import Diagnostic, error

aspect = Aspect(__name__)


def is_print_argument(s: StringLit) -> bool:
    """Whether the string is an argument of a call of the predefined `print`."""
    call = s.parent.parent if isinstance(s.parent, List) else None
    if not isinstance(call, Call) or call.receiver is not None or call.receiver_expr is s:
        return False
    func = function_lookup_.resolve(call)
    return func is not None and predefined_.predefined_kind(func) == predefined_.PRINT


@aspect.contribute("problems", on=StringLit, when=lambda s: not is_print_argument(s))
def _string_outside_print(s: StringLit) -> Diagnostic:
    return error(span_of(s), "string-outside-print",
                 "a string can only be an argument of print",
                 "strings are not values of the language: print(\"x = \", x) writes text")
