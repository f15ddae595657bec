"""An unparser for rdsl ASTs (tests only): source text that parses back to the same tree.

Parentheses are written only where precedence needs them, so round trips test the
grammar's precedence and associativity too. `spaces=True` separates vector elements with
white space instead of commas (to test the layout pass's element separation). Part B nodes
(docs/language.md B1) are written too; an `Else` block holding just an `If` is written
`else if`.
"""

from __future__ import annotations

from rdsl.ast_spec import rdsl_nodes as ast

_PREC: dict[type[ast.Binary], int] = {
    ast.Or: 1, ast.And: 2, ast.Eq: 3, ast.Ne: 3, ast.Lt: 3, ast.Le: 3, ast.Gt: 3, ast.Ge: 3,
    ast.Compose: 4, ast.Add: 5, ast.Sub: 5, ast.Mul: 6, ast.Div: 6}
_OPS: dict[type[ast.Binary], str] = {
    ast.Or: "||", ast.And: "&&", ast.Eq: "==", ast.Ne: "!=", ast.Lt: "<", ast.Le: "<=",
    ast.Gt: ">", ast.Ge: ">=", ast.Compose: "<<", ast.Add: "+", ast.Sub: "-", ast.Mul: "*",
    ast.Div: "/"}
_COMPARISON = 3
_UNARY, _POSTFIX, _PRIMARY = 7, 8, 9
_ROT = {ast.RotateXLit: "RotateX", ast.RotateYLit: "RotateY", ast.RotateZLit: "RotateZ"}
_MIR = {ast.MirrorXLit: "MirrorX", ast.MirrorYLit: "MirrorY", ast.MirrorZLit: "MirrorZ"}
_ESCAPES = {"\\": "\\\\", '"': '\\"', "\n": "\\n", "\t": "\\t"}


def unparse(program: ast.Program, spaces: bool = False) -> str:
    lines: list[str] = []
    for stmt in program.stmt_list:
        _stmt(stmt, 0, lines, spaces)
    return "".join(line + "\n" for line in lines)


def type_text(t: ast.TypeUse) -> str:
    if isinstance(t, ast.JVectorTypeUse):
        return f"JVector<{t.of.name}>"
    return t.name


def _names(comps: ast.List[ast.CompUse], spaces: bool) -> str:
    return "[" + (" " if spaces else ", ").join(c.name for c in comps) + "]"


def _params(params: ast.List[ast.Param]) -> str:
    return ", ".join(f"{type_text(p.type)} {p.name}" for p in params)


def _stmt(stmt: ast.Stmt, depth: int, lines: list[str], spaces: bool,
          prefix: str = "") -> None:
    pad = "    " * depth
    e = (lambda x: expr(x, spaces))  # noqa: E731
    block: ast.Block | None = None
    if isinstance(stmt, ast.VarDecl):
        text = f"{type_text(stmt.type)} {stmt.name}" + (
            f" = {e(stmt.init)}" if stmt.init else "")
    elif isinstance(stmt, ast.Assign):
        text = f"{stmt.target.name} = {e(stmt.expr)}"
    elif isinstance(stmt, ast.FuncDecl):
        receiver = f"{stmt.receiver.name}." if stmt.receiver else ""
        text = f"{type_text(stmt.return_type)} {receiver}{stmt.name}({_params(stmt.param_list)})"
        block = stmt.body
    elif isinstance(stmt, ast.CallStmt):
        text = e(stmt.call)
    elif isinstance(stmt, ast.Return):
        text = f"return {e(stmt.expr)}"
    elif isinstance(stmt, ast.SyncAfter):
        text = f"sync {_names(stmt.component_list, spaces)} after {_names(stmt.after_list, spaces)}"
    elif isinstance(stmt, ast.Sync):
        text = "sync " + _names(stmt.component_list, spaces)
    elif isinstance(stmt, ast.SyncAll):
        text = "sync"
    elif isinstance(stmt, ast.Repeat):
        text = "repeat" + (f" ({e(stmt.count)})" if stmt.count else "")
        block = stmt.body
    elif isinstance(stmt, ast.TransformBlock):
        text = f"transform {e(stmt.transform)}" if stmt.keyword else e(stmt.transform)
        block = stmt.body
    elif isinstance(stmt, ast.IsStmt):
        text = f"{stmt.sub.name} is {stmt.super.name}"
    elif isinstance(stmt, ast.If):
        lines.append(pad + prefix + f"if {e(stmt.cond)}")
        _block(stmt.then, depth, lines, spaces)
        other = stmt.else_
        if other is None:
            return
        if len(other.stmt_list) == 1 and isinstance(other.stmt_list[0], ast.If):
            _stmt(other.stmt_list[0], depth, lines, spaces, "else ")
            return
        lines.append(pad + "else")
        _block(other, depth, lines, spaces)
        return
    elif isinstance(stmt, ast.While):
        text = f"while {e(stmt.cond)}"
        block = stmt.body
    elif isinstance(stmt, ast.Follows):
        text = f"{stmt.follower.name} follows {stmt.master.name}"
        block = stmt.body
    elif isinstance(stmt, ast.Together):
        text = "together " + _names(stmt.component_list, spaces)
        block = stmt.body
    elif isinstance(stmt, ast.AbstractComp):
        text = f"abstract {stmt.name.name}"
    elif isinstance(stmt, ast.AbstractFunc):
        text = (f"abstract {type_text(stmt.return_type)} {stmt.receiver.name}.{stmt.name}"
                f"({_params(stmt.param_list)})")
    else:
        raise TypeError(stmt)
    lines.append(pad + prefix + text)
    if block is not None:
        _block(block, depth, lines, spaces)


