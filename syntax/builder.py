"""The AST builder: one method per named production of `rdsl.lark`, called by the parser at
each reduction with the production's values (tokens for terminals, the built values for
nonterminals), returning the AST node (`rdsl_nodes`) or helper value for it. The AST is so
built during parsing, with no parse tree in between.

Spans: every node covers the text from its first to its last token (a parenthesised
expression includes its parentheses); a `List` or `Opt` covers its elements, or is the
zero-width point where they would be when empty; `Program` covers the whole file.

Binary operators arrive as a flat chain `[operand, op, operand, op, ...]` (an expression
without operators is just its operand) and are grouped by
`PRECEDENCE` with an explicit operator stack (never recursion: a 100,000-term sum is fine).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any, Final

from rdsl.ast_spec import rdsl_nodes as ast
from rdsl.ast_spec.node import Node
from rdsl.ast_spec.source import Span
from rdsl.syntax.lexer import Token, is_int_text

#: Binary operators by token type: (precedence, node class); higher binds tighter, all are
#: left-associative (docs/language.md A2).
PRECEDENCE: Final[dict[str, tuple[int, type[ast.Binary]]]] = {
    "COMPOSE": (1, ast.Compose),
    "PLUS": (2, ast.Add),
    "MINUS": (2, ast.Sub),
    "STAR": (3, ast.Mul),
    "SLASH": (3, ast.Div),
}

_ROTATIONS: Final[dict[str, type[ast.RotateLit]]] = {
    "RotateX": ast.RotateXLit, "RotateY": ast.RotateYLit, "RotateZ": ast.RotateZLit}
_MIRRORS: Final[dict[str, type[ast.MirrorLit]]] = {
    "MirrorX": ast.MirrorXLit, "MirrorY": ast.MirrorYLit, "MirrorZ": ast.MirrorZLit}

Values = list[Any]


class Builder:
    """The production methods for one source file (spans need its name)."""

    def __init__(self, filename: str, text: str) -> None:
        self.filename = filename
        self.text = text

    def callback(self, name: str) -> Callable[[Values], Any]:
        """The method building production `name` (a rule name or alias of `rdsl.lark`)."""
        method = getattr(self, "p_" + name, None)
        if method is None:
            raise LookupError(f"builder has no method for production '{name}'")
        return method

    # ------------------------------------------------------------------ spans

    def tok_span(self, tok: Token) -> Span:
        return Span(self.filename, tok.line, tok.column, tok.end_line, tok.end_column)

    def span_of(self, first: Token | Node, last: Token | Node) -> Span:
        """From the start of `first` to the end of `last`."""
        if isinstance(first, Token):
            line, col = first.line, first.column
        else:
            assert first.span is not None
            line, col = first.span.line, first.span.col
        if isinstance(last, Token):
            end_line, end_col = last.end_line, last.end_column
        else:
            assert last.span is not None
            end_line, end_col = last.span.end_line, last.span.end_col
        return Span(self.filename, line, col, end_line, end_col)

    def point_after(self, tok: Token) -> Span:
        return Span(self.filename, tok.end_line, tok.end_column, tok.end_line, tok.end_column)

    def point_at(self, tok: Token) -> Span:
        return Span(self.filename, tok.line, tok.column, tok.line, tok.column)

    def items_span(self, items: Sequence[Node], where: Span) -> Span:
        """The span of a list of nodes: from the first to the last (the element's own span
        when there is one: spans are immutable values), or `where` if empty."""
        if not items:
            return where
        first = items[0].span
        if len(items) == 1:
            assert first is not None
            return first
        last = items[-1].span
        assert first is not None and last is not None
        return Span(self.filename, first.line, first.col, last.end_line, last.end_col)

    @staticmethod
    def set_opt_span(node: Node, index: int, where: Span) -> None:
        """Give the `Opt` child `index` of `node` the span of its value, or `where`."""
        opt = node.children()[index]
        value = opt.children()
        opt.span = value[0].span if value else where

    # ------------------------------------------------------------------ lists

    @staticmethod
    def p_list_empty(s: Values) -> list[Any]:
        return []

    @staticmethod
    def p_list_one(s: Values) -> list[Any]:
        return [s[0]]

    @staticmethod
    def p_list_more(s: Values) -> list[Any]:  # list COMMA item
        items: list[Any] = s[0]
        items.append(s[2])
        return items

    @staticmethod
    def p_list_append(s: Values) -> list[Any]:  # list item
        items: list[Any] = s[0]
        items.append(s[1])
        return items

    # ------------------------------------------------------------------ statements

    def p_program(self, s: Values) -> ast.Program:
        stmts: list[ast.Stmt] = s[0]
        lines = self.text.splitlines() or [""]
        end = Span(self.filename, len(lines), len(lines[-1]) + 1, len(lines),
                   len(lines[-1]) + 1)
        whole = Span(self.filename, 1, 1, end.end_line, end.end_col)
        program = ast.Program(stmts, span=whole)
        program.stmt_list.span = self.items_span(stmts, end)
        return program

    def p_block(self, s: Values) -> ast.Block:  # _NL _INDENT stmts _DEDENT
        stmts: list[ast.Stmt] = s[2]
        span = self.items_span(stmts, self.point_at(s[1]))
        block = ast.Block(stmts, span=span)
        block.stmt_list.span = span
        return block

    @staticmethod
    def p_simple_stmt(s: Values) -> ast.Stmt:  # stmt _NL
        stmt: ast.Stmt = s[0]
        return stmt

    def p_type_use(self, s: Values) -> ast.TypeUse:
        tok: Token = s[0]
        return ast.TypeUse(tok.value, span=self.tok_span(tok))

    def p_var_decl(self, s: Values) -> ast.VarDecl:  # type NAME
        type_use, name = s
        node = ast.VarDecl(type_use, name.value, None, span=self.span_of(type_use, name))
        self.set_opt_span(node, 1, self.point_after(name))
        return node

    def p_var_decl_init(self, s: Values) -> ast.VarDecl:  # type NAME = expr
        type_use, name, _, init = s
        node = ast.VarDecl(type_use, name.value, init, span=self.span_of(type_use, init))
        self.set_opt_span(node, 1, init.span)
        return node

    def p_assign(self, s: Values) -> ast.Assign:  # NAME = expr
        name, _, expr = s
        target = ast.VarUse(name.value, span=self.tok_span(name))
        return ast.Assign(target, expr, span=self.span_of(name, expr))

    def p_call_stmt(self, s: Values) -> ast.CallStmt:
        call: ast.Call = s[0]
        return ast.CallStmt(call, span=call.span)

    def p_return_stmt(self, s: Values) -> ast.Return:  # RETURN expr
        return ast.Return(s[1], span=self.span_of(s[0], s[1]))

    def p_sync(self, s: Values) -> ast.Sync:  # SYNC [ names ]
        names: list[Token] = s[2]
        comps = [ast.CompUse(n.value, span=self.tok_span(n)) for n in names]
        node = ast.Sync(comps, span=self.span_of(s[0], s[3]))
        node.component_list.span = self.items_span(comps, self.point_after(s[1]))
        return node

    def p_is_stmt(self, s: Values) -> ast.IsStmt:  # NAME IS NAME
        sub, _, sup = s
        return ast.IsStmt(ast.CompUse(sub.value, span=self.tok_span(sub)),
                          ast.CompUse(sup.value, span=self.tok_span(sup)),
                          span=self.span_of(sub, sup))

    def p_func_decl(self, s: Values) -> ast.FuncDecl:  # type NAME ( params ) block
        return_type, name, lpar, params, _, body = s
        node = ast.FuncDecl(return_type, None, name.value, params, body,
                            span=self.span_of(return_type, body))
        node.param_list.span = self.items_span(params, self.point_after(lpar))
        self.set_opt_span(node, 1, self.point_at(name))
        return node

    def p_method_decl(self, s: Values) -> ast.FuncDecl:  # type NAME . NAME ( params ) block
        return_type, recv, _, name, lpar, params, _, body = s
        receiver = ast.CompUse(recv.value, span=self.tok_span(recv))
        node = ast.FuncDecl(return_type, receiver, name.value, params, body,
                            span=self.span_of(return_type, body))
        node.param_list.span = self.items_span(params, self.point_after(lpar))
        self.set_opt_span(node, 1, self.point_at(recv))
        return node

    def p_param(self, s: Values) -> ast.Param:  # type NAME
        type_use, name = s
        return ast.Param(type_use, name.value, span=self.span_of(type_use, name))

    def p_repeat_forever(self, s: Values) -> ast.Repeat:  # REPEAT block
        keyword, body = s
        node = ast.Repeat(None, body, span=self.span_of(keyword, body))
        self.set_opt_span(node, 0, self.point_after(keyword))
        return node

    def p_repeat_count(self, s: Values) -> ast.Repeat:  # REPEAT ( expr ) block
        keyword, _, count, _, body = s
        node = ast.Repeat(count, body, span=self.span_of(keyword, body))
        self.set_opt_span(node, 0, count.span)
        return node

    def p_transform_keyword_block(self, s: Values) -> ast.TransformBlock:
        keyword, expr, body = s
        return ast.TransformBlock(expr, body, True, span=self.span_of(keyword, body))

    def p_transform_literal_block(self, s: Values) -> ast.TransformBlock:
        literal, body = s
        return ast.TransformBlock(literal, body, False, span=self.span_of(literal, body))

    # ------------------------------------------------------------------ expressions

    @staticmethod
    def p_chain_first(s: Values) -> list[Any]:  # operand op operand
        return s

    @staticmethod
    def p_chain_more(s: Values) -> list[Any]:  # chain op operand
        chain: list[Any] = s[0]
        chain.append(s[1])
        chain.append(s[2])
        return chain

    def p_expr(self, s: Values) -> ast.Expr:
        """Group a chain `a op b op c ...` by precedence, left-associatively."""
        chain: list[Any] = s[0]
        operands: list[ast.Expr] = [chain[0]]
        operators: list[tuple[int, type[ast.Binary]]] = []
        for k in range(1, len(chain), 2):
            entry = PRECEDENCE[chain[k].type]
            while operators and operators[-1][0] >= entry[0]:
                self._reduce(operands, operators.pop()[1])
            operators.append(entry)
            operands.append(chain[k + 1])
        while operators:
            self._reduce(operands, operators.pop()[1])
        return operands[0]

    def _reduce(self, operands: list[ast.Expr], cls: type[ast.Binary]) -> None:
        right = operands.pop()
        left = operands.pop()
        node: ast.Binary = cls(left, right, span=self.span_of(left, right))
        operands.append(node)

    def p_neg(self, s: Values) -> ast.Neg:  # MINUS operand
        return ast.Neg(s[1], span=self.span_of(s[0], s[1]))

    def p_var(self, s: Values) -> ast.VarUse:
        tok: Token = s[0]
        return ast.VarUse(tok.value, span=self.tok_span(tok))

    def p_paren(self, s: Values) -> ast.Expr:  # ( expr )
        expr: ast.Expr = s[1]
        expr.span = self.span_of(s[0], s[2])
        return expr

    def p_number(self, s: Values) -> ast.NumLit:
        tok: Token = s[0]
        return ast.NumLit(tok.value, is_int_text(tok.value), "", span=self.tok_span(tok))

    def p_number_unit(self, s: Values) -> ast.NumLit:
        tok, unit = s
        return ast.NumLit(tok.value, is_int_text(tok.value), unit.value,
                          span=self.span_of(tok, unit))

    def p_neg_number(self, s: Values) -> ast.Neg:  # MINUS NUMBER
        return ast.Neg(self.p_number(s[1:]), span=self.span_of(s[0], s[1]))

    def p_neg_number_unit(self, s: Values) -> ast.Neg:  # MINUS NUMBER UNIT
        return ast.Neg(self.p_number_unit(s[1:]), span=self.span_of(s[0], s[2]))

    def p_call(self, s: Values) -> ast.Call:  # NAME ( args )
        name, lpar, args, rpar = s
        node = ast.Call(None, name.value, args, span=self.span_of(name, rpar))
        node.arg_list.span = self.items_span(args, self.point_after(lpar))
        self.set_opt_span(node, 0, self.point_at(name))
        return node

    def p_method_call(self, s: Values) -> ast.Call:  # NAME . NAME ( args )
        recv, _, name, lpar, args, rpar = s
        receiver = ast.CompUse(recv.value, span=self.tok_span(recv))
        node = ast.Call(receiver, name.value, args, span=self.span_of(recv, rpar))
        node.arg_list.span = self.items_span(args, self.point_after(lpar))
        self.set_opt_span(node, 0, receiver.span or self.point_at(recv))
        return node

    def p_cvector(self, s: Values) -> ast.CVectorLit:  # [ elements ]
        node = ast.CVectorLit(s[1], span=self.span_of(s[0], s[2]))
        node.element_list.span = self.items_span(s[1], self.point_after(s[0]))
        return node

    def p_jvector(self, s: Values) -> ast.JVectorLit:  # < jelements >
        node = ast.JVectorLit(s[1], span=self.span_of(s[0], s[2]))
        node.element_list.span = self.items_span(s[1], self.point_after(s[0]))
        return node

    def p_scale(self, s: Values) -> ast.ScaleLit:
        return ast.ScaleLit(s[1], span=self.span_of(s[0], s[1]))

    def p_translate(self, s: Values) -> ast.TranslateLit:
        return ast.TranslateLit(s[1], span=self.span_of(s[0], s[1]))

    def p_rotate(self, s: Values) -> ast.RotateLit:
        node: ast.RotateLit = _ROTATIONS[s[0].value](s[1], span=self.span_of(s[0], s[1]))
        return node

    def p_mirror(self, s: Values) -> ast.MirrorLit:
        node: ast.MirrorLit = _MIRRORS[s[0].value](span=self.tok_span(s[0]))
        return node
