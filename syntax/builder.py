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

The one error the grammar lets through on purpose, a chained comparison `a < b < c`, is
collected in `diagnostics`; the parser then reports it and returns no tree.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from typing import Any, Final

from rdsl.ast_spec import rdsl_nodes as ast
from rdsl.ast_spec.node import Node, copy_span, end_of, place, place_over, start_of
from rdsl.ast_spec.source import Diagnostic, Span, error
from rdsl.syntax.lexer import Token, is_int_text

#: Binary operators by token type: (precedence, node class); higher binds tighter
#: (docs/language.md A2, B1). All are left-associative except the comparisons
#: (`COMPARISON`), which do not associate: `a < b < c` is `chained-comparison`.
PRECEDENCE: Final[dict[str, tuple[int, type[ast.Binary]]]] = {
    "OR": (1, ast.Or),
    "AND": (2, ast.And),
    "EQEQ": (3, ast.Eq),
    "NE": (3, ast.Ne),
    "LT": (3, ast.Lt),
    "LE": (3, ast.Le),
    "GT": (3, ast.Gt),
    "GE": (3, ast.Ge),
    "COMPOSE": (4, ast.Compose),
    "PLUS": (5, ast.Add),
    "MINUS": (5, ast.Sub),
    "STAR": (6, ast.Mul),
    "SLASH": (6, ast.Div),
}
#: The precedence level of the non-associative comparisons.
COMPARISON: Final = 3
#: The token types of the comparisons.
_COMPARISONS: Final = frozenset(t for t, (level, _) in PRECEDENCE.items() if level == COMPARISON)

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
        self.diagnostics: list[Diagnostic] = []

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
        if first.__class__ is Token:
            line, col = first.line, first.column
        else:
            line, col = start_of(first)  # type: ignore[arg-type]
        if last.__class__ is Token:
            end_line, end_col = last.end_line, last.end_column
        else:
            end_line, end_col = end_of(last)  # type: ignore[arg-type]
        return Span(self.filename, line, col, end_line, end_col)

    def put(self, node: Node, first: Token | Node, last: Token | Node) -> None:
        """Give `node` the span from the start of `first` to the end of `last` (`span_of`
        without building a `Span`)."""
        if first.__class__ is Token:
            line, col = first.line, first.column
        else:
            line, col = start_of(first)  # type: ignore[arg-type]
        if last.__class__ is Token:
            end_line, end_col = last.end_line, last.end_column
        else:
            end_line, end_col = end_of(last)  # type: ignore[arg-type]
        place(node, self.filename, line, col, end_line, end_col)

    def put_point(self, node: Node, tok: Token) -> None:
        """Give `node` the empty span at the start of `tok` (`point_at`, without a `Span`)."""
        place(node, self.filename, tok.line, tok.column, tok.line, tok.column)

    def point_after(self, tok: Token) -> Span:
        return Span(self.filename, tok.end_line, tok.end_column, tok.end_line, tok.end_column)

    def point_after_node(self, node: Node) -> Span:
        end_line, end_col = end_of(node)
        return Span(self.filename, end_line, end_col, end_line, end_col)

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
    def place_items(node: Node, items: Sequence[Node], where: Span) -> None:
        """Give a `List` node the span of its items (from the first to the last), or `where`
        if it has none: `items_span` without building a `Span`."""
        if not items:
            node.span = where
        elif len(items) == 1:
            copy_span(node, items[0])
        else:
            place_over(node, items[0], items[-1])

    def place_items_after(self, node: Node, items: Sequence[Node], tok: Token) -> None:
        """`place_items` with, for no items, the point right after `tok`."""
        if items:
            self.place_items(node, items, None)  # type: ignore[arg-type]
        else:
            node.span = self.point_after(tok)

    @staticmethod
    def set_opt_span(node: Node, index: int, where: Span) -> None:
        """Give the `Opt` child `index` of `node` the span of its value, or `where`."""
        opt = node._kids[index]  # (not `children()`: that copies the list, twice a call)
        value = opt._kids
        if value:
            copy_span(opt, value[0])
        else:
            opt.span = where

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
        self.place_items(program.stmt_list, stmts, end)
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

    def p_component_type(self, s: Values) -> ast.ComponentTypeUse:  # NAME
        tok: Token = s[0]
        span = self.tok_span(tok)
        return ast.ComponentTypeUse(tok.value, ast.CompUse(tok.value, span=span), span=span)

    def p_jvector_type(self, s: Values) -> ast.JVectorTypeUse:  # JVECTOR < NAME >
        keyword, _, name, closer = s
        return ast.JVectorTypeUse(keyword.value,
                                  ast.CompUse(name.value, span=self.tok_span(name)),
                                  span=self.span_of(keyword, closer))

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
        node = ast.CallStmt(call)
        copy_span(node, call)
        return node

    def p_return_stmt(self, s: Values) -> ast.Return:  # RETURN expr
        return ast.Return(s[1], span=self.span_of(s[0], s[1]))

    def p_sync(self, s: Values) -> ast.Sync:  # SYNC [ names ]
        names: list[Token] = s[2]
        comps = [ast.CompUse(n.value, span=self.tok_span(n)) for n in names]
        node = ast.Sync(comps, span=self.span_of(s[0], s[3]))
        self.place_items_after(node.component_list, comps, s[1])
        return node

    def comp_list(self, names: list[Token]) -> list[ast.CompUse]:
        """The `CompUse` of each name of a component list (`sync`, `together`)."""
        return [ast.CompUse(n.value, span=self.tok_span(n)) for n in names]

    def p_sync_all(self, s: Values) -> ast.SyncAll:  # SYNC
        return ast.SyncAll(span=self.tok_span(s[0]))

    def p_sync_after(self, s: Values) -> ast.SyncAfter:  # SYNC [ names ] AFTER [ names ]
        held = self.comp_list(s[2])
        after = self.comp_list(s[6])
        node = ast.SyncAfter(held, after, span=self.span_of(s[0], s[7]))
        self.place_items_after(node.component_list, held, s[1])
        self.place_items_after(node.after_list, after, s[5])
        return node

    def p_if_then(self, s: Values) -> ast.If:  # IF expr block
        keyword, cond, then = s
        node = ast.If(cond, then, None, span=self.span_of(keyword, then))
        self.set_opt_span(node, 2, self.point_after_node(then))
        return node

    def p_if_else(self, s: Values) -> ast.If:  # IF expr block ELSE block
        keyword, cond, then, _, other = s
        node = ast.If(cond, then, other, span=self.span_of(keyword, other))
        self.set_opt_span(node, 2, other.span)
        return node

    def p_if_else_if(self, s: Values) -> ast.If:  # IF expr block ELSE if_stmt
        keyword, cond, then, _, chain = s
        other = ast.Block([chain], span=chain.span)
        other.stmt_list.span = chain.span
        node = ast.If(cond, then, other, span=self.span_of(keyword, chain))
        self.set_opt_span(node, 2, chain.span)
        return node

    def p_while_stmt(self, s: Values) -> ast.While:  # WHILE expr block
        keyword, cond, body = s
        return ast.While(cond, body, span=self.span_of(keyword, body))

    def p_follows(self, s: Values) -> ast.Follows:  # NAME FOLLOWS NAME block
        follower, _, master, body = s
        return ast.Follows(ast.CompUse(follower.value, span=self.tok_span(follower)),
                           ast.CompUse(master.value, span=self.tok_span(master)), body,
                           span=self.span_of(follower, body))

    def p_together(self, s: Values) -> ast.Together:  # TOGETHER [ names ] block
        comps = self.comp_list(s[2])
        node = ast.Together(comps, s[4], span=self.span_of(s[0], s[4]))
        self.place_items_after(node.component_list, comps, s[1])
        return node

    def p_abstract_comp(self, s: Values) -> ast.AbstractComp:  # ABSTRACT NAME
        keyword, name = s
        return ast.AbstractComp(ast.CompUse(name.value, span=self.tok_span(name)),
                                span=self.span_of(keyword, name))

    def p_abstract_func(self, s: Values) -> ast.AbstractFunc:
        # ABSTRACT type NAME . NAME ( params )
        keyword, return_type, recv, _, name, lpar, params, rpar = s
        receiver = ast.CompUse(recv.value, span=self.tok_span(recv))
        node = ast.AbstractFunc(return_type, receiver, name.value, params,
                                span=self.span_of(keyword, rpar))
        self.place_items_after(node.param_list, params, lpar)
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
        self.place_items_after(node.param_list, params, lpar)
        self.set_opt_span(node, 1, self.point_at(name))
        return node

    def p_method_decl(self, s: Values) -> ast.FuncDecl:  # type NAME . NAME ( params ) block
        return_type, recv, _, name, lpar, params, _, body = s
        receiver = ast.CompUse(recv.value, span=self.tok_span(recv))
        node = ast.FuncDecl(return_type, receiver, name.value, params, body,
                            span=self.span_of(return_type, body))
        self.place_items_after(node.param_list, params, lpar)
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

    # A chain keeps an operator's token type (an interned string) rather than the token:
    # the tokens of a million-term sum would take some 200 MB until the expression ends.
    # Only comparisons keep their token, for the position of `chained-comparison`.

    @staticmethod
    def p_chain_first(s: Values) -> list[Any]:  # operand op operand
        op: Token = s[1]
        if op.type not in _COMPARISONS:
            s[1] = op.type
        return s

    @staticmethod
    def p_chain_more(s: Values) -> list[Any]:  # chain op operand
        chain: list[Any] = s[0]
        op: Token = s[1]
        chain.append(op if op.type in _COMPARISONS else op.type)
        chain.append(s[2])
        return chain

    def p_expr(self, s: Values) -> ast.Expr:
        """Group a chain `a op b op c ...` by precedence, left-associatively."""
        chain: list[Any] = s[0]
        operands: list[ast.Expr] = [chain[0]]
        operators: list[tuple[int, type[ast.Binary]]] = []
        previous_comparison: Token | None = None  # the last comparison at this level
        for k in range(1, len(chain), 2):
            op: Token | str = chain[k]
            entry = PRECEDENCE[op if isinstance(op, str) else op.type]
            if entry[0] < COMPARISON:
                previous_comparison = None
            elif entry[0] == COMPARISON:
                assert isinstance(op, Token)
                if previous_comparison is not None:
                    self._chained(previous_comparison, op)
                previous_comparison = op
            while operators and operators[-1][0] >= entry[0]:
                self._reduce(operands, operators.pop()[1])
            operators.append(entry)
            operands.append(chain[k + 1])
        while operators:
            self._reduce(operands, operators.pop()[1])
        return operands[0]

    def _chained(self, first: Token, second: Token) -> None:
        """`a < b < c`: comparisons do not associate (B1); the fix is `&&`."""
        self.diagnostics.append(error(
            self.tok_span(second), "chained-comparison",
            f"comparisons do not chain: '{first.value}' and then '{second.value}' at the "
            f"same level; write 'a {first.value} b && b {second.value} c', or parenthesise",
            "rdsl reads a < b < c neither as (a < b) < c nor as a < b && b < c"))

    def _reduce(self, operands: list[ast.Expr], cls: type[ast.Binary]) -> None:
        right = operands.pop()
        left = operands.pop()
        node: ast.Binary = cls(left, right)
        place_over(node, left, right)
        operands.append(node)

    def p_neg(self, s: Values) -> ast.Neg:  # MINUS operand
        node = ast.Neg(s[1])
        self.put(node, s[0], s[1])
        return node

    def p_not(self, s: Values) -> ast.Not:  # BANG operand
        return ast.Not(s[1], span=self.span_of(s[0], s[1]))

    def p_string(self, s: Values) -> ast.StringLit:
        tok: Token = s[0]
        return ast.StringLit(tok.value, span=self.tok_span(tok))

    def p_boolean(self, s: Values) -> ast.BoolLit:
        tok: Token = s[0]
        return ast.BoolLit(tok.value == "true", span=self.tok_span(tok))

    def p_name_field(self, s: Values) -> ast.Field:  # NAME . NAME
        target, _, name = s
        var = ast.VarUse(target.value, span=self.tok_span(target))
        return ast.Field(var, name.value, span=self.span_of(target, name))

    def p_field(self, s: Values) -> ast.Field:  # postfix . NAME
        target, _, name = s
        return ast.Field(target, name.value, span=self.span_of(target, name))

    def p_var(self, s: Values) -> ast.VarUse:
        tok: Token = s[0]
        return ast.VarUse(tok.value, span=self.tok_span(tok))

    def p_paren(self, s: Values) -> ast.Expr:  # ( expr )
        expr: ast.Expr = s[1]
        expr.span = self.span_of(s[0], s[2])
        return expr

    def p_number(self, s: Values) -> ast.NumLit:
        tok: Token = s[0]
        value = tok.value
        node = ast.NumLit(value, is_int_text(value), "")
        place(node, self.filename, tok.line, tok.column, tok.end_line, tok.end_column)
        return node

    def p_number_unit(self, s: Values) -> ast.NumLit:
        tok, unit = s
        return ast.NumLit(tok.value, is_int_text(tok.value), unit.value,
                          span=self.span_of(tok, unit))

    def p_neg_number(self, s: Values) -> ast.Neg:  # MINUS NUMBER
        node = ast.Neg(self.p_number(s[1:]))
        self.put(node, s[0], s[1])
        return node

    def p_neg_number_unit(self, s: Values) -> ast.Neg:  # MINUS NUMBER UNIT
        return ast.Neg(self.p_number_unit(s[1:]), span=self.span_of(s[0], s[2]))

    def p_call(self, s: Values) -> ast.Call:  # NAME ( args )
        name, lpar, args, rpar = s
        node = ast.Call(None, name.value, args, None)
        self.put(node, name, rpar)
        self.place_items_after(node.arg_list, args, lpar)
        kids = node._kids  # the two empty `Opt`s: the point at the name
        self.put_point(kids[0], name)
        self.put_point(kids[2], name)
        return node

    def p_method_call(self, s: Values) -> ast.Call:  # NAME . NAME ( args )
        recv, _, name, lpar, args, rpar = s
        receiver = ast.CompUse(recv.value)
        self.put(receiver, recv, recv)
        node = ast.Call(receiver, name.value, args, None)
        self.put(node, recv, rpar)
        self.place_items_after(node.arg_list, args, lpar)
        kids = node._kids
        copy_span(kids[0], receiver)  # the `Opt` of the receiver: its span
        self.put_point(kids[2], recv)  # the empty one: the point at the receiver
        return node

    def p_receiver_call(self, s: Values) -> ast.Call:  # postfix . NAME ( args )
        target, _, name, lpar, args, rpar = s
        node = ast.Call(None, name.value, args, target, span=self.span_of(target, rpar))
        self.place_items_after(node.arg_list, args, lpar)
        assert target.span is not None
        start = Span(self.filename, target.span.line, target.span.col, target.span.line,
                     target.span.col)
        self.set_opt_span(node, 0, start)
        self.set_opt_span(node, 2, target.span)
        return node

    def p_cvector(self, s: Values) -> ast.CVectorLit:  # [ elements ]
        node = ast.CVectorLit(s[1])
        self.put(node, s[0], s[2])
        self.place_items_after(node.element_list, s[1], s[0])
        return node

    def p_jvector(self, s: Values) -> ast.JVectorLit:  # < jelements >
        node = ast.JVectorLit(s[1])
        self.put(node, s[0], s[2])
        self.place_items_after(node.element_list, s[1], s[0])
        return node

    def p_scale(self, s: Values) -> ast.ScaleLit:
        return ast.ScaleLit(s[1], span=self.span_of(s[0], s[1]))

    def p_translate(self, s: Values) -> ast.TranslateLit:
        return ast.TranslateLit(s[1], span=self.span_of(s[0], s[1]))

    def p_rotate(self, s: Values) -> ast.RotateLit:
        node: ast.RotateLit = _ROTATIONS[s[0].value](s[1], span=self.span_of(s[0], s[1]))
        return node

    def p_pose(self, s: Values) -> ast.PoseLit:
        return ast.PoseLit(s[1], span=self.span_of(s[0], s[1]))

    def p_mirror(self, s: Values) -> ast.MirrorLit:
        node: ast.MirrorLit = _MIRRORS[s[0].value](span=self.tok_span(s[0]))
        return node
