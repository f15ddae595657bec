"""PicoJava name analysis in pASTadd: the benchmark's peer half (runs under Python 3.13).

The same grammar and attributes as `examples/picojava` (rdsl), written the way pASTadd's own
documentation writes them: node classes with `child()`/`child_list()`/`token()` descriptors
(what `pastadd.grammar.generate_grammar` emits for the .ast below), synthesized attributes
as plain functions assigned to classes, inherited equations with `@inh(Parent.child)`, an
NTA for the predefined type, and a collection with `contribute` for the errors.

    Program ::= Block;
    Block ::= BlockStmt*;
    abstract BlockStmt;  abstract Stmt : BlockStmt;
    abstract Decl : BlockStmt ::= <Name>;  abstract TypeDecl : Decl;
    ClassDecl : TypeDecl ::= [Superclass:IdUse] Body:Block;
    VarDecl : Decl ::= TypeAccess:Access;
    AssignStmt : Stmt ::= Variable:Access Value:Exp;
    WhileStmt : Stmt ::= Condition:Exp Body:Stmt;
    abstract Exp;  abstract Access : Exp;
    abstract IdUse : Access ::= <Name>;  Use : IdUse;
    Dot : Access ::= ObjectReference:Access IdUse;
    BooleanLiteral : Exp ::= <Value>;
    PrimitiveDecl : TypeDecl;

Run as a script it is the subprocess the bench starts: it reads a tree description
(`bench/picojava_tree.py` format) from a JSON file, builds and evaluates it once, and prints
one JSON object: build and evaluation CPU seconds (`time.process_time`), and the counts the
bench compares with rdsl's.
One run per process, because pASTadd keeps every node it ever made in a module-level
registry (`pastadd._incremental._node_registry`) and dependency graph: a fresh interpreter
per repetition is its clean state.
"""

from __future__ import annotations

import gc
import json
import sys
import time
from collections.abc import Sequence
from typing import Any

from pastadd import ASTNode, child, child_list, circular, collection, contribute, inh, nta, token

# ---------------------------------------------------------------- node classes (the grammar)


class Program(ASTNode):
    """Program ::= Block;"""

    block = child()


class Block(ASTNode):
    """Block ::= BlockStmt*;"""

    block_stmts = child_list()


class BlockStmt(ASTNode):
    """abstract BlockStmt;"""

    _abstract = True


class Stmt(BlockStmt):
    """abstract Stmt : BlockStmt;"""

    _abstract = True


class Decl(BlockStmt):
    """abstract Decl : BlockStmt ::= <Name>;"""

    _abstract = True
    name = token(default=None)


class TypeDecl(Decl):
    """abstract TypeDecl : Decl;"""

    _abstract = True


class ClassDecl(TypeDecl):
    """ClassDecl : TypeDecl ::= [Superclass:IdUse] Body:Block;"""

    superclass = child(optional=True)
    body = child()


class PrimitiveDecl(TypeDecl):
    """PrimitiveDecl : TypeDecl;"""


class VarDecl(Decl):
    """VarDecl : Decl ::= TypeAccess:Access;"""

    type_access = child()


class AssignStmt(Stmt):
    """AssignStmt : Stmt ::= Variable:Access Value:Exp;"""

    variable = child()
    value = child()


class WhileStmt(Stmt):
    """WhileStmt : Stmt ::= Condition:Exp Body:Stmt;"""

    condition = child()
    body = child()


class Exp(ASTNode):
    """abstract Exp;"""

    _abstract = True


class Access(Exp):
    """abstract Access : Exp;"""

    _abstract = True


class IdUse(Access):
    """abstract IdUse : Access ::= <Name>;"""

    _abstract = True
    name = token(default=None)


class Use(IdUse):
    """Use : IdUse;"""


class Dot(Access):
    """Dot : Access ::= ObjectReference:Access IdUse;"""

    object_reference = child()
    id_use = child()


class BooleanLiteral(Exp):
    """BooleanLiteral : Exp ::= <Value>;"""

    value = token(default=None)


# ---------------------------------------------------------------- name analysis


CLASS_BODY_INDEX = 1
"""ClassDecl's children: [Superclass] (0, None when absent), Body (1)."""
DOT_MEMBER_INDEX = 1
"""Dot's children: ObjectReference (0), IdUse (1)."""


