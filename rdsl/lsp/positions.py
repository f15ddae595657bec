"""Positions: source spans to editor ranges, the node under the cursor, where names are written.

rdsl spans count lines and columns from 1 in code points, end exclusive; the protocol
counts from 0 in the code units the client chose (UTF-16 unless negotiated), which pygls's
`PositionCodec` converts. Inside the server a cursor is a `Cursor` (1-based line and column
in code points, like a span).

The tree records spans of whole declarations; a declared name (`VarDecl`, `Param`,
`FuncDecl`) and the name of a call are tokens without a span of their own, so `name_span`
finds them in the line text, after the part that has one (the type, the receiver).
"""

from __future__ import annotations

import re
from collections.abc import Sequence

import attrs
from lsprotocol import types
from pygls.workspace.position_codec import PositionCodec

from rdsl.ast_spec.node import List, Node, Opt
from rdsl.ast_spec.rdsl_nodes import AbstractFunc, Call, FuncDecl, Param, VarDecl
from rdsl.ast_spec.source import Span

WORD = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")


@attrs.frozen(order=True)
class Cursor:
    """A position in rdsl terms: 1-based line and column, in code points."""

    line: int
    col: int


def to_cursor(lines: Sequence[str], position: types.Position,
              codec: PositionCodec) -> Cursor | None:
    """The cursor of a client position, or None for a position outside the text (past the
    last line, or past the end of its line)."""
    if not 0 <= position.line < len(lines) or position.character < 0:
        return None
    if position.character > codec.client_num_units(lines[position.line]):
        return None
    server = codec.position_from_client_units(lines, position)
    return Cursor(server.line + 1, server.character + 1)


def to_position(lines: Sequence[str], line: int, col: int,
                codec: PositionCodec) -> types.Position:
    """The client position of a 1-based (line, col)."""
    index = min(max(line - 1, 0), max(len(lines) - 1, 0))
    text = lines[index] if lines else ""
    character = max(0, min(col - 1, len(text)))
    return codec.position_to_client_units(lines or [""],
                                          types.Position(line=index, character=character))


def to_range(span: Span, lines: Sequence[str], codec: PositionCodec) -> types.Range:
    """The client range of a span of this document."""
    return types.Range(start=to_position(lines, span.line, span.col, codec),
                       end=to_position(lines, span.end_line, span.end_col, codec))


def contains(span: Span, cursor: Cursor) -> bool:
    """Whether the cursor is on the span, its end included (a cursor just after a word is
    still on it, as editors place it)."""
    return (span.line, span.col) <= (cursor.line, cursor.col) <= (span.end_line, span.end_col)


def _useful(node: Node) -> bool:
    """Empty lists and absent options have spans of zero width, which hold no node."""
    return not isinstance(node, List | Opt) or bool(node.children())


def path_at(top: Node, cursor: Cursor) -> list[Node]:
    """The nodes whose spans hold the cursor, outermost first, starting at `top`: the
    descent picks, at each level, the first child that holds it (a cursor between two
    names, at the end of one and the start of the next, is on the first)."""
    path = [top]
    node = top
    while True:
        holding = [k for k in node.children()
                   if k.span is not None and _useful(k) and contains(k.span, cursor)]
        if not holding:
            return path
        node = holding[0]
        path.append(node)


def node_at(top: Node, cursor: Cursor) -> Node:
    """The innermost node holding the cursor (`top` if none below it does)."""
    return path_at(top, cursor)[-1]


def _find_word(lines: Sequence[str], name: str, line: int, col: int) -> Span | None:
    """The first occurrence of the word `name` on `line` at or after `col`."""
    if not 1 <= line <= len(lines):
        return None
    text = lines[line - 1]
    for match in WORD.finditer(text, max(col - 1, 0)):
        if match.group() == name:
            return Span("", line, match.start() + 1, line, match.end() + 1)
    return None


def name_span(node: Node, lines: Sequence[str]) -> Span | None:
    """Where the name of a declaration or call is written (file left empty), or None."""
    if node.span is None:
        return None
    after: Span | None
    if isinstance(node, VarDecl | Param):
        after = node.type.span
    elif isinstance(node, FuncDecl | AbstractFunc):
        after = node.receiver.span if node.receiver is not None else node.return_type.span
    elif isinstance(node, Call):
        after = node.receiver.span if node.receiver is not None else None
        if after is None:
            return _find_word(lines, node.name, node.span.line, node.span.col)
    else:
        return None
    if after is None:
        return None
    return _find_word(lines, node.name, after.end_line, after.end_col)


def word_at(lines: Sequence[str], cursor: Cursor) -> tuple[str, Span] | None:
    """The identifier under the cursor (its end included), with its span."""
    if not 1 <= cursor.line <= len(lines):
        return None
    text = lines[cursor.line - 1]
    for match in WORD.finditer(text):
        if match.start() + 1 <= cursor.col <= match.end() + 1:
            return match.group(), Span("", cursor.line, match.start() + 1, cursor.line,
                                       match.end() + 1)
    return None
