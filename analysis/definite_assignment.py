"""Definite assignment: no variable is read before it has a value (docs/language.md A8).

A variable declared without an initialiser has no value until it is assigned. A read of it
where it is not assigned on every path from its declaration is an error
(`read-before-assignment`). The paths are those of structured statements:
- statements run in order; a transformed, `follows` or `together` block runs its body once;
- `repeat (n)` may run its body zero times, so what the body assigns counts after the
  repeat only when `n` is a known int >= 1 (constants.py) or the repeat runs forever (then
  nothing after it runs at all); a `while` body may not run either (except `while true`);
- after an `if`, a variable is assigned when every branch assigns it and there is an
  `else` (an `else if` chain is a nested `if` in the else block);
- a function body is analysed on its own, each time from its parameters (which have
  values) and the locals it declares.

Globals read by functions (A8, "statically where it can be decided"): a top-level call,
outside any condition or loop, of a function that surely reads a global before it has a
value is an error at the call: the global's declaration has not run yet, or it has no
initialiser and nothing before the call may have assigned it (an assignment anywhere
before, or a call of a function that may assign it). "Surely reads": the function, or a
function it surely calls (a call without receiver or on a concrete component), reads the
global outside its conditions and loops before it may assign it. Every other such read is
left to the run time: a call that runs before the global has a value is then a run-time
error naming the variable (`checked_at_run_time`).

Attributes: `unassigned_reads(unit)` on `Program` and `FuncDecl`, the reads before a value
in that unit, in program order; `read_before_value(use)` for one use;
`early_global_reads(program)` for the calls (with global_effects.py);
`checked_at_run_time(use)` for the reads the run time must check.
"""


from __future__ import annotations

from collections.abc import Iterable
from typing import Literal

import attrs

from rdsl.analysis import constants as constants_
from rdsl.analysis import global_effects as global_effects_
from rdsl.analysis import name_binding as name_binding_
from rdsl.analysis import placement as placement_
from rdsl.analysis.diagnostics import span_of
from rdsl.analysis.placement import is_top_level
from rdsl.aspects import Aspect
from rdsl.ast_spec.node import Node
from rdsl.ast_spec.rdsl_nodes import (
    Assign,
    Block,
    BoolLit,
    Call,
    CallStmt,
    Expr,
    Follows,
    FuncDecl,
    If,
    Param,
    Program,
    Repeat,
    Return,
    Stmt,
    Together,
    TransformBlock,
    VarDecl,
    VarUse,
    While,
)
from rdsl.ast_spec.source import Diagnostic, error

aspect = Aspect(__name__)


@attrs.define
class _Frame:
    """A statement list being walked: its statements, the next index, how many entries the
    trail of assignments had when the list was entered, what leaving it does with the
    assignments made in it (`merge`: they count after it, the list surely ran; `discard`:
    undone, it may not have run; `branch`: handed to `owner`, the `if` it is a branch of,
    then undone), and whether it runs exactly once whenever the unit's statement around it
    does (`sure`: not inside a condition or a loop)."""

    statements: list[Stmt]
    index: int
    mark: int
    mode: Literal["merge", "discard", "branch"]
    sure: bool
    owner: _IfFrame | None = None


@attrs.define
class _IfFrame:
    """An `if` being walked: its branch blocks, the next one, what each walked branch
    assigned, and whether the branches cover every case (there is an `else`)."""

    branches: list[Block]
    index: int
    results: list[set[VarDecl]]
    complete: bool


def _branches(stmt: If) -> tuple[list[Block], bool]:
    """The blocks of an `if` (then, else) and whether it has an else part. An `else if`
    is an else block holding the rest of the chain, walked as a nested `if`."""
    blocks = [stmt.then]
    if stmt.else_ is not None:
        blocks.append(stmt.else_)
    return blocks, stmt.else_ is not None


def _body_surely_runs(stmt: Repeat | While) -> bool:
    if isinstance(stmt, Repeat):
        return global_effects_.repeat_surely_runs(stmt)
    if isinstance(stmt.cond, BoolLit):
        return stmt.cond.value  # `while true`: nothing after it runs
    return constants_.const_value(stmt.cond) is True


