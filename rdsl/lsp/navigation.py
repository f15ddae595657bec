"""Go to definition and find references: variables, functions (dispatch-aware), components.

`symbol_at` says what the cursor is on: a variable (its declaration, via `name_binding.decl`),
a function (the declarations a call may run, via dispatch per concrete component, or the
declaration whose name the cursor is on) or a component (by name). Then:
- the definition of a variable is its declaration; of a function, every declaration the
  call may run (a predefined state: its `group_state` in the SRDF file); of a component,
  its `is` statements (and `abstract` declarations), and for an SRDF group its line in the
  SRDF file;
- the references of a variable are its uses; of a function, every call that may run it
  (dispatch-aware); of a component, every place its name is written.
"""

from __future__ import annotations

from collections.abc import Iterator
from pathlib import Path

import attrs

from rdsl.analysis import components as components_
from rdsl.analysis import name_binding as names_
from rdsl.analysis import predefined as predefined_
from rdsl.ast_spec.rdsl_nodes import (
    AbstractComp,
    AbstractFunc,
    Call,
    Compilation,
    CompUse,
    FuncDecl,
    IsStmt,
    Param,
    PredefinedFunc,
    VarDecl,
    VarUse,
)
from rdsl.ast_spec.source import Span
from rdsl.lsp import describe
from rdsl.lsp.documents import Analysis
from rdsl.lsp.positions import Cursor, contains, name_span, path_at


@attrs.frozen
class Variable:
    declaration: VarDecl | Param


@attrs.frozen
class Function:
    declarations: tuple[FuncDecl, ...]
    name: str


@attrs.frozen
class Component:
    name: str


Symbol = Variable | Function | Component


@attrs.frozen
class Location:
    """A span in this document (`uri` None) or a line of another file (the SRDF)."""

    span: Span
    uri: str | None = None


def symbol_at(analysis: Analysis, cursor: Cursor) -> tuple[Symbol, Span] | None:
    """The symbol under the cursor and the span of the name there."""
    root = analysis.root
    if root is None:
        return None
    lines = analysis.lines
    for node in reversed(path_at(root.program, cursor)):
        if isinstance(node, CompUse):
            assert node.span is not None
            return Component(node.name), node.span
        if isinstance(node, VarUse):
            assert node.span is not None
            found = names_.decl(node)
            return (Variable(found), node.span) if found is not None else None
        if isinstance(node, Call | FuncDecl | VarDecl | Param | AbstractFunc):
            span = name_span(node, lines)
            if span is None or not contains(span, cursor):
                continue
            if isinstance(node, Call):
                decls = tuple(dict.fromkeys(r.target.decl for r in describe.call_targets(node)))
                return Function(decls, node.name), span
            if isinstance(node, FuncDecl):
                return Function((node,), node.name), span
            if isinstance(node, VarDecl | Param):
                return Variable(node), span
            return None
    return None


def _srdf(root: Compilation, group: str, state: str | None = None) -> Location | None:
    found = describe.srdf_line(root, group, state)
    if found is None:
        return None
    path, line = found
    return Location(Span(path, line, 1, line, 1), Path(path).resolve().as_uri())


def _is_statements(root: Compilation) -> Iterator[IsStmt | AbstractComp]:
    for node in root.program.walk():
        if isinstance(node, IsStmt | AbstractComp):
            yield node


def definition(analysis: Analysis, cursor: Cursor) -> list[Location]:
    """Where the symbol under the cursor is defined (several places for a function that
    dispatch chooses per component, or a component named in several `is` statements)."""
    found = symbol_at(analysis, cursor)
    root = analysis.root
    if found is None or root is None:
        return []
    symbol, _ = found
    lines = analysis.lines
    if isinstance(symbol, Variable):
        span = name_span(symbol.declaration, lines)
        return [Location(span)] if span is not None else []
    if isinstance(symbol, Function):
        places = []
        for f in symbol.declarations:
            if isinstance(f, PredefinedFunc):
                if f.receiver is None:
                    continue
                state = f.name if f.kind == predefined_.STATE else None
                srdf = _srdf(root, f.receiver.name, state)
                if srdf is not None:
                    places.append(srdf)
            elif (span := name_span(f, lines)) is not None:
                places.append(Location(span))
        return places
    places = []
    component = components_.components(root).get(symbol.name)
    if component is not None and component.is_concrete:
        srdf = _srdf(root, symbol.name)
        if srdf is not None:
            places.append(srdf)
    for stmt in _is_statements(root):
        if isinstance(stmt, AbstractComp):
            if stmt.name.name == symbol.name and stmt.name.span is not None:
                places.append(Location(stmt.name.span))
        elif stmt.sub.name == symbol.name or (component is not None
                                              and not component.is_concrete
                                              and stmt.super.name == symbol.name):
            assert stmt.span is not None
            places.append(Location(stmt.span))
    return places


def references(analysis: Analysis, cursor: Cursor, include_declaration: bool) -> list[Span]:
    """The spans in this document where the symbol under the cursor is used."""
    found = symbol_at(analysis, cursor)
    root = analysis.root
    if found is None or root is None:
        return []
    return list(uses(root, analysis, found[0], include_declaration))


def uses(root: Compilation, analysis: Analysis, symbol: Symbol,
         include_declaration: bool) -> Iterator[Span]:
    """Every place `symbol` is written in the program (its declarations if asked)."""
    lines = analysis.lines
    if isinstance(symbol, Variable):
        if include_declaration and (span := name_span(symbol.declaration, lines)) is not None:
            yield span
        for node in root.program.walk():
            if isinstance(node, VarUse) and node.span is not None \
                    and names_.decl(node) is symbol.declaration:
                yield node.span
        return
    if isinstance(symbol, Function):
        wanted = set(symbol.declarations)
        for node in root.program.walk():
            if include_declaration and node in wanted \
                    and (span := name_span(node, lines)) is not None:
                yield span
            elif isinstance(node, Call) and node.name == symbol.name and any(
                    r.target.decl in wanted for r in describe.call_targets(node)):
                span = name_span(node, lines)
                if span is not None:
                    yield span
        return
    for node in root.program.walk():
        if isinstance(node, CompUse) and node.name == symbol.name and node.span is not None:
            yield node.span
