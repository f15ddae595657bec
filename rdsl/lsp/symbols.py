"""Document symbols (functions, globals, components) and the rename of variables and functions.

Rename keeps the program's meaning: a variable is renamed at its declaration and every use
that binds to it; a function at every declaration that a call reaching one of them may also
run (the closure over dispatch: renaming `Arm.reach` renames `left_arm.reach` too, when one
call may run either) and at every such call. Predefined functions and components are not
renamed (they come from the robot), and a new name must be a name, not a keyword.
"""

from __future__ import annotations

from collections.abc import Iterator

import attrs

from rdsl.ast_spec.rdsl_nodes import (
    AbstractComp,
    AbstractFunc,
    Block,
    Call,
    Compilation,
    FuncDecl,
    IsStmt,
    PredefinedFunc,
    Stmt,
    VarDecl,
)
from rdsl.ast_spec.source import Span
from rdsl.lsp import describe
from rdsl.lsp.documents import Analysis
from rdsl.lsp.navigation import Function, Variable, symbol_at, uses
from rdsl.lsp.positions import WORD, Cursor, name_span
from rdsl.syntax.lexer import KEYWORDS


@attrs.frozen
class Outline:
    """One document symbol: its name, kind ("function", "variable", "component",
    "inheritance"), detail, whole span, name span and children."""

    name: str
    kind: str
    detail: str
    span: Span
    name_span: Span
    children: tuple[Outline, ...] = ()


def _locals(block: Block, analysis: Analysis) -> Iterator[Outline]:
    for stmt in block.stmt_list:
        if isinstance(stmt, VarDecl):
            yield from _variable(stmt, analysis)
        for kid in stmt.children():
            if isinstance(kid, Block):
                yield from _locals(kid, analysis)


def _variable(d: VarDecl, analysis: Analysis) -> Iterator[Outline]:
    span = name_span(d, analysis.lines)
    if d.span is not None and span is not None:
        yield Outline(d.name, "variable", d.type.name, d.span, span)


def _outline(stmt: Stmt, analysis: Analysis) -> Iterator[Outline]:
    if stmt.span is None:
        return
    if isinstance(stmt, FuncDecl):
        span = name_span(stmt, analysis.lines)
        if span is not None:
            yield Outline(stmt.name if stmt.receiver is None
                          else f"{stmt.receiver.name}.{stmt.name}", "function",
                          describe.signature(stmt), stmt.span, span,
                          tuple(_locals(stmt.body, analysis)))
    elif isinstance(stmt, AbstractFunc):
        span = name_span(stmt, analysis.lines)
        if span is not None:
            yield Outline(f"{stmt.receiver.name}.{stmt.name}", "function", "abstract",
                          stmt.span, span)
    elif isinstance(stmt, VarDecl):
        yield from _variable(stmt, analysis)
    elif isinstance(stmt, IsStmt) and stmt.sub.span is not None:
        yield Outline(f"{stmt.sub.name} is {stmt.super.name}", "inheritance", "", stmt.span,
                      stmt.sub.span)
    elif isinstance(stmt, AbstractComp) and stmt.name.span is not None:
        yield Outline(stmt.name.name, "component", "abstract", stmt.span, stmt.name.span)


def outline(analysis: Analysis) -> list[Outline]:
    """The top-level symbols of the document, in order."""
    root = analysis.root
    if root is None:
        return []
    return [o for stmt in root.program.stmt_list for o in _outline(stmt, analysis)]


class RenameRefused(ValueError):
    """The symbol cannot be renamed, or not to that name (the message says why)."""


def _renamable(analysis: Analysis, cursor: Cursor) -> tuple[Variable | Function, Span]:
    found = symbol_at(analysis, cursor)
    if found is None:
        raise RenameRefused("only variables and functions can be renamed")
    symbol, span = found
    if not isinstance(symbol, Variable | Function):
        raise RenameRefused("only variables and functions can be renamed")
    if isinstance(symbol, Function):
        if not symbol.declarations:
            raise RenameRefused(f"'{symbol.name}' does not resolve to a declaration")
        if any(isinstance(f, PredefinedFunc) for f in symbol.declarations):
            raise RenameRefused(f"'{symbol.name}' is a predefined function of the robot")
    return symbol, span


def prepare(analysis: Analysis, cursor: Cursor) -> Span:
    """The span of the name that would be renamed (RenameRefused if none)."""
    return _renamable(analysis, cursor)[1]


def _dispatch_closure(root: Compilation, start: tuple[FuncDecl, ...]) -> set[FuncDecl]:
    """The declarations that must be renamed together with `start`: every declaration some
    call reaching one of them may also run, transitively."""
    wanted = set(start)
    calls = [n for n in root.program.walk() if isinstance(n, Call)]
    changed = True
    while changed:
        changed = False
        for call in calls:
            runs = {r.target.decl for r in describe.call_targets(call)}
            if runs & wanted and not runs <= wanted:
                wanted |= runs
                changed = True
    return wanted


def rename(analysis: Analysis, cursor: Cursor, new_name: str) -> list[Span]:
    """The spans to replace by `new_name` (RenameRefused when it cannot be done)."""
    if not WORD.fullmatch(new_name) or new_name in KEYWORDS:
        raise RenameRefused(f"'{new_name}' is not a name (a letter or _, then letters, "
                            "digits, _; not a keyword)")
    symbol, _ = _renamable(analysis, cursor)
    root = analysis.root
    assert root is not None
    if isinstance(symbol, Function):
        closure = _dispatch_closure(root, symbol.declarations)
        if any(isinstance(f, PredefinedFunc) for f in closure):
            raise RenameRefused(f"a call of '{symbol.name}' may also run a predefined "
                                "function")
        symbol = Function(tuple(closure), symbol.name)
    return sorted(set(uses(root, analysis, symbol, include_declaration=True)))