def _walk_unit(statements: Iterable[Stmt],
               early: list[EarlyGlobalRead] | None = None) -> list[VarUse]:
    """The reads before a value in one flow unit, in one pass: the variables assigned so
    far are one set plus a trail of the additions, so leaving a block that may not run
    undoes its additions in time proportional to them (linear overall; iterative, so deep
    nesting is fine). With `early` (the top level), also the calls that surely read a
    global before it has a value (global_effects.py), appended to it."""
    found: list[VarUse] = []
    tracked: set[VarDecl] = set()
    """The variables of this unit declared without initialiser."""
    assigned: set[VarDecl] = set()
    trail: list[VarDecl] = []
    declared: set[VarDecl] = set()
    """(Top level) the globals whose declaration has run."""
    maybe_assigned: set[VarDecl] = set()
    """(Top level) the variables some statement walked so far may have assigned."""
    stack: list[_Frame | _IfFrame] = [_Frame(list(statements), 0, 0, "merge", True)]

    def check(expr: Node | None) -> None:
        if not tracked:
            return  # no variable of this unit lacks an initialiser (so far): nothing to find
        # At the top level memoised (it is walked again after an edit of the list)
        reads = (global_effects_.expression_reads(expr)
                 if early is not None and isinstance(expr, Expr)
                 else global_effects_.variable_reads(expr))
        for use in reads:
            declaration = name_binding_.decl(use)
            if (isinstance(declaration, VarDecl) and declaration in tracked
                    and declaration not in assigned):
                found.append(use)

    def assign(target: VarDecl) -> None:
        if target not in assigned:
            assigned.add(target)
            trail.append(target)

    def check_calls(stmt: Stmt, sure: bool) -> None:
        if early is None:
            return
        calls = global_effects_.statement_calls(stmt)
        effects = [global_effects_.may_of_call(c) for c in calls]
        if sure:
            for index, call in enumerate(calls):
                reads = global_effects_.sure_reads_of_call(call)
                if not reads:
                    continue
                others = set().union(*(may for i, may in enumerate(effects) if i != index))
                for decl, use in reads.items():
                    if decl not in declared:
                        early.append(EarlyGlobalRead(call, decl, use, "declaration"))
                    elif decl.init is None and decl not in maybe_assigned \
                            and decl not in others:
                        early.append(EarlyGlobalRead(call, decl, use, "value"))
        for may in effects:
            maybe_assigned.update(may)

    while stack:
        frame = stack[-1]
        if isinstance(frame, _IfFrame):
            if frame.index < len(frame.branches):
                block = frame.branches[frame.index]
                frame.index += 1
                stack.append(_Frame(list(block.stmt_list), 0, len(trail), "branch", False,
                                    frame))
                continue
            stack.pop()
            if frame.complete and frame.results:
                for target in set.intersection(*frame.results):
                    assign(target)
            continue
        if frame.index >= len(frame.statements):
            stack.pop()
            if frame.mode == "branch" and frame.owner is not None:
                frame.owner.results.append(set(trail[frame.mark:]))
            if frame.mode != "merge":
                while len(trail) > frame.mark:
                    assigned.discard(trail.pop())
            continue
        stmt = frame.statements[frame.index]
        frame.index += 1
        sure = frame.sure
        if isinstance(stmt, VarDecl):
            check(stmt.init)
            check_calls(stmt, sure)
            if stmt.init is None:
                tracked.add(stmt)
            if early is not None and is_top_level(stmt):
                declared.add(stmt)
        elif isinstance(stmt, Assign):
            check(stmt.expr)
            check_calls(stmt, sure)
            written = name_binding_.decl(stmt.target)
            if isinstance(written, VarDecl):
                assign(written)
                maybe_assigned.add(written)
        elif isinstance(stmt, CallStmt | Return):
            check(stmt.call if isinstance(stmt, CallStmt) else stmt.expr)
            check_calls(stmt, sure)
        elif isinstance(stmt, Repeat | While):
            check(stmt.count if isinstance(stmt, Repeat) else stmt.cond)
            check_calls(stmt, sure)
            surely = _body_surely_runs(stmt)
            stack.append(_Frame(list(stmt.body.stmt_list), 0, len(trail),
                                "merge" if surely else "discard", False))
        elif isinstance(stmt, If):
            check(stmt.cond)
            check_calls(stmt, sure)
            blocks, complete = _branches(stmt)
            stack.append(_IfFrame(blocks, 0, [], complete))
        elif isinstance(stmt, TransformBlock):
            check(stmt.transform)
            check_calls(stmt, sure)
            stack.append(_Frame(list(stmt.body.stmt_list), 0, len(trail), "merge", sure))
        elif isinstance(stmt, Follows | Together):
            stack.append(_Frame(list(stmt.body.stmt_list), 0, len(trail), "merge", sure))
        # Sync, SyncAfter, SyncAll, Follows/Together members: components only.
        # FuncDecl: a unit of its own; IsStmt, AbstractComp, AbstractFunc: no variables.
    return found


