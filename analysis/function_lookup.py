"""Function signatures, availability, overloads and dispatch (docs/language.md A6, A7).

Signatures. A declaration's signature is (receiver or None, name, parameter types); user
declarations and the predefined ones (`predefined.predefined`, an NTA) are one table. A second
declaration of a signature is `duplicate-function`, of a predefined one
`redeclared-predefined`; lookup only ever sees the first.

Overloads. A declaration applies to a call when the arities agree and every argument type is
the parameter type, or `int` where the parameter is `float` (A3); an argument of type `error`
matches anything (its problem is already reported). Among the applicable declarations of one
component the one with the fewest int-to-float widenings wins; a tie is `ambiguous-call`.

Dispatch on a concrete component c (`dispatch_on`):
1. the depth-first walk from c over its parents in `is` order (`components.is_walk`; the
   thesis's rule 1 before rule 2): the first component met with an applicable declaration
   wins. Candidates further on the walk that the winner does not override (they are not
   among its supers) were passed over by the is-order rule: `is-order-dispatch` warning,
   naming the chosen implementation and why.
2. else the SRDF subgroups of c (A6): the one subgroup whose own dispatch finds it; the call
   then runs on that subgroup (`panda_arm_hand.open()` opens `panda_hand`). Two subgroups:
   `ambiguous-call`.

A call `X.f(...)` with X abstract is allowed only inside a function declared on X, where X
means the concrete component the call runs on (else `abstract-receiver`; the same holds for
X as a `sync` member). It resolves statically (`resolve`) when the walk from X finds a
declaration (inherited by every member), or when every concrete member of X has one (A7);
when only some have one, `missing-on-member`. At run time (lowering) it dispatches per
concrete member, `dispatch(call, member)`, starting at the member: so every member is
checked here too (is-order warnings name the member; `return-type-differs` when a member
runs an implementation whose return type is not the one the call was typed with). On an
abstract X without members nothing is reported: the function never runs, and
`abstract-without-members` says so.

Part B (B2). Parameter types may be component types and `JVector<C>`; an argument fits a
parameter by `component_types.conversion`, and among the applicable declarations of one
component the most specific wins (a component type over what it inherits from, `JVector<C>`
over `JVector`), then the fewest widenings. The variadic predefined functions (`moveVia`: two
or more CVectors; `print`: anything) fit by their own rule. A receiver that is a component
value (receivers.py) of static type X needs the function available on X: looked up like a
call on X inside a function on X, and dispatched per concrete member at run time. A chain-only
function on a gripper is `needs-chain`, `holding` on a non-gripper `needs-gripper`.

A call with no receiver sees only declarations with no receiver. A call that finds nothing is
`unknown-function` (with "did you mean" or the list of what is available) or
`no-matching-overload` (with the candidates).
"""

from __future__ import annotations

from collections.abc import Iterable

import attrs

from rdsl.analysis import component_types as component_types_
from rdsl.analysis import components as components_
from rdsl.analysis import diagnostics as diagnostics_
from rdsl.analysis import name_binding as name_binding_
from rdsl.analysis import predefined as predefined_
from rdsl.analysis import receivers as receivers_
from rdsl.analysis import types as types_
from rdsl.aspects import Aspect
from rdsl.ast_spec.node import Node
from rdsl.ast_spec.rdsl_nodes import (
    Call,
    Compilation,
    CompUse,
    Follows,
    FuncDecl,
    PredefinedFunc,
    Sync,
    Together,
)
from rdsl.ast_spec.source import Diagnostic, Span, error, warning

aspect = Aspect(__name__)

Signature = tuple[str | None, str, tuple[str, ...]]
"""(receiver component or None, function name, parameter type names)."""

ERROR_TYPE = "error"


# ---------------------------------------------------------------- signatures


@aspect.syn(FuncDecl)
def signature(f: FuncDecl) -> Signature:
    """The signature of a declaration (A7)."""
    receiver = None if f.receiver is None else f.receiver.name
    return (receiver, f.name, tuple(name_binding_.written_type(p.type) for p in f.param_list))


def return_type(f: FuncDecl) -> str:
    """The type a declaration returns (`JVector<C>` for `getJoints`, B6)."""
    return name_binding_.written_type(f.return_type)


def _joints_of_receiver(f: FuncDecl) -> bool:
    """`C.getJoints()`: its type is the JVector of whatever component the call is on."""
    return isinstance(f, PredefinedFunc) and f.name == "getJoints"


