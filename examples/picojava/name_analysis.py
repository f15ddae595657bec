"""PicoJava name analysis: which declaration every identifier use denotes.

The lookup rules (JastAdd's PicoJava; the benchmark's oracle in bench/picojava_tree.py
follows the same ones):
- in a block, a use sees the declarations *before* its statement, then the enclosing scope;
- in a class body, after the body's own earlier declarations, the members of the superclass
  chain, then the scope around the class; a superclass name is looked up around the class;
- in `a.b`, `b` is looked up among the members of the class that is the type of `a` (and its
  superclasses) only;
- the outermost scope holds the predefined types (`boolean`), an NTA of the program.
A name that resolves nowhere is an error, collected by `errors` on the program.

The superclass chain is cycle-safe: `has_cycle_on_superclass_chain` is a circular attribute,
and a class on (or extending into) a cycle has no superclass for lookup purposes.
`type_decl` lives here rather than in type_analysis because `a.b` needs the type of `a`.
"""

from __future__ import annotations

from rdsl.aspects import Aspect
from rdsl.ast_spec.node import List, Node
from rdsl.ast_spec.source import Diagnostic, Span, error

from .nodes import (
    Access,
    Block,
    ClassDecl,
    Decl,
    Dot,
    IdUse,
    PrimitiveDecl,
    Program,
    TypeDecl,
    VarDecl,
)

aspect = Aspect(__name__)

NO_SPAN = Span("<picojava>", 1, 1, 1, 1)
"""Where a diagnostic points when the tree was built without source spans."""


@aspect.nta(Program)
def predefined_type(program: Program) -> List[TypeDecl]:
    """The predefined types, a computed subtree under the program."""
    return List([PrimitiveDecl("boolean")])


@aspect.syn(Block)
def local_lookup(block: Block, name: str, before: int) -> Decl | None:
    """The first declaration of `name` among the block's first `before` statements."""
    stmts = block.block_stmt_list
    for k in range(min(before, len(stmts))):
        stmt = stmts[k]
        if isinstance(stmt, Decl) and stmt.name == name:
            return stmt
    return None


@aspect.syn(Block)
def member_lookup(block: Block, name: str) -> Decl | None:
    """The first declaration of `name` anywhere in the block (a class body's members)."""
    for stmt in block.block_stmt_list:
        if isinstance(stmt, Decl) and stmt.name == name:
            return stmt
    return None


lookup = aspect.inh("lookup", on=Node, params=1)
"""lookup(node, name): the declaration `name` denotes at `node`, or None."""


@lookup.equation(Program)
def _lookup_in_program(program: Program, child: Node, name: str) -> Decl | None:
    for decl in predefined_type(program):
        if decl.name == name:
            return decl
    return None


@lookup.equation(Block, child="block_stmt_list")
def _lookup_in_block(block: Block, child: Node, name: str) -> Decl | None:
    decl = local_lookup(block, name, child.child_index)
    return decl if decl is not None else lookup(block, name)


@lookup.equation(ClassDecl, child="body")
def _lookup_in_class_body(cls: ClassDecl, child: Node, name: str) -> Decl | None:
    superclass = superclass_decl(cls)
    if superclass is not None:
        decl = remote_lookup(superclass, name)
        if decl is not None:
            return decl
    return lookup(cls, name)


@lookup.equation(Dot, child="id_use")
def _lookup_member(dot: Dot, child: Node, name: str) -> Decl | None:
    target = decl(dot.object_reference)
    type_ = type_decl(target) if target is not None else None
    return remote_lookup(type_, name) if type_ is not None else None


@aspect.syn(Access)
def decl(access: Access) -> Decl | None:
    """The declaration an access denotes (None if it names nothing)."""
    raise NotImplementedError(f"decl of {type(access).__name__}")  # every Access refines it


@decl.equation(IdUse)
def _decl_of_use(use: IdUse) -> Decl | None:
    return lookup(use, use.name)


@decl.equation(Dot)
def _decl_of_dot(dot: Dot) -> Decl | None:
    return decl(dot.id_use)


@aspect.syn(ClassDecl)
def named_superclass(cls: ClassDecl) -> ClassDecl | None:
    """The class the superclass name denotes, cycles or not (None: none, or not a class)."""
    use = cls.superclass
    if use is None:
        return None
    found = decl(use)
    return found if isinstance(found, ClassDecl) else None


@aspect.circular(ClassDecl, bottom=True)
def has_cycle_on_superclass_chain(cls: ClassDecl) -> bool:
    """Whether following superclasses from `cls` never ends (a fixpoint from True)."""
    superclass = named_superclass(cls)
    return superclass is not None and has_cycle_on_superclass_chain(superclass)


@aspect.syn(ClassDecl)
def superclass_decl(cls: ClassDecl) -> ClassDecl | None:
    """The superclass used for lookup: None on a cyclic chain."""
    if has_cycle_on_superclass_chain(cls):
        return None
    return named_superclass(cls)


@aspect.syn(TypeDecl)
def remote_lookup(type_: TypeDecl, name: str) -> Decl | None:
    """A member `name` of the type, seen from outside (a primitive type has none)."""
    return None


@remote_lookup.equation(ClassDecl)
def _remote_lookup_in_class(cls: ClassDecl, name: str) -> Decl | None:
    found = member_lookup(cls.body, name)
    if found is not None:
        return found
    superclass = superclass_decl(cls)
    return remote_lookup(superclass, name) if superclass is not None else None


@aspect.syn(Decl)
def type_decl(decl_: Decl) -> TypeDecl | None:
    """The type of what a declaration declares: a type is its own; a variable's is what its
    type access names, if that is a type."""
    return decl_ if isinstance(decl_, TypeDecl) else None


@type_decl.equation(VarDecl)
def _type_of_variable(var: VarDecl) -> TypeDecl | None:
    found = decl(var.type_access)
    return type_decl(found) if isinstance(found, TypeDecl) else None


errors = aspect.coll("errors", on=Program, initial=list, add=list.append)
"""errors(program): a diagnostic per identifier use that resolves nowhere, in tree order."""


@errors.contribution(IdUse, when=lambda use: decl(use) is None, to=lambda use: use.root())
def _unknown_name(use: IdUse) -> Diagnostic:
    return error(use.span or NO_SPAN, "unknown-name", f"cannot find symbol {use.name}")