@nta(Program)
def predefined_types(self: Program) -> list[PrimitiveDecl]:
    """The predefined types, as a computed subtree under the program (JastAdd's NTA)."""
    boolean = PrimitiveDecl()
    boolean.name = "boolean"
    return [boolean]


def _local_lookup(self: Block, name: str, index: int) -> Decl | None:
    """The declaration of `name` among the first `index` statements (declare before use)."""
    for stmt in self.block_stmts[:index]:
        if isinstance(stmt, Decl) and stmt.name == name:
            return stmt
    return None


Block.local_lookup = _local_lookup


def _member_lookup(self: Block, name: str) -> Decl | None:
    """The declaration of `name` anywhere in the block (a class body's members)."""
    for stmt in self.block_stmts:
        if isinstance(stmt, Decl) and stmt.name == name:
            return stmt
    return None


Block.member_lookup = _member_lookup


@inh(Program)
def lookup(self: Program, child_index: int, name: str) -> Decl | None:
    """Outermost scope: the predefined types."""
    for decl in self.predefined_types:
        if decl.name == name:
            return decl
    return None


def _block_lookup(self: Block, child_index: int, name: str) -> Decl | None:
    """In a block: the declarations before the statement, then the enclosing scope."""
    decl = self.local_lookup(name, child_index)
    return decl if decl is not None else self.lookup(name)


inh(Block.block_stmts).lookup = _block_lookup


def _class_body_lookup(self: ClassDecl, child_index: int, name: str) -> Decl | None:
    """In a class body: the superclass chain's members, then the scope around the class.

    For all children, told apart by index (the superclass name, child 0, is looked up around
    the class), for the reason given at `_dot_lookup`.
    """
    if child_index != CLASS_BODY_INDEX:
        return self.lookup(name)
    superclass = self.superclass_decl
    if superclass is not None:
        decl = superclass.remote_lookup(name)
        if decl is not None:
            return decl
    return self.lookup(name)


inh(ClassDecl).lookup = _class_body_lookup


def _dot_lookup(self: Dot, child_index: int, name: str) -> Decl | None:
    """In `a.b`, `b` names a member of the class that is the type of `a`.

    Registered for all of Dot's children and told apart by index (0 is `a`, which is looked
    up in the enclosing scope, 1 is `b`), not as `@inh(Dot.id_use)`: pASTadd matches a
    child-targeted equation by first evaluating every argument-free synthesized attribute of
    the parent (`_build_child_targets`), here `Dot.decl`, which re-enters this very lookup
    before the equation is matched and caches the enclosing scope's answer for `b`; on
    ClassDecl the same re-entry inside the circular superclass check caches a None
    superclass. Both give wrong counts (the bench's oracle catches them); an equation for
    all children is pASTadd's own documented form and is never matched that way.
    """
    if child_index != DOT_MEMBER_INDEX:
        return self.lookup(name)
    decl = self.object_reference.decl
    type_decl = decl.type_decl if decl is not None else None
    return type_decl.remote_lookup(name) if type_decl is not None else None


inh(Dot).lookup = _dot_lookup

IdUse.decl = lambda self: self.lookup(self.name)
Dot.decl = lambda self: self.id_use.decl


def _named_superclass(self: ClassDecl) -> ClassDecl | None:
    """The class the superclass name denotes, cycles or not (None: none, or not a class)."""
    if self.superclass is None:
        return None
    decl = self.superclass.decl
    return decl if isinstance(decl, ClassDecl) else None


ClassDecl.named_superclass = _named_superclass


def _has_cycle_on_superclass_chain(self: ClassDecl) -> bool:
    """Whether following superclasses from this class never ends (a fixpoint from True)."""
    superclass = self.named_superclass
    return superclass is not None and superclass.has_cycle_on_superclass_chain


ClassDecl.has_cycle_on_superclass_chain = circular(bottom=True)(_has_cycle_on_superclass_chain)


def _superclass_decl(self: ClassDecl) -> ClassDecl | None:
    """The superclass used for lookup: None on a cyclic chain."""
    if self.has_cycle_on_superclass_chain:
        return None
    return self.named_superclass


ClassDecl.superclass_decl = _superclass_decl


def _class_remote_lookup(self: ClassDecl, name: str) -> Decl | None:
    """A member of this class or, failing that, of its superclass chain."""
    decl = self.body.member_lookup(name)
    if decl is not None:
        return decl
    superclass = self.superclass_decl
    return superclass.remote_lookup(name) if superclass is not None else None


