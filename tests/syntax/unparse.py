"""An unparser for rdsl ASTs (tests only): source text that parses back to the same tree.

Parentheses are written only where precedence needs them, so round trips test the
grammar's precedence and associativity too. `spaces=True` separates vector elements with
white space instead of commas (to test the layout pass's element separation).
"""

from __future__ import annotations

from rdsl.ast_spec import rdsl_nodes as ast

_PREC = {ast.Compose: 1, ast.Add: 2, ast.Sub: 2, ast.Mul: 3, ast.Div: 3}
_OPS = {ast.Compose: "<<", ast.Add: "+", ast.Sub: "-", ast.Mul: "*", ast.Div: "/"}
_UNARY, _PRIMARY = 4, 5
_ROT = {ast.RotateXLit: "RotateX", ast.RotateYLit: "RotateY", ast.RotateZLit: "RotateZ"}
_MIR = {ast.MirrorXLit: "MirrorX", ast.MirrorYLit: "MirrorY", ast.MirrorZLit: "MirrorZ"}


def unparse(program: ast.Program, spaces: bool = False) -> str:
    lines: list[str] = []
    for stmt in program.stmt_list:
        _stmt(stmt, 0, lines, spaces)
    return "".join(line + "\n" for line in lines)


def _stmt(stmt: ast.Stmt, depth: int, lines: list[str], spaces: bool) -> None:
    pad = "    " * depth
    e = (lambda x: expr(x, spaces))  # noqa: E731
    block: ast.Block | None = None
    if isinstance(stmt, ast.VarDecl):
        text = f"{stmt.type.name} {stmt.name}" + (f" = {e(stmt.init)}" if stmt.init else "")
    elif isinstance(stmt, ast.Assign):
        text = f"{stmt.target.name} = {e(stmt.expr)}"
    elif isinstance(stmt, ast.FuncDecl):
        receiver = f"{stmt.receiver.name}." if stmt.receiver else ""
        params = ", ".join(f"{p.type.name} {p.name}" for p in stmt.param_list)
        text = f"{stmt.return_type.name} {receiver}{stmt.name}({params})"
        block = stmt.body
    elif isinstance(stmt, ast.CallStmt):
        text = e(stmt.call)
    elif isinstance(stmt, ast.Return):
        text = f"return {e(stmt.expr)}"
    elif isinstance(stmt, ast.Sync):
        text = "sync [" + (" " if spaces else ", ").join(c.name for c in stmt.component_list) + "]"
    elif isinstance(stmt, ast.Repeat):
        text = "repeat" + (f" ({e(stmt.count)})" if stmt.count else "")
        block = stmt.body
    elif isinstance(stmt, ast.TransformBlock):
        text = f"transform {e(stmt.transform)}" if stmt.keyword else e(stmt.transform)
        block = stmt.body
    elif isinstance(stmt, ast.IsStmt):
        text = f"{stmt.sub.name} is {stmt.super.name}"
    else:
        raise TypeError(stmt)
    lines.append(pad + text)
    if block is not None:
        for inner in block.stmt_list:
            _stmt(inner, depth + 1, lines, spaces)


def _prec(node: ast.Expr) -> int:
    if isinstance(node, ast.Binary):
        return _PREC[type(node)]
    if isinstance(node, ast.Neg):
        return _UNARY
    return _PRIMARY


def expr(node: ast.Expr, spaces: bool = False) -> str:
    if isinstance(node, ast.Binary):
        p = _PREC[type(node)]
        left = expr(node.left, spaces)
        right = expr(node.right, spaces)
        if _prec(node.left) < p:
            left = f"({left})"
        if _prec(node.right) <= p:
            right = f"({right})"
        return f"{left} {_OPS[type(node)]} {right}"
    if isinstance(node, ast.Neg):
        inner = expr(node.operand, spaces)
        return "-" + (f"({inner})" if _prec(node.operand) < _UNARY else inner)
    if isinstance(node, ast.NumLit):
        return node.text + (f" {node.unit}" if node.unit else "")
    if isinstance(node, ast.VarUse):
        return node.name
    if isinstance(node, ast.Call):
        receiver = f"{node.receiver.name}." if node.receiver else ""
        return f"{receiver}{node.name}(" + ", ".join(expr(a, spaces) for a in node.arg_list) + ")"
    if isinstance(node, ast.CVectorLit):
        sep = " " if spaces else ", "
        return "[" + sep.join(expr(x, spaces) for x in node.element_list) + "]"
    if isinstance(node, ast.JVectorLit):
        sep = " " if spaces else ", "
        return "<" + sep.join(_jelem(x, spaces) for x in node.element_list) + ">"
    if isinstance(node, ast.ScaleLit):
        return "Scale " + _arg(node.factor, spaces)
    if isinstance(node, ast.TranslateLit):
        return "Translate " + _arg(node.offset, spaces)
    if isinstance(node, ast.RotateLit):
        return _ROT[type(node)] + " " + _arg(node.angle, spaces)
    if isinstance(node, ast.MirrorLit):
        return _MIR[type(node)]
    raise TypeError(node)


def _jelem(node: ast.Expr, spaces: bool) -> str:
    """A JVector element: a number, a negative number, a name, else in parentheses."""
    if isinstance(node, (ast.NumLit, ast.VarUse)):
        return expr(node, spaces)
    if isinstance(node, ast.Neg) and isinstance(node.operand, ast.NumLit):
        return expr(node, spaces)
    return f"({expr(node, spaces)})"


def _arg(node: ast.Expr, spaces: bool) -> str:
    """A transformation literal's argument: `['-'] primary`, else in parentheses."""
    if _prec(node) == _PRIMARY:
        return expr(node, spaces)
    if isinstance(node, ast.Neg) and _prec(node.operand) == _PRIMARY:
        return expr(node, spaces)
    return f"({expr(node, spaces)})"
