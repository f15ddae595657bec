"""Building PicoJava trees from a plain description, and finding their identifier uses.

The description (the benchmark's format, see bench/picojava_tree.py) is nested lists or
tuples of strings and None, JSON-compatible:

    program = ["Program", [stmt, ...]]
    stmt    = ["ClassDecl", NAME, NAME | None, [stmt, ...]]    name, superclass, body
            | ["VarDecl", NAME, access]                      name, type
            | ["AssignStmt", access, exp]
            | ["WhileStmt", exp, stmt]
    exp     = access | ["BooleanLiteral", "true" | "false"]
    access  = ["Use", NAME] | ["Dot", access, NAME]

A malformed description raises `DescriptionError` naming the path to the bad part.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

from .nodes import (
    Access,
    AssignStmt,
    Block,
    BlockStmt,
    BooleanLiteral,
    ClassDecl,
    Dot,
    Exp,
    IdUse,
    Program,
    Use,
    VarDecl,
    WhileStmt,
)


class DescriptionError(ValueError):
    """A tree description that does not follow the format; the message says where."""


def build_tree(spec: Sequence[Any]) -> Program:
    """The PicoJava tree a description denotes (recursive over its nesting, which is a few
    dozen levels for real programs)."""
    _expect(spec, "Program", 2, "program")
    stmts = _seq(spec[1], "program")
    return Program(Block([_stmt(s, f"program[{i}]") for i, s in enumerate(stmts)]))


def _seq(value: Any, where: str) -> Sequence[Any]:
    if not isinstance(value, list | tuple):
        raise DescriptionError(f"{where}: expected a list, got {value!r}")
    return value


def _name(value: Any, where: str) -> str:
    if not isinstance(value, str):
        raise DescriptionError(f"{where}: expected a name (a string), got {value!r}")
    return value


def _expect(spec: Any, kind: str, size: int, where: str) -> None:
    if not isinstance(spec, list | tuple) or not spec or spec[0] != kind or len(spec) != size:
        raise DescriptionError(f"{where}: expected [{kind!r}, ...] with {size - 1} part(s), "
                               f"got {spec!r}"[:300])


def _stmt(spec: Any, where: str) -> BlockStmt:
    kind = spec[0] if isinstance(spec, list | tuple) and spec else None
    if kind == "ClassDecl":
        _expect(spec, "ClassDecl", 4, where)
        superclass = None if spec[2] is None else Use(_name(spec[2], f"{where}.superclass"))
        body = [_stmt(s, f"{where}.body[{i}]") for i, s in enumerate(_seq(spec[3], where))]
        return ClassDecl(_name(spec[1], where), superclass, Block(body))
    if kind == "VarDecl":
        _expect(spec, "VarDecl", 3, where)
        return VarDecl(_name(spec[1], where), _access(spec[2], f"{where}.type"))
    if kind == "AssignStmt":
        _expect(spec, "AssignStmt", 3, where)
        return AssignStmt(_access(spec[1], f"{where}.variable"), _exp(spec[2], f"{where}.value"))
    if kind == "WhileStmt":
        _expect(spec, "WhileStmt", 3, where)
        return WhileStmt(_exp(spec[1], f"{where}.condition"), _stmt(spec[2], f"{where}.body"))
    raise DescriptionError(f"{where}: expected a statement, got {spec!r}"[:300])


def _exp(spec: Any, where: str) -> Exp:
    if isinstance(spec, list | tuple) and spec and spec[0] == "BooleanLiteral":
        _expect(spec, "BooleanLiteral", 2, where)
        return BooleanLiteral(_name(spec[1], where))
    return _access(spec, where)


def _access(spec: Any, where: str) -> Access:
    kind = spec[0] if isinstance(spec, list | tuple) and spec else None
    if kind == "Use":
        _expect(spec, "Use", 2, where)
        return Use(_name(spec[1], where))
    if kind == "Dot":
        _expect(spec, "Dot", 3, where)
        return Dot(_access(spec[1], f"{where}.object"), Use(_name(spec[2], f"{where}.member")))
    raise DescriptionError(f"{where}: expected an access (Use or Dot), got {spec!r}"[:300])


def id_uses(program: Program) -> list[IdUse]:
    """Every identifier use of the parsed tree, in preorder."""
    return [node for node in program.walk() if isinstance(node, IdUse)]
