"""The abstract grammar of rdsl (docs/language.md Part A and Part B), in JastAdd syntax.

`ast_spec/rdsl_nodes.py` is generated from this file:
    python -m rdsl.ast_spec.codegen ast_spec/rdsl.ast -o ast_spec/rdsl_nodes.py
and a test checks that the checked-in module is up to date.

Conventions
- Every name that analysis binds is its own node with a source span: `VarUse` (a variable
  read, or the target of an assignment), `CompUse` (a component: call receiver, function
  receiver, both sides of `is`, the members of `sync`), `TypeUse` (a type written in a
  declaration). Declared names (variables, parameters, functions) are `<Name>` tokens of
  their declaration; the declaration's span starts at its type.
- Parentheses leave no node: `(e)` is the node of `e`, its span widened to the parentheses.
- Number literals keep their source text, whether they are int literals, and their unit
  suffix (`deg rad m cm mm`, "" when there is none); `-5` is `Neg(NumLit "5")`.
- Vector literals keep all their elements; the element count (six for a CVector, the
  component's joint count for a JVector) is checked by analysis, not by the parser.
- Part B (docs/language.md B1) adds node classes, and one optional child at the end of
  `Call` (`ReceiverExpr`), so every Part A program parses to the same tree as before
  (no Part B node in it; child indices unchanged).
- Receivers. In `X.f(args)` with X a plain name, the receiver is a `CompUse` (Receiver),
  as in Part A. In Part B that name may also be a component-valued variable or parameter
  (`Arm other` ... `other.moveTo(p)`): analysis first looks the name up as a variable in
  scope (A8); if one is found, the receiver is that variable's value (its static type is
  the variable's component type, dispatch at run time, B2), else it is a component name
  as in Part A. The same holds for the members of `sync`, `sync ... after`, `follows` and
  `together` (B1 `comp_expr`); the `CompUse` of `is`, of a function's receiver, of
  `abstract` and of a type always names a component. A receiver that is any other
  expression (a call `Arm.gripper().open()`, a field, a parenthesised expression
  `(other).f()`) is `ReceiverExpr`; at most one of the two is present (neither on a
  plain call `f()`).

Generated from rdsl.ast by `python -m rdsl.ast_spec.codegen`; do not edit.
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
    import rdsl.robots.model

_GRAMMAR_SOURCE = (
    '// The abstract grammar of rdsl (docs/language.md Part A and Part B), in'
    ' JastAdd syntax.\n'
    '//\n'
    '// `ast_spec/rdsl_nodes.py` is generated from this file:\n'
    '//     python -m rdsl.ast_spec.codegen ast_spec/rdsl.ast -o ast_spec/rds'
    'l_nodes.py\n'
    '// and a test checks that the checked-in module is up to date.\n'
    '//\n'
    '// Conventions\n'
    '// - Every name that analysis binds is its own node with a source span: '
    '`VarUse` (a variable\n'
    '//   read, or the target of an assignment), `CompUse` (a component: call'
    ' receiver, function\n'
    '//   receiver, both sides of `is`, the members of `sync`), `TypeUse` (a '
    'type written in a\n'
    '//   declaration). Declared names (variables, parameters, functions) are'
    ' `<Name>` tokens of\n'
    "//   their declaration; the declaration's span starts at its type.\n"
    '// - Parentheses leave no node: `(e)` is the node of `e`, its span widen'
    'ed to the parentheses.\n'
    '// - Number literals keep their source text, whether they are int litera'
    'ls, and their unit\n'
    '//   suffix (`deg rad m cm mm`, "" when there is none); `-5` is `Neg(Num'
    'Lit "5")`.\n'
    '// - Vector literals keep all their elements; the element count (six for'
    ' a CVector, the\n'
    "//   component's joint count for a JVector) is checked by analysis, not "
    'by the parser.\n'
    '// - Part B (docs/language.md B1) adds node classes, and one optional ch'
    'ild at the end of\n'
    '//   `Call` (`ReceiverExpr`), so every Part A program parses to the same'
    ' tree as before\n'
    '//   (no Part B node in it; child indices unchanged).\n'
    '// - Receivers. In `X.f(args)` with X a plain name, the receiver is a `C'
    'ompUse` (Receiver),\n'
    '//   as in Part A. In Part B that name may also be a component-valued va'
    'riable or parameter\n'
    '//   (`Arm other` ... `other.moveTo(p)`): analysis first looks the name '
    'up as a variable in\n'
    "//   scope (A8); if one is found, the receiver is that variable's value "
    '(its static type is\n'
    "//   the variable's component type, dispatch at run time, B2), else it i"
    's a component name\n'
    '//   as in Part A. The same holds for the members of `sync`, `sync ... a'
    'fter`, `follows` and\n'
    "//   `together` (B1 `comp_expr`); the `CompUse` of `is`, of a function's"
    ' receiver, of\n'
    '//   `abstract` and of a type always names a component. A receiver that '
    'is any other\n'
    '//   expression (a call `Arm.gripper().open()`, a field, a parenthesised'
    ' expression\n'
    '//   `(other).f()`) is `ReceiverExpr`; at most one of the two is present'
    ' (neither on a\n'
    '//   plain call `f()`).\n'
    '\n'
    'Program ::= Stmt*;\n'
    '\n'
    '// An indented block: a scope of its own (docs/language.md A8).\n'
    'Block ::= Stmt*;\n'
    '\n'
    'abstract Stmt;\n'
    '\n'
    '// `CVector p = e` or `float x` (no initialiser).\n'
    'VarDecl : Stmt ::= Type:TypeUse <Name> [Init:Expr];\n'
    '\n'
    '// `x = e`: `Target` is the variable written.\n'
    'Assign : Stmt ::= Target:VarUse Expr;\n'
    '\n'
    '// `T [Receiver.]name(T1 p1, ...)` and its body; the parameter list is a'
    ' scope of its own\n'
    '// around the body.\n'
    'FuncDecl : Stmt ::= ReturnType:TypeUse [Receiver:CompUse] <Name> Param* '
    'Body:Block;\n'
    '\n'
    '// A call in statement position.\n'
    'CallStmt : Stmt ::= Call;\n'
    '\n'
    '// `return e`.\n'
    'Return : Stmt ::= Expr;\n'
    '\n'
    '// `sync [A B ...]` (commas optional): a two-way sync of the listed comp'
    'onents (A9).\n'
    'Sync : Stmt ::= Component:CompUse*;\n'
    '\n'
    '// `sync [A B] after [C D]` (B4): the one-way sync; `Component` (A B, in'
    'herited) are held\n'
    '// until every motion of `After` (C D) issued before it has finished. `s'
    'ync [A B]` is the\n'
    '// same as `sync [A B] after [A B]`, but the parser builds `Sync` for it'
    '.\n'
    'SyncAfter : Sync ::= After:CompUse*;\n'
    '\n'
    '// `sync` with no list (B4): a sync of every component of the robot.\n'
    'SyncAll : Stmt;\n'
    '\n'
    '// `repeat (n)` and its block, or `repeat` alone (forever): `Count` abse'
    'nt.\n'
    'Repeat : Stmt ::= [Count:Expr] Body:Block;\n'
    '\n'
    '// `transform E` + block (`Keyword` true), or a transformation literal +'
    ' block (`Keyword`\n'
    '// false, `Transform` is the literal).\n'
    'TransformBlock : Stmt ::= Transform:Expr Body:Block <Keyword:bool>;\n'
    '\n'
    '// `Sub is Super`.\n'
    'IsStmt : Stmt ::= Sub:CompUse Super:CompUse;\n'
    '\n'
    '// `if c` + block, `else if c2` + block ..., `else` + block (B1). An `el'
    'se if` chain is\n'
    '// nested: `Else` is then a Block holding exactly one `If` (the rest of '
    'the chain), its span\n'
    '// that of that `If` (from the second `if` on). `Else` absent: no else p'
    'art.\n'
    'If : Stmt ::= Cond:Expr Then:Block [Else:Block];\n'
    '\n'
    '// `while c` + block (B1).\n'
    'While : Stmt ::= Cond:Expr Body:Block;\n'
    '\n'
    '// `S follows M` + block (B4): `Follower` is S, `Master` is M. Either ma'
    'y be a component\n'
    '// name or a component-valued variable (see Receivers above).\n'
    'Follows : Stmt ::= Follower:CompUse Master:CompUse Body:Block;\n'
    '\n'
    '// `together [A B ...]` + block (B4).\n'
    'Together : Stmt ::= Component:CompUse* Body:Block;\n'
    '\n'
    '// `abstract Arm` (B2): declares the abstract component `Name`.\n'
    'AbstractComp : Stmt ::= Name:CompUse;\n'
    '\n'
    '// `abstract float Arm.reachOf(CVector p)` (B2): a required function of '
    '`Receiver`, with\n'
    '// no body; its span starts at `abstract`.\n'
    'AbstractFunc : Stmt ::= ReturnType:TypeUse Receiver:CompUse <Name> Param'
    '*;\n'
    '\n'
    '// A formal parameter `T name`.\n'
    'Param ::= Type:TypeUse <Name>;\n'
    '\n'
    '// A type as written: `void float int CVector JVector Transformation`, a'
    'nd in Part B `bool`\n'
    '// and `Object` (the keyword itself).\n'
    'TypeUse ::= <Name>;\n'
    '\n'
    '// A component used as a type (B2): `Arm other`, `Gripper g`. `Name` is '
    "the component's name\n"
    '// as written (so every TypeUse has a printable name); `Component` is th'
    'e use analysis binds.\n'
    'ComponentTypeUse : TypeUse ::= Component:CompUse;\n'
    '\n'
    '// `JVector<C>` (B2): `Name` is "JVector", `Of` the component C.\n'
    'JVectorTypeUse : TypeUse ::= Of:CompUse;\n'
    '\n'
    '// A component name as written; bound by analysis to a concrete (SRDF) o'
    'r abstract component.\n'
    'CompUse ::= <Name>;\n'
    '\n'
    'abstract Expr;\n'
    '\n'
    '// A variable name in an expression (or as an assignment target).\n'
    'VarUse : Expr ::= <Name>;\n'
    '\n'
    '// `[Receiver.]name(args)`; `Name` is the function name. `ReceiverExpr` '
    '(Part B) is a\n'
    '// receiver that is not a plain name: `Arm.gripper().open()` is\n'
    '// `Call open ReceiverExpr=(Call gripper Receiver=Arm)`; see Receivers a'
    'bove. At most one of\n'
    '// `Receiver` and `ReceiverExpr` is present.\n'
    'Call : Expr ::= [Receiver:CompUse] <Name> Arg:Expr* [ReceiverExpr:Expr];'
    '\n'
    '\n'
    '// `p.x` (B2): the field `Name` (x y z roll pitch yaw, checked by analys'
    'is) of the CVector\n'
    '// `Target`; `p.x` on a plain name is `Field(VarUse p, "x")`.\n'
    'Field : Expr ::= Target:Expr <Name>;\n'
    '\n'
    '// `42`, `1.5`, `.5`, `1e-3`, `90 deg`, `25 mm`: Text is the digits as w'
    'ritten, IsInt says the\n'
    '// text is an int literal (digits only), Unit is the suffix or "".\n'
    'NumLit : Expr ::= <Text> <IsInt:bool> <Unit>;\n'
    '\n'
    '// `[x y z roll pitch yaw]` and `<j1 j2 ...>`.\n'
    'CVectorLit : Expr ::= Element:Expr*;\n'
    'JVectorLit : Expr ::= Element:Expr*;\n'
    '\n'
    '// `true`, `false` (B2).\n'
    'BoolLit : Expr ::= <Value:bool>;\n'
    '\n'
    '// `"..."` (B1): `Value` is the decoded text (with the escapes \\" \\\\ \\n '
    '\\t\n'
    '// replaced). Strings are only allowed as arguments of `print` (B7): the'
    ' parser accepts\n'
    '// one wherever a primary may stand, and analysis reports every other us'
    'e (issue 11).\n'
    'StringLit : Expr ::= <Value>;\n'
    '\n'
    'abstract Binary : Expr ::= Left:Expr Right:Expr;\n'
    'Add : Binary;\n'
    'Sub : Binary;\n'
    'Mul : Binary;\n'
    'Div : Binary;\n'
    '// `A << B`: B is applied first, then A.\n'
    'Compose : Binary;\n'
    '// Comparisons (B2), non-associative: `a < b < c` is a syntax diagnostic'
    '.\n'
    'abstract Compare : Binary;\n'
    'Eq : Compare;\n'
    'Ne : Compare;\n'
    'Lt : Compare;\n'
    'Le : Compare;\n'
    'Gt : Compare;\n'
    'Ge : Compare;\n'
    '// `a && b`, `a || b` (B2): short-circuit.\n'
    'abstract Logic : Binary;\n'
    'And : Logic;\n'
    'Or : Logic;\n'
    '\n'
    'abstract Unary : Expr ::= Operand:Expr;\n'
    'Neg : Unary;\n'
    '// `!b` (B2).\n'
    'Not : Unary;\n'
    '\n'
    '// Transformation literals, one node kind per constructor.\n'
    'abstract TransformLit : Expr;\n'
    'ScaleLit : TransformLit ::= Factor:Expr;\n'
    'TranslateLit : TransformLit ::= Offset:Expr;\n'
    'abstract RotateLit : TransformLit ::= Angle:Expr;\n'
    'RotateXLit : RotateLit;\n'
    'RotateYLit : RotateLit;\n'
    'RotateZLit : RotateLit;\n'
    'abstract MirrorLit : TransformLit;\n'
    'MirrorXLit : MirrorLit;\n'
    'MirrorYLit : MirrorLit;\n'
    'MirrorZLit : MirrorLit;\n'
    '// `Pose p` (B5): the rigid transformation mapping the base frame onto t'
    'he frame at `Frame`.\n'
    'PoseLit : TransformLit ::= Frame:Expr;\n'
    '\n'
    '// A predefined function (docs/language.md A7), built from the robot mod'
    'el by the\n'
    '// `predefined` nonterminal attribute of `analysis/predefined.py`, never'
    ' parsed:\n'
    '// `length(CVector)`, `C.moveTo(JVector)`, `C.moveTo(CVector)`, `C.s()` '
    'per SRDF group_state.\n'
    '// `Kind` is "length", "move-joints", "move-pose" or "state"; the body i'
    's empty; no span.\n'
    'PredefinedFunc : FuncDecl ::= <Kind>;\n'
    '\n'
    '// The root of an analysed program (added by analysis, not by the parser'
    '): the program and\n'
    '// the robot model it is checked and run against (`analysis/robot.py`), '
    'and the source file\n'
    '// name diagnostics use.\n'
    'Compilation ::= Program <Model:rdsl.robots.model.RobotModel> <File>;\n'
)
GRAMMAR: Grammar = parse_grammar(_GRAMMAR_SOURCE, 'rdsl.ast')


class Program(Node):
    """`Program ::= Stmt:Stmt*;`"""

    __slots__ = ()
    __match_args__ = ("stmt_list",)
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = (
        ChildSpec("Stmt", "stmt_list", "Stmt", "list", "list"),
    )
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = ()
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = None

    def __init__(self, stmt_list: Iterable[Stmt], *, span: Span | None = None) -> None:
        self.parent = None
        self._span = self._file = None
        if span is not None:
            self.span = span
        self._slot = None
        self._index = 0
        self._cache = None
        self._kids = (_make_list(self, stmt_list, Stmt, "Stmt", 0),)

    @property
    def stmt_list(self) -> List[Stmt]:
        """The `Stmt:Stmt*` children (a `List` node)."""
        return self._kids[0]  # type: ignore[return-value]


class Block(Node):
    """An indented block: a scope of its own (docs/language.md A8).

    `Block ::= Stmt:Stmt*;`
    """

    __slots__ = ()
    __match_args__ = ("stmt_list",)
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = (
        ChildSpec("Stmt", "stmt_list", "Stmt", "list", "list"),
    )
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = ()
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = None

    def __init__(self, stmt_list: Iterable[Stmt], *, span: Span | None = None) -> None:
        self.parent = None
        self._span = self._file = None
        if span is not None:
            self.span = span
        self._slot = None
        self._index = 0
        self._cache = None
        self._kids = (_make_list(self, stmt_list, Stmt, "Stmt", 0),)

    @property
    def stmt_list(self) -> List[Stmt]:
        """The `Stmt:Stmt*` children (a `List` node)."""
        return self._kids[0]  # type: ignore[return-value]


class Stmt(Node):
    """`abstract Stmt;`"""

    __slots__ = ()
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = ()
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = ()
    __ast_abstract__: ClassVar[bool] = True
    __ast_super__: ClassVar[str | None] = None

    def __init__(self, *args: object, **kwargs: object) -> None:
        raise TypeError("Stmt is abstract and cannot be instantiated")


class VarDecl(Stmt):
    """`CVector p = e` or `float x` (no initialiser).

    `VarDecl : Stmt ::= Type:TypeUse <Name:str> [Init:Expr];`
    """

    __slots__ = ("name",)
    __match_args__ = ("type", "name", "init")
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = (
        ChildSpec("Type", "type", "TypeUse", "one", "one"),
        ChildSpec("Init", "init", "Expr", "opt", "opt"),
    )
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = (
        TokenSpec("Name", "name", "str"),
    )
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "Stmt"

    name: str

    def __init__(
        self,
        type: TypeUse,
        name: str,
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
        if not isinstance(type, TypeUse) or type.parent is not None:
            raise _bad_child("VarDecl", "Type", type, TypeUse)
        type.parent = self
        type._slot = "Type"
        type._index = 0
        self._kids = (type, _make_opt(self, init, Expr, "Init", 1),)

    @property
    def type(self) -> TypeUse:
        """The `Type:TypeUse` child."""
        return self._kids[0]  # type: ignore[return-value]

    @type.setter
    def type(self, value: TypeUse) -> None:
        self.set_child(0, value)

    @property
    def init(self) -> Expr | None:
        """The `[Init:Expr]` child, or None."""
        kids = self._kids[1]._kids
        return kids[0] if kids else None  # type: ignore[return-value]

    @init.setter
    def init(self, value: Expr | None) -> None:
        self._kids[1].set(value)  # type: ignore[attr-defined]


class Assign(Stmt):
    """`x = e`: `Target` is the variable written.

    `Assign : Stmt ::= Target:VarUse Expr:Expr;`
    """

    __slots__ = ()
    __match_args__ = ("target", "expr")
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = (
        ChildSpec("Target", "target", "VarUse", "one", "one"),
        ChildSpec("Expr", "expr", "Expr", "one", "one"),
    )
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = ()
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "Stmt"

    def __init__(self, target: VarUse, expr: Expr, *, span: Span | None = None) -> None:
        self.parent = None
        self._span = self._file = None
        if span is not None:
            self.span = span
        self._slot = None
        self._index = 0
        self._cache = None
        if not isinstance(target, VarUse) or target.parent is not None:
            raise _bad_child("Assign", "Target", target, VarUse)
        target.parent = self
        target._slot = "Target"
        target._index = 0
        if not isinstance(expr, Expr) or expr.parent is not None:
            raise _bad_child("Assign", "Expr", expr, Expr)
        expr.parent = self
        expr._slot = "Expr"
        expr._index = 1
        self._kids = (target, expr,)

    @property
    def target(self) -> VarUse:
        """The `Target:VarUse` child."""
        return self._kids[0]  # type: ignore[return-value]

    @target.setter
    def target(self, value: VarUse) -> None:
        self.set_child(0, value)

    @property
    def expr(self) -> Expr:
        """The `Expr:Expr` child."""
        return self._kids[1]  # type: ignore[return-value]

    @expr.setter
    def expr(self, value: Expr) -> None:
        self.set_child(1, value)


class FuncDecl(Stmt):
    """`T [Receiver.]name(T1 p1, ...)` and its body; the parameter list is a scope of its own
    around the body.

    `FuncDecl : Stmt ::= ReturnType:TypeUse [Receiver:CompUse] <Name:str> Param:Param*
      Body:Block;`
    """

    __slots__ = ("name",)
    __match_args__ = ("return_type", "receiver", "name", "param_list", "body")
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = (
        ChildSpec("ReturnType", "return_type", "TypeUse", "one", "one"),
        ChildSpec("Receiver", "receiver", "CompUse", "opt", "opt"),
        ChildSpec("Param", "param_list", "Param", "list", "list"),
        ChildSpec("Body", "body", "Block", "one", "one"),
    )
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = (
        TokenSpec("Name", "name", "str"),
    )
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "Stmt"

    name: str

    def __init__(
        self,
        return_type: TypeUse,
        receiver: CompUse | None,
        name: str,
        param_list: Iterable[Param],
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
        if not isinstance(return_type, TypeUse) or return_type.parent is not None:
            raise _bad_child("FuncDecl", "ReturnType", return_type, TypeUse)
        return_type.parent = self
        return_type._slot = "ReturnType"
        return_type._index = 0
        if not isinstance(body, Block) or body.parent is not None:
            raise _bad_child("FuncDecl", "Body", body, Block)
        body.parent = self
        body._slot = "Body"
        body._index = 3
        self._kids = (
            return_type,
            _make_opt(self, receiver, CompUse, "Receiver", 1),
            _make_list(self, param_list, Param, "Param", 2),
            body,
        )

    @property
    def return_type(self) -> TypeUse:
        """The `ReturnType:TypeUse` child."""
        return self._kids[0]  # type: ignore[return-value]

    @return_type.setter
    def return_type(self, value: TypeUse) -> None:
        self.set_child(0, value)

    @property
    def receiver(self) -> CompUse | None:
        """The `[Receiver:CompUse]` child, or None."""
        kids = self._kids[1]._kids
        return kids[0] if kids else None  # type: ignore[return-value]

    @receiver.setter
    def receiver(self, value: CompUse | None) -> None:
        self._kids[1].set(value)  # type: ignore[attr-defined]

    @property
    def param_list(self) -> List[Param]:
        """The `Param:Param*` children (a `List` node)."""
        return self._kids[2]  # type: ignore[return-value]

    @property
    def body(self) -> Block:
        """The `Body:Block` child."""
        return self._kids[3]  # type: ignore[return-value]

    @body.setter
    def body(self, value: Block) -> None:
        self.set_child(3, value)


class CallStmt(Stmt):
    """A call in statement position.

    `CallStmt : Stmt ::= Call:Call;`
    """

    __slots__ = ()
    __match_args__ = ("call",)
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = (
        ChildSpec("Call", "call", "Call", "one", "one"),
    )
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = ()
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "Stmt"

    def __init__(self, call: Call, *, span: Span | None = None) -> None:
        self.parent = None
        self._span = self._file = None
        if span is not None:
            self.span = span
        self._slot = None
        self._index = 0
        self._cache = None
        if not isinstance(call, Call) or call.parent is not None:
            raise _bad_child("CallStmt", "Call", call, Call)
        call.parent = self
        call._slot = "Call"
        call._index = 0
        self._kids = (call,)

    @property
    def call(self) -> Call:
        """The `Call:Call` child."""
        return self._kids[0]  # type: ignore[return-value]

    @call.setter
    def call(self, value: Call) -> None:
        self.set_child(0, value)


class Return(Stmt):
    """`return e`.

    `Return : Stmt ::= Expr:Expr;`
    """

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
            raise _bad_child("Return", "Expr", expr, Expr)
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


class Sync(Stmt):
    """`sync [A B ...]` (commas optional): a two-way sync of the listed components (A9).

    `Sync : Stmt ::= Component:CompUse*;`
    """

    __slots__ = ()
    __match_args__ = ("component_list",)
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = (
        ChildSpec("Component", "component_list", "CompUse", "list", "list"),
    )
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = ()
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "Stmt"

    def __init__(self, component_list: Iterable[CompUse], *, span: Span | None = None) -> None:
        self.parent = None
        self._span = self._file = None
        if span is not None:
            self.span = span
        self._slot = None
        self._index = 0
        self._cache = None
        self._kids = (_make_list(self, component_list, CompUse, "Component", 0),)

    @property
    def component_list(self) -> List[CompUse]:
        """The `Component:CompUse*` children (a `List` node)."""
        return self._kids[0]  # type: ignore[return-value]


class SyncAfter(Sync):
    """`sync [A B] after [C D]` (B4): the one-way sync; `Component` (A B, inherited) are held
    until every motion of `After` (C D) issued before it has finished. `sync [A B]` is the
    same as `sync [A B] after [A B]`, but the parser builds `Sync` for it.

    `SyncAfter : Sync ::= After:CompUse*;`
    """

    __slots__ = ()
    __match_args__ = ("component_list", "after_list")
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = (
        ChildSpec("Component", "component_list", "CompUse", "list", "list"),
        ChildSpec("After", "after_list", "CompUse", "list", "list"),
    )
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = ()
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "Sync"

    def __init__(
        self,
        component_list: Iterable[CompUse],
        after_list: Iterable[CompUse],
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
            _make_list(self, component_list, CompUse, "Component", 0),
            _make_list(self, after_list, CompUse, "After", 1),
        )

    @property
    def after_list(self) -> List[CompUse]:
        """The `After:CompUse*` children (a `List` node)."""
        return self._kids[1]  # type: ignore[return-value]


class SyncAll(Stmt):
    """`sync` with no list (B4): a sync of every component of the robot.

    `SyncAll : Stmt;`
    """

    __slots__ = ()
    __match_args__ = ()
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = ()
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = ()
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "Stmt"

    def __init__(self, *, span: Span | None = None) -> None:
        self.parent = None
        self._span = self._file = None
        if span is not None:
            self.span = span
        self._slot = None
        self._index = 0
        self._cache = None
        self._kids = _NO_KIDS


class Repeat(Stmt):
    """`repeat (n)` and its block, or `repeat` alone (forever): `Count` absent.

    `Repeat : Stmt ::= [Count:Expr] Body:Block;`
    """

    __slots__ = ()
    __match_args__ = ("count", "body")
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = (
        ChildSpec("Count", "count", "Expr", "opt", "opt"),
        ChildSpec("Body", "body", "Block", "one", "one"),
    )
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = ()
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "Stmt"

    def __init__(self, count: Expr | None, body: Block, *, span: Span | None = None) -> None:
        self.parent = None
        self._span = self._file = None
        if span is not None:
            self.span = span
        self._slot = None
        self._index = 0
        self._cache = None
        if not isinstance(body, Block) or body.parent is not None:
            raise _bad_child("Repeat", "Body", body, Block)
        body.parent = self
        body._slot = "Body"
        body._index = 1
        self._kids = (_make_opt(self, count, Expr, "Count", 0), body,)

    @property
    def count(self) -> Expr | None:
        """The `[Count:Expr]` child, or None."""
        kids = self._kids[0]._kids
        return kids[0] if kids else None  # type: ignore[return-value]

    @count.setter
    def count(self, value: Expr | None) -> None:
        self._kids[0].set(value)  # type: ignore[attr-defined]

    @property
    def body(self) -> Block:
        """The `Body:Block` child."""
        return self._kids[1]  # type: ignore[return-value]

    @body.setter
    def body(self, value: Block) -> None:
        self.set_child(1, value)


class TransformBlock(Stmt):
    """`transform E` + block (`Keyword` true), or a transformation literal + block (`Keyword`
    false, `Transform` is the literal).

    `TransformBlock : Stmt ::= Transform:Expr Body:Block <Keyword:bool>;`
    """

    __slots__ = ("keyword",)
    __match_args__ = ("transform", "body", "keyword")
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = (
        ChildSpec("Transform", "transform", "Expr", "one", "one"),
        ChildSpec("Body", "body", "Block", "one", "one"),
    )
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = (
        TokenSpec("Keyword", "keyword", "bool"),
    )
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "Stmt"

    keyword: bool

    def __init__(
        self,
        transform: Expr,
        body: Block,
        keyword: bool,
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
        self.keyword = keyword
        if not isinstance(transform, Expr) or transform.parent is not None:
            raise _bad_child("TransformBlock", "Transform", transform, Expr)
        transform.parent = self
        transform._slot = "Transform"
        transform._index = 0
        if not isinstance(body, Block) or body.parent is not None:
            raise _bad_child("TransformBlock", "Body", body, Block)
        body.parent = self
        body._slot = "Body"
        body._index = 1
        self._kids = (transform, body,)

    @property
    def transform(self) -> Expr:
        """The `Transform:Expr` child."""
        return self._kids[0]  # type: ignore[return-value]

    @transform.setter
    def transform(self, value: Expr) -> None:
        self.set_child(0, value)

    @property
    def body(self) -> Block:
        """The `Body:Block` child."""
        return self._kids[1]  # type: ignore[return-value]

    @body.setter
    def body(self, value: Block) -> None:
        self.set_child(1, value)


class IsStmt(Stmt):
    """`Sub is Super`.

    `IsStmt : Stmt ::= Sub:CompUse Super:CompUse;`
    """

    __slots__ = ()
    __match_args__ = ("sub", "super")
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = (
        ChildSpec("Sub", "sub", "CompUse", "one", "one"),
        ChildSpec("Super", "super", "CompUse", "one", "one"),
    )
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = ()
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "Stmt"

    def __init__(self, sub: CompUse, super: CompUse, *, span: Span | None = None) -> None:
        self.parent = None
        self._span = self._file = None
        if span is not None:
            self.span = span
        self._slot = None
        self._index = 0
        self._cache = None
        if not isinstance(sub, CompUse) or sub.parent is not None:
            raise _bad_child("IsStmt", "Sub", sub, CompUse)
        sub.parent = self
        sub._slot = "Sub"
        sub._index = 0
        if not isinstance(super, CompUse) or super.parent is not None:
            raise _bad_child("IsStmt", "Super", super, CompUse)
        super.parent = self
        super._slot = "Super"
        super._index = 1
        self._kids = (sub, super,)

    @property
    def sub(self) -> CompUse:
        """The `Sub:CompUse` child."""
        return self._kids[0]  # type: ignore[return-value]

    @sub.setter
    def sub(self, value: CompUse) -> None:
        self.set_child(0, value)

    @property
    def super(self) -> CompUse:
        """The `Super:CompUse` child."""
        return self._kids[1]  # type: ignore[return-value]

    @super.setter
    def super(self, value: CompUse) -> None:
        self.set_child(1, value)


class If(Stmt):
    """`if c` + block, `else if c2` + block ..., `else` + block (B1). An `else if` chain is
    nested: `Else` is then a Block holding exactly one `If` (the rest of the chain), its span
    that of that `If` (from the second `if` on). `Else` absent: no else part.

    `If : Stmt ::= Cond:Expr Then:Block [Else:Block];`
    """

    __slots__ = ()
    __match_args__ = ("cond", "then", "else_")
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = (
        ChildSpec("Cond", "cond", "Expr", "one", "one"),
        ChildSpec("Then", "then", "Block", "one", "one"),
        ChildSpec("Else", "else_", "Block", "opt", "opt"),
    )
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = ()
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "Stmt"

    def __init__(
        self,
        cond: Expr,
        then: Block,
        else_: Block | None,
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
        if not isinstance(cond, Expr) or cond.parent is not None:
            raise _bad_child("If", "Cond", cond, Expr)
        cond.parent = self
        cond._slot = "Cond"
        cond._index = 0
        if not isinstance(then, Block) or then.parent is not None:
            raise _bad_child("If", "Then", then, Block)
        then.parent = self
        then._slot = "Then"
        then._index = 1
        self._kids = (cond, then, _make_opt(self, else_, Block, "Else", 2),)

    @property
    def cond(self) -> Expr:
        """The `Cond:Expr` child."""
        return self._kids[0]  # type: ignore[return-value]

    @cond.setter
    def cond(self, value: Expr) -> None:
        self.set_child(0, value)

    @property
    def then(self) -> Block:
        """The `Then:Block` child."""
        return self._kids[1]  # type: ignore[return-value]

    @then.setter
    def then(self, value: Block) -> None:
        self.set_child(1, value)

    @property
    def else_(self) -> Block | None:
        """The `[Else:Block]` child, or None."""
        kids = self._kids[2]._kids
        return kids[0] if kids else None  # type: ignore[return-value]

    @else_.setter
    def else_(self, value: Block | None) -> None:
        self._kids[2].set(value)  # type: ignore[attr-defined]


class While(Stmt):
    """`while c` + block (B1).

    `While : Stmt ::= Cond:Expr Body:Block;`
    """

    __slots__ = ()
    __match_args__ = ("cond", "body")
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = (
        ChildSpec("Cond", "cond", "Expr", "one", "one"),
        ChildSpec("Body", "body", "Block", "one", "one"),
    )
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = ()
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "Stmt"

    def __init__(self, cond: Expr, body: Block, *, span: Span | None = None) -> None:
        self.parent = None
        self._span = self._file = None
        if span is not None:
            self.span = span
        self._slot = None
        self._index = 0
        self._cache = None
        if not isinstance(cond, Expr) or cond.parent is not None:
            raise _bad_child("While", "Cond", cond, Expr)
        cond.parent = self
        cond._slot = "Cond"
        cond._index = 0
        if not isinstance(body, Block) or body.parent is not None:
            raise _bad_child("While", "Body", body, Block)
        body.parent = self
        body._slot = "Body"
        body._index = 1
        self._kids = (cond, body,)

    @property
    def cond(self) -> Expr:
        """The `Cond:Expr` child."""
        return self._kids[0]  # type: ignore[return-value]

    @cond.setter
    def cond(self, value: Expr) -> None:
        self.set_child(0, value)

    @property
    def body(self) -> Block:
        """The `Body:Block` child."""
        return self._kids[1]  # type: ignore[return-value]

    @body.setter
    def body(self, value: Block) -> None:
        self.set_child(1, value)


class Follows(Stmt):
    """`S follows M` + block (B4): `Follower` is S, `Master` is M. Either may be a component
    name or a component-valued variable (see Receivers above).

    `Follows : Stmt ::= Follower:CompUse Master:CompUse Body:Block;`
    """

    __slots__ = ()
    __match_args__ = ("follower", "master", "body")
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = (
        ChildSpec("Follower", "follower", "CompUse", "one", "one"),
        ChildSpec("Master", "master", "CompUse", "one", "one"),
        ChildSpec("Body", "body", "Block", "one", "one"),
    )
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = ()
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "Stmt"

    def __init__(
        self,
        follower: CompUse,
        master: CompUse,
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
        if not isinstance(follower, CompUse) or follower.parent is not None:
            raise _bad_child("Follows", "Follower", follower, CompUse)
        follower.parent = self
        follower._slot = "Follower"
        follower._index = 0
        if not isinstance(master, CompUse) or master.parent is not None:
            raise _bad_child("Follows", "Master", master, CompUse)
        master.parent = self
        master._slot = "Master"
        master._index = 1
        if not isinstance(body, Block) or body.parent is not None:
            raise _bad_child("Follows", "Body", body, Block)
        body.parent = self
        body._slot = "Body"
        body._index = 2
        self._kids = (follower, master, body,)

    @property
    def follower(self) -> CompUse:
        """The `Follower:CompUse` child."""
        return self._kids[0]  # type: ignore[return-value]

    @follower.setter
    def follower(self, value: CompUse) -> None:
        self.set_child(0, value)

    @property
    def master(self) -> CompUse:
        """The `Master:CompUse` child."""
        return self._kids[1]  # type: ignore[return-value]

    @master.setter
    def master(self, value: CompUse) -> None:
        self.set_child(1, value)

    @property
    def body(self) -> Block:
        """The `Body:Block` child."""
        return self._kids[2]  # type: ignore[return-value]

    @body.setter
    def body(self, value: Block) -> None:
        self.set_child(2, value)


class Together(Stmt):
    """`together [A B ...]` + block (B4).

    `Together : Stmt ::= Component:CompUse* Body:Block;`
    """

    __slots__ = ()
    __match_args__ = ("component_list", "body")
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = (
        ChildSpec("Component", "component_list", "CompUse", "list", "list"),
        ChildSpec("Body", "body", "Block", "one", "one"),
    )
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = ()
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "Stmt"

    def __init__(
        self,
        component_list: Iterable[CompUse],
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
        if not isinstance(body, Block) or body.parent is not None:
            raise _bad_child("Together", "Body", body, Block)
        body.parent = self
        body._slot = "Body"
        body._index = 1
        self._kids = (_make_list(self, component_list, CompUse, "Component", 0), body,)

    @property
    def component_list(self) -> List[CompUse]:
        """The `Component:CompUse*` children (a `List` node)."""
        return self._kids[0]  # type: ignore[return-value]

    @property
    def body(self) -> Block:
        """The `Body:Block` child."""
        return self._kids[1]  # type: ignore[return-value]

    @body.setter
    def body(self, value: Block) -> None:
        self.set_child(1, value)


class AbstractComp(Stmt):
    """`abstract Arm` (B2): declares the abstract component `Name`.

    `AbstractComp : Stmt ::= Name:CompUse;`
    """

    __slots__ = ()
    __match_args__ = ("name",)
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = (
        ChildSpec("Name", "name", "CompUse", "one", "one"),
    )
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = ()
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "Stmt"

    def __init__(self, name: CompUse, *, span: Span | None = None) -> None:
        self.parent = None
        self._span = self._file = None
        if span is not None:
            self.span = span
        self._slot = None
        self._index = 0
        self._cache = None
        if not isinstance(name, CompUse) or name.parent is not None:
            raise _bad_child("AbstractComp", "Name", name, CompUse)
        name.parent = self
        name._slot = "Name"
        name._index = 0
        self._kids = (name,)

    @property
    def name(self) -> CompUse:
        """The `Name:CompUse` child."""
        return self._kids[0]  # type: ignore[return-value]

    @name.setter
    def name(self, value: CompUse) -> None:
        self.set_child(0, value)


class AbstractFunc(Stmt):
    """`abstract float Arm.reachOf(CVector p)` (B2): a required function of `Receiver`, with
    no body; its span starts at `abstract`.

    `AbstractFunc : Stmt ::= ReturnType:TypeUse Receiver:CompUse <Name:str> Param:Param*;`
    """

    __slots__ = ("name",)
    __match_args__ = ("return_type", "receiver", "name", "param_list")
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = (
        ChildSpec("ReturnType", "return_type", "TypeUse", "one", "one"),
        ChildSpec("Receiver", "receiver", "CompUse", "one", "one"),
        ChildSpec("Param", "param_list", "Param", "list", "list"),
    )
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = (
        TokenSpec("Name", "name", "str"),
    )
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "Stmt"

    name: str

    def __init__(
        self,
        return_type: TypeUse,
        receiver: CompUse,
        name: str,
        param_list: Iterable[Param],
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
        if not isinstance(return_type, TypeUse) or return_type.parent is not None:
            raise _bad_child("AbstractFunc", "ReturnType", return_type, TypeUse)
        return_type.parent = self
        return_type._slot = "ReturnType"
        return_type._index = 0
        if not isinstance(receiver, CompUse) or receiver.parent is not None:
            raise _bad_child("AbstractFunc", "Receiver", receiver, CompUse)
        receiver.parent = self
        receiver._slot = "Receiver"
        receiver._index = 1
        self._kids = (return_type, receiver, _make_list(self, param_list, Param, "Param", 2),)

    @property
    def return_type(self) -> TypeUse:
        """The `ReturnType:TypeUse` child."""
        return self._kids[0]  # type: ignore[return-value]

    @return_type.setter
    def return_type(self, value: TypeUse) -> None:
        self.set_child(0, value)

    @property
    def receiver(self) -> CompUse:
        """The `Receiver:CompUse` child."""
        return self._kids[1]  # type: ignore[return-value]

    @receiver.setter
    def receiver(self, value: CompUse) -> None:
        self.set_child(1, value)

    @property
    def param_list(self) -> List[Param]:
        """The `Param:Param*` children (a `List` node)."""
        return self._kids[2]  # type: ignore[return-value]


class Param(Node):
    """A formal parameter `T name`.

    `Param ::= Type:TypeUse <Name:str>;`
    """

    __slots__ = ("name",)
    __match_args__ = ("type", "name")
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = (
        ChildSpec("Type", "type", "TypeUse", "one", "one"),
    )
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = (
        TokenSpec("Name", "name", "str"),
    )
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = None

    name: str

    def __init__(self, type: TypeUse, name: str, *, span: Span | None = None) -> None:
        self.parent = None
        self._span = self._file = None
        if span is not None:
            self.span = span
        self._slot = None
        self._index = 0
        self._cache = None
        self.name = name
        if not isinstance(type, TypeUse) or type.parent is not None:
            raise _bad_child("Param", "Type", type, TypeUse)
        type.parent = self
        type._slot = "Type"
        type._index = 0
        self._kids = (type,)

    @property
    def type(self) -> TypeUse:
        """The `Type:TypeUse` child."""
        return self._kids[0]  # type: ignore[return-value]

    @type.setter
    def type(self, value: TypeUse) -> None:
        self.set_child(0, value)


class TypeUse(Node):
    """A type as written: `void float int CVector JVector Transformation`, and in Part B `bool`
    and `Object` (the keyword itself).

    `TypeUse ::= <Name:str>;`
    """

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


class ComponentTypeUse(TypeUse):
    """A component used as a type (B2): `Arm other`, `Gripper g`. `Name` is the component's name
    as written (so every TypeUse has a printable name); `Component` is the use analysis binds.

    `ComponentTypeUse : TypeUse ::= Component:CompUse;`
    """

    __slots__ = ()
    __match_args__ = ("name", "component")
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = (
        ChildSpec("Component", "component", "CompUse", "one", "one"),
    )
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = (
        TokenSpec("Name", "name", "str"),
    )
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "TypeUse"

    def __init__(self, name: str, component: CompUse, *, span: Span | None = None) -> None:
        self.parent = None
        self._span = self._file = None
        if span is not None:
            self.span = span
        self._slot = None
        self._index = 0
        self._cache = None
        self.name = name
        if not isinstance(component, CompUse) or component.parent is not None:
            raise _bad_child("ComponentTypeUse", "Component", component, CompUse)
        component.parent = self
        component._slot = "Component"
        component._index = 0
        self._kids = (component,)

    @property
    def component(self) -> CompUse:
        """The `Component:CompUse` child."""
        return self._kids[0]  # type: ignore[return-value]

    @component.setter
    def component(self, value: CompUse) -> None:
        self.set_child(0, value)


class JVectorTypeUse(TypeUse):
    """`JVector<C>` (B2): `Name` is "JVector", `Of` the component C.

    `JVectorTypeUse : TypeUse ::= Of:CompUse;`
    """

    __slots__ = ()
    __match_args__ = ("name", "of")
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = (
        ChildSpec("Of", "of", "CompUse", "one", "one"),
    )
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = (
        TokenSpec("Name", "name", "str"),
    )
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "TypeUse"

    def __init__(self, name: str, of: CompUse, *, span: Span | None = None) -> None:
        self.parent = None
        self._span = self._file = None
        if span is not None:
            self.span = span
        self._slot = None
        self._index = 0
        self._cache = None
        self.name = name
        if not isinstance(of, CompUse) or of.parent is not None:
            raise _bad_child("JVectorTypeUse", "Of", of, CompUse)
        of.parent = self
        of._slot = "Of"
        of._index = 0
        self._kids = (of,)

    @property
    def of(self) -> CompUse:
        """The `Of:CompUse` child."""
        return self._kids[0]  # type: ignore[return-value]

    @of.setter
    def of(self, value: CompUse) -> None:
        self.set_child(0, value)


class CompUse(Node):
    """A component name as written; bound by analysis to a concrete (SRDF) or abstract component.

    `CompUse ::= <Name:str>;`
    """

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


class Expr(Node):
    """`abstract Expr;`"""

    __slots__ = ()
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = ()
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = ()
    __ast_abstract__: ClassVar[bool] = True
    __ast_super__: ClassVar[str | None] = None

    def __init__(self, *args: object, **kwargs: object) -> None:
        raise TypeError("Expr is abstract and cannot be instantiated")


class VarUse(Expr):
    """A variable name in an expression (or as an assignment target).

    `VarUse : Expr ::= <Name:str>;`
    """

    __slots__ = ("name",)
    __match_args__ = ("name",)
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = ()
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = (
        TokenSpec("Name", "name", "str"),
    )
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "Expr"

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


class Call(Expr):
    """`[Receiver.]name(args)`; `Name` is the function name. `ReceiverExpr` (Part B) is a
    receiver that is not a plain name: `Arm.gripper().open()` is
    `Call open ReceiverExpr=(Call gripper Receiver=Arm)`; see Receivers above. At most one of
    `Receiver` and `ReceiverExpr` is present.

    `Call : Expr ::= [Receiver:CompUse] <Name:str> Arg:Expr* [ReceiverExpr:Expr];`
    """

    __slots__ = ("name",)
    __match_args__ = ("receiver", "name", "arg_list", "receiver_expr")
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = (
        ChildSpec("Receiver", "receiver", "CompUse", "opt", "opt"),
        ChildSpec("Arg", "arg_list", "Expr", "list", "list"),
        ChildSpec("ReceiverExpr", "receiver_expr", "Expr", "opt", "opt"),
    )
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = (
        TokenSpec("Name", "name", "str"),
    )
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "Expr"

    name: str

    def __init__(
        self,
        receiver: CompUse | None,
        name: str,
        arg_list: Iterable[Expr],
        receiver_expr: Expr | None,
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
        self._kids = (
            _make_opt(self, receiver, CompUse, "Receiver", 0),
            _make_list(self, arg_list, Expr, "Arg", 1),
            _make_opt(self, receiver_expr, Expr, "ReceiverExpr", 2),
        )

    @property
    def receiver(self) -> CompUse | None:
        """The `[Receiver:CompUse]` child, or None."""
        kids = self._kids[0]._kids
        return kids[0] if kids else None  # type: ignore[return-value]

    @receiver.setter
    def receiver(self, value: CompUse | None) -> None:
        self._kids[0].set(value)  # type: ignore[attr-defined]

    @property
    def arg_list(self) -> List[Expr]:
        """The `Arg:Expr*` children (a `List` node)."""
        return self._kids[1]  # type: ignore[return-value]

    @property
    def receiver_expr(self) -> Expr | None:
        """The `[ReceiverExpr:Expr]` child, or None."""
        kids = self._kids[2]._kids
        return kids[0] if kids else None  # type: ignore[return-value]

    @receiver_expr.setter
    def receiver_expr(self, value: Expr | None) -> None:
        self._kids[2].set(value)  # type: ignore[attr-defined]


class Field(Expr):
    """`p.x` (B2): the field `Name` (x y z roll pitch yaw, checked by analysis) of the CVector
    `Target`; `p.x` on a plain name is `Field(VarUse p, "x")`.

    `Field : Expr ::= Target:Expr <Name:str>;`
    """

    __slots__ = ("name",)
    __match_args__ = ("target", "name")
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = (
        ChildSpec("Target", "target", "Expr", "one", "one"),
    )
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = (
        TokenSpec("Name", "name", "str"),
    )
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "Expr"

    name: str

    def __init__(self, target: Expr, name: str, *, span: Span | None = None) -> None:
        self.parent = None
        self._span = self._file = None
        if span is not None:
            self.span = span
        self._slot = None
        self._index = 0
        self._cache = None
        self.name = name
        if not isinstance(target, Expr) or target.parent is not None:
            raise _bad_child("Field", "Target", target, Expr)
        target.parent = self
        target._slot = "Target"
        target._index = 0
        self._kids = (target,)

    @property
    def target(self) -> Expr:
        """The `Target:Expr` child."""
        return self._kids[0]  # type: ignore[return-value]

    @target.setter
    def target(self, value: Expr) -> None:
        self.set_child(0, value)


class NumLit(Expr):
    """`42`, `1.5`, `.5`, `1e-3`, `90 deg`, `25 mm`: Text is the digits as written, IsInt says
      the
    text is an int literal (digits only), Unit is the suffix or "".

    `NumLit : Expr ::= <Text:str> <IsInt:bool> <Unit:str>;`
    """

    __slots__ = ("text", "is_int", "unit")
    __match_args__ = ("text", "is_int", "unit")
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = ()
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = (
        TokenSpec("Text", "text", "str"),
        TokenSpec("IsInt", "is_int", "bool"),
        TokenSpec("Unit", "unit", "str"),
    )
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "Expr"

    text: str
    is_int: bool
    unit: str

    def __init__(self, text: str, is_int: bool, unit: str, *, span: Span | None = None) -> None:
        self.parent = None
        self._span = self._file = None
        if span is not None:
            self.span = span
        self._slot = None
        self._index = 0
        self._cache = None
        self.text = text
        self.is_int = is_int
        self.unit = unit
        self._kids = _NO_KIDS


class CVectorLit(Expr):
    """`[x y z roll pitch yaw]` and `<j1 j2 ...>`.

    `CVectorLit : Expr ::= Element:Expr*;`
    """

    __slots__ = ()
    __match_args__ = ("element_list",)
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = (
        ChildSpec("Element", "element_list", "Expr", "list", "list"),
    )
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = ()
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "Expr"

    def __init__(self, element_list: Iterable[Expr], *, span: Span | None = None) -> None:
        self.parent = None
        self._span = self._file = None
        if span is not None:
            self.span = span
        self._slot = None
        self._index = 0
        self._cache = None
        self._kids = (_make_list(self, element_list, Expr, "Element", 0),)

    @property
    def element_list(self) -> List[Expr]:
        """The `Element:Expr*` children (a `List` node)."""
        return self._kids[0]  # type: ignore[return-value]


class JVectorLit(Expr):
    """`JVectorLit : Expr ::= Element:Expr*;`"""

    __slots__ = ()
    __match_args__ = ("element_list",)
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = (
        ChildSpec("Element", "element_list", "Expr", "list", "list"),
    )
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = ()
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "Expr"

    def __init__(self, element_list: Iterable[Expr], *, span: Span | None = None) -> None:
        self.parent = None
        self._span = self._file = None
        if span is not None:
            self.span = span
        self._slot = None
        self._index = 0
        self._cache = None
        self._kids = (_make_list(self, element_list, Expr, "Element", 0),)

    @property
    def element_list(self) -> List[Expr]:
        """The `Element:Expr*` children (a `List` node)."""
        return self._kids[0]  # type: ignore[return-value]


class BoolLit(Expr):
    """`true`, `false` (B2).

    `BoolLit : Expr ::= <Value:bool>;`
    """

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


class StringLit(Expr):
    """`"..."` (B1): `Value` is the decoded text (with the escapes \\" \\\\ \\n \\t
    replaced). Strings are only allowed as arguments of `print` (B7): the parser accepts
    one wherever a primary may stand, and analysis reports every other use (issue 11).

    `StringLit : Expr ::= <Value:str>;`
    """

    __slots__ = ("value",)
    __match_args__ = ("value",)
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = ()
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = (
        TokenSpec("Value", "value", "str"),
    )
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "Expr"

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


class Sub(Binary):
    """`Sub : Binary;`"""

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
            raise _bad_child("Sub", "Left", left, Expr)
        left.parent = self
        left._slot = "Left"
        left._index = 0
        if not isinstance(right, Expr) or right.parent is not None:
            raise _bad_child("Sub", "Right", right, Expr)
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


class Div(Binary):
    """`Div : Binary;`"""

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
            raise _bad_child("Div", "Left", left, Expr)
        left.parent = self
        left._slot = "Left"
        left._index = 0
        if not isinstance(right, Expr) or right.parent is not None:
            raise _bad_child("Div", "Right", right, Expr)
        right.parent = self
        right._slot = "Right"
        right._index = 1
        self._kids = (left, right,)


class Compose(Binary):
    """`A << B`: B is applied first, then A.

    `Compose : Binary;`
    """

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
            raise _bad_child("Compose", "Left", left, Expr)
        left.parent = self
        left._slot = "Left"
        left._index = 0
        if not isinstance(right, Expr) or right.parent is not None:
            raise _bad_child("Compose", "Right", right, Expr)
        right.parent = self
        right._slot = "Right"
        right._index = 1
        self._kids = (left, right,)


class Compare(Binary):
    """Comparisons (B2), non-associative: `a < b < c` is a syntax diagnostic.

    `abstract Compare : Binary;`
    """

    __slots__ = ()
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = (
        ChildSpec("Left", "left", "Expr", "one", "one"),
        ChildSpec("Right", "right", "Expr", "one", "one"),
    )
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = ()
    __ast_abstract__: ClassVar[bool] = True
    __ast_super__: ClassVar[str | None] = "Binary"

    def __init__(self, *args: object, **kwargs: object) -> None:
        raise TypeError("Compare is abstract and cannot be instantiated")


class Eq(Compare):
    """`Eq : Compare;`"""

    __slots__ = ()
    __match_args__ = ("left", "right")
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = (
        ChildSpec("Left", "left", "Expr", "one", "one"),
        ChildSpec("Right", "right", "Expr", "one", "one"),
    )
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = ()
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "Compare"

    def __init__(self, left: Expr, right: Expr, *, span: Span | None = None) -> None:
        self.parent = None
        self._span = self._file = None
        if span is not None:
            self.span = span
        self._slot = None
        self._index = 0
        self._cache = None
        if not isinstance(left, Expr) or left.parent is not None:
            raise _bad_child("Eq", "Left", left, Expr)
        left.parent = self
        left._slot = "Left"
        left._index = 0
        if not isinstance(right, Expr) or right.parent is not None:
            raise _bad_child("Eq", "Right", right, Expr)
        right.parent = self
        right._slot = "Right"
        right._index = 1
        self._kids = (left, right,)


class Ne(Compare):
    """`Ne : Compare;`"""

    __slots__ = ()
    __match_args__ = ("left", "right")
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = (
        ChildSpec("Left", "left", "Expr", "one", "one"),
        ChildSpec("Right", "right", "Expr", "one", "one"),
    )
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = ()
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "Compare"

    def __init__(self, left: Expr, right: Expr, *, span: Span | None = None) -> None:
        self.parent = None
        self._span = self._file = None
        if span is not None:
            self.span = span
        self._slot = None
        self._index = 0
        self._cache = None
        if not isinstance(left, Expr) or left.parent is not None:
            raise _bad_child("Ne", "Left", left, Expr)
        left.parent = self
        left._slot = "Left"
        left._index = 0
        if not isinstance(right, Expr) or right.parent is not None:
            raise _bad_child("Ne", "Right", right, Expr)
        right.parent = self
        right._slot = "Right"
        right._index = 1
        self._kids = (left, right,)


class Lt(Compare):
    """`Lt : Compare;`"""

    __slots__ = ()
    __match_args__ = ("left", "right")
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = (
        ChildSpec("Left", "left", "Expr", "one", "one"),
        ChildSpec("Right", "right", "Expr", "one", "one"),
    )
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = ()
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "Compare"

    def __init__(self, left: Expr, right: Expr, *, span: Span | None = None) -> None:
        self.parent = None
        self._span = self._file = None
        if span is not None:
            self.span = span
        self._slot = None
        self._index = 0
        self._cache = None
        if not isinstance(left, Expr) or left.parent is not None:
            raise _bad_child("Lt", "Left", left, Expr)
        left.parent = self
        left._slot = "Left"
        left._index = 0
        if not isinstance(right, Expr) or right.parent is not None:
            raise _bad_child("Lt", "Right", right, Expr)
        right.parent = self
        right._slot = "Right"
        right._index = 1
        self._kids = (left, right,)


class Le(Compare):
    """`Le : Compare;`"""

    __slots__ = ()
    __match_args__ = ("left", "right")
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = (
        ChildSpec("Left", "left", "Expr", "one", "one"),
        ChildSpec("Right", "right", "Expr", "one", "one"),
    )
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = ()
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "Compare"

    def __init__(self, left: Expr, right: Expr, *, span: Span | None = None) -> None:
        self.parent = None
        self._span = self._file = None
        if span is not None:
            self.span = span
        self._slot = None
        self._index = 0
        self._cache = None
        if not isinstance(left, Expr) or left.parent is not None:
            raise _bad_child("Le", "Left", left, Expr)
        left.parent = self
        left._slot = "Left"
        left._index = 0
        if not isinstance(right, Expr) or right.parent is not None:
            raise _bad_child("Le", "Right", right, Expr)
        right.parent = self
        right._slot = "Right"
        right._index = 1
        self._kids = (left, right,)


class Gt(Compare):
    """`Gt : Compare;`"""

    __slots__ = ()
    __match_args__ = ("left", "right")
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = (
        ChildSpec("Left", "left", "Expr", "one", "one"),
        ChildSpec("Right", "right", "Expr", "one", "one"),
    )
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = ()
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "Compare"

    def __init__(self, left: Expr, right: Expr, *, span: Span | None = None) -> None:
        self.parent = None
        self._span = self._file = None
        if span is not None:
            self.span = span
        self._slot = None
        self._index = 0
        self._cache = None
        if not isinstance(left, Expr) or left.parent is not None:
            raise _bad_child("Gt", "Left", left, Expr)
        left.parent = self
        left._slot = "Left"
        left._index = 0
        if not isinstance(right, Expr) or right.parent is not None:
            raise _bad_child("Gt", "Right", right, Expr)
        right.parent = self
        right._slot = "Right"
        right._index = 1
        self._kids = (left, right,)


class Ge(Compare):
    """`Ge : Compare;`"""

    __slots__ = ()
    __match_args__ = ("left", "right")
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = (
        ChildSpec("Left", "left", "Expr", "one", "one"),
        ChildSpec("Right", "right", "Expr", "one", "one"),
    )
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = ()
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "Compare"

    def __init__(self, left: Expr, right: Expr, *, span: Span | None = None) -> None:
        self.parent = None
        self._span = self._file = None
        if span is not None:
            self.span = span
        self._slot = None
        self._index = 0
        self._cache = None
        if not isinstance(left, Expr) or left.parent is not None:
            raise _bad_child("Ge", "Left", left, Expr)
        left.parent = self
        left._slot = "Left"
        left._index = 0
        if not isinstance(right, Expr) or right.parent is not None:
            raise _bad_child("Ge", "Right", right, Expr)
        right.parent = self
        right._slot = "Right"
        right._index = 1
        self._kids = (left, right,)


class Logic(Binary):
    """`a && b`, `a || b` (B2): short-circuit.

    `abstract Logic : Binary;`
    """

    __slots__ = ()
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = (
        ChildSpec("Left", "left", "Expr", "one", "one"),
        ChildSpec("Right", "right", "Expr", "one", "one"),
    )
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = ()
    __ast_abstract__: ClassVar[bool] = True
    __ast_super__: ClassVar[str | None] = "Binary"

    def __init__(self, *args: object, **kwargs: object) -> None:
        raise TypeError("Logic is abstract and cannot be instantiated")


class And(Logic):
    """`And : Logic;`"""

    __slots__ = ()
    __match_args__ = ("left", "right")
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = (
        ChildSpec("Left", "left", "Expr", "one", "one"),
        ChildSpec("Right", "right", "Expr", "one", "one"),
    )
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = ()
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "Logic"

    def __init__(self, left: Expr, right: Expr, *, span: Span | None = None) -> None:
        self.parent = None
        self._span = self._file = None
        if span is not None:
            self.span = span
        self._slot = None
        self._index = 0
        self._cache = None
        if not isinstance(left, Expr) or left.parent is not None:
            raise _bad_child("And", "Left", left, Expr)
        left.parent = self
        left._slot = "Left"
        left._index = 0
        if not isinstance(right, Expr) or right.parent is not None:
            raise _bad_child("And", "Right", right, Expr)
        right.parent = self
        right._slot = "Right"
        right._index = 1
        self._kids = (left, right,)


class Or(Logic):
    """`Or : Logic;`"""

    __slots__ = ()
    __match_args__ = ("left", "right")
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = (
        ChildSpec("Left", "left", "Expr", "one", "one"),
        ChildSpec("Right", "right", "Expr", "one", "one"),
    )
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = ()
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "Logic"

    def __init__(self, left: Expr, right: Expr, *, span: Span | None = None) -> None:
        self.parent = None
        self._span = self._file = None
        if span is not None:
            self.span = span
        self._slot = None
        self._index = 0
        self._cache = None
        if not isinstance(left, Expr) or left.parent is not None:
            raise _bad_child("Or", "Left", left, Expr)
        left.parent = self
        left._slot = "Left"
        left._index = 0
        if not isinstance(right, Expr) or right.parent is not None:
            raise _bad_child("Or", "Right", right, Expr)
        right.parent = self
        right._slot = "Right"
        right._index = 1
        self._kids = (left, right,)


class Unary(Expr):
    """`abstract Unary : Expr ::= Operand:Expr;`"""

    __slots__ = ()
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = (
        ChildSpec("Operand", "operand", "Expr", "one", "one"),
    )
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = ()
    __ast_abstract__: ClassVar[bool] = True
    __ast_super__: ClassVar[str | None] = "Expr"

    def __init__(self, *args: object, **kwargs: object) -> None:
        raise TypeError("Unary is abstract and cannot be instantiated")

    @property
    def operand(self) -> Expr:
        """The `Operand:Expr` child."""
        return self._kids[0]  # type: ignore[return-value]

    @operand.setter
    def operand(self, value: Expr) -> None:
        self.set_child(0, value)


class Neg(Unary):
    """`Neg : Unary;`"""

    __slots__ = ()
    __match_args__ = ("operand",)
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = (
        ChildSpec("Operand", "operand", "Expr", "one", "one"),
    )
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = ()
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "Unary"

    def __init__(self, operand: Expr, *, span: Span | None = None) -> None:
        self.parent = None
        self._span = self._file = None
        if span is not None:
            self.span = span
        self._slot = None
        self._index = 0
        self._cache = None
        if not isinstance(operand, Expr) or operand.parent is not None:
            raise _bad_child("Neg", "Operand", operand, Expr)
        operand.parent = self
        operand._slot = "Operand"
        operand._index = 0
        self._kids = (operand,)


class Not(Unary):
    """`!b` (B2).

    `Not : Unary;`
    """

    __slots__ = ()
    __match_args__ = ("operand",)
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = (
        ChildSpec("Operand", "operand", "Expr", "one", "one"),
    )
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = ()
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "Unary"

    def __init__(self, operand: Expr, *, span: Span | None = None) -> None:
        self.parent = None
        self._span = self._file = None
        if span is not None:
            self.span = span
        self._slot = None
        self._index = 0
        self._cache = None
        if not isinstance(operand, Expr) or operand.parent is not None:
            raise _bad_child("Not", "Operand", operand, Expr)
        operand.parent = self
        operand._slot = "Operand"
        operand._index = 0
        self._kids = (operand,)


class TransformLit(Expr):
    """Transformation literals, one node kind per constructor.

    `abstract TransformLit : Expr;`
    """

    __slots__ = ()
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = ()
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = ()
    __ast_abstract__: ClassVar[bool] = True
    __ast_super__: ClassVar[str | None] = "Expr"

    def __init__(self, *args: object, **kwargs: object) -> None:
        raise TypeError("TransformLit is abstract and cannot be instantiated")


class ScaleLit(TransformLit):
    """`ScaleLit : TransformLit ::= Factor:Expr;`"""

    __slots__ = ()
    __match_args__ = ("factor",)
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = (
        ChildSpec("Factor", "factor", "Expr", "one", "one"),
    )
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = ()
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "TransformLit"

    def __init__(self, factor: Expr, *, span: Span | None = None) -> None:
        self.parent = None
        self._span = self._file = None
        if span is not None:
            self.span = span
        self._slot = None
        self._index = 0
        self._cache = None
        if not isinstance(factor, Expr) or factor.parent is not None:
            raise _bad_child("ScaleLit", "Factor", factor, Expr)
        factor.parent = self
        factor._slot = "Factor"
        factor._index = 0
        self._kids = (factor,)

    @property
    def factor(self) -> Expr:
        """The `Factor:Expr` child."""
        return self._kids[0]  # type: ignore[return-value]

    @factor.setter
    def factor(self, value: Expr) -> None:
        self.set_child(0, value)


class TranslateLit(TransformLit):
    """`TranslateLit : TransformLit ::= Offset:Expr;`"""

    __slots__ = ()
    __match_args__ = ("offset",)
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = (
        ChildSpec("Offset", "offset", "Expr", "one", "one"),
    )
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = ()
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "TransformLit"

    def __init__(self, offset: Expr, *, span: Span | None = None) -> None:
        self.parent = None
        self._span = self._file = None
        if span is not None:
            self.span = span
        self._slot = None
        self._index = 0
        self._cache = None
        if not isinstance(offset, Expr) or offset.parent is not None:
            raise _bad_child("TranslateLit", "Offset", offset, Expr)
        offset.parent = self
        offset._slot = "Offset"
        offset._index = 0
        self._kids = (offset,)

    @property
    def offset(self) -> Expr:
        """The `Offset:Expr` child."""
        return self._kids[0]  # type: ignore[return-value]

    @offset.setter
    def offset(self, value: Expr) -> None:
        self.set_child(0, value)


class RotateLit(TransformLit):
    """`abstract RotateLit : TransformLit ::= Angle:Expr;`"""

    __slots__ = ()
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = (
        ChildSpec("Angle", "angle", "Expr", "one", "one"),
    )
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = ()
    __ast_abstract__: ClassVar[bool] = True
    __ast_super__: ClassVar[str | None] = "TransformLit"

    def __init__(self, *args: object, **kwargs: object) -> None:
        raise TypeError("RotateLit is abstract and cannot be instantiated")

    @property
    def angle(self) -> Expr:
        """The `Angle:Expr` child."""
        return self._kids[0]  # type: ignore[return-value]

    @angle.setter
    def angle(self, value: Expr) -> None:
        self.set_child(0, value)


class RotateXLit(RotateLit):
    """`RotateXLit : RotateLit;`"""

    __slots__ = ()
    __match_args__ = ("angle",)
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = (
        ChildSpec("Angle", "angle", "Expr", "one", "one"),
    )
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = ()
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "RotateLit"

    def __init__(self, angle: Expr, *, span: Span | None = None) -> None:
        self.parent = None
        self._span = self._file = None
        if span is not None:
            self.span = span
        self._slot = None
        self._index = 0
        self._cache = None
        if not isinstance(angle, Expr) or angle.parent is not None:
            raise _bad_child("RotateXLit", "Angle", angle, Expr)
        angle.parent = self
        angle._slot = "Angle"
        angle._index = 0
        self._kids = (angle,)


class RotateYLit(RotateLit):
    """`RotateYLit : RotateLit;`"""

    __slots__ = ()
    __match_args__ = ("angle",)
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = (
        ChildSpec("Angle", "angle", "Expr", "one", "one"),
    )
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = ()
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "RotateLit"

    def __init__(self, angle: Expr, *, span: Span | None = None) -> None:
        self.parent = None
        self._span = self._file = None
        if span is not None:
            self.span = span
        self._slot = None
        self._index = 0
        self._cache = None
        if not isinstance(angle, Expr) or angle.parent is not None:
            raise _bad_child("RotateYLit", "Angle", angle, Expr)
        angle.parent = self
        angle._slot = "Angle"
        angle._index = 0
        self._kids = (angle,)


class RotateZLit(RotateLit):
    """`RotateZLit : RotateLit;`"""

    __slots__ = ()
    __match_args__ = ("angle",)
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = (
        ChildSpec("Angle", "angle", "Expr", "one", "one"),
    )
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = ()
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "RotateLit"

    def __init__(self, angle: Expr, *, span: Span | None = None) -> None:
        self.parent = None
        self._span = self._file = None
        if span is not None:
            self.span = span
        self._slot = None
        self._index = 0
        self._cache = None
        if not isinstance(angle, Expr) or angle.parent is not None:
            raise _bad_child("RotateZLit", "Angle", angle, Expr)
        angle.parent = self
        angle._slot = "Angle"
        angle._index = 0
        self._kids = (angle,)


class MirrorLit(TransformLit):
    """`abstract MirrorLit : TransformLit;`"""

    __slots__ = ()
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = ()
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = ()
    __ast_abstract__: ClassVar[bool] = True
    __ast_super__: ClassVar[str | None] = "TransformLit"

    def __init__(self, *args: object, **kwargs: object) -> None:
        raise TypeError("MirrorLit is abstract and cannot be instantiated")


class MirrorXLit(MirrorLit):
    """`MirrorXLit : MirrorLit;`"""

    __slots__ = ()
    __match_args__ = ()
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = ()
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = ()
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "MirrorLit"

    def __init__(self, *, span: Span | None = None) -> None:
        self.parent = None
        self._span = self._file = None
        if span is not None:
            self.span = span
        self._slot = None
        self._index = 0
        self._cache = None
        self._kids = _NO_KIDS


class MirrorYLit(MirrorLit):
    """`MirrorYLit : MirrorLit;`"""

    __slots__ = ()
    __match_args__ = ()
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = ()
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = ()
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "MirrorLit"

    def __init__(self, *, span: Span | None = None) -> None:
        self.parent = None
        self._span = self._file = None
        if span is not None:
            self.span = span
        self._slot = None
        self._index = 0
        self._cache = None
        self._kids = _NO_KIDS


class MirrorZLit(MirrorLit):
    """`MirrorZLit : MirrorLit;`"""

    __slots__ = ()
    __match_args__ = ()
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = ()
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = ()
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "MirrorLit"

    def __init__(self, *, span: Span | None = None) -> None:
        self.parent = None
        self._span = self._file = None
        if span is not None:
            self.span = span
        self._slot = None
        self._index = 0
        self._cache = None
        self._kids = _NO_KIDS


class PoseLit(TransformLit):
    """`Pose p` (B5): the rigid transformation mapping the base frame onto the frame at `Frame`.

    `PoseLit : TransformLit ::= Frame:Expr;`
    """

    __slots__ = ()
    __match_args__ = ("frame",)
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = (
        ChildSpec("Frame", "frame", "Expr", "one", "one"),
    )
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = ()
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "TransformLit"

    def __init__(self, frame: Expr, *, span: Span | None = None) -> None:
        self.parent = None
        self._span = self._file = None
        if span is not None:
            self.span = span
        self._slot = None
        self._index = 0
        self._cache = None
        if not isinstance(frame, Expr) or frame.parent is not None:
            raise _bad_child("PoseLit", "Frame", frame, Expr)
        frame.parent = self
        frame._slot = "Frame"
        frame._index = 0
        self._kids = (frame,)

    @property
    def frame(self) -> Expr:
        """The `Frame:Expr` child."""
        return self._kids[0]  # type: ignore[return-value]

    @frame.setter
    def frame(self, value: Expr) -> None:
        self.set_child(0, value)


class PredefinedFunc(FuncDecl):
    """A predefined function (docs/language.md A7), built from the robot model by the
    `predefined` nonterminal attribute of `analysis/predefined.py`, never parsed:
    `length(CVector)`, `C.moveTo(JVector)`, `C.moveTo(CVector)`, `C.s()` per SRDF group_state.
    `Kind` is "length", "move-joints", "move-pose" or "state"; the body is empty; no span.

    `PredefinedFunc : FuncDecl ::= <Kind:str>;`
    """

    __slots__ = ("kind",)
    __match_args__ = ("return_type", "receiver", "name", "param_list", "body", "kind")
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = (
        ChildSpec("ReturnType", "return_type", "TypeUse", "one", "one"),
        ChildSpec("Receiver", "receiver", "CompUse", "opt", "opt"),
        ChildSpec("Param", "param_list", "Param", "list", "list"),
        ChildSpec("Body", "body", "Block", "one", "one"),
    )
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = (
        TokenSpec("Name", "name", "str"),
        TokenSpec("Kind", "kind", "str"),
    )
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = "FuncDecl"

    kind: str

    def __init__(
        self,
        return_type: TypeUse,
        receiver: CompUse | None,
        name: str,
        param_list: Iterable[Param],
        body: Block,
        kind: str,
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
        self.kind = kind
        if not isinstance(return_type, TypeUse) or return_type.parent is not None:
            raise _bad_child("PredefinedFunc", "ReturnType", return_type, TypeUse)
        return_type.parent = self
        return_type._slot = "ReturnType"
        return_type._index = 0
        if not isinstance(body, Block) or body.parent is not None:
            raise _bad_child("PredefinedFunc", "Body", body, Block)
        body.parent = self
        body._slot = "Body"
        body._index = 3
        self._kids = (
            return_type,
            _make_opt(self, receiver, CompUse, "Receiver", 1),
            _make_list(self, param_list, Param, "Param", 2),
            body,
        )


class Compilation(Node):
    """The root of an analysed program (added by analysis, not by the parser): the program and
    the robot model it is checked and run against (`analysis/robot.py`), and the source file
    name diagnostics use.

    `Compilation ::= Program:Program <Model:rdsl.robots.model.RobotModel> <File:str>;`
    """

    __slots__ = ("model", "file")
    __match_args__ = ("program", "model", "file")
    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = (
        ChildSpec("Program", "program", "Program", "one", "one"),
    )
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = (
        TokenSpec("Model", "model", "rdsl.robots.model.RobotModel"),
        TokenSpec("File", "file", "str"),
    )
    __ast_abstract__: ClassVar[bool] = False
    __ast_super__: ClassVar[str | None] = None

    model: rdsl.robots.model.RobotModel
    file: str

    def __init__(
        self,
        program: Program,
        model: rdsl.robots.model.RobotModel,
        file: str,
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
        self.model = model
        self.file = file
        if not isinstance(program, Program) or program.parent is not None:
            raise _bad_child("Compilation", "Program", program, Program)
        program.parent = self
        program._slot = "Program"
        program._index = 0
        self._kids = (program,)

    @property
    def program(self) -> Program:
        """The `Program:Program` child."""
        return self._kids[0]  # type: ignore[return-value]

    @program.setter
    def program(self, value: Program) -> None:
        self.set_child(0, value)


NODE_CLASSES: dict[str, type[Node]] = {
    "Program": Program,
    "Block": Block,
    "Stmt": Stmt,
    "VarDecl": VarDecl,
    "Assign": Assign,
    "FuncDecl": FuncDecl,
    "CallStmt": CallStmt,
    "Return": Return,
    "Sync": Sync,
    "SyncAfter": SyncAfter,
    "SyncAll": SyncAll,
    "Repeat": Repeat,
    "TransformBlock": TransformBlock,
    "IsStmt": IsStmt,
    "If": If,
    "While": While,
    "Follows": Follows,
    "Together": Together,
    "AbstractComp": AbstractComp,
    "AbstractFunc": AbstractFunc,
    "Param": Param,
    "TypeUse": TypeUse,
    "ComponentTypeUse": ComponentTypeUse,
    "JVectorTypeUse": JVectorTypeUse,
    "CompUse": CompUse,
    "Expr": Expr,
    "VarUse": VarUse,
    "Call": Call,
    "Field": Field,
    "NumLit": NumLit,
    "CVectorLit": CVectorLit,
    "JVectorLit": JVectorLit,
    "BoolLit": BoolLit,
    "StringLit": StringLit,
    "Binary": Binary,
    "Add": Add,
    "Sub": Sub,
    "Mul": Mul,
    "Div": Div,
    "Compose": Compose,
    "Compare": Compare,
    "Eq": Eq,
    "Ne": Ne,
    "Lt": Lt,
    "Le": Le,
    "Gt": Gt,
    "Ge": Ge,
    "Logic": Logic,
    "And": And,
    "Or": Or,
    "Unary": Unary,
    "Neg": Neg,
    "Not": Not,
    "TransformLit": TransformLit,
    "ScaleLit": ScaleLit,
    "TranslateLit": TranslateLit,
    "RotateLit": RotateLit,
    "RotateXLit": RotateXLit,
    "RotateYLit": RotateYLit,
    "RotateZLit": RotateZLit,
    "MirrorLit": MirrorLit,
    "MirrorXLit": MirrorXLit,
    "MirrorYLit": MirrorYLit,
    "MirrorZLit": MirrorZLit,
    "PoseLit": PoseLit,
    "PredefinedFunc": PredefinedFunc,
    "Compilation": Compilation,
}
_bind_node_classes(NODE_CLASSES)
