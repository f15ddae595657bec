"""PicoJava: the classic small language of RAG papers (JastAdd's example), as the second
language built with the rdsl framework. Blocks of declarations and statements, classes
with an optional superclass, variables typed by class names, and (dotted) variable uses.
The predefined type `boolean` is a nonterminal attribute of the program.

Generated from picojava.ast by `python -m rdsl.ast_spec.codegen`; do not edit.
Regenerate after changing the grammar (a test checks this file is up to date).
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import ClassVar

from rdsl.ast_spec.grammar import Grammar, parse_grammar
from rdsl.ast_spec.node import NO_KIDS as _NO_KIDS
from rdsl.ast_spec.node import ChildSpec, List, Node, TokenSpec
from rdsl.ast_spec.node import bad_child as _bad_child
from rdsl.ast_spec.node import bind_node_classes as _bind_node_classes
from rdsl.ast_spec.node import make_list as _make_list
from rdsl.ast_spec.node import make_opt as _make_opt
from rdsl.ast_spec.source import Span

_GRAMMAR_SOURCE = (
    "// PicoJava: the classic small language of RAG papers (JastAdd's example"
    '), as the second\n'
    '// language built with the rdsl framework. Blocks of declarations and st'
    'atements, classes\n'
    '// with an optional superclass, variables typed by class names, and (dot'
    'ted) variable uses.\n'
    '// The predefined type `boolean` is a nonterminal attribute of the progr'
    'am.\n'
    '\n'
    'Program ::= Block /PredefinedType:TypeDecl*/;\n'
    'Block ::= BlockStmt*;\n'
    '\n'
    'abstract BlockStmt;\n'
    'abstract Stmt : BlockStmt;\n'
    'abstract Decl : BlockStmt ::= <Name>;\n'
    'abstract TypeDecl : Decl;\n'
    'ClassDecl : TypeDecl ::= [Superclass:IdUse] Body:Block;\n'
    'PrimitiveDecl : TypeDecl;\n'
    'VarDecl : Decl ::= TypeAccess:Access;\n'
    '\n'
    'AssignStmt : Stmt ::= Variable:Access Value:Exp;\n'
    'WhileStmt : Stmt ::= Condition:Exp Body:Stmt;\n'
    '\n'
    'abstract Exp;\n'
    'abstract Access : Exp;\n'
    'abstract IdUse : Access ::= <Name>;\n'
    'Use : IdUse;\n'
    'Dot : Access ::= ObjectReference:Access IdUse;\n'
    'BooleanLiteral : Exp ::= <Value>;\n'
)
GRAMMAR: Grammar = parse_grammar(_GRAMMAR_SOURCE, 'picojava.ast')


class Program(Node):
    """`Program ::= Block:Block /PredefinedType:TypeDecl*/;`"""

    __slots__ = ()
    __match_args__ = ("block",)
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = (
        ChildSpec("Block", "block", "Block", "one", "one"),
        ChildSpec("PredefinedType", "predefined_type", "TypeDecl", "nta", "list"),
    )
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = ()
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = None

    def __init__(self, block: Block, *, span: Span | None = None) -> None:
        self.parent = None
        self._span = self._file = None
        if span is not None:
            self.span = span
        self._slot = None
        self._index = 0
        self._cache = None
        if not isinstance(block, Block) or block.parent is not None:
            raise _bad_child("Program", "Block", block, Block)
        block.parent = self
        block._slot = "Block"
        block._index = 0
        self._kids = (block,)

    @property
    def block(self) -> Block:
        """The `Block:Block` child."""
        return self._kids[0]  # type: ignore[return-value]

    @block.setter
    def block(self, value: Block) -> None:
        self.set_child(0, value)


class Block(Node):
    """`Block ::= BlockStmt:BlockStmt*;`"""

    __slots__ = ()
    __match_args__ = ("block_stmt_list",)
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = (
        ChildSpec("BlockStmt", "block_stmt_list", "BlockStmt", "list", "list"),
    )
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = ()
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = None

    def __init__(self, block_stmt_list: Iterable[BlockStmt], *, span: Span | None = None) -> None:
        self.parent = None
        self._span = self._file = None
        if span is not None:
            self.span = span
        self._slot = None
        self._index = 0
        self._cache = None
        self._kids = (_make_list(self, block_stmt_list, BlockStmt, "BlockStmt", 0),)

    @property
    def block_stmt_list(self) -> List[BlockStmt]:
        """The `BlockStmt:BlockStmt*` children (a `List` node)."""
        return self._kids[0]  # type: ignore[return-value]


class BlockStmt(Node):
    """`abstract BlockStmt;`"""

    __slots__ = ()
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = ()
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = ()
    __ast_abstract__: ClassVar[bool] = True
    __ast_super__: ClassVar[str | None] = None

    def __init__(self, *args: object, **kwargs: object) -> None:
        raise TypeError("BlockStmt is abstract and cannot be instantiated")


class Stmt(BlockStmt):
    """`abstract Stmt : BlockStmt;`"""

    __slots__ = ()
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = ()
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = ()
    __ast_abstract__: ClassVar[bool] = True
    __ast_super__: ClassVar[str | None] = "BlockStmt"

    def __init__(self, *args: object, **kwargs: object) -> None:
        raise TypeError("Stmt is abstract and cannot be instantiated")


class Decl(BlockStmt):
    """`abstract Decl : BlockStmt ::= <Name:str>;`"""

    __slots__ = ("name",)
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = ()
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = (
        TokenSpec("Name", "name", "str"),
    )
    __ast_abstract__: ClassVar[bool] = True
    __ast_super__: ClassVar[str | None] = "BlockStmt"

    name: str

    def __init__(self, *args: object, **kwargs: object) -> None:
        raise TypeError("Decl is abstract and cannot be instantiated")


class TypeDecl(Decl):
    """`abstract TypeDecl : Decl;`"""

    __slots__ = ()
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = ()
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = (
        TokenSpec("Name", "name", "str"),
    )
    __ast_abstract__: ClassVar[bool] = True
    __ast_super__: ClassVar[str | None] = "Decl"

    def __init__(self, *args: object, **kwargs: object) -> None:
        raise TypeError("TypeDecl is abstract and cannot be instantiated")


class ClassDecl(TypeDecl):
    """`ClassDecl : TypeDecl ::= [Superclass:IdUse] Body:Block;`"""

    __slots__ = ()
    __match_args__ = ("name", "superclass", "body")
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = (
        ChildSpec("Superclass", "superclass", "IdUse", "opt", "opt"),
        ChildSpec("Body", "body", "Block", "one", "one"),
    )
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = (
        TokenSpec("Name", "name", "str"),
    )
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "TypeDecl"

    def __init__(
        self,
        name: str,
        superclass: IdUse | None,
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
            raise _bad_child("ClassDecl", "Body", body, Block)
        body.parent = self
        body._slot = "Body"
        body._index = 1
        self._kids = (_make_opt(self, superclass, IdUse, "Superclass", 0), body,)

    @property
    def superclass(self) -> IdUse | None:
        """The `[Superclass:IdUse]` child, or None."""
        kids = self._kids[0]._kids
        return kids[0] if kids else None  # type: ignore[return-value]

    @superclass.setter
    def superclass(self, value: IdUse | None) -> None:
        self._kids[0].set(value)  # type: ignore[attr-defined]

    @property
    def body(self) -> Block:
        """The `Body:Block` child."""
        return self._kids[1]  # type: ignore[return-value]

    @body.setter
    def body(self, value: Block) -> None:
        self.set_child(1, value)


class PrimitiveDecl(TypeDecl):
    """`PrimitiveDecl : TypeDecl;`"""

    __slots__ = ()
    __match_args__ = ("name",)
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = ()
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = (
        TokenSpec("Name", "name", "str"),
    )
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "TypeDecl"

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


class VarDecl(Decl):
    """`VarDecl : Decl ::= TypeAccess:Access;`"""

    __slots__ = ()
    __match_args__ = ("name", "type_access")
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = (
        ChildSpec("TypeAccess", "type_access", "Access", "one", "one"),
    )
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = (
        TokenSpec("Name", "name", "str"),
    )
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "Decl"

    def __init__(self, name: str, type_access: Access, *, span: Span | None = None) -> None:
        self.parent = None
        self._span = self._file = None
        if span is not None:
            self.span = span
        self._slot = None
        self._index = 0
        self._cache = None
        self.name = name
        if not isinstance(type_access, Access) or type_access.parent is not None:
            raise _bad_child("VarDecl", "TypeAccess", type_access, Access)
        type_access.parent = self
        type_access._slot = "TypeAccess"
        type_access._index = 0
        self._kids = (type_access,)

    @property
    def type_access(self) -> Access:
        """The `TypeAccess:Access` child."""
        return self._kids[0]  # type: ignore[return-value]

    @type_access.setter
    def type_access(self, value: Access) -> None:
        self.set_child(0, value)


class AssignStmt(Stmt):
    """`AssignStmt : Stmt ::= Variable:Access Value:Exp;`"""

    __slots__ = ()
    __match_args__ = ("variable", "value")
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = (
        ChildSpec("Variable", "variable", "Access", "one", "one"),
        ChildSpec("Value", "value", "Exp", "one", "one"),
    )
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = ()
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "Stmt"

    def __init__(self, variable: Access, value: Exp, *, span: Span | None = None) -> None:
        self.parent = None
        self._span = self._file = None
        if span is not None:
            self.span = span
        self._slot = None
        self._index = 0
        self._cache = None
        if not isinstance(variable, Access) or variable.parent is not None:
            raise _bad_child("AssignStmt", "Variable", variable, Access)
        variable.parent = self
        variable._slot = "Variable"
        variable._index = 0
        if not isinstance(value, Exp) or value.parent is not None:
            raise _bad_child("AssignStmt", "Value", value, Exp)
        value.parent = self
        value._slot = "Value"
        value._index = 1
        self._kids = (variable, value,)

    @property
    def variable(self) -> Access:
        """The `Variable:Access` child."""
        return self._kids[0]  # type: ignore[return-value]

    @variable.setter
    def variable(self, value: Access) -> None:
        self.set_child(0, value)

    @property
    def value(self) -> Exp:
        """The `Value:Exp` child."""
        return self._kids[1]  # type: ignore[return-value]

    @value.setter
    def value(self, value: Exp) -> None:
        self.set_child(1, value)


class WhileStmt(Stmt):
    """`WhileStmt : Stmt ::= Condition:Exp Body:Stmt;`"""

    __slots__ = ()
    __match_args__ = ("condition", "body")
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = (
        ChildSpec("Condition", "condition", "Exp", "one", "one"),
        ChildSpec("Body", "body", "Stmt", "one", "one"),
    )
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = ()
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "Stmt"

    def __init__(self, condition: Exp, body: Stmt, *, span: Span | None = None) -> None:
        self.parent = None
        self._span = self._file = None
        if span is not None:
            self.span = span
        self._slot = None
        self._index = 0
        self._cache = None
        if not isinstance(condition, Exp) or condition.parent is not None:
            raise _bad_child("WhileStmt", "Condition", condition, Exp)
        condition.parent = self
        condition._slot = "Condition"
        condition._index = 0
        if not isinstance(body, Stmt) or body.parent is not None:
            raise _bad_child("WhileStmt", "Body", body, Stmt)
        body.parent = self
        body._slot = "Body"
        body._index = 1
        self._kids = (condition, body,)

    @property
    def condition(self) -> Exp:
        """The `Condition:Exp` child."""
        return self._kids[0]  # type: ignore[return-value]

    @condition.setter
    def condition(self, value: Exp) -> None:
        self.set_child(0, value)

    @property
    def body(self) -> Stmt:
        """The `Body:Stmt` child."""
        return self._kids[1]  # type: ignore[return-value]

    @body.setter
    def body(self, value: Stmt) -> None:
        self.set_child(1, value)


class Exp(Node):
    """`abstract Exp;`"""

    __slots__ = ()
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = ()
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = ()
    __ast_abstract__: ClassVar[bool] = True
    __ast_super__: ClassVar[str | None] = None

    def __init__(self, *args: object, **kwargs: object) -> None:
        raise TypeError("Exp is abstract and cannot be instantiated")


class Access(Exp):
    """`abstract Access : Exp;`"""

    __slots__ = ()
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = ()
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = ()
    __ast_abstract__: ClassVar[bool] = True
    __ast_super__: ClassVar[str | None] = "Exp"

    def __init__(self, *args: object, **kwargs: object) -> None:
        raise TypeError("Access is abstract and cannot be instantiated")


class IdUse(Access):
    """`abstract IdUse : Access ::= <Name:str>;`"""

    __slots__ = ("name",)
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = ()
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = (
        TokenSpec("Name", "name", "str"),
    )
    __ast_abstract__: ClassVar[bool] = True
    __ast_super__: ClassVar[str | None] = "Access"

    name: str

    def __init__(self, *args: object, **kwargs: object) -> None:
        raise TypeError("IdUse is abstract and cannot be instantiated")


class Use(IdUse):
    """`Use : IdUse;`"""

    __slots__ = ()
    __match_args__ = ("name",)
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = ()
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = (
        TokenSpec("Name", "name", "str"),
    )
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "IdUse"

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


class Dot(Access):
    """`Dot : Access ::= ObjectReference:Access IdUse:IdUse;`"""

    __slots__ = ()
    __match_args__ = ("object_reference", "id_use")
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = (
        ChildSpec("ObjectReference", "object_reference", "Access", "one", "one"),
        ChildSpec("IdUse", "id_use", "IdUse", "one", "one"),
    )
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = ()
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "Access"

    def __init__(
        self,
        object_reference: Access,
        id_use: IdUse,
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
        if not isinstance(object_reference, Access) or object_reference.parent is not None:
            raise _bad_child("Dot", "ObjectReference", object_reference, Access)
        object_reference.parent = self
        object_reference._slot = "ObjectReference"
        object_reference._index = 0
        if not isinstance(id_use, IdUse) or id_use.parent is not None:
            raise _bad_child("Dot", "IdUse", id_use, IdUse)
        id_use.parent = self
        id_use._slot = "IdUse"
        id_use._index = 1
        self._kids = (object_reference, id_use,)

    @property
    def object_reference(self) -> Access:
        """The `ObjectReference:Access` child."""
        return self._kids[0]  # type: ignore[return-value]

    @object_reference.setter
    def object_reference(self, value: Access) -> None:
        self.set_child(0, value)

    @property
    def id_use(self) -> IdUse:
        """The `IdUse:IdUse` child."""
        return self._kids[1]  # type: ignore[return-value]

    @id_use.setter
    def id_use(self, value: IdUse) -> None:
        self.set_child(1, value)


class BooleanLiteral(Exp):
    """`BooleanLiteral : Exp ::= <Value:str>;`"""

    __slots__ = ("value",)
    __match_args__ = ("value",)
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = ()
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = (
        TokenSpec("Value", "value", "str"),
    )
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "Exp"

    value: str

    def __init__(self, value: str, *, span: Span | None = None) -> None:
        self.parent = None
        self._span = self._file = None
        if span is not None:
            self.span = span
        self._slot = None
        self._index = 0
        self._cache = None
        self.value = value
        self._kids = _NO_KIDS


NODE_CLASSES: dict[str, type[Node]] = {
    "Program": Program,
    "Block": Block,
    "BlockStmt": BlockStmt,
    "Stmt": Stmt,
    "Decl": Decl,
    "TypeDecl": TypeDecl,
    "ClassDecl": ClassDecl,
    "PrimitiveDecl": PrimitiveDecl,
    "VarDecl": VarDecl,
    "AssignStmt": AssignStmt,
    "WhileStmt": WhileStmt,
    "Exp": Exp,
    "Access": Access,
    "IdUse": IdUse,
    "Use": Use,
    "Dot": Dot,
    "BooleanLiteral": BooleanLiteral,
}
_bind_node_classes(NODE_CLASSES)
