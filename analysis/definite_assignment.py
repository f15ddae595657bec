"""Definite assignment: no variable is read before it has a value (docs/language.md A8).

A variable declared without an initialiser has no value until it is assigned. A read of it
where it is not assigned on every path from its declaration is an error
(`read-before-assignment`). The paths are those of structured statements:
- statements run in order; a transformed block runs its body once;
- `repeat (n)` may run its body zero times, so what the body assigns counts after the
  repeat only when `n` is a known int >= 1 (constants.py) or the repeat runs forever (then
  nothing after it runs at all);
- a function body is analysed on its own, each time from its parameters (which have
  values) and the locals it declares.

Decided statically: reads of a variable declared in the same flow unit, the top level or
one function body (the top level includes the blocks of its repeats and transformed blocks,
not the bodies of functions). Left to the run time (the dynamic case of A8): a function
that reads a *global*. Whether that global has a value depends on when the function is
called: a call that runs before the global's declaration, or before the assignment to a
global declared without initialiser, is a run-time error naming the variable.

Attributes: `unassigned_reads(unit)` on `Program` and `FuncDecl`, the reads before a value
in that unit, in program order; `read_before_value(use)` for one use;
`checked_at_run_time(use)` for the reads the run time must check.
"""

from __future__ import annotations

from collections.abc import Iterable

import attrs

from rdsl.analysis import constants as constants_
from rdsl.analysis import name_binding as name_binding_
from rdsl.analysis import placement as placement_
from rdsl.analysis.diagnostics import span_of
from rdsl.aspects import Aspect
from rdsl.ast_spec.node import Node
from rdsl.ast_spec.rdsl_nodes import (
    Assign,
    CallStmt,
    FuncDecl,
    Param,
    Program,
    Repeat,
    Return,
    Stmt,
    Sync,
    TransformBlock,
    VarDecl,
    VarUse,
)
from rdsl.ast_spec.source import Diagnostic, error

aspect = Aspect(__name__)


def _reads(node: Node | None) -> list[VarUse]:
    """The variable reads in an expression, in source order (an iterative walk)."""
    if node is None:
        return []
    return [n for n in node.walk() if isinstance(n, VarUse)]


def body_surely_runs(repeat: Repeat) -> bool:
    """Whether a repeat's body runs at least once before what follows it runs: forever, or
    a count known to be an int >= 1."""
    if repeat.count is None:
        return True
    count = constants_.const_value(repeat.count)
    return isinstance(count, int) and not isinstance(count, bool) and count >= 1


@attrs.define
class _Frame:
    """A statement list being walked: its statements, the next index, how many entries the
    trail of assignments had when the list was entered, and whether the list surely runs
    (`merge`: its assignments count after it; otherwise they are undone on leaving it)."""

    statements: list[Stmt]
    index: int
    mark: int
    merge: bool


def _walk_unit(statements: Iterable[Stmt]) -> list[VarUse]:
    """The reads before a value in one flow unit, in one pass: the variables assigned so
    far are one set plus a trail of the additions, so leaving a block that may not run
    undoes its additions in time proportional to them (linear overall; iterative, so deep
    nesting is fine)."""
    found: list[VarUse] = []
    tracked: set[VarDecl] = set()
    """The variables of this unit declared without initialiser."""
    assigned: set[VarDecl] = set()
    trail: list[VarDecl] = []
    stack = [_Frame(list(statements), 0, 0, True)]

    def check(expr: Node | None) -> None:
        if not tracked:
            return  # no variable of this unit lacks an initialiser (so far): nothing to find
        for use in _reads(expr):
            declaration = name_binding_.decl(use)
            if (isinstance(declaration, VarDecl) and declaration in tracked
                    and declaration not in assigned):
                found.append(use)

    def enter(body: list[Stmt], surely_runs: bool) -> None:
        stack.append(_Frame(body, 0, len(trail), surely_runs))

    while stack:
        frame = stack[-1]
        if frame.index >= len(frame.statements):
            stack.pop()
            if not frame.merge:
                while len(trail) > frame.mark:
                    assigned.discard(trail.pop())
            continue
        stmt = frame.statements[frame.index]
        frame.index += 1
        if isinstance(stmt, VarDecl):
            check(stmt.init)
            if stmt.init is None:
                tracked.add(stmt)
        elif isinstance(stmt, Assign):
            check(stmt.expr)
            target = name_binding_.decl(stmt.target)
            if isinstance(target, VarDecl) and target not in assigned:
                assigned.add(target)
                trail.append(target)
        elif isinstance(stmt, CallStmt):
            check(stmt.call)
        elif isinstance(stmt, Return):
            check(stmt.expr)
        elif isinstance(stmt, Repeat):
            check(stmt.count)
            enter(list(stmt.body.stmt_list), body_surely_runs(stmt))
        elif isinstance(stmt, TransformBlock):
            check(stmt.transform)
            enter(list(stmt.body.stmt_list), True)
        elif isinstance(stmt, Sync):
            pass  # components only
        # FuncDecl: a unit of its own; IsStmt: no variables.
    return found


@aspect.syn(Program)
def top_level_unassigned_reads(program: Program) -> tuple[VarUse, ...]:
    """The reads before a value among the top-level statements and their blocks."""
    return tuple(_walk_unit(program.stmt_list))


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


@aspect.contribute("problems", on=FuncDecl, each=True)
def _function_problems(func: FuncDecl) -> list[Diagnostic]:
    return [_problem(u) for u in function_unassigned_reads(func)]