def _block(block: ast.Block, depth: int, lines: list[str], spaces: bool) -> None:
    for inner in block.stmt_list:
        _stmt(inner, depth + 1, lines, spaces)


def _prec(node: ast.Expr) -> int:
    if isinstance(node, ast.Binary):
        return _PREC[type(node)]
    if isinstance(node, (ast.Neg, ast.Not, ast.TransformLit)):
        return _UNARY
    if isinstance(node, (ast.Call, ast.Field, ast.VarUse)):
        return _POSTFIX
    return _PRIMARY


def _receiver(node: ast.Expr, spaces: bool, call: bool) -> str:
    """The target of `.`: a postfix expression; a number in parentheses (`1.x` is no
    number), and so is a plain name before a call (`(x).f()`: `x.f()` has a `CompUse`
    receiver)."""
    text = expr(node, spaces)
    if (_prec(node) < _POSTFIX or isinstance(node, ast.NumLit)
            or (call and isinstance(node, ast.VarUse))):
        return f"({text})"
    return text


def expr(node: ast.Expr, spaces: bool = False) -> str:
    if isinstance(node, ast.Binary):
        p = _PREC[type(node)]
        left = expr(node.left, spaces)
        right = expr(node.right, spaces)
        if _prec(node.left) < p or (p == _COMPARISON and _prec(node.left) == p):
            left = f"({left})"
        if _prec(node.right) <= p:
            right = f"({right})"
        return f"{left} {_OPS[type(node)]} {right}"
    if isinstance(node, (ast.Neg, ast.Not)):
        inner = expr(node.operand, spaces)
        sign = "-" if isinstance(node, ast.Neg) else "!"
        return sign + (f"({inner})" if _prec(node.operand) < _UNARY else inner)
    if isinstance(node, ast.NumLit):
        return node.text + (f" {node.unit}" if node.unit else "")
    if isinstance(node, ast.VarUse):
        return node.name
    if isinstance(node, ast.BoolLit):
        return "true" if node.value else "false"
    if isinstance(node, ast.StringLit):
        return '"' + "".join(_ESCAPES.get(c, c) for c in node.value) + '"'
    if isinstance(node, ast.Field):
        return f"{_receiver(node.target, spaces, False)}.{node.name}"
    if isinstance(node, ast.Call):
        if node.receiver_expr is not None:
            receiver = _receiver(node.receiver_expr, spaces, True) + "."
        else:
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
    if isinstance(node, ast.PoseLit):
        return "Pose " + _arg(node.frame, spaces)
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
    """A transformation literal's argument: `['-'] postfix` or a transformation literal
    (B1), else in parentheses."""
    def bare(n: ast.Expr) -> bool:
        return _prec(n) >= _POSTFIX or isinstance(n, ast.TransformLit)

    if bare(node) or (isinstance(node, ast.Neg) and bare(node.operand)):
        return expr(node, spaces)
    return f"({expr(node, spaces)})"