def call_return_type(call: Call, f: FuncDecl) -> str:
    """The type of a call of `f`: its return type, except that `getJoints` on a receiver of
    static type X (an abstract X inside a function on it, a component value) gives
    `JVector<X>`, whatever member it runs on (B6)."""
    if _joints_of_receiver(f):
        receiver = receivers_.call_receiver(call)
        if receiver is not None:
            return f"JVector<{receiver.component}>"
    return return_type(f)


def signature_text(sig: Signature) -> str:
    """`Arm.reach(CVector)`, `length(CVector)`."""
    receiver, name, params = sig
    prefix = "" if receiver is None else f"{receiver}."
    return f"{prefix}{name}({', '.join(params)})"


@aspect.syn(Compilation)
def first_declarations(root: Compilation) -> dict[Signature, FuncDecl]:
    """Signature -> the declaration that counts: the predefined one, else the first user one."""
    first: dict[Signature, FuncDecl] = {}
    for f in (*predefined_.predefined(root), *components_.declarations(root).functions):
        first.setdefault(_variadic_signature(root, f) or signature(f), f)
    return first


def _variadic_signature(root: Compilation, f: FuncDecl) -> Signature | None:
    """A user declaration that a variadic predefined function covers (`print(...)` of any
    parameters, `C.moveVia` of two or more CVectors) counts as that predefined signature,
    so it is `redeclared-predefined`."""
    if isinstance(f, PredefinedFunc):
        return None
    receiver, name, params = signature(f)
    for predefined in declared_on_predefined(root, receiver, name):
        minimum = predefined_.variadic_minimum(predefined)
        if minimum is None or len(params) < minimum:
            continue
        if name == "print" or all(p == "CVector" for p in params):
            return signature(predefined)
    return None


def declared_on_predefined(root: Compilation, receiver: str | None,
                           name: str) -> tuple[PredefinedFunc, ...]:
    """The predefined declarations of `name` on exactly that receiver."""
    return tuple(f for f in predefined_.predefined(root)
                 if f.name == name and (f.receiver.name if f.receiver else None) == receiver)


@aspect.syn(Compilation)
def function_table(root: Compilation) -> dict[str | None, dict[str, tuple[FuncDecl, ...]]]:
    """Receiver (None: no receiver) -> function name -> its declarations (one per signature;
    predefined first, then in program order)."""
    table: dict[str | None, dict[str, list[FuncDecl]]] = {}
    for (receiver, name, _), f in first_declarations(root).items():
        if receiver != (f.receiver.name if f.receiver is not None else None):
            continue  # paranoia: a user declaration on another receiver never lands here
        table.setdefault(receiver, {}).setdefault(name, []).append(f)
    return {r: {n: tuple(fs) for n, fs in by_name.items()} for r, by_name in table.items()}


def declared_on(root: Compilation, receiver: str | None, name: str) -> tuple[FuncDecl, ...]:
    """The declarations of `name` on exactly that receiver."""
    return function_table(root).get(receiver, {}).get(name, ())


def _duplicate_problem(f: FuncDecl) -> Diagnostic | None:
    root = components_.compilation_of(f)
    first = first_declarations(root)[_variadic_signature(root, f) or signature(f)]
    if first is f:
        return None
    text = signature_text(signature(f))
    if isinstance(first, PredefinedFunc):
        return error(head_span(f), "redeclared-predefined",
                     f"'{text}' is a predefined function and cannot be declared again",
                     _predefined_note(first))
    where = f" (line {first.span.line})" if first.span is not None else ""
    return error(head_span(f), "duplicate-function",
                 f"'{text}' is already declared{where}",
                 "overloads must differ in their parameter types")


def _predefined_note(f: PredefinedFunc) -> str:
    if f.kind in predefined_.PART_B_KINDS:
        return (f"'{f.name}' is a predefined function of the Part B language "
                "(docs/language.md B3-B7): rename yours")
    if f.kind == predefined_.STATE and f.receiver is not None:
        return f"it moves {f.receiver.name} to its SRDF state '{f.name}'"
    return "it is provided for the robot by the language (docs/language.md A7)"


@aspect.contribute("problems", on=FuncDecl, each=True)
def _duplicate(f: FuncDecl) -> list[Diagnostic]:
    problem = _duplicate_problem(f)
    return [] if problem is None else [problem]


