"""Hover: what the name or expression under the cursor is, in Markdown.

- a call's name: the declaration dispatch chose (`void Arm.reach(CVector at)`, declared at
  line N, reached through `left_arm is Arm`), per concrete member for an abstract
  receiver, and its doc comment;
- a component: its SRDF group (joints, states, subgroups, TCP link) or, if abstract, its
  members; and the `is` parents;
- a variable (use or declaration) or parameter: its declared type and where;
- a function's name in its declaration: its signature and doc comment;
- any other expression: its type (`types.type_of`).
"""

from __future__ import annotations

from collections.abc import Sequence

from rdsl.analysis import components as components_
from rdsl.analysis import name_binding as names_
from rdsl.analysis import types as types_
from rdsl.ast_spec.node import Node
from rdsl.ast_spec.rdsl_nodes import (
    Call,
    Compilation,
    CompUse,
    Expr,
    FuncDecl,
    Param,
    PredefinedFunc,
    VarDecl,
    VarUse,
)
from rdsl.ast_spec.source import Span
from rdsl.lsp import describe
from rdsl.lsp.documents import Analysis
from rdsl.lsp.positions import Cursor, contains, name_span, path_at

Hover = tuple[str, Span]
"""Markdown text and the span it is about."""


def _code(text: str) -> str:
    return f"```rdsl\n{text}\n```"


def function_text(f: FuncDecl, lines: Sequence[str]) -> str:
    """A declaration's signature, where it is, and its doc comment."""
    parts = [_code(describe.signature(f)), describe.where(f)]
    comment = describe.doc_comment(f, lines)
    if comment:
        parts.append(comment)
    return "\n\n".join(parts)


def call_text(call: Call, lines: Sequence[str]) -> str:
    """The declarations a call runs, by dispatch."""
    reached = describe.call_targets(call)
    if not reached:
        return f"`{call.name}`: no declaration found for this call"
    parts = []
    for r in reached:
        on = f"on **{r.component}**: " if len(reached) > 1 and r.component else ""
        via = ""
        if len(r.target.path) > 1:
            via = f", reached through `{describe.path_text(r.target.path)}`"
        if r.target.runs_on is not None and r.component is not None \
                and r.target.runs_on != r.component:
            via += f", runs on the SRDF subgroup {r.target.runs_on}"
        parts.append(f"{on}{_code(describe.signature(r.target.decl))}\n\n"
                     f"{describe.where(r.target.decl)}{via}")
    first = reached[0].target.decl
    comment = describe.doc_comment(first, lines) if not isinstance(first, PredefinedFunc) else ""
    if comment:
        parts.append(comment)
    return "\n\n---\n\n".join(parts)


def component_text(root: Compilation, name: str) -> str:
    """A component: its SRDF group or its members, and its `is` parents."""
    component = components_.components(root).get(name)
    if component is None:
        return f"`{name}`: unknown component"
    parents = components_.parents_in_order(root, name)
    is_line = f"\n\n`{name} is {', '.join(parents)}`" if parents else ""
    group = component.group
    if group is None:
        members = components_.concrete_members(root, name)
        listed = ", ".join(members) if members else "none"
        return f"**{name}**: abstract component\n\nconcrete members: {listed}{is_line}"
    lines = [f"**{name}**: SRDF group of robot `{root.model.name}`"
             + (" (a chain)" if group.is_chain else "")]
    if group.joints:
        lines.append(f"joints: {', '.join(group.joints)}")
    if group.states:
        lines.append(f"states: {', '.join(group.states)}")
    if group.subgroups:
        lines.append(f"subgroups: {', '.join(group.subgroups)}")
    if group.tcp_link:
        lines.append(f"TCP link: {group.tcp_link}")
    found = describe.srdf_line(root, name)
    if found is not None:
        lines.append(f"declared at {found[0]}:{found[1]}")
    return "\n\n".join(lines) + is_line


def variable_text(declaration: VarDecl | Param) -> str:
    kind = "parameter" if isinstance(declaration, Param) else "variable"
    line = f" declared at line {declaration.span.line}" if declaration.span else ""
    return f"{_code(f'{declaration.type.name} {declaration.name}')}\n\n{kind}{line}"


def hover(analysis: Analysis, cursor: Cursor) -> Hover | None:
    """What to show for the cursor, or None (no tree, or nothing there)."""
    root = analysis.root
    if root is None:
        return None
    lines = analysis.lines
    path: list[Node] = path_at(root.program, cursor)
    for node in reversed(path):
        if isinstance(node, Call | FuncDecl | VarDecl | Param):
            span = name_span(node, lines)
            if span is None or not contains(span, cursor):
                if isinstance(node, Call | Expr):
                    return _expression(node)
                continue
            if isinstance(node, Call):
                return call_text(node, lines), span
            if isinstance(node, FuncDecl):
                return function_text(node, lines), span
            return variable_text(node), span
        if isinstance(node, CompUse):
            assert node.span is not None
            return component_text(root, node.name), node.span
        if isinstance(node, VarUse):
            assert node.span is not None
            found = names_.decl(node)
            if found is None:
                return f"`{node.name}`: unknown variable", node.span
            return variable_text(found), node.span
        if isinstance(node, Expr):
            return _expression(node)
    return None


def _expression(e: Expr) -> Hover | None:
    if e.span is None:
        return None
    return f"type: `{types_.type_of(e)}`", e.span
