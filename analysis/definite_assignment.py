"""Definite assignment: no variable is read before it has a value (LANGUAGE.md A8).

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
    """A statement list being walked: the next index, the variables assigned so far, and
    what to do with them at the end (`merge`: the block surely runs, so its assignments
    count after it; otherwise the assignments before it are all that is sure)."""

    statements: list[Stmt]
    index: int
    assigned: set[VarDecl]
    merge: bool


def _walk_unit(statements: Iterable[Stmt], initially: set[VarDecl]) -> list[VarUse]:
    """The reads before a value in one flow unit (iterative: deep nesting is fine)."""
    found: list[VarUse] = []
    stack = [_Frame(list(statements), 0, set(initially), True)]

    def check(expr: Node | None, assigned: set[VarDecl]) -> None:
        for use in _reads(expr):
            declaration = name_binding_.decl(use)
            if (isinstance(declaration, VarDecl) and declaration.init is None
                    and declaration in tracked and declaration not in assigned):
                found.append(use)

    tracked: set[VarDecl] = set()
    while stack:
        frame = stack[-1]
        if frame.index >= len(frame.statements):
            stack.pop()
            if stack and frame.merge:
                stack[-1].assigned = frame.assigned
            continue
        stmt = frame.statements[frame.index]
        frame.index += 1
        assigned = frame.assigned
        if isinstance(stmt, VarDecl):
            check(stmt.init, assigned)
            if stmt.init is None:
                tracked.add(stmt)
        elif isinstance(stmt, Assign):
            check(stmt.expr, assigned)
            target = name_binding_.decl(stmt.target)
            if isinstance(target, VarDecl):
                assigned.add(target)
        elif isinstance(stmt, CallStmt):
            check(stmt.call, assigned)
        elif isinstance(stmt, Return):
            check(stmt.expr, assigned)
        elif isinstance(stmt, Repeat):
            check(stmt.count, assigned)
            stack.append(_Frame(list(stmt.body.stmt_list), 0, set(assigned),
                                body_surely_runs(stmt)))
        elif isinstance(stmt, TransformBlock):
            check(stmt.transform, assigned)
            stack.append(_Frame(list(stmt.body.stmt_list), 0, set(assigned), True))
        elif isinstance(stmt, Sync):
            pass  # components only
        # FuncDecl: a unit of its own; IsStmt: no variables
    return found


@aspect.syn(Program)
def top_level_unassigned_reads(program: Program) -> tuple[VarUse, ...]:
    """The reads before a value among the top-level statements and their blocks."""
    return tuple(_walk_unit(program.stmt_list, set()))


@aspect.syn(FuncDecl)
def function_unassigned_reads(func: FuncDecl) -> tuple[VarUse, ...]:
    """The reads before a value of the locals of one function body."""
    return tuple(_walk_unit(func.body.stmt_list, set()))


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
    return error(use.span, "read-before-assignment",
                 f"variable '{use.name}' is read before it has a value",
                 f"it is declared without an initialiser at {line} and not assigned on "
                 "every path to this read")


@aspect.contribute("problems", on=Program, each=True)
def _top_level_problems(program: Program) -> list[Diagnostic]:
    return [_problem(u) for u in top_level_unassigned_reads(program)]


@aspect.contribute("problems", on=FuncDecl, each=True)
def _function_problems(func: FuncDecl) -> list[Diagnostic]:
    return [_problem(u) for u in function_unassigned_reads(func)]

