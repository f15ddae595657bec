"""Walks over the lowered program that more than one back end needs (`rdsl.ir.program`)."""

from __future__ import annotations

from collections.abc import Iterator

from rdsl.ir import program as ir


def statements(stmts: tuple[ir.Stmt, ...]) -> Iterator[ir.Stmt]:
    """Every statement, nested blocks (`repeat`, `transform`) included, in program order."""
    for s in stmts:
        yield s
        if isinstance(s, ir.Repeat | ir.Transform):
            yield from statements(s.body)


def bodies(program: ir.Program) -> list[tuple[ir.Stmt, ...]]:
    """The top-level statements, then the body of every function."""
    return [program.body, *(f.body for f in program.functions.values())]


def has_forever_repeat(program: ir.Program) -> bool:
    """Whether a `repeat` without count occurs anywhere (top level or a function)."""
    return any(isinstance(s, ir.Repeat) and s.count is None
               for body in bodies(program) for s in statements(body))


def own_expressions(stmt: ir.Stmt) -> list[ir.Expr]:
    """The expressions a statement evaluates itself (not those of its nested block)."""
    match stmt:
        case ir.Declare(init=init):
            return [] if init is None else [init]
        case ir.Assign(value=value) | ir.Return(value=value):
            return [value]
        case ir.Call(arguments=args):
            return list(args)
        case ir.Motion(target=target):
            return [] if target is None else [target]
        case ir.Repeat(count=count):
            return [] if count is None else [count]
        case ir.Transform(transformation=t):
            return [t]
    return []
