"""Long operator chains evaluated bottom-up, so that checking them does not recurse deeply.

`1 + 1 + ... + 1` parses to a left-leaning tree as deep as the sum is long (a 4 MB file of
one sum: a million levels). The equations of `types.typing` and `units.unit_kind` on a
`Binary` demand the attribute of their left operand, so the first demand at the top recurses
down the whole chain; the engine survives that (`aspects/deep.py` continues in fresh threads),
but each level then costs several Python frames and C stack, which is most of the time and
memory of checking such a file. `evaluate_long_chains(root)` walks the statements first and,
for every expression of a statement whose left spine of `Binary` operators is at least
`LONG_CHAIN` long, demands those attributes on the spine from the bottom up: each demand then
finds its left operand memoised and recurses one level. The values are the same; only the
order of demands changes (every attribute is a pure function of the tree).

Only expressions that are direct parts of a statement (an initialiser, an assigned value, a
returned value, a `repeat` count, a `transform` expression, the arguments of a call
statement) are looked at: finding chains anywhere would walk every node of every program, a
cost every check would pay for a shape that only huge generated inputs have. A long chain
elsewhere is still checked correctly, by the engine's deep evaluation.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence

from rdsl.analysis import types as types_
from rdsl.analysis import units as units_
from rdsl.ast_spec.node import List, Node, Opt
from rdsl.ast_spec.rdsl_nodes import (
    Binary,
    CallStmt,
    Compilation,
    Expr,
    FuncDecl,
    Repeat,
    Stmt,
    TransformBlock,
)

LONG_CHAIN = 256
"""Shorter spines recurse shallowly enough to be left to the equations."""


def evaluate_long_chains(root: Compilation, statements: Sequence[Stmt] | None = None) -> int:
    """Demand `typing` and `unit_kind` bottom-up on every long left spine of a statement's
    expression (see the module docstring); the number of spine nodes so evaluated. Only in
    `statements` (top-level ones) when given: after an edit of those, the editor server's
    re-analysis (`rdsl.lsp.incremental`) need not walk the whole program again."""
    done = 0
    chosen: Sequence[Stmt] = list(root.program.stmt_list) if statements is None \
        else statements
    for expr in _statement_expressions(chosen):
        spine = _left_spine(expr)
        if len(spine) < LONG_CHAIN:
            continue
        for node in reversed(spine):
            types_.typing(node)
            units_.unit_kind(node)
        done += len(spine)
    return done


def _left_spine(expr: Expr) -> list[Binary]:
    """`expr` and its left operands while they are `Binary`, top first."""
    spine: list[Binary] = []
    node: Node = expr
    while isinstance(node, Binary):
        spine.append(node)
        node = node.left
    return spine


def _statement_expressions(statements: Sequence[Stmt]) -> Iterator[Expr]:
    """The expressions that are direct parts of the statements, nested blocks included (one
    pass over the statements, not over the expressions)."""
    pending: list[Stmt] = list(reversed(statements))
    while pending:
        stmt = pending.pop()
        parts = stmt.call.arg_list if isinstance(stmt, CallStmt) else stmt.children()
        for part in parts:
            if isinstance(part, Opt | List):
                yield from (c for c in part.children() if isinstance(c, Expr))
            elif isinstance(part, Expr):
                yield part
        if isinstance(stmt, FuncDecl | Repeat | TransformBlock):
            pending.extend(reversed(stmt.body.stmt_list))
