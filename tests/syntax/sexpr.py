"""A compact, readable rendering of rdsl ASTs for test assertions.

`VarUse` is its name, `CompUse` `@name`, `TypeUse` `:name` (a component type `:@Arm`,
`JVector<C>` `:JVector<@C>`), `NumLit` its text and unit (`90deg`), `StringLit` its value in
double quotes (Python's escapes), a `List` `[...]`, an empty `Opt` `_`; every other node is
`(Class token... child...)`, except that a `Call` without a `ReceiverExpr` (every Part A
call) leaves that child out.
"""

from __future__ import annotations

from rdsl.ast_spec import rdsl_nodes as ast
from rdsl.ast_spec.node import List, Node, Opt
from rdsl.syntax.parse import parse_program


def sexpr(node: Node) -> str:
    if isinstance(node, List):
        return "[" + " ".join(sexpr(k) for k in node) + "]"
    if isinstance(node, Opt):
        return "_" if node.value is None else sexpr(node.value)
    if isinstance(node, ast.VarUse):
        return node.name
    if isinstance(node, ast.CompUse):
        return "@" + node.name
    if isinstance(node, ast.ComponentTypeUse):
        return ":" + sexpr(node.component)
    if isinstance(node, ast.JVectorTypeUse):
        return f":{node.name}<{sexpr(node.of)}>"
    if isinstance(node, ast.TypeUse):
        return ":" + node.name
    if isinstance(node, ast.StringLit):
        return '"' + node.value.encode("unicode_escape").decode("ascii").replace('"', '\\"') + '"'

    if isinstance(node, ast.NumLit):
        return node.text + node.unit
    parts = [type(node).__name__]
    parts += [str(getattr(node, t.accessor)) for t in type(node).__ast_tokens__]
    kids = node.children()
    if isinstance(node, ast.Call) and node.receiver_expr is None:
        kids = kids[:2]
    parts += [sexpr(k) for k in kids]
    return "(" + " ".join(parts) + ")"


def parse_ok(text: str, filename: str = "test.rdsl") -> ast.Program:
    """The program of `text`, which must parse without any diagnostic."""
    result = parse_program(text, filename)
    assert result.diagnostics == [], [d.message for d in result.diagnostics]
    assert result.program is not None
    return result.program


def stmts(text: str) -> list[str]:
    """The top-level statements of `text`, rendered."""
    return [sexpr(s) for s in parse_ok(text).stmt_list]


def expr(text: str) -> str:
    """The expression `text` (parsed as the initialiser of a declaration), rendered."""
    program = parse_ok(f"float x = {text}\n")
    decl = program.stmt_list[0]
    assert isinstance(decl, ast.VarDecl) and decl.init is not None
    return sexpr(decl.init)
