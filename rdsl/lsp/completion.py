"""Completion: after `C.` the functions available on C; elsewhere variables in scope,
component names, functions without a receiver, keywords and snippets.

While the user types, the text often does not parse (`left_arm.` alone is a syntax error),
so completion works from the newest tree that parsed (`Analysis.tree`), and the cursor's
context is read from the line text. The functions on C are what a call on C can name
(`function_lookup.available_names`: the `is` walk, SRDF subgroups, and for an abstract C its
members), with their signatures; a variable `p` of type CVector offers its fields (B2).
Variables in scope are the declarations before the cursor in the blocks around it: a block
reaches from its first line to the next statement beside its owner (an empty line at the end
of a function body is still in it when indented).
"""

from __future__ import annotations

import re
from collections.abc import Iterator, Sequence

import attrs

from rdsl.analysis import components as components_
from rdsl.analysis import function_lookup as lookup_
from rdsl.analysis import types as types_
from rdsl.ast_spec.rdsl_nodes import Block, Compilation, FuncDecl, Param, Stmt, VarDecl
from rdsl.lsp import describe
from rdsl.lsp.documents import Analysis
from rdsl.lsp.positions import Cursor
from rdsl.syntax.lexer import KEYWORDS

AFTER_DOT = re.compile(r"([A-Za-z_][A-Za-z0-9_]*)\.([A-Za-z0-9_]*)$")


@attrs.frozen
class Item:
    """One completion: `kind` is "function", "variable", "component", "keyword", "snippet"
    or "field"; `text` is inserted (a snippet with `$1` placeholders when `snippet`)."""

    label: str
    kind: str
    detail: str = ""
    text: str = ""
    snippet: bool = False
    documentation: str = ""


SNIPPETS: tuple[Item, ...] = (
    Item("follows", "snippet", "S follows M: S keeps its pose relative to M (B4)",
         "${1:right_arm} follows ${2:left_arm}\n\t$0", True),
    Item("together", "snippet", "together [A B]: one synchronised Cartesian motion (B4)",
         "together [${1:left_arm} ${2:right_arm}]\n\t$0", True),
    Item("transform", "snippet", "transform E: a transformed block (A5)",
         "transform ${1:MirrorY}\n\t$0", True),
    Item("repeat", "snippet", "repeat (n): a block n times (A9)",
         "repeat (${1:2})\n\t$0", True),
    Item("sync", "snippet", "sync [A B]: the components wait for each other (A9)",
         "sync [${1:left_arm} ${2:right_arm}]", True),
    Item("function", "snippet", "a function declared on a component (A7)",
         "void ${1:Arm}.${2:name}(${3})\n\t$0", True),
    Item("is", "snippet", "Sub is Super: an abstract component (A6)",
         "${1:left_arm} is ${2:Arm}", True),
)


def _call_snippet(f: lookup_.FuncDecl) -> str:
    params = ", ".join(f"${{{i}:{p.name}}}" for i, p in enumerate(f.param_list, start=1))
    return f"{f.name}({params})"


def _function_items(decls: Sequence[lookup_.FuncDecl], lines: Sequence[str]) -> Iterator[Item]:
    for f in decls:
        yield Item(f.name, "function", describe.signature(f), _call_snippet(f), True,
                   describe.doc_comment(f, lines) or describe.where(f))


def _on_component(root: Compilation, name: str, lines: Sequence[str]) -> list[Item]:
    available = lookup_.available_names(root, name)
    return [item for function in sorted(available)
            for item in _function_items(available[function], lines)]


def _region_end(stmts: Sequence[Stmt], index: int, last_line: int) -> int:
    """The last line of statement `index`'s region: before the next statement, or the
    region's end."""
    following = stmts[index + 1].span if index + 1 < len(stmts) else None
    return following.line - 1 if following is not None else last_line


def _scan(stmts: Sequence[Stmt], cursor: Cursor, indent: int, end_line: int,
          found: dict[str, VarDecl | Param]) -> None:
    """Add the declarations visible at the cursor in this statement list and below."""
    for index, stmt in enumerate(stmts):
        span = stmt.span
        if span is None or (span.line, span.col) >= (cursor.line, cursor.col):
            return
        if isinstance(stmt, VarDecl) and (span.end_line, span.end_col) <= (cursor.line,
                                                                            cursor.col):
            found[stmt.name] = stmt
        region_end = _region_end(stmts, index, end_line)
        if not (span.line <= cursor.line <= region_end) or indent <= span.col:
            continue
        for kid in stmt.children():
            if isinstance(kid, Block) and kid.span is not None \
                    and kid.span.line <= cursor.line:
                if isinstance(stmt, FuncDecl):
                    found.update({p.name: p for p in stmt.param_list})
                _scan(list(kid.stmt_list), cursor, indent, region_end, found)


def variables_in_scope(root: Compilation, lines: Sequence[str],
                       cursor: Cursor) -> dict[str, VarDecl | Param]:
    """The variables visible at the cursor, innermost last (a local shadows a global)."""
    line = lines[cursor.line - 1] if 1 <= cursor.line <= len(lines) else ""
    prefix = line[: max(cursor.col - 1, 0)]
    # the column the statement being written starts at: the cursor's on a line of blanks
    indent = cursor.col if not prefix.strip() else len(line) - len(line.lstrip(" \t")) + 1
    found: dict[str, VarDecl | Param] = {}
    _scan(list(root.program.stmt_list), cursor, indent, len(lines), found)
    return found


def _fields(declaration: VarDecl | Param) -> list[Item]:
    if declaration.type.name != "CVector":
        return []
    return [Item(f, "field", f"float {declaration.name}.{f}", f) for f in types_.CVECTOR_SLOTS]


def complete(analysis: Analysis, cursor: Cursor) -> list[Item]:
    """The completions at the cursor (none without any tree that parsed)."""
    root = analysis.tree
    lines = analysis.lines
    if root is None or not 1 <= cursor.line <= len(lines):
        return []
    prefix = lines[cursor.line - 1][: max(cursor.col - 1, 0)]
    if prefix.lstrip().startswith("//"):
        return []
    scope = variables_in_scope(root, lines, cursor)
    dotted = AFTER_DOT.search(prefix)
    if dotted is not None:
        receiver = dotted.group(1)
        if receiver in scope:
            return _fields(scope[receiver])
        if receiver in components_.components(root):
            return _on_component(root, receiver, lines)
        return []
    items = [Item(name, "variable", f"{d.type.name} {name}") for name, d in scope.items()]
    for name, component in components_.components(root).items():
        kind = "SRDF group" if component.is_concrete else "abstract component"
        items.append(Item(name, "component", kind))
    for decls in lookup_.function_table(root).get(None, {}).values():
        items.extend(_function_items(decls, lines))
    items.extend(Item(word, "keyword") for word in KEYWORDS)
    items.extend(SNIPPETS)
    return items
