"""What running a function does to the global variables (docs/language.md A8): the globals
it surely reads before it assigns them, and those it may assign. definite_assignment.py uses
them to decide, at a top-level call, that a global is read before it has a value.

- `may_assign(root)`: per user function, every global it may assign: its own assignments
  anywhere in its body, and those of every function of a name it calls (all declarations of
  that name: an over-approximation, so that no call is missed), transitively (propagated
  to the callers until nothing grows, so recursion is fine).
- `global_effects(root)`: for the functions the top-level calls outside conditions and
  loops run (`sure_top_level_calls`), and those they surely call, also the globals each
  *surely* reads before it may assign them: reads outside its conditions and loops (a
  `repeat (n)` with a known n >= 1, a transformed, `follows` or `together` block count as
  straight-line), and the sure reads of the functions it surely calls (a call without
  receiver, or on a concrete component name: `function_lookup`), before anything before
  them may assign the global. A call within one recursion contributes no reads (an
  under-approximation: a sure read stays sure).
"""

from __future__ import annotations

from collections.abc import Iterator

import attrs

from rdsl.analysis import components as components_
from rdsl.analysis import constants as constants_
from rdsl.analysis import function_lookup as function_lookup_
from rdsl.analysis import motions as motions_
from rdsl.analysis import name_binding as name_binding_
from rdsl.analysis.placement import is_top_level
from rdsl.aspects import Aspect
from rdsl.ast_spec.node import List, Node, Opt
from rdsl.ast_spec.rdsl_nodes import (
    Assign,
    Call,
    Compilation,
    Expr,
    Follows,
    FuncDecl,
    If,
    PredefinedFunc,
    Program,
    Repeat,
    Stmt,
    Together,
    TransformBlock,
    VarDecl,
    VarUse,
    While,
)

aspect = Aspect(__name__)


def variable_reads(node: Node | None) -> list[VarUse]:
    """The variable reads in an expression, in source order (an iterative walk)."""
    if node is None:
        return []
    return [n for n in node.walk() if isinstance(n, VarUse)]


def repeat_surely_runs(repeat: Repeat) -> bool:
    """Whether a repeat's body runs at least once before what follows it runs: forever, or
    a count known to be an int >= 1."""
    if repeat.count is None:
        return True
    count = constants_.const_value(repeat.count)
    return isinstance(count, int) and not isinstance(count, bool) and count >= 1


def statement_expressions(stmt: Stmt) -> list[Node]:
    """The expressions of a statement itself, not of the blocks it holds (nor the target of
    an assignment: it is written, not read)."""
    if isinstance(stmt, Assign):
        return [stmt.expr]
    found: list[Node] = []
    for child in stmt.children():
        nodes = child.children() if isinstance(child, List | Opt) else (child,)
        found.extend(n for n in nodes if isinstance(n, Expr))
    return found


@aspect.syn(Stmt)
def statement_calls(stmt: Stmt) -> tuple[Call, ...]:
    """The calls in a statement's own expressions (`statement_expressions`), in source
    order. Memoised: the walk of the top level (definite_assignment.py) runs again after
    every edit of the program's statement list (`rdsl lsp`), and then takes these from the
    memo tables instead of walking every expression again."""
    return tuple(c for e in statement_expressions(stmt) for c in e.walk() if isinstance(c, Call))


@aspect.syn(Expr)
def expression_reads(expr: Expr) -> tuple[VarUse, ...]:
    """`variable_reads(expr)`, memoised (for the walk of the top level, as
    `statement_calls`)."""
    return tuple(variable_reads(expr))


@attrs.frozen
class GlobalEffects:
    """What running a function does to the globals: `reads`, the globals it surely reads
    before it (or a function it calls) assigns them, each with its first such read; `may`,
    every global it or a function it may call may assign."""

    reads: dict[VarDecl, VarUse]
    may: frozenset[VarDecl]


_NONE = GlobalEffects({}, frozenset())


def _is_global(declaration: object) -> bool:
    return isinstance(declaration, VarDecl) and is_top_level(declaration)