ClassDecl.remote_lookup = _class_remote_lookup
PrimitiveDecl.remote_lookup = lambda self, name: None

# ---------------------------------------------------------------- type analysis (what Dot needs)

ClassDecl.type_decl = lambda self: self
PrimitiveDecl.type_decl = lambda self: self


def _var_type_decl(self: VarDecl) -> TypeDecl | None:
    """The declared type: what the type access names, if that is a type."""
    decl = self.type_access.decl
    return decl.type_decl if isinstance(decl, TypeDecl) else None


VarDecl.type_decl = _var_type_decl

# ---------------------------------------------------------------- errors

Program.errors = collection(bottom=list, combine=list.append)
contribute(
    IdUse,
    lambda self: f"cannot find symbol {self.name}",
    to=Program.errors,
    when=lambda self: self.decl is None,
    target=lambda self: self._find_root(),
)

# ---------------------------------------------------------------- building from the description


def _use(name: str) -> Use:
    use = Use()
    use.name = name
    return use


def build_tree(spec: Sequence[Any]) -> Program:
    """The pASTadd tree for a `picojava_tree` description.

    Recursive over the description's nesting (a few dozen levels for generated programs;
    pASTadd's own tree walks are recursive too).
    """
    if spec[0] != "Program":
        raise ValueError(f"a description starts with 'Program', not {spec[0]!r}")
    return Program(block=Block(block_stmts=[_stmt(s) for s in spec[1]]))


def _stmt(spec: Sequence[Any]) -> BlockStmt:
    kind = spec[0]
    if kind == "ClassDecl":
        decl = ClassDecl(
            superclass=_use(spec[2]) if spec[2] is not None else None,
            body=Block(block_stmts=[_stmt(s) for s in spec[3]]),
        )
        decl.name = spec[1]
        return decl
    if kind == "VarDecl":
        var = VarDecl(type_access=_access(spec[2]))
        var.name = spec[1]
        return var
    if kind == "AssignStmt":
        return AssignStmt(variable=_access(spec[1]), value=_exp(spec[2]))
    if kind == "WhileStmt":
        return WhileStmt(condition=_exp(spec[1]), body=_stmt(spec[2]))
    raise ValueError(f"not a statement: {kind!r}")


def _exp(spec: Sequence[Any]) -> Exp:
    if spec[0] == "BooleanLiteral":
        literal = BooleanLiteral()
        literal.value = spec[1]
        return literal
    return _access(spec)


def _access(spec: Sequence[Any]) -> Access:
    kind = spec[0]
    if kind == "Use":
        return _use(spec[1])
    if kind == "Dot":
        return Dot(object_reference=_access(spec[1]), id_use=_use(spec[2]))
    raise ValueError(f"not an access: {kind!r}")


def id_uses(program: Program) -> list[IdUse]:
    """Every IdUse in the tree, preorder (what the bench evaluates `decl` on)."""
    found: list[IdUse] = []
    stack: list[ASTNode] = [program]
    while stack:
        node = stack.pop()
        if isinstance(node, IdUse):
            found.append(node)
        stack.extend(reversed([c for c in node.children.data if c is not None]))
    return found


def evaluate(program: Program, uses: Sequence[IdUse]) -> tuple[int, int]:
    """Every use's `decl` and the error collection: (resolved uses, errors)."""
    resolved = sum(1 for use in uses if use.decl is not None)
    return resolved, len(program.errors)


def run(spec: Sequence[Any]) -> dict[str, Any]:
    """Build and evaluate once, timed; the bench's measurement of pASTadd."""
    start = time.process_time()
    program = build_tree(spec)
    built = time.process_time()
    uses = id_uses(program)  # finding the uses is timed by neither side
    evaluating = time.process_time()
    resolved, errors = evaluate(program, uses)
    done = time.process_time()
    return {
        "build_seconds": built - start,
        "eval_seconds": done - evaluating,
        "uses": len(uses),
        "resolved": resolved,
        "errors": errors,
    }


def main(argv: Sequence[str]) -> int:
    """`python pastadd_picojava.py SPEC.json`: print one JSON result line."""
    if len(argv) != 1:
        print("usage: pastadd_picojava.py SPEC.json", file=sys.stderr)
        return 2
    with open(argv[0], encoding="utf-8") as handle:
        spec = json.load(handle)
    sys.setrecursionlimit(max(sys.getrecursionlimit(), 20_000))
    gc.collect()
    print(json.dumps(run(spec)))
    return 0


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))
