"""PicoJava type analysis: the type of every expression, subtyping, and type errors.

`is_subtype_of` follows the superclass names as written, so on a cyclic chain it would
recurse forever as a plain attribute; it is a circular attribute (from False) instead, which
makes it terminate on any chain and answer "not a subtype" for classes only reachable
through the cycle without meeting the other type.
"""

from __future__ import annotations

from rdsl.aspects import Aspect
from rdsl.ast_spec.source import Diagnostic, error

from .name_analysis import NO_SPAN, decl, lookup, named_superclass, type_decl
from .nodes import (
    Access,
    AssignStmt,
    BooleanLiteral,
    ClassDecl,
    Exp,
    PrimitiveDecl,
    Program,
    TypeDecl,
    WhileStmt,
)

aspect = Aspect(__name__)


@aspect.syn(Exp)
def type_of(exp: Exp) -> TypeDecl | None:
    """The type of an expression (None when it cannot be told: unknown names)."""
    raise NotImplementedError(f"type_of {type(exp).__name__}")  # every Exp refines it


@type_of.equation(Access)
def _type_of_access(access: Access) -> TypeDecl | None:
    found = decl(access)
    return type_decl(found) if found is not None else None


@type_of.equation(BooleanLiteral)
def _type_of_literal(literal: BooleanLiteral) -> TypeDecl | None:
    return boolean_type(literal)


@aspect.syn(Exp)
def boolean_type(exp: Exp) -> TypeDecl | None:
    """The predefined `boolean`, as seen from the expression."""
    found = lookup(exp, "boolean")
    return found if isinstance(found, PrimitiveDecl) else None


@aspect.circular(TypeDecl, bottom=False)
def is_subtype_of(type_: TypeDecl, other: TypeDecl) -> bool:
    """Whether a value of `type_` may be used where `other` is expected."""
    return type_ is other


@is_subtype_of.equation(ClassDecl)
def _class_is_subtype_of(cls: ClassDecl, other: TypeDecl) -> bool:
    if cls is other:
        return True
    superclass = named_superclass(cls)
    return superclass is not None and is_subtype_of(superclass, other)


type_errors = aspect.coll("type_errors", on=Program, initial=list, add=list.append)
"""type_errors(program): assignments of incompatible types, non-boolean conditions."""


def _incompatible(stmt: AssignStmt) -> bool:
    target, value = type_of(stmt.variable), type_of(stmt.value)
    return target is not None and value is not None and not is_subtype_of(value, target)


@type_errors.contribution(AssignStmt, when=_incompatible)
def _assign_error(stmt: AssignStmt) -> Diagnostic:
    target, value = type_of(stmt.variable), type_of(stmt.value)
    assert target is not None and value is not None
    return error(stmt.span or NO_SPAN, "type-mismatch",
                 f"cannot assign a {value.name} to a {target.name}")


def _not_boolean(stmt: WhileStmt) -> bool:
    found = type_of(stmt.condition)
    return found is not None and found is not boolean_type(stmt.condition)


@type_errors.contribution(WhileStmt, when=_not_boolean)
def _condition_error(stmt: WhileStmt) -> Diagnostic:
    found = type_of(stmt.condition)
    assert found is not None
    return error(stmt.span or NO_SPAN, "type-mismatch",
                 f"a while condition must be boolean, not {found.name}")
