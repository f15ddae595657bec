"""Formatting: indentation normalised to four spaces per block level, trailing space removed.

rdsl's blocks are given by indentation (the off-side rule), so formatting re-indents every
statement line by its block depth, found with the same stack the indenter uses. Lines
inside an unclosed bracket or a `/* */` comment keep their place relative to the line that
opened it; a comment line takes the indentation of the next statement line. The result must
parse to the same tree (`Node.tree_equal`) or no edit is offered: formatting never changes
what a program means. A document with syntax errors is not formatted.
"""

from __future__ import annotations

from collections.abc import Sequence

from rdsl.ast_spec.rdsl_nodes import Compilation
from rdsl.syntax.parse import parse_program

INDENT = "    "


def _scan(line: str, depth: int, in_comment: bool) -> tuple[int, bool, bool]:
    """Bracket depth and block-comment state after `line`, and whether it holds code."""
    code = False
    i = 0
    in_string = False
    while i < len(line):
        pair = line[i:i + 2]
        c = line[i]
        if in_comment:
            if pair == "*/":
                in_comment = False
                i += 1
        elif in_string:
            if c == "\\":
                i += 1
            elif c == '"':
                in_string = False
        elif pair == "//":
            break
        elif pair == "/*":
            in_comment = True
            i += 1
        elif c == '"':
            in_string = code = True
        elif c in "([{":
            depth, code = depth + 1, True
        elif c in ")]}":
            depth, code = max(depth - 1, 0), True
        elif not c.isspace():
            code = True
        i += 1
    return depth, in_comment, code


def reindent(lines: Sequence[str]) -> list[str]:
    """The lines re-indented (pure; see the module docs)."""
    out: list[str | None] = []
    widths: list[int] = [0]
    depth, in_comment = 0, False
    pending_comments: list[int] = []
    shift = 0  # what the last statement line's indentation changed by
    for line in lines:
        stripped = line.rstrip()
        leading = len(stripped) - len(stripped.lstrip(" "))
        continuation = depth > 0 or in_comment
        depth, in_comment, code = _scan(stripped, depth, in_comment)
        if continuation:
            out.append(" " * max(leading + shift, 0) + stripped.lstrip(" ") if stripped
                       else "")
            continue
        if not stripped:
            out.append("")
            continue
        if not code:  # a comment line: indented like the next statement
            pending_comments.append(len(out))
            out.append(stripped.lstrip(" "))
            continue
        while len(widths) > 1 and leading < widths[-1]:
            widths.pop()
        if leading > widths[-1]:
            widths.append(leading)
        indent = INDENT * (len(widths) - 1)
        shift = len(indent) - leading
        for index in pending_comments:
            out[index] = indent + (out[index] or "")
        pending_comments.clear()
        out.append(indent + stripped.lstrip(" "))
    return [line if line is not None else "" for line in out]


def formatted(text: str, root: Compilation | None, filename: str) -> str | None:
    """The formatted text, or None when it would be unchanged or cannot be formatted."""
    if root is None:
        return None
    lines = text.split("\n")
    new = "\n".join(reindent(lines))
    if new == text:
        return None
    again = parse_program(new, filename)
    if again.program is None or again.diagnostics or not again.program.tree_equal(root.program):
        return None
    return new