def _followed(call: Call) -> FuncDecl | None:
    """The user function a call statically runs, where it is known: a call without receiver,
    or one whose receiver names a concrete component (motions.static_component)."""
    if call.receiver_expr is not None:
        return None
    if call.receiver is None:
        decl = function_lookup_.resolve(call)
    else:
        component = motions_.static_component(call.receiver)
        decl = None if component is None else function_lookup_.dispatch(call, component)
    return None if decl is None or isinstance(decl, PredefinedFunc) else decl


@aspect.syn(Compilation)
def may_assign(root: Compilation) -> dict[FuncDecl, frozenset[VarDecl]]:
    """Per user function, every global it may assign, itself or through any function its
    calls may run (every declaration of the called name: an over-approximation)."""
    functions = components_.declarations(root).functions
    by_name: dict[str, list[FuncDecl]] = {}
    for f in functions:
        by_name.setdefault(f.name, []).append(f)
    callees: dict[FuncDecl, set[FuncDecl]] = {}
    direct: dict[FuncDecl, set[VarDecl]] = {}
    for f in functions:
        callees[f] = set()
        direct[f] = set()
        for node in f.body.walk():
            if isinstance(node, Assign):
                target = name_binding_.decl(node.target)
                if _is_global(target):
                    assert isinstance(target, VarDecl)
                    direct[f].add(target)
            elif isinstance(node, Call):
                callees[f].update(by_name.get(node.name, ()))
    # Propagate to callers until nothing grows (the sets only grow, so this ends).
    callers: dict[FuncDecl, set[FuncDecl]] = {f: set() for f in functions}
    for f, called in callees.items():
        for g in called:
            callers[g].add(f)
    found = {f: set(direct[f]) for f in functions}
    pending = [f for f in functions if found[f]]
    while pending:
        g = pending.pop()
        for f in callers[g]:
            if not found[g] <= found[f]:
                found[f] |= found[g]
                pending.append(f)
    return {f: frozenset(found[f]) for f in functions}


@aspect.syn(Compilation)
def may_assign_by_name(root: Compilation) -> dict[str, frozenset[VarDecl]]:
    """Function name -> every global some function of that name may assign."""
    found: dict[str, set[VarDecl]] = {}
    for f, assigned in may_assign(root).items():
        found.setdefault(f.name, set()).update(assigned)
    return {name: frozenset(assigned) for name, assigned in found.items()}


def _may_of_call(root: Compilation, call: Call) -> frozenset[VarDecl]:
    return may_assign_by_name(root).get(call.name, frozenset())


def _may_in(root: Compilation, node: Node) -> set[VarDecl]:
    """Every global a block may assign, directly or through its calls."""
    found: set[VarDecl] = set()
    for n in node.walk():
        if isinstance(n, Assign):
            target = name_binding_.decl(n.target)
            if _is_global(target):
                assert isinstance(target, VarDecl)
                found.add(target)
        elif isinstance(n, Call):
            found |= _may_of_call(root, n)
    return found


def _sure_reads(root: Compilation, func: FuncDecl,
                known: dict[FuncDecl, GlobalEffects]) -> dict[VarDecl, VarUse]:
    """The globals `func` surely reads before assigning them (see `GlobalEffects`); a call
    of a function not in `known` (one of the same recursion) contributes no reads."""
    reads: dict[VarDecl, VarUse] = {}
    assigned_here: set[VarDecl] = set()
    stack: list[Iterator[Stmt]] = [iter(func.body.stmt_list)]
    while stack:
        stmt = next(stack[-1], None)
        if stmt is None:
            stack.pop()
            continue
        expressions = statement_expressions(stmt)
        calls = [c for e in expressions for c in e.walk() if isinstance(c, Call)]
        for call in calls:
            target = _followed(call)
            if target is not None and target in known:
                for decl, use in known[target].reads.items():
                    if decl not in assigned_here:
                        reads.setdefault(decl, use)
        for call in calls:
            assigned_here |= _may_of_call(root, call)
        for e in expressions:
            for use in variable_reads(e):
                declaration = name_binding_.decl(use)
                if _is_global(declaration) and declaration not in assigned_here:
                    assert isinstance(declaration, VarDecl)
                    reads.setdefault(declaration, use)
        if isinstance(stmt, Assign):
            written = name_binding_.decl(stmt.target)
            if _is_global(written):
                assert isinstance(written, VarDecl)
                assigned_here.add(written)
        elif isinstance(stmt, TransformBlock | Follows | Together) or (
                isinstance(stmt, Repeat) and repeat_surely_runs(stmt)):
            stack.append(iter(stmt.body.stmt_list))
        elif isinstance(stmt, Repeat | While | If):
            assigned_here |= _may_in(root, stmt)  # may or may not run
    return reads


