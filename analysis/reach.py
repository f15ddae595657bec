"""Cartesian targets within reach (docs/language.md A4, A5, A9): `unreachable-pose` before the run.

A `C.moveTo(CVector p)` whose `p` is known statically (`constants.const_value`) and that runs
under statically known transformations is an error when the transformed position lies
outside C's reach sphere (`rdsl.robots.reach`): farther from the chain's first joint than the
chain is long. No inverse kinematics: a target inside the sphere may still be unreachable,
and that stays a run-time question (the back ends solve IK and report `unreachable-pose`).

The transformation a call runs under is the composition of the `transform` blocks around it
(`outer << inner`, A5) and, inside a function, of the transformation its caller ran under
(it is dynamic). So:
- at top level, the call runs under its lexically enclosing blocks only;
- in a function body, under every *context* the function can run in: a pair (the concrete
  component its receiver means, the caller's transformation composed with the blocks around
  the call), over every call that can dispatch to it (`function_contexts`). A function is
  decided only when all of its contexts are known: a caller's transformation that is not
  statically known, recursion that keeps producing new transformations, or more than
  `MAX_CONTEXTS` contexts leave it unknown, and nothing in it is reported.
A call is reported when its target is out of reach in *every* context and for every
component it can move (an abstract receiver: the member of each context), so a report means
the motion fails whenever it runs, whichever way the program reaches it. (Like `joint-limit`,
the check does not ask whether the code runs at all: a motion in `repeat (0)` is reported; a
function that is never called has no context and is not.)
"""

from __future__ import annotations

import math
from collections.abc import Iterable

import attrs

from rdsl.analysis import components as components_
from rdsl.analysis import constants as constants_
from rdsl.analysis import function_lookup as function_lookup_
from rdsl.analysis import placement as placement_
from rdsl.analysis import predefined as predefined_
from rdsl.analysis import robot as robot_
from rdsl.analysis.diagnostics import span_of
from rdsl.aspects import Aspect
from rdsl.ast_spec.node import Node
from rdsl.ast_spec.rdsl_nodes import (
    Call,
    Compilation,
    FuncDecl,
    PredefinedFunc,
    Stmt,
    TransformBlock,
)
from rdsl.ast_spec.source import Diagnostic, error
from rdsl.ir import transformation as transformation_
from rdsl.ir.transformation import Transformation
from rdsl.ir.vectors import CVectorValue
from rdsl.robots.reach import Reach, chain_reach

aspect = Aspect(__name__)

MAX_CONTEXTS = 32
"""More contexts than this for one function leave it undecided (recursion under a
Translate would otherwise produce new ones forever)."""


@attrs.frozen
class Context:
    """One way a function body runs: the concrete component its receiver means (None for a
    function without a receiver) and the current transformation of its caller (A5)."""

    component: str | None
    transformation: Transformation


TOP_LEVEL = frozenset({Context(None, transformation_.IDENTITY)})
"""The program's own statements run once, untransformed, with no receiver bound."""


# ---------------------------------------------------------------- transformations


lexical_transformation = aspect.inh("lexical_transformation", on=Node)
"""The composition of the `transform` blocks around a node inside its function body (or the
program), innermost applied first; None when one of them is not statically known."""


@lexical_transformation.equation(Compilation)
def _untransformed_at_root(root: Compilation, child: Node) -> Transformation | None:
    return transformation_.IDENTITY


@lexical_transformation.equation(FuncDecl)
def _untransformed_in_function(func: FuncDecl, child: Node) -> Transformation | None:
    return transformation_.IDENTITY  # the caller's part is in `function_contexts`


@lexical_transformation.equation(TransformBlock, child="body")
def _under_the_block(block: TransformBlock, child: Node) -> Transformation | None:
    outer = lexical_transformation(block)
    inner = constants_.const_value(block.transform)
    if outer is None or not isinstance(inner, Transformation):
        return None
    return _compose(outer, inner)