def head_span(f: FuncDecl) -> Span:
    """The span of a declaration's head on its first line (`void Arm.reach(CVector at`),
    where a problem with the declaration itself is reported."""
    assert f.span is not None
    end = f.receiver.span if f.receiver is not None else f.return_type.span
    if len(f.param_list):
        end = f.param_list[len(f.param_list) - 1].span
    if end is None or end.end_line != f.span.line:
        return Span(f.span.file, f.span.line, f.span.col, f.span.line, f.span.col + 1)
    return Span(f.span.file, f.span.line, f.span.col, end.end_line, end.end_col)


# ---------------------------------------------------------------- overloads


def widenings(root: Compilation, params: tuple[str, ...],
              args: tuple[str, ...]) -> int | None:
    """How many int-to-float widenings make `args` fit `params`; None if they do not fit."""
    if len(params) != len(args):
        return None
    cost = 0
    for param, arg in zip(params, args, strict=True):
        step = component_types_.conversion(root, param, arg)
        if step is None:
            return None
        cost += step
    return cost


def fit(root: Compilation, f: FuncDecl, args: tuple[str, ...]) -> int | None:
    """The widenings a call with `args` needs to call `f`, None if it does not fit; the
    variadic predefined functions take their own rule (`print`: any values; `moveVia`: at
    least two CVectors)."""
    minimum = predefined_.variadic_minimum(f)
    if minimum is None:
        return widenings(root, signature(f)[2], args)
    if len(args) < minimum:
        return None
    if f.name == "print":
        return 0 if "void" not in args else None
    return widenings(root, ("CVector",) * len(args), args)


def best_overloads(decls: Iterable[FuncDecl], args: tuple[str, ...],
                   root: Compilation | None = None) -> tuple[FuncDecl, ...]:
    """The applicable declarations that are most specific (B2), and among those the ones
    with the fewest widenings (several: a tie)."""
    candidates = tuple(decls)
    if not candidates:
        return ()
    if root is None:
        root = components_.compilation_of(candidates[0])
    scored = [(cost, f) for f in candidates if (cost := fit(root, f, args)) is not None]
    if len(scored) > 1:
        scored = [(cost, f) for cost, f in scored
                  if not any(component_types_.more_specific(root, signature(g)[2],
                                                            signature(f)[2])
                             for _, g in scored if g is not f)]
    if not scored:
        return ()
    least = min(cost for cost, _ in scored)
    return tuple(f for cost, f in scored if cost == least)


# ---------------------------------------------------------------- lookup results


@attrs.frozen
class Target:
    """Where a call goes: the declaration `decl`, found on component `owner` (None: no
    receiver), running on `runs_on` (the concrete component the receiver means in its body:
    the call's component, or the subgroup that offers it; None without a receiver).
    `path` is the `is` chain the walk took to the owner; `passed_over` are the candidates on
    other `is` branches that the is-order rule ruled out, each with its path."""

    decl: FuncDecl
    owner: str | None
    runs_on: str | None
    path: tuple[str, ...] = ()
    passed_over: tuple[tuple[FuncDecl, tuple[str, ...]], ...] = ()


@attrs.frozen
class Ambiguity:
    """Several declarations fit equally well; `why` says how (for the message)."""

    candidates: tuple[FuncDecl, ...]
    why: str
    hint: str = "convert an argument (write 1.0 for a float) to choose one overload"


Lookup = Target | Ambiguity | None


@aspect.syn(Compilation)
def dispatch_on(root: Compilation, component: str, name: str,
                args: tuple[str, ...]) -> Lookup:
    """A call `component.name(args)` on a concrete (or, for the walk part, any) component."""
    walk = components_.is_walk(root, component)
    table = function_table(root)
    hits = [(k, found) for k in walk
            if (decls := table.get(k, {}).get(name))
            and (found := best_overloads(decls, args, root))]
    if hits:
        owner, found = hits[0]
        if len(found) > 1 and ERROR_TYPE not in args:
            return Ambiguity(found, f"the overloads on {owner} fit equally well")
        overridden = components_.supers(root, owner)
        passed = tuple((fs[0], components_.is_path(root, component, k))
                       for k, fs in hits[1:] if k not in overridden)
        return Target(found[0], owner, component, components_.is_path(root, component, owner),
                      passed)
    return _via_subgroups(root, component, name, args)


