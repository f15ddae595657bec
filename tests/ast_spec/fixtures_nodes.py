"""A small test language for the node-class generator: every component form appears once
or more (children, named children, lists, optionals, tokens of several types, NTAs,
abstract types, and concrete types extended by other types).

Generated from fixtures_nodes.ast by `python -m rdsl.ast_spec.codegen`; do not edit.
Regenerate after changing the grammar (a test checks this file is up to date).
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import TYPE_CHECKING, ClassVar

from rdsl.ast_spec.grammar import Grammar, parse_grammar
from rdsl.ast_spec.node import NO_KIDS as _NO_KIDS
from rdsl.ast_spec.node import ChildSpec, List, Node, TokenSpec
from rdsl.ast_spec.node import bad_child as _bad_child
from rdsl.ast_spec.node import bind_node_classes as _bind_node_classes
from rdsl.ast_spec.node import make_list as _make_list
from rdsl.ast_spec.node import make_opt as _make_opt
from rdsl.ast_spec.source import Span

if TYPE_CHECKING:
    import fractions

_GRAMMAR_SOURCE = (
    '// A small test language for the node-class generator: every component f'
    'orm appears once\n'
    '// or more (children, named children, lists, optionals, tokens of severa'
    'l types, NTAs,\n'
    '// abstract types, and concrete types extended by other types).\n'
    '\n'
    'abstract Stmt;\n'
    'Program ::= Decl* Main:Block /Predefined:Decl*/;\n'
    'abstract Decl;\n'
    'VarDecl : Decl ::= <Name> <Type:str> [Init:Expr];\n'
    'FuncDecl : Decl ::= <Name> Param:VarDecl* Body:Block;\n'
    'Block : Stmt ::= Stmt* [Label];\n'
    'Label ::= <Name>;\n'
    'Assign : Stmt ::= <Target> Value:Expr;\n'
    'ExprStmt : Stmt ::= Expr;\n'
    '\n'
    'abstract Expr;\n'
    '/* literals */\n'
    'IntLit : Expr ::= <Value:int>;\n'
    'FloatLit : Expr ::= <Value:float>;\n'
    'BoolLit : Expr ::= <Value:bool>;\n'
    'FracLit : Expr ::= <Value:fractions.Fraction>;\n'
    'VarUse : Expr ::= <ID>;\n'
    'abstract Binary : Expr ::= Left:Expr Right:Expr;\n'
    'Add : Binary;\n'
    'Mul : Binary;\n'
    'Call : Expr ::= <Callee> Args:Expr*;\n'
    '/* a concrete type extended by another: CheckedCall adds a component aft'
    "er Call's */\n"
    'CheckedCall : Call ::= [Fallback:Expr] /Resolved:FuncDecl/;\n'
)
GRAMMAR: Grammar = parse_grammar(_GRAMMAR_SOURCE, 'fixtures_nodes.ast')


class Stmt(Node):
    """`abstract Stmt;`"""

    __slots__ = ()
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = ()
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = ()
    __ast_abstract__: ClassVar[bool] = True
    __ast_super__: ClassVar[str | None] = None

    def __init__(self, *args: object, **kwargs: object) -> None:
        raise TypeError("Stmt is abstract and cannot be instantiated")


class Program(Node):
    """`Program ::= Decl:Decl* Main:Block /Predefined:Decl*/;`"""

    __slots__ = ()
    __match_args__ = ("decl_list", "main")
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = (
        ChildSpec("Decl", "decl_list", "Decl", "list", "list"),
        ChildSpec("Main", "main", "Block", "one", "one"),
        ChildSpec("Predefined", "predefined", "Decl", "nta", "list"),
    )
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = ()
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = None

    def __init__(self, decl_list: Iterable[Decl], main: Block, *, span: Span | None = None) -> None:
        self.parent = None
        self._span = self._file = None
        if span is not None:
            self.span = span
        self._slot = None
        self._index = 0
        self._cache = None
        if not isinstance(main, Block) or main.parent is not None:
            raise _bad_child("Program", "Main", main, Block)
        main.parent = self
        main._slot = "Main"
        main._index = 1
        self._kids = (_make_list(self, decl_list, Decl, "Decl", 0), main,)

    @property
    def decl_list(self) -> List[Decl]:
        """The `Decl:Decl*` children (a `List` node)."""
        return self._kids[0]  # type: ignore[return-value]

    @property
    def main(self) -> Block:
        """The `Main:Block` child."""
        return self._kids[1]  # type: ignore[return-value]

    @main.setter
    def main(self, value: Block) -> None:
        self.set_child(1, value)


class Decl(Node):
    """`abstract Decl;`"""

    __slots__ = ()
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = ()
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = ()
    __ast_abstract__: ClassVar[bool] = True
    __ast_super__: ClassVar[str | None] = None

    def __init__(self, *args: object, **kwargs: object) -> None:
        raise TypeError("Decl is abstract and cannot be instantiated")


class VarDecl(Decl):
    """`VarDecl : Decl ::= <Name:str> <Type:str> [Init:Expr];`"""

    __slots__ = ("name", "type")
    __match_args__ = ("name", "type", "init")
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = (
        ChildSpec("Init", "init", "Expr", "opt", "opt"),
    )
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = (
        TokenSpec("Name", "name", "str"),
        TokenSpec("Type", "type", "str"),
    )
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "Decl"

    name: str
    type: str

    def __init__(
        self,
        name: str,
        type: str,
        init: Expr | None,
        *,
        span: Span | None = None,
    ) -> None:
        self.parent = None
        self._span = self._file = None
        if span is not None:
            self.span = span
        self._slot = None
        self._index = 0
        self._cache = None
        self.name = name
        self.type = type
        self._kids = (_make_opt(self, init, Expr, "Init", 0),)

    @property
    def init(self) -> Expr | None:
        """The `[Init:Expr]` child, or None."""
        kids = self._kids[0]._kids
        return kids[0] if kids else None  # type: ignore[return-value]

    @init.setter
    def init(self, value: Expr | None) -> None:
        self._kids[0].set(value)  # type: ignore[attr-defined]


class FuncDecl(Decl):
    """`FuncDecl : Decl ::= <Name:str> Param:VarDecl* Body:Block;`"""

    __slots__ = ("name",)
    __match_args__ = ("name", "param_list", "body")
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = (
        ChildSpec("Param", "param_list", "VarDecl", "list", "list"),
        ChildSpec("Body", "body", "Block", "one", "one"),
    )
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = (
        TokenSpec("Name", "name", "str"),
    )
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "Decl"

    name: str

    def __init__(
        self,
        name: str,
        param_list: Iterable[VarDecl],
        body: Block,
        *,
        span: Span | None = None,
    ) -> None:
        self.parent = None
        self._span = self._file = None
        if span is not None:
            self.span = span
        self._slot = None
        self._index = 0
        self._cache = None
        self.name = name
        if not isinstance(body, Block) or body.parent is not None:
            raise _bad_child("FuncDecl", "Body", body, Block)
        body.parent = self
        body._slot = "Body"
        body._index = 1
        self._kids = (_make_list(self, param_list, VarDecl, "Param", 0), body,)

    @property
    def param_list(self) -> List[VarDecl]:
        """The `Param:VarDecl*` children (a `List` node)."""
        return self._kids[0]  # type: ignore[return-value]

    @property
    def body(self) -> Block:
        """The `Body:Block` child."""
        return self._kids[1]  # type: ignore[return-value]

    @body.setter
    def body(self, value: Block) -> None:
        self.set_child(1, value)


class Block(Stmt):
    """`Block : Stmt ::= Stmt:Stmt* [Label:Label];`"""

    __slots__ = ()
    __match_args__ = ("stmt_list", "label")
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = (
        ChildSpec("Stmt", "stmt_list", "Stmt", "list", "list"),
        ChildSpec("Label", "label", "Label", "opt", "opt"),
    )
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = ()
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "Stmt"

    def __init__(
        self,
        stmt_list: Iterable[Stmt],
        label: Label | None,
        *,
        span: Span | None = None,
    ) -> None:
        self.parent = None
        self._span = self._file = None
        if span is not None:
            self.span = span
        self._slot = None
        self._index = 0
        self._cache = None
        self._kids = (
            _make_list(self, stmt_list, Stmt, "Stmt", 0),
            _make_opt(self, label, Label, "Label", 1),
        )

    @property
    def stmt_list(self) -> List[Stmt]:
        """The `Stmt:Stmt*` children (a `List` node)."""
        return self._kids[0]  # type: ignore[return-value]

    @property
    def label(self) -> Label | None:
        """The `[Label:Label]` child, or None."""
        kids = self._kids[1]._kids
        return kids[0] if kids else None  # type: ignore[return-value]

    @label.setter
    def label(self, value: Label | None) -> None:
        self._kids[1].set(value)  # type: ignore[attr-defined]


class Label(Node):
    """`Label ::= <Name:str>;`"""

    __slots__ = ("name",)
    __match_args__ = ("name",)
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = ()
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = (
        TokenSpec("Name", "name", "str"),
    )
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = None

    name: str

    def __init__(self, name: str, *, span: Span | None = None) -> None:
        self.parent = None
        self._span = self._file = None
        if span is not None:
            self.span = span
        self._slot = None
        self._index = 0
        self._cache = None
        self.name = name
        self._kids = _NO_KIDS


class Assign(Stmt):
    """`Assign : Stmt ::= <Target:str> Value:Expr;`"""

    __slots__ = ("target",)
    __match_args__ = ("target", "value")
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = (
        ChildSpec("Value", "value", "Expr", "one", "one"),
    )
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = (
        TokenSpec("Target", "target", "str"),
    )
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "Stmt"

    target: str

    def __init__(self, target: str, value: Expr, *, span: Span | None = None) -> None:
        self.parent = None
        self._span = self._file = None
        if span is not None:
            self.span = span
        self._slot = None
        self._index = 0
        self._cache = None
        self.target = target
        if not isinstance(value, Expr) or value.parent is not None:
            raise _bad_child("Assign", "Value", value, Expr)
        value.parent = self
        value._slot = "Value"
        value._index = 0
        self._kids = (value,)

    @property
    def value(self) -> Expr:
        """The `Value:Expr` child."""
        return self._kids[0]  # type: ignore[return-value]

    @value.setter
    def value(self, value: Expr) -> None:
        self.set_child(0, value)


class ExprStmt(Stmt):
    """`ExprStmt : Stmt ::= Expr:Expr;`"""

    __slots__ = ()
    __match_args__ = ("expr",)
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = (
        ChildSpec("Expr", "expr", "Expr", "one", "one"),
    )
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = ()
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "Stmt"

    def __init__(self, expr: Expr, *, span: Span | None = None) -> None:
        self.parent = None
        self._span = self._file = None
        if span is not None:
            self.span = span
        self._slot = None
        self._index = 0
        self._cache = None
        if not isinstance(expr, Expr) or expr.parent is not None:
            raise _bad_child("ExprStmt", "Expr", expr, Expr)
        expr.parent = self
        expr._slot = "Expr"
        expr._index = 0
        self._kids = (expr,)

    @property
    def expr(self) -> Expr:
        """The `Expr:Expr` child."""
        return self._kids[0]  # type: ignore[return-value]

    @expr.setter
    def expr(self, value: Expr) -> None:
        self.set_child(0, value)


class Expr(Node):
    """`abstract Expr;`"""

    __slots__ = ()
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = ()
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = ()
    __ast_abstract__: ClassVar[bool] = True
    __ast_super__: ClassVar[str | None] = None

    def __init__(self, *args: object, **kwargs: object) -> None:
        raise TypeError("Expr is abstract and cannot be instantiated")


class IntLit(Expr):
    """literals

    `IntLit : Expr ::= <Value:int>;`
    """

    __slots__ = ("value",)
    __match_args__ = ("value",)
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = ()
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = (
        TokenSpec("Value", "value", "int"),
    )
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "Expr"

    value: int

    def __init__(self, value: int, *, span: Span | None = None) -> None:
        self.parent = None
        self._span = self._file = None
        if span is not None:
            self.span = span
        self._slot = None
        self._index = 0
        self._cache = None
        self.value = value
        self._kids = _NO_KIDS


class FloatLit(Expr):
    """`FloatLit : Expr ::= <Value:float>;`"""

    __slots__ = ("value",)
    __match_args__ = ("value",)
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = ()
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = (
        TokenSpec("Value", "value", "float"),
    )
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "Expr"

    value: float

    def __init__(self, value: float, *, span: Span | None = None) -> None:
        self.parent = None
        self._span = self._file = None
        if span is not None:
            self.span = span
        self._slot = None
        self._index = 0
        self._cache = None
        self.value = value
        self._kids = _NO_KIDS


class BoolLit(Expr):
    """`BoolLit : Expr ::= <Value:bool>;`"""

    __slots__ = ("value",)
    __match_args__ = ("value",)
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = ()
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = (
        TokenSpec("Value", "value", "bool"),
    )
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "Expr"

    value: bool

    def __init__(self, value: bool, *, span: Span | None = None) -> None:
        self.parent = None
        self._span = self._file = None
        if span is not None:
            self.span = span
        self._slot = None
        self._index = 0
        self._cache = None
        self.value = value
        self._kids = _NO_KIDS


class FracLit(Expr):
    """`FracLit : Expr ::= <Value:fractions.Fraction>;`"""

    __slots__ = ("value",)
    __match_args__ = ("value",)
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = ()
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = (
        TokenSpec("Value", "value", "fractions.Fraction"),
    )
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "Expr"

    value: fractions.Fraction

    def __init__(self, value: fractions.Fraction, *, span: Span | None = None) -> None:
        self.parent = None
        self._span = self._file = None
        if span is not None:
            self.span = span
        self._slot = None
        self._index = 0
        self._cache = None
        self.value = value
        self._kids = _NO_KIDS


class VarUse(Expr):
    """`VarUse : Expr ::= <ID:str>;`"""

    __slots__ = ("id",)
    __match_args__ = ("id",)
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = ()
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = (
        TokenSpec("ID", "id", "str"),
    )
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "Expr"

    id: str

    def __init__(self, id: str, *, span: Span | None = None) -> None:
        self.parent = None
        self._span = self._file = None
        if span is not None:
            self.span = span
        self._slot = None
        self._index = 0
        self._cache = None
        self.id = id
        self._kids = _NO_KIDS


class Binary(Expr):
    """`abstract Binary : Expr ::= Left:Expr Right:Expr;`"""

    __slots__ = ()
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = (
        ChildSpec("Left", "left", "Expr", "one", "one"),
        ChildSpec("Right", "right", "Expr", "one", "one"),
    )
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = ()
    __ast_abstract__: ClassVar[bool] = True
    __ast_super__: ClassVar[str | None] = "Expr"

    def __init__(self, *args: object, **kwargs: object) -> None:
        raise TypeError("Binary is abstract and cannot be instantiated")

    @property
    def left(self) -> Expr:
        """The `Left:Expr` child."""
        return self._kids[0]  # type: ignore[return-value]

    @left.setter
    def left(self, value: Expr) -> None:
        self.set_child(0, value)

    @property
    def right(self) -> Expr:
        """The `Right:Expr` child."""
        return self._kids[1]  # type: ignore[return-value]

    @right.setter
    def right(self, value: Expr) -> None:
        self.set_child(1, value)


class Add(Binary):
    """`Add : Binary;`"""

    __slots__ = ()
    __match_args__ = ("left", "right")
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = (
        ChildSpec("Left", "left", "Expr", "one", "one"),
        ChildSpec("Right", "right", "Expr", "one", "one"),
    )
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = ()
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "Binary"

    def __init__(self, left: Expr, right: Expr, *, span: Span | None = None) -> None:
        self.parent = None
        self._span = self._file = None
        if span is not None:
            self.span = span
        self._slot = None
        self._index = 0
        self._cache = None
        if not isinstance(left, Expr) or left.parent is not None:
            raise _bad_child("Add", "Left", left, Expr)
        left.parent = self
        left._slot = "Left"
        left._index = 0
        if not isinstance(right, Expr) or right.parent is not None:
            raise _bad_child("Add", "Right", right, Expr)
        right.parent = self
        right._slot = "Right"
        right._index = 1
        self._kids = (left, right,)


class Mul(Binary):
    """`Mul : Binary;`"""

    __slots__ = ()
    __match_args__ = ("left", "right")
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = (
        ChildSpec("Left", "left", "Expr", "one", "one"),
        ChildSpec("Right", "right", "Expr", "one", "one"),
    )
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = ()
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "Binary"

    def __init__(self, left: Expr, right: Expr, *, span: Span | None = None) -> None:
        self.parent = None
        self._span = self._file = None
        if span is not None:
            self.span = span
        self._slot = None
        self._index = 0
        self._cache = None
        if not isinstance(left, Expr) or left.parent is not None:
            raise _bad_child("Mul", "Left", left, Expr)
        left.parent = self
        left._slot = "Left"
        left._index = 0
        if not isinstance(right, Expr) or right.parent is not None:
            raise _bad_child("Mul", "Right", right, Expr)
        right.parent = self
        right._slot = "Right"
        right._index = 1
        self._kids = (left, right,)


class Call(Expr):
    """`Call : Expr ::= <Callee:str> Args:Expr*;`"""

    __slots__ = ("callee",)
    __match_args__ = ("callee", "args_list")
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = (
        ChildSpec("Args", "args_list", "Expr", "list", "list"),
    )
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = (
        TokenSpec("Callee", "callee", "str"),
    )
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "Expr"

    callee: str

    def __init__(self, callee: str, args_list: Iterable[Expr], *, span: Span | None = None) -> None:
        self.parent = None
        self._span = self._file = None
        if span is not None:
            self.span = span
        self._slot = None
        self._index = 0
        self._cache = None
        self.callee = callee
        self._kids = (_make_list(self, args_list, Expr, "Args", 0),)

    @property
    def args_list(self) -> List[Expr]:
        """The `Args:Expr*` children (a `List` node)."""
        return self._kids[0]  # type: ignore[return-value]


class CheckedCall(Call):
    """a concrete type extended by another: CheckedCall adds a component after Call's

    `CheckedCall : Call ::= [Fallback:Expr] /Resolved:FuncDecl/;`
    """

    __slots__ = ()
    __match_args__ = ("callee", "args_list", "fallback")
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = (
        ChildSpec("Args", "args_list", "Expr", "list", "list"),
        ChildSpec("Fallback", "fallback", "Expr", "opt", "opt"),
        ChildSpec("Resolved", "resolved", "FuncDecl", "nta", "one"),
    )
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = (
        TokenSpec("Callee", "callee", "str"),
    )
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "Call"

    def __init__(
        self,
        callee: str,
        args_list: Iterable[Expr],
        fallback: Expr | None,
        *,
        span: Span | None = None,
    ) -> None:
        self.parent = None
        self._span = self._file = None
        if span is not None:
            self.span = span
        self._slot = None
        self._index = 0
        self._cache = None
        self.callee = callee
        self._kids = (
            _make_list(self, args_list, Expr, "Args", 0),
            _make_opt(self, fallback, Expr, "Fallback", 1),
        )

    @property
    def fallback(self) -> Expr | None:
        """The `[Fallback:Expr]` child, or None."""
        kids = self._kids[1]._kids
        return kids[0] if kids else None  # type: ignore[return-value]

    @fallback.setter
    def fallback(self, value: Expr | None) -> None:
        self._kids[1].set(value)  # type: ignore[attr-defined]


NODE_CLASSES: dict[str, type[Node]] = {
    "Stmt": Stmt,
    "Program": Program,
    "Decl": Decl,
    "VarDecl": VarDecl,
    "FuncDecl": FuncDecl,
    "Block": Block,
    "Label": Label,
    "Assign": Assign,
    "ExprStmt": ExprStmt,
    "Expr": Expr,
    "IntLit": IntLit,
    "FloatLit": FloatLit,
    "BoolLit": BoolLit,
    "FracLit": FracLit,
    "VarUse": VarUse,
    "Binary": Binary,
    "Add": Add,
    "Mul": Mul,
    "Call": Call,
    "CheckedCall": CheckedCall,
}
_bind_node_classes(NODE_CLASSES)