def _compose(outer: Transformation, inner: Transformation) -> Transformation | None:
    try:
        return transformation_.compose(outer, inner)
    except (ValueError, OverflowError):  # leaves the float range: the run time reports it
        return None


# ---------------------------------------------------------------- contexts of functions


Contexts = frozenset[Context] | None
"""The contexts a function runs in; None: not all statically known."""


@aspect.syn(Stmt)
def statement_user_calls(stmt: Stmt) -> tuple[tuple[FuncDecl | None, Call], ...]:
    """Every call in one top-level statement (preorder), with the function whose body holds
    it (None: top level). Per statement (and memoised) so that after an edit of the
    program's statement list `rdsl lsp` walks only the new statements, and `user_calls`,
    recombined equal, cuts off `function_contexts` (issue 14)."""
    return tuple((placement_.enclosing_function(node), node) for node in stmt.walk()
                 if isinstance(node, Call))


@aspect.syn(Compilation)
def user_calls(root: Compilation) -> dict[FuncDecl | None, tuple[Call, ...]]:
    """Every call of the program, by the function whose body holds it (None: top level)."""
    found: dict[FuncDecl | None, list[Call]] = {}
    for stmt in root.program.stmt_list:
        for func, call in statement_user_calls(stmt):
            found.setdefault(func, []).append(call)
    return {f: tuple(calls) for f, calls in found.items()}


def _receivers(call: Call, context: Context) -> tuple[str | None, ...] | None:
    """The concrete components a call's receiver means in `context` (None: unknown)."""
    if call.receiver is None:
        return (None,)
    component = components_.component_of(call.receiver)
    if component is None:
        return None
    if component.is_concrete:
        return (component.name,)
    return None if context.component is None else (context.component,)


@aspect.syn(Compilation)
def function_contexts(root: Compilation) -> dict[FuncDecl, Contexts]:
    """The contexts of every user function that is called (a worklist fixpoint over the
    calls; a function that is never called is absent). A call reaching a function from an
    unknown context, or under an unknown transformation, makes that function unknown."""
    calls = user_calls(root)
    contexts: dict[FuncDecl | None, Contexts] = {None: TOP_LEVEL}
    pending: list[FuncDecl | None] = [None]
    while pending:
        caller = pending.pop()
        for call in calls.get(caller, ()):
            for target, new in _reached(call, contexts[caller]):
                old = contexts.get(target, frozenset())
                merged = _merged(old, new)
                if target not in contexts or merged is not old:
                    contexts[target] = merged
                    pending.append(target)
    return {f: c for f, c in contexts.items() if f is not None}


def _merged(old: Contexts, new: Contexts) -> Contexts:
    """`old | new` (None: unknown, also beyond `MAX_CONTEXTS`), and `old` itself when `new`
    adds nothing. Contexts hash only by component and orientation class (a Transformation's
    equality has a tolerance), so a set comparison costs a quadratic number of equality
    tests: membership of the few new ones is what is tested."""
    if old is None or new is None:
        return None
    added = [c for c in new if c not in old]
    if not added:
        return old
    merged = old.union(added)
    return None if len(merged) > MAX_CONTEXTS else merged


def _reached(call: Call, caller: Contexts) -> Iterable[tuple[FuncDecl, Contexts]]:
    """The user functions a call can run and the contexts it gives them (None: unknown)."""
    lexical = lexical_transformation(call)
    for context in caller if caller is not None else (None,):
        members = None if context is None else _receivers(call, context)
        if context is None or members is None:
            yield from ((decl, None) for decl in _possible_targets(call))
            continue
        for member in members:
            target = function_lookup_.dispatch_target(call, member)
            if target is None or isinstance(target.decl, PredefinedFunc):
                continue
            current = None if lexical is None else _compose(context.transformation, lexical)
            yield target.decl, (None if current is None
                                else frozenset({Context(target.runs_on, current)}))