def _via_subgroups(root: Compilation, component: str, name: str,
                   args: tuple[str, ...]) -> Lookup:
    known = components_.components(root).get(component)
    if known is None or known.group is None:
        return None
    offers = [(s, found) for s in known.group.subgroups
              if (found := dispatch_on(root, s, name, args)) is not None]
    if not offers:
        return None
    if len(offers) == 1:
        return offers[0][1]
    decls = tuple(d for _, found in offers for d in _decls_of(found))
    subgroups = " and ".join(s for s, _ in offers)
    return Ambiguity(decls, f"subgroups {subgroups} of {component} both offer it",
                     f"declare it on {component} itself to choose")


def _decls_of(found: Target | Ambiguity) -> tuple[FuncDecl, ...]:
    return (found.decl,) if isinstance(found, Target) else found.candidates


@aspect.syn(Compilation)
def lookup_abstract(root: Compilation, component: str, name: str,
                    args: tuple[str, ...]) -> Lookup:
    """A call `X.name(args)` with X abstract, inside a function declared on X: declared on X
    or a super of X, or available on every concrete member of X (A7)."""
    walk = components_.is_walk(root, component)
    table = function_table(root)
    for k in walk:
        found = best_overloads(table.get(k, {}).get(name, ()), args, root)
        if found:
            if len(found) > 1 and ERROR_TYPE not in args:
                return Ambiguity(found, f"the overloads on {k} fit equally well")
            return Target(found[0], k, component, components_.is_path(root, component, k))
    members = components_.concrete_members(root, component)
    results = [dispatch_on(root, m, name, args) for m in members]
    if not members or not all(isinstance(r, Target) for r in results):
        return None
    first = results[0]
    assert isinstance(first, Target)
    return Target(first.decl, first.owner, component)


@aspect.syn(Compilation)
def lookup_plain(root: Compilation, name: str, args: tuple[str, ...]) -> Lookup:
    """A call `name(args)` without a receiver: declarations without one only."""
    found = best_overloads(declared_on(root, None, name), args, root)
    if not found:
        return None
    if len(found) > 1 and ERROR_TYPE not in args:
        return Ambiguity(found, "the overloads fit equally well")
    return Target(found[0], None, None)


# ---------------------------------------------------------------- calls


@aspect.syn(Call)
def argument_types(call: Call) -> tuple[str, ...]:
    """The types of a call's arguments (`types.type_of`)."""
    return tuple(types_.type_of(a) for a in call.arg_list)


def enclosing_declaration(node: Node) -> FuncDecl | None:
    """The function declaration whose body contains `node`, if any."""
    parent = node.parent
    while parent is not None and not isinstance(parent, FuncDecl):
        parent = parent.parent
    return parent


def abstract_use_allowed(use: CompUse) -> bool:
    """Whether an abstract component may be named here: inside a function declared on it."""
    func = enclosing_declaration(use)
    return func is not None and func.receiver is not None and func.receiver.name == use.name


@aspect.syn(Call)
def call_lookup(call: Call) -> Lookup:
    """The static lookup of a call: a `Target`, an `Ambiguity`, or None (not found, or the
    receiver is unknown or misused: reported by `call_problems` or `components`)."""
    root = components_.compilation_of(call)
    args = argument_types(call)
    if not receivers_.has_receiver(call):
        return lookup_plain(root, call.name, args)
    receiver = receivers_.call_receiver(call)
    if receiver is None:
        return None
    component = components_.components(root)[receiver.component]
    if component.is_concrete:
        return dispatch_on(root, component.name, call.name, args)
    if not receiver.is_value and (call.receiver is None
                                  or not abstract_use_allowed(call.receiver)):
        return None
    return lookup_abstract(root, component.name, call.name, args)


@aspect.syn(Call)
def resolve(call: Call) -> FuncDecl | None:
    """The declaration a call statically refers to (for its type and checks); None when the
    call does not resolve, which is always reported (here, or for its receiver or an
    argument). For an abstract receiver: the declaration the first member would run."""
    found = call_lookup(call)
    return found.decl if isinstance(found, Target) else None