body_surely_runs = global_effects_.repeat_surely_runs
"""Whether a repeat's body runs at least once before what follows it runs."""


# ---------------------------------------------------------------- globals read by calls


@attrs.frozen
class EarlyGlobalRead:
    """A top-level call, outside any condition or loop, that surely reads the global `decl`
    before it has a value (`use` is the read, in the function the call runs or in one it
    calls): `why` is "declaration" (the declaration has not run yet) or "value" (declared
    without initialiser and not assigned by anything before the call)."""

    call: Call
    decl: VarDecl
    use: VarUse
    why: Literal["declaration", "value"]


@aspect.syn(Program)
def top_level_walk(program: Program) -> tuple[tuple[VarUse, ...], tuple[EarlyGlobalRead, ...]]:
    """One walk of the top level: its reads before a value, and its early global reads."""
    early: list[EarlyGlobalRead] = []
    reads = _walk_unit(program.stmt_list, early)
    return tuple(reads), tuple(early)


def early_global_reads(program: Program) -> tuple[EarlyGlobalRead, ...]:
    """The top-level calls, outside any condition or loop, that surely read a global before
    it has a value (A8: "statically where it can be decided")."""
    return top_level_walk(program)[1]


@aspect.syn(Program)
def top_level_unassigned_reads(program: Program) -> tuple[VarUse, ...]:
    """The reads before a value among the top-level statements and their blocks."""
    return top_level_walk(program)[0]


@aspect.syn(FuncDecl)
def function_unassigned_reads(func: FuncDecl) -> tuple[VarUse, ...]:
    """The reads before a value of the locals of one function body."""
    return tuple(_walk_unit(func.body.stmt_list))


def unassigned_reads(unit: Program | FuncDecl) -> tuple[VarUse, ...]:
    """The reads before a value in a flow unit, in program order."""
    if isinstance(unit, Program):
        return top_level_unassigned_reads(unit)
    return function_unassigned_reads(unit)


def read_before_value(use: VarUse) -> bool:
    """Whether this read is statically known to happen before the variable has a value."""
    node: Node | None = use.parent
    while node is not None and not isinstance(node, Program | FuncDecl):
        node = node.parent
    return node is not None and use in unassigned_reads(node)


def checked_at_run_time(use: VarUse) -> bool:
    """Whether this read is the dynamic case of A8: a function body reading a global
    variable, whose value depends on when the function is called. Back ends check such a
    read and report a run-time error naming the variable if it has no value yet."""
    declaration = name_binding_.decl(use)
    if declaration is None or isinstance(declaration, Param):
        return False
    return (placement_.enclosing_function(use) is not None
            and placement_.enclosing_function(declaration) is None)


def _problem(use: VarUse) -> Diagnostic:
    declaration = name_binding_.decl(use)
    line = (f"line {declaration.span.line}" if declaration is not None
            and declaration.span is not None else "its declaration")
    return error(span_of(use), "read-before-assignment",
                 f"variable '{use.name}' is read before it has a value",
                 f"it is declared without an initialiser at {line} and not assigned on "
                 "every path to this read")


@aspect.contribute("problems", on=Program, each=True)
def _top_level_problems(program: Program) -> list[Diagnostic]:
    return [_problem(u) for u in top_level_unassigned_reads(program)]


def _call_text(call: Call) -> str:
    receiver = f"{call.receiver.name}." if call.receiver is not None else ""
    return f"{receiver}{call.name}(...)"


def _early_problem(early: EarlyGlobalRead) -> Diagnostic:
    decl, use = early.decl, early.use
    function = placement_.enclosing_function(use)
    reader = f"'{function.name}' reads it" if function is not None else "it is read"
    at = f" at line {use.span.line}" if use.span is not None else ""
    line = f"line {decl.span.line}" if decl.span is not None else "its declaration"
    if early.why == "declaration":
        why = f"'{decl.name}' is declared at {line}, after this call"
    else:
        why = (f"'{decl.name}' is declared without an initialiser at {line} and nothing "
               "before this call assigns it")
    return error(span_of(early.call), "read-before-assignment",
                 f"call '{_call_text(early.call)}' reads global variable '{decl.name}' "
                 "before it has a value",
                 f"{why}; {reader}{at}")


@aspect.contribute("problems", on=Program, each=True)
def _early_global_problems(program: Program) -> list[Diagnostic]:
    return [_early_problem(e) for e in early_global_reads(program)]


@aspect.contribute("problems", on=FuncDecl, each=True)
def _function_problems(func: FuncDecl) -> list[Diagnostic]:
    return [_problem(u) for u in function_unassigned_reads(func)]

