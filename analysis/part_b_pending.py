"""TEMPORARY (issue 11): Part B constructs that analysis does not know yet.

The parser builds the Part B nodes of docs/language.md B1 (`ast_spec/rdsl.ast`), but the
analyses of Part A do not know them: evaluated on them, they would report nonsense or fail.
Until the Part B analyses exist, `diagnostics(root)` (analysis/diagnostics.py) asks this
module first: a program with Part B constructs gets one `part-b-not-yet` error per construct
and nothing else (no Part A attribute is evaluated on it), so `rdsl check` gives diagnostics,
never a traceback. The helper who writes the Part B analysis deletes this module, its call
in analysis/diagnostics.py, the code `part-b-not-yet` (ir/errorcodes.py, docs/diagnostics.md)
and tests/analysis/test_part_b_pending.py.

Note for that helper: string literals are valid only as arguments of `print` (B1, B7); every
other `StringLit` is an analysis error (issue 11).
"""

from __future__ import annotations

from rdsl.ast_spec import rdsl_nodes as ast
from rdsl.ast_spec.node import Node
from rdsl.ast_spec.source import Diagnostic, error

#: How each Part B node class reads in the message (most specific class first).
_CONSTRUCTS: tuple[tuple[type[Node], str], ...] = (
    (ast.If, "if"),
    (ast.While, "while"),
    (ast.Follows, "follows"),
    (ast.Together, "together"),
    (ast.AbstractComp, "abstract"),
    (ast.AbstractFunc, "abstract"),
    (ast.SyncAfter, "sync ... after"),
    (ast.SyncAll, "sync (of every component)"),
    (ast.ComponentTypeUse, "component type"),
    (ast.JVectorTypeUse, "JVector<C>"),
    (ast.BoolLit, "true/false"),
    (ast.StringLit, "string"),
    (ast.Eq, "=="), (ast.Ne, "!="), (ast.Lt, "<"), (ast.Le, "<="), (ast.Gt, ">"),
    (ast.Ge, ">="), (ast.And, "&&"), (ast.Or, "||"), (ast.Not, "!"),
    (ast.PoseLit, "Pose"),
    (ast.Field, "field"),
)
_PART_B_TYPES = frozenset({"bool", "Object"})


def construct(node: Node) -> str | None:
    """The Part B construct `node` is, in words, or None for a Part A node."""
    for cls, words in _CONSTRUCTS:
        if isinstance(node, cls):
            return words
    if isinstance(node, ast.TypeUse) and node.name in _PART_B_TYPES:
        return node.name
    if isinstance(node, ast.Call) and node.receiver_expr is not None:
        return "call on an expression"
    return None


def pending(program: ast.Program) -> list[Diagnostic]:
    """One `part-b-not-yet` error per Part B construct in `program` (empty for Part A)."""
    found: list[Diagnostic] = []
    for node in program.walk():
        words = construct(node)
        if words is not None and node.span is not None:
            found.append(error(node.span, "part-b-not-yet",
                               f"Part B construct '{words}' is not analysed yet",
                               "the parser reads it; its checks are being written (issue 11)"))
    return found
