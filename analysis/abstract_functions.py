"""Abstract function declarations (docs/language.md B2).

`abstract float Arm.reachOf(CVector p)` declares a function every concrete member of Arm
must have: for each member, the dispatch walk of A7 (function_lookup.dispatch_on) must find an
implementation with exactly that signature and return type. A member without one is
`missing-implementation`, reported at the abstract declaration and naming the member. The
declaration itself adds nothing to lookup: a call on Arm finds what every member has (A7).
An `abstract` of a concrete component is `abstract-concrete`.
"""

from __future__ import annotations

from rdsl.analysis import components as components_
from rdsl.analysis import function_lookup as function_lookup_
from rdsl.analysis import name_binding as name_binding_
from rdsl.analysis.diagnostics import span_of
from rdsl.aspects import Aspect
from rdsl.ast_spec.rdsl_nodes import AbstractComp, AbstractFunc
from rdsl.ast_spec.source import Diagnostic, error

aspect = Aspect(__name__)


def required_signature(f: AbstractFunc) -> function_lookup_.Signature:
    return (f.receiver.name, f.name,
            tuple(name_binding_.written_type(p.type) for p in f.param_list))


@aspect.syn(AbstractFunc)
def members_without_implementation(f: AbstractFunc) -> tuple[tuple[str, str], ...]:
    """(member, why) for every concrete member of the receiver lacking the function."""
    root = components_.compilation_of(f)
    component = components_.components(root).get(f.receiver.name)
    if component is None:
        return ()
    _, name, params = required_signature(f)
    returned = name_binding_.written_type(f.return_type)
    missing: list[tuple[str, str]] = []
    for member in components_.concrete_members(root, component.name):
        found = function_lookup_.dispatch_on(root, member, name, params)
        if not isinstance(found, function_lookup_.Target):
            others = function_lookup_.available_names(root, member).get(name, [])
            texts = ", ".join(function_lookup_.signature_text(function_lookup_.signature(d))
                              for d in others)
            missing.append((member, f"has only {texts}" if texts else "has none"))
        elif function_lookup_.signature(found.decl)[2] != params:
            missing.append((member, "has only "
                            + function_lookup_.signature_text(function_lookup_.signature(
                                found.decl))))
        elif function_lookup_.return_type(found.decl) != returned:
            missing.append((member, f"has one that returns "
                            f"{function_lookup_.return_type(found.decl)}"))
    return tuple(missing)


@aspect.contribute("problems", on=AbstractFunc, each=True)
def _missing(f: AbstractFunc) -> list[Diagnostic]:
    text = function_lookup_.signature_text(required_signature(f))
    returned = name_binding_.written_type(f.return_type)
    return [error(span_of(f), "missing-implementation",
                  f"abstract function '{returned} {text}' has no implementation on {member}: "
                  f"{member} {why}",
                  f"declare `{returned} {member}.{f.name}(...)` or on a component "
                  f"{member} inherits from")
            for member, why in members_without_implementation(f)]


def _names_concrete(d: AbstractComp) -> bool:
    found = components_.components(components_.compilation_of(d)).get(d.name.name)
    return found is not None and found.is_concrete


@aspect.contribute("problems", on=AbstractComp, when=_names_concrete)
def _abstract_concrete(d: AbstractComp) -> Diagnostic:
    return error(span_of(d), "abstract-concrete",
                 f"'{d.name.name}' is a concrete component (an SRDF group); it cannot be "
                 "declared abstract", "use a new name for the abstract component")