@aspect.syn(Call)
def dispatch_target(call: Call, component: str | None) -> Target | None:
    """Where the call goes at run time when its receiver means the concrete `component`
    (None, or ignored, for a call without a receiver). `runs_on` is the component the
    implementation's body runs on (a subgroup for `panda_arm_hand.open()`)."""
    root = components_.compilation_of(call)
    args = argument_types(call)
    if not receivers_.has_receiver(call) or component is None:
        found = lookup_plain(root, call.name, args)
    else:
        found = dispatch_on(root, component, call.name, args)
    return found if isinstance(found, Target) else None


def dispatch(call: Call, component: str | None) -> FuncDecl | None:
    """The declaration a call runs when its receiver means the concrete `component` (A7
    depth-first is-order rule, then SRDF subgroups); used by lowering."""
    target = dispatch_target(call, component)
    return None if target is None else target.decl


def _call_text(call: Call, args: tuple[str, ...]) -> str:
    prefix = f"{receivers_.receiver_text(call)}." if receivers_.has_receiver(call) else ""
    return f"{prefix}{call.name}({', '.join(args)})"


@aspect.syn(Call)
def call_problems(call: Call) -> tuple[Diagnostic, ...]:
    """Every problem of one call: not found, ambiguous, abstract receiver, is-order. (A
    tuple: memoised for every call, and most have none; `()` costs no object.)"""
    found = call_lookup(call)
    if isinstance(found, Target):  # the common case first: found, on a concrete receiver
        if not receivers_.has_receiver(call):
            return ()
        receiver = _static_component(call)
        if receiver is not None and receiver.is_concrete and not found.passed_over:
            return ()
    root = components_.compilation_of(call)
    args = argument_types(call)
    component = None
    if receivers_.has_receiver(call):
        component = _static_component(call)
        if component is None:
            return ()  # unknown-component (components), receiver-not-component (receivers)
        by_name = not receivers_.call_receiver_is_value(call)
        if by_name and not component.is_concrete and call.receiver is not None \
                and not abstract_use_allowed(call.receiver):
            return (_abstract_receiver(root, call.receiver, "as a receiver"),)
    if isinstance(found, Ambiguity):
        candidates = ", ".join(signature_text(signature(d)) for d in found.candidates)
        return (error(diagnostics_.span_of(call), "ambiguous-call",
                      f"call '{_call_text(call, args)}' is ambiguous: {found.why}",
                      f"candidates: {candidates}", found.hint),)
    if found is None:
        if (ERROR_TYPE in args or "string" in args) and _name_available(root, call):
            return ()  # an argument is already wrong (a string: string-outside-print)
        if component is not None and not component.is_concrete \
                and not components_.concrete_members(root, component.name):
            return ()  # the function never runs: abstract-without-members says so
        return (_not_found(root, call, args),)
    return (*_return_type_problems(root, call, args, found), *_is_order_warnings(root, call, args))


@aspect.contribute("problems", on=Call, each=True)
def _call_problems(call: Call) -> tuple[Diagnostic, ...]:
    return call_problems(call)


def _static_component(call: Call) -> components_.Component | None:
    """The component a call's receiver has statically (its name, or its value's type)."""
    receiver = receivers_.call_receiver(call)
    if receiver is None:
        return None
    return components_.components(components_.compilation_of(call)).get(receiver.component)


def _abstract_receiver(root: Compilation, use: CompUse, role: str) -> Diagnostic:
    members = components_.concrete_members(root, use.name)
    example = f" (its members: {', '.join(members)})" if members else ""
    assert use.span is not None
    return error(use.span, "abstract-receiver",
                 f"'{use.name}' is an abstract component; it can be used {role} only inside "
                 f"a function declared on {use.name}",
                 f"name a concrete component instead{example}")


def _is_abstract_sync_member(use: CompUse) -> bool:
    if not isinstance(components_.context_of(use), Sync | Follows | Together):
        return False
    component = components_.component_of(use)
    return component is not None and not component.is_concrete \
        and not abstract_use_allowed(use)


@aspect.contribute("problems", on=CompUse, when=_is_abstract_sync_member)
def _abstract_sync_member(use: CompUse) -> Diagnostic:
    context = components_.context_of(use)
    role = "in a follows" if isinstance(context, Follows) else \
        "in a together" if isinstance(context, Together) else "in a sync"
    return _abstract_receiver(components_.compilation_of(use), use, role)


# ---------------------------------------------------------------- per-member checks