def _possible_targets(call: Call) -> Iterable[FuncDecl]:
    """Every user function a call could run, whatever its receiver means (an abstract one:
    any concrete member)."""
    members: Iterable[str | None] = (None,)
    if call.receiver is not None:
        component = components_.component_of(call.receiver)
        if component is None:
            return
        members = ((component.name,) if component.is_concrete else
                   components_.concrete_members(components_.compilation_of(call),
                                                component.name))
    for member in members:
        target = function_lookup_.dispatch_target(call, member)
        if target is not None and not isinstance(target.decl, PredefinedFunc):
            yield target.decl


def call_contexts(call: Call) -> Contexts:
    """The contexts the statements around `call` run in."""
    func = placement_.enclosing_function(call)
    if func is None:
        return TOP_LEVEL
    return function_contexts(components_.compilation_of(call)).get(func, frozenset())


# ---------------------------------------------------------------- the check


@attrs.frozen
class OutOfReach:
    """One way the target misses: the component, where its TCP would have to be (m, base
    frame), and the component's reach sphere."""

    component: str
    point: tuple[float, float, float]
    reach: Reach
    transformed: bool


def _is_pose_motion(call: Call) -> bool:
    target = function_lookup_.resolve(call)
    return (isinstance(target, PredefinedFunc) and target.kind == predefined_.MOVE_POSE
            and len(call.arg_list) == 1)


def misses(call: Call) -> tuple[OutOfReach, ...] | None:
    """Every (context, component) way the call's known target is out of reach, or None when
    the target is known to be within reach somewhere, or not known (pure but for the
    memoised attributes it reads)."""
    if not _is_pose_motion(call):
        return None
    value = constants_.const_value(call.arg_list[0])
    lexical = lexical_transformation(call)
    contexts = call_contexts(call)
    if not isinstance(value, CVectorValue) or lexical is None or not contexts:
        return None
    model = robot_.robot_model(call)
    found: dict[tuple[str, tuple[float, float, float]], OutOfReach] = {}
    for context in contexts:
        members = _receivers(call, context)
        current = _compose(context.transformation, lexical)
        if members is None or current is None:
            return None
        point = current.apply_position(value.values[:3])
        for member in members:
            target = function_lookup_.dispatch_target(call, member)
            moved = target.runs_on if target is not None else None
            reach = chain_reach(model, moved) if moved is not None else None
            if reach is None or not math.isfinite(reach.radius) or not reach.rules_out(point):
                return None
            key = (reach.group, tuple(round(c, 9) for c in point))
            found.setdefault(key, OutOfReach(reach.group, point, reach,  # type: ignore[arg-type]
                                             not current.is_identity()))
    return tuple(sorted(found.values(), key=lambda m: (m.component, m.point)))


def _number(x: float) -> str:
    text = f"{x:.4g}"
    return "0" if text == "-0" else text


def _clause(miss: OutOfReach, named: bool) -> str:
    position = "[" + ", ".join(_number(c) for c in miss.point) + "] m"
    where = (f"its position after the transformation, {position}," if miss.transformed
             else f"its position {position}")
    on = f"on {miss.component}, " if named else ""
    return (f"{on}{where} is {miss.reach.distance(miss.point):.3f} m from {miss.component}'s "
            f"first joint ({miss.reach.first_joint}), and {miss.component} reaches at most "
            f"{miss.reach.radius:.3f} m")


@aspect.syn(Call)
def reach_problems(call: Call) -> tuple[Diagnostic, ...]:
    """`unreachable-pose` for a `moveTo(CVector)` whose known target is out of reach in
    every context it runs in (a tuple: memoised for every call, most have none)."""
    found = misses(call)
    if not found:
        return ()
    several = len(found) > 1
    clauses = "; ".join(_clause(m, several) for m in found)
    every = " in every way it runs" if several else ""
    return (error(span_of(call), "unreachable-pose",
                  f"the target is out of reach{every}: {clauses}"),)


@aspect.contribute("problems", on=Call, each=True)
def _reach(call: Call) -> tuple[Diagnostic, ...]:
    return reach_problems(call)