def _sure_calls_of(stmt: Stmt) -> Iterator[Call]:
    """The calls of one top-level statement outside every condition and loop: in its own
    expressions and in its transformed, `follows` and `together` blocks."""
    pending: list[Stmt] = [stmt]
    while pending:
        stmt = pending.pop()
        yield from statement_calls(stmt)
        if isinstance(stmt, TransformBlock | Follows | Together):
            pending.extend(reversed(stmt.body.stmt_list))


def sure_top_level_calls(program: Program) -> Iterator[Call]:
    """The calls of the top level outside every condition and loop: in the top-level
    statements' own expressions and in their transformed, `follows` and `together` blocks."""
    for stmt in program.stmt_list:
        yield from _sure_calls_of(stmt)


@aspect.syn(Stmt)
def sure_call_targets(stmt: Stmt) -> tuple[FuncDecl, ...]:
    """The user functions that the sure calls of one top-level statement run (`_followed`),
    in source order. Per statement (and memoised) so that after an edit of the program's
    statement list `rdsl lsp` computes only the new statements' part and a cheap combine
    (`sure_top_level_starts`), and `global_effects` is cut off when that comes out equal."""
    return tuple(f for c in _sure_calls_of(stmt) if (f := _followed(c)) is not None)


@aspect.syn(Program)
def sure_top_level_starts(program: Program) -> tuple[FuncDecl, ...]:
    """The user functions the sure top-level calls (`sure_top_level_calls`) run, each once,
    in the order of their first call."""
    return tuple(dict.fromkeys(f for stmt in program.stmt_list for f in sure_call_targets(stmt)))


def _followed_calls(f: FuncDecl) -> list[FuncDecl]:
    return [callee for node in f.body.walk() if isinstance(node, Call)
            and (callee := _followed(node)) is not None]


@aspect.syn(Compilation)
def global_effects(root: Compilation) -> dict[FuncDecl, GlobalEffects]:
    """`GlobalEffects` of the user functions that the sure top-level calls
    (`sure_top_level_calls`) run, and of those they surely call: callees before callers."""
    table = may_assign(root)
    known: dict[FuncDecl, GlobalEffects] = {}
    # Depth first over the calls, each function after the functions it calls (postorder,
    # iterative): a call back into a function still on the walk (recursion) finds it
    # unknown and contributes no reads.
    started: set[FuncDecl] = set()
    for start in sure_top_level_starts(root.program):
        if start in started:  # a callee of an earlier start
            continue
        started.add(start)
        stack: list[tuple[FuncDecl, Iterator[FuncDecl]]] = [
            (start, iter(_followed_calls(start)))]
        while stack:
            f, remaining = stack[-1]
            callee = next(remaining, None)
            if callee is None:
                stack.pop()
                known[f] = GlobalEffects(_sure_reads(root, f, known), table.get(f, frozenset()))
            elif callee not in started:
                started.add(callee)
                stack.append((callee, iter(_followed_calls(callee))))
    return known


def may_of_call(call: Call) -> frozenset[VarDecl]:
    """Every global a call may assign (through any function of its name)."""
    return _may_of_call(components_.compilation_of(call), call)


def sure_reads_of_call(call: Call) -> dict[VarDecl, VarUse]:
    """The globals a sure top-level call (`sure_top_level_calls`) surely reads before it
    assigns them; empty where its function is not known statically."""
    target = _followed(call)
    if target is None:
        return {}
    return global_effects(components_.compilation_of(call)).get(target, _NONE).reads