def _return_type_problems(root: Compilation, call: Call, args: tuple[str, ...],
                          found: Target) -> list[Diagnostic]:
    """A call on an abstract X is typed by `resolve`; every member must run an
    implementation with that return type, or the static type would be wrong at run time."""
    component = _static_component(call)
    if component is None or component.is_concrete:
        return []
    expected = return_type(found.decl)
    problems = []
    for member in components_.concrete_members(root, component.name):
        target = dispatch_on(root, member, call.name, args)
        if not isinstance(target, Target) or return_type(target.decl) == expected \
                or (_joints_of_receiver(found.decl) and _joints_of_receiver(target.decl)):
            continue
        problems.append(error(  # the span is read only for a problem (moving it re-reads)
            diagnostics_.span_of(call), "return-type-differs",
            f"'{_call_text(call, args)}' returns {expected} "
            f"({signature_text(signature(found.decl))}), but on {member} it runs "
            f"{signature_text(signature(target.decl))}, which returns "
            f"{return_type(target.decl)}",
            "implementations that can replace each other must return the same type"))
    return problems


# ---------------------------------------------------------------- is-order warnings


def _is_order_warnings(root: Compilation, call: Call, args: tuple[str, ...]) -> list[Diagnostic]:
    component = _static_component(call)
    if component is None:
        return []
    concrete = (component.name,) if component.is_concrete \
        else components_.concrete_members(root, component.name)
    problems = []
    for c in concrete:
        found = dispatch_on(root, c, call.name, args)
        if not isinstance(found, Target) or not found.passed_over:
            continue
        chosen = signature_text(signature(found.decl))
        other, other_path = found.passed_over[0]
        on = "" if component.is_concrete else f" on {c}"
        problems.append(warning(
            diagnostics_.span_of(call), "is-order-dispatch",
            f"call '{_call_text(call, args)}'{on} runs {chosen}, not "
            f"{signature_text(signature(other))}: the `is` statements of {c} are searched in "
            f"program order, and '{' is '.join(found.path)}' comes first",
            f"{signature_text(signature(other))} is reached through "
            f"'{' is '.join(other_path)}'; declare {call.name} on {c} to choose explicitly"))
    return problems


# ---------------------------------------------------------------- not found


def available_names(root: Compilation, receiver: str | None) -> dict[str, list[FuncDecl]]:
    """What a call on `receiver` can name: function name -> declarations (for messages):
    those on the walk from it, on its subgroups, and (abstract) on every concrete member."""
    table = function_table(root)
    if receiver is None:
        return {n: list(fs) for n, fs in table.get(None, {}).items()}
    known = components_.components(root)
    found: dict[str, list[FuncDecl]] = {}

    def add(name: str, decls: Iterable[FuncDecl]) -> None:
        present = found.setdefault(name, [])
        present.extend(f for f in decls if f not in present)

    pending, seen = [receiver], set()
    while pending:
        component = pending.pop()
        if component in seen:
            continue
        seen.add(component)
        for k in components_.is_walk(root, component):
            for name, decls in table.get(k, {}).items():
                add(name, decls)
        group = known[component].group if component in known else None
        pending.extend(group.subgroups if group is not None else ())
    receiving = known.get(receiver)
    if receiving is not None and not receiving.is_concrete:
        per_member = [available_names(root, m)
                      for m in components_.concrete_members(root, receiver)]
        if per_member:
            for name in set.intersection(*(set(p) for p in per_member)):
                add(name, per_member[0][name])
    return found


def _listing(decls: Iterable[FuncDecl]) -> str:
    """`moveTo(JVector), reach(CVector)`: what is available, without receivers."""
    return ", ".join(sorted({signature_text((None, *signature(f)[1:])) for f in decls}))


def _name_available(root: Compilation, call: Call) -> bool:
    found = receivers_.call_receiver(call)
    receiver = None if found is None else found.component
    return call.name in available_names(root, receiver)


