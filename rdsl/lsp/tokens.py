"""Semantic tokens: components, functions, variables, parameters, numbers and their units.

Each token comes from the analysed tree, so the colour says what the name *is*: a
component (abstract ones carry the `abstract` modifier), a user function or a predefined
one (`defaultLibrary`), a variable or a parameter, a declaration (`declaration`). A number's
unit suffix (`90 deg`, `25 mm`) is a token of its own, of the type `unit` (not a standard
type: the VS Code extension maps it to a TextMate scope).
"""

from __future__ import annotations

from collections.abc import Iterator

from rdsl.analysis import components as components_
from rdsl.analysis import function_lookup as lookup_
from rdsl.analysis import name_binding as names_
from rdsl.ast_spec.rdsl_nodes import (
    Call,
    ComponentTypeUse,
    CompUse,
    FuncDecl,
    JVectorTypeUse,
    NumLit,
    Param,
    PredefinedFunc,
    TypeUse,
    VarDecl,
    VarUse,
)
from rdsl.ast_spec.source import Span
from rdsl.lsp.documents import Analysis
from rdsl.lsp.positions import name_span

TOKEN_TYPES = ("class", "function", "variable", "parameter", "number", "unit", "type")
TOKEN_MODIFIERS = ("declaration", "abstract", "defaultLibrary")

Token = tuple[Span, str, tuple[str, ...]]
"""A single-line span, its token type and modifiers."""


def _number(n: NumLit) -> Iterator[Token]:
    span = n.span
    if span is None or span.line != span.end_line:
        return
    unit_start = span.end_col - len(n.unit) if n.unit else span.end_col
    yield Span(span.file, span.line, span.col, span.line,
               min(span.col + len(n.text), unit_start)), "number", ()
    if n.unit:
        yield Span(span.file, span.line, unit_start, span.line, span.end_col), "unit", ()


def _tokens_of(node: object, analysis: Analysis) -> Iterator[Token]:
    lines = analysis.lines
    if isinstance(node, CompUse) and node.span is not None:
        component = components_.component_of(node)
        if component is not None:
            yield node.span, "class", () if component.is_concrete else ("abstract",)
    elif isinstance(node, Call):
        span = name_span(node, lines)
        if span is not None:
            called = lookup_.resolve(node)
            yield span, "function", (("defaultLibrary",)
                                     if isinstance(called, PredefinedFunc) else ())
    elif isinstance(node, FuncDecl):
        span = name_span(node, lines)
        if span is not None:
            yield span, "function", ("declaration",)
    elif isinstance(node, VarDecl | Param):
        span = name_span(node, lines)
        if span is not None:
            yield span, "parameter" if isinstance(node, Param) else "variable", ("declaration",)
    elif isinstance(node, VarUse) and node.span is not None:
        found = names_.decl(node)
        if found is not None:
            yield node.span, "parameter" if isinstance(found, Param) else "variable", ()
    elif isinstance(node, NumLit):
        yield from _number(node)
    elif isinstance(node, TypeUse) and not isinstance(node, ComponentTypeUse | JVectorTypeUse) \
            and node.span is not None:
        yield node.span, "type", ()


def semantic_tokens(analysis: Analysis) -> list[Token]:
    """Every token of the document, in document order, single-line and non-overlapping."""
    root = analysis.root
    if root is None:
        return []
    found = [t for node in root.program.walk() for t in _tokens_of(node, analysis)
             if t[0].line == t[0].end_line and t[0].end_col > t[0].col]
    found.sort(key=lambda t: (t[0].line, t[0].col))
    kept: list[Token] = []
    for token in found:  # drop overlaps (a name inside a longer token), keeping the first
        if kept and kept[-1][0].line == token[0].line and kept[-1][0].end_col > token[0].col:
            continue
        kept.append(token)
    return kept
