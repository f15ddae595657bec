"""What the calls of a block statically do: motions and getters, and on which component
(docs/language.md A9, B3, B4, B6). The static checks of `follows` and `together`
(coordination.py) are built on it.

A receiver is *statically known* where it names a concrete component directly (a component
name that no variable in scope shadows, or a variable whose type is a concrete component:
nothing inherits from one), or, inside a function body reached from a call whose
receiver is known, where it is the function's own receiver (it means the component the call
runs on, A7). A receiver that is a variable or an expression is not known here: its value is
decided at run time (B2).

A call is followed into the function it runs when that function is known: a call without
receiver, or one on a known receiver (dispatched as at run time, `function_lookup.
dispatch_target`, so `panda_arm_hand.open()` runs on `panda_hand`). A call on a receiver
known only at run time is followed into its static declaration (`function_lookup.resolve`),
with the function's own receiver unknown inside: its getters, and its motions on component
names, are the same whatever it runs on. (Other implementations it may dispatch to at run
time are not visited.)

- `effects(block)`: every motion and getter the block issues on some path, each with the
  call *in the block* that issues it (where a problem is reported) and the innermost call.
- `motion_counts(block)`: how many motions each component issues in the block, where that
  number is the same on every run: straight-line code, `repeat (n)` with a known `n`, an
  `if` whose branches (an `else` included) agree, and the bodies of known functions.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator
from typing import Literal, TypeAlias

import attrs

from rdsl.analysis import components as components_
from rdsl.analysis import constants as constants_
from rdsl.analysis import function_lookup as function_lookup_
from rdsl.analysis import name_binding as name_binding_
from rdsl.analysis import predefined as predefined_
from rdsl.analysis import receivers as receivers_
from rdsl.aspects import Aspect
from rdsl.ast_spec.node import List, Node, Opt
from rdsl.ast_spec.rdsl_nodes import (
    Block,
    Call,
    CompUse,
    Expr,
    FuncDecl,
    If,
    PredefinedFunc,
    Repeat,
    Stmt,
    While,
)

aspect = Aspect(__name__)

MOTIONS = frozenset({"moveTo", "moveLinear", "moveVia", "moveArc", "moveRelative",
                     "contactMove"})
"""The predefined motions (A7, B3); every SRDF state `C.s()` is a motion too."""
GETTERS = frozenset({"getPosition", "getJoints", "contact", "holding", "locate"})
"""The getters (B6) and `locate` (B5): they wait for motions to finish."""

SelfBinding: TypeAlias = tuple[str, str] | None
"""Inside a function body reached from a known call: (the function's receiver name, the
concrete component it means there); None elsewhere."""

MAX_DEPTH = 200
"""How deep `motion_counts` follows nested blocks and calls before it gives up (the count is
then not static): deeper programs are left to the run time, and no recursion overflows."""


def static_component(use: CompUse, binding: SelfBinding = None) -> str | None:
    """The concrete component a receiver or member statically names, or None."""
    if name_binding_.comp_use_variable(use) is not None:
        # A component-valued variable (B2): its value is known at run time, unless its type
        # is a concrete component, which nothing inherits from.
        receiver = receivers_.member_receiver(use)
        if receiver is None:
            return None
        component = components_.components(components_.compilation_of(use)).get(
            receiver.component)
        return receiver.component if component is not None and component.is_concrete \
            else None
    if binding is not None and use.name == binding[0]:
        return binding[1]
    component = components_.component_of(use)
    return use.name if component is not None and component.is_concrete else None


@attrs.frozen
class Step:
    """Where a call goes, statically: the declaration it runs (None: not known), the concrete
    component it runs on (None: not known or no receiver), and the binding inside its body."""

    decl: FuncDecl | None
    component: str | None
    binding: SelfBinding


def step_of(call: Call, binding: SelfBinding) -> Step:
    """The static target of `call` under `binding`."""
    component = None if call.receiver is None else static_component(call.receiver, binding)
    if call.receiver is not None and component is not None:
        target = function_lookup_.dispatch_target(call, component)
        if target is None:
            return Step(None, component, None)
        decl = target.decl
        runs_on = target.runs_on or component
        inner = None if decl.receiver is None else (decl.receiver.name, runs_on)
        return Step(decl, runs_on, inner)
    return Step(function_lookup_.resolve(call), None, None)


def is_motion(decl: FuncDecl) -> bool:
    return isinstance(decl, PredefinedFunc) and (
        decl.name in MOTIONS or decl.kind == predefined_.STATE)


def is_getter(decl: FuncDecl) -> bool:
    return isinstance(decl, PredefinedFunc) and decl.name in GETTERS


def _calls_in(node: Node) -> Iterator[Call]:
    """The calls in `node`, in source order (an iterative walk)."""
    return (n for n in node.walk() if isinstance(n, Call))


@attrs.frozen
class Effect:
    """A motion or getter issued by a block: `issued_by` is the call in the block, `call`
    the predefined call itself (the same, or one inside a function it runs), `component` the
    concrete component it acts on (None: not known statically)."""

    kind: Literal["motion", "getter"]
    issued_by: Call
    call: Call
    component: str | None


@aspect.syn(Block)
def effects(block: Block) -> tuple[Effect, ...]:
    """Every motion and getter `block` issues on some path (see the module docs)."""
    found: list[Effect] = []
    seen: set[tuple[FuncDecl, SelfBinding]] = set()
    pending: list[tuple[Node, SelfBinding, Call | None]] = [(block, None, None)]
    while pending:
        node, binding, issued_by = pending.pop()
        for call in _calls_in(node):
            origin = issued_by or call
            step = step_of(call, binding)
            decl = step.decl
            if decl is None:
                continue
            if is_motion(decl):
                found.append(Effect("motion", origin, call, step.component))
            elif is_getter(decl):
                found.append(Effect("getter", origin, call, step.component))
            elif not isinstance(decl, PredefinedFunc) and (decl, step.binding) not in seen:
                seen.add((decl, step.binding))
                pending.append((decl.body, step.binding, origin))
    found.sort(key=lambda e: _position(e.issued_by))
    return tuple(found)


def _position(node: Node) -> tuple[int, int]:
    return (node.span.line, node.span.col) if node.span is not None else (0, 0)


# ---------------------------------------------------------------- motion counts


@attrs.frozen
class Counts:
    """Motions per concrete component: `known` where the number is static; the components
    in `uncertain` (or every component, `any_uncertain`) issue a number decided at run time."""

    known: dict[str, int] = attrs.field(factory=dict)
    uncertain: frozenset[str] = frozenset()
    any_uncertain: bool = False

    def of(self, component: str) -> int | None:
        """The static number of motions of `component`, or None."""
        if self.any_uncertain or component in self.uncertain:
            return None
        return self.known.get(component, 0)

    def then(self, other: Counts) -> Counts:
        """This, followed by `other`."""
        known = dict(self.known)
        for c, n in other.known.items():
            known[c] = known.get(c, 0) + n
        return Counts(known, self.uncertain | other.uncertain,
                      self.any_uncertain or other.any_uncertain)

    def times(self, n: int) -> Counts:
        return Counts({c: k * n for c, k in self.known.items() if k * n}, self.uncertain,
                      self.any_uncertain)

    def unsure(self) -> Counts:
        """The same motions, run a number of times known only at run time."""
        return Counts({}, self.uncertain | frozenset(self.known), self.any_uncertain)


UNKNOWN = Counts(any_uncertain=True)


def _sequence(parts: Iterable[Counts]) -> Counts:
    total = Counts()
    for part in parts:
        total = total.then(part)
    return total


def _in_expr(expr: Node | None, binding: SelfBinding, depth: int,
             active: frozenset[FuncDecl]) -> Counts:
    """The motions issued by the calls in an expression or a call statement."""
    if expr is None:
        return Counts()
    total = Counts()
    for call in _calls_in(expr):
        step = step_of(call, binding)
        decl = step.decl
        if decl is None:
            if call.receiver is None and call.receiver_expr is None:
                continue  # an unknown plain function: reported elsewhere
            return UNKNOWN
        if isinstance(decl, PredefinedFunc):
            if not is_motion(decl):
                continue
            if step.component is None:
                return UNKNOWN  # a motion on a receiver known only at run time
            total = total.then(Counts({step.component: 1}))
            continue
        if (call.receiver is not None and step.component is None) or decl in active:
            return UNKNOWN  # dispatched at run time, or recursive
        total = total.then(_in_statements(decl.body.stmt_list, step.binding, depth + 1,
                                          active | {decl}))
    return total


def _in_statements(statements: Iterable[Stmt], binding: SelfBinding, depth: int,
                   active: frozenset[FuncDecl]) -> Counts:
    if depth > MAX_DEPTH:
        return UNKNOWN
    parts: list[Counts] = []
    for stmt in statements:
        parts.append(_in_statement(stmt, binding, depth, active))
    return _sequence(parts)


def _parts(stmt: Stmt) -> Iterator[Node]:
    """The children of a statement, with `List`/`Opt` children flattened."""
    for child in stmt.children():
        if isinstance(child, List | Opt):
            yield from child.children()
        else:
            yield child


def _in_statement(stmt: Stmt, binding: SelfBinding, depth: int,
                  active: frozenset[FuncDecl]) -> Counts:
    if isinstance(stmt, FuncDecl):
        return Counts()  # misplaced (placement.py); does not run here
    parts = list(_parts(stmt))
    blocks = [c for c in parts if isinstance(c, Block)]
    head = _sequence(_in_expr(c, binding, depth, active) for c in parts
                     if isinstance(c, Expr))
    if isinstance(stmt, If):
        branches = [_in_statements(stmt.then.stmt_list, binding, depth + 1, active)]
        if stmt.else_ is not None:
            branches.append(_in_statements(stmt.else_.stmt_list, binding, depth + 1, active))
        if len(branches) == 2 and branches[0] == branches[1]:
            return head.then(branches[0])
        return head.then(_sequence(b.unsure() for b in branches))
    if not blocks:
        return head
    body = _sequence(_in_statements(b.stmt_list, binding, depth + 1, active) for b in blocks)
    if isinstance(stmt, While):
        return head.then(body.unsure())
    if isinstance(stmt, Repeat):
        count = constants_.const_value(stmt.count) if stmt.count is not None else None
        if isinstance(count, int) and not isinstance(count, bool) and count >= 0:
            return head.then(body.times(count))
        return head.then(body.unsure())
    return head.then(body)  # a transformed, follows or together block runs once


@aspect.syn(Block)
def motion_counts(block: Block) -> Counts:
    """The motions each component issues in `block` (see the module docs)."""
    return _in_statements(block.stmt_list, None, 0, frozenset())