def _not_found(root: Compilation, call: Call, args: tuple[str, ...]) -> Diagnostic:
    assert call.span is not None
    found = receivers_.call_receiver(call)
    receiver = None if found is None else found.component
    where = "without a receiver" if receiver is None else f"on {receiver}"
    kind_problem = _component_kind_problem(root, call, receiver)
    if kind_problem is not None:
        return kind_problem
    if receiver is not None and not components_.components(root)[receiver].is_concrete:
        members = components_.concrete_members(root, receiver)
        missing = [m for m in members
                   if not isinstance(dispatch_on(root, m, call.name, args), Target)]
        if 0 < len(missing) < len(members):
            return error(call.span, "missing-on-member",
                         f"'{_call_text(call, args)}' is not available on every member of "
                         f"{receiver}: {', '.join(missing)} "
                         f"{'has' if len(missing) == 1 else 'have'} no such function",
                         f"declare {call.name} on {receiver}, or on each of its members")
    names = available_names(root, receiver)
    if call.name in names:
        if receiver is None and call.name == "locate" and len(args) == 1 \
                and all(isinstance(f, PredefinedFunc) for f in names[call.name]):
            return error(call.span, "locate-not-object",
                         f"locate takes an Object, found {args[0]}",
                         "an Object is a variable initialised by box, cylinder, fixedBox or "
                         "fixedCylinder (B5)")
        return error(call.span, "no-matching-overload",
                     f"no '{call.name}' {where} takes ({', '.join(args)})",
                     f"candidates: {_listing(names[call.name])}",
                     *_argument_notes(root, names[call.name], args))
    notes = []
    close = diagnostics_.did_you_mean(call.name, names)
    elsewhere = sorted({r for r, by_name in function_table(root).items()
                        if call.name in by_name and r != receiver}, key=str)
    if elsewhere:
        owners = ", ".join("no receiver" if r is None else str(r) for r in elsewhere)
        notes.append(f"'{call.name}' is declared on: {owners}")
    if close is None and names:
        notes.append(f"available {where}: "
                     f"{_listing(f for decls in names.values() for f in decls)}")
    hint = f"; did you mean '{close}'?" if close else ""
    return error(call.span, "unknown-function",
                 f"no function '{call.name}' {where}{hint}", *notes)


def _component_kind_problem(root: Compilation, call: Call,
                            receiver: str | None) -> Diagnostic | None:
    """A chain-only Part B function on a component without a TCP (`needs-chain`), or
    `holding` on a component that is no gripper (`needs-gripper`)."""
    if receiver is None:
        return None
    assert call.span is not None
    members = components_.concrete_members(root, receiver)
    model = root.model
    if call.name in predefined_.CHAIN_ONLY:
        lacking = [m for m in members if not model.groups[m].is_chain]
        if lacking:
            chains = [n for n, g in model.groups.items() if g.is_chain]
            return error(call.span, "needs-chain",
                         f"'{call.name}' needs a chain with a tool centre point, and "
                         f"{_is_not(lacking, 'one', 'chains')}",
                         f"the chains of {model.name} are: {', '.join(chains)}")
    if call.name in predefined_.GRIPPER_ONLY:
        grippers = {e.group for e in model.end_effectors}
        lacking = [m for m in members if m not in grippers]
        if lacking:
            return error(call.span, "needs-gripper",
                         f"'{call.name}' asks a gripper, and "
                         f"{_is_not(lacking, 'one', 'grippers')}",
                         f"the grippers of {model.name} are: {', '.join(sorted(grippers))}")
    return None


def _argument_notes(root: Compilation, candidates: Iterable[FuncDecl],
                    args: tuple[str, ...]) -> tuple[str, ...]:
    """With one candidate of the call's arity, why the first unfitting argument does not
    fit it, naming both types when they are components or typed JVectors (B2)."""
    same_arity = [f for f in candidates if len(signature(f)[2]) == len(args)
                  and predefined_.variadic_minimum(f) is None]
    if len(same_arity) != 1:
        return ()
    params = signature(same_arity[0])[2]
    for index, (param, arg) in enumerate(zip(params, args, strict=True)):
        if component_types_.converts(root, param, arg):
            continue
        if component_types_.is_component_type(param) \
                and component_types_.is_component_type(arg):
            return (f"argument {index + 1} is {arg}, which is not {param} and does not "
                    f"inherit from it",)
        of_param = component_types_.jvector_component(param)
        of_arg = component_types_.jvector_component(arg)
        if of_param is not None and of_arg is not None:
            return (f"argument {index + 1} is a JVector for {of_arg}, not one for {of_param}",)
        return ()
    return ()


def _is_not(names: list[str], one: str, many: str) -> str:
    """`left_gripper is not one`, `left_gripper and right_gripper are not chains`."""
    if len(names) == 1:
        return f"{names[0]} is not {one}"
    return f"{', '.join(names[:-1])} and {names[-1]} are not {many}"
