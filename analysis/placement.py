"""Where statements may stand (docs/language.md A7, thesis 3.2.1).

- Function declarations and `is` statements only at top level, not inside any block
  (`function-not-top-level`, `is-not-top-level`).
- `return expr` only as the last statement of the body of a non-void function, directly in
  that body (not inside a `repeat` or transformed block of it): `misplaced-return` anywhere
  else, `return-in-void` in a void function.
- A non-void function ends with `return` (`missing-return`); a void function has none.

Whether the returned expression has the function's type is types.py's concern.

Attributes: `enclosing_function(node)` (inh): the function declaration whose body holds the
node, or None at top level; `is_top_level(stmt)`: the statement is directly in the program.
"""

from __future__ import annotations

from rdsl.analysis.diagnostics import span_of
from rdsl.aspects import Aspect
from rdsl.ast_spec.node import Node
from rdsl.ast_spec.rdsl_nodes import (
    Compilation,
    FuncDecl,
    IsStmt,
    PredefinedFunc,
    Program,
    Return,
    Stmt,
)
from rdsl.ast_spec.source import Diagnostic, error

aspect = Aspect(__name__)

enclosing_function = aspect.inh("enclosing_function", on=Node, params=0)
"""The function declaration around a node (its parameters and body), or None."""


@enclosing_function.equation(Compilation)
def _no_function_at_root(root: Compilation, child: Node) -> FuncDecl | None:
    return None


@enclosing_function.equation(Program)
def _no_function_at_top_level(program: Program, child: Node) -> FuncDecl | None:
    return None


@enclosing_function.equation(FuncDecl)
def _this_function(func: FuncDecl, child: Node) -> FuncDecl | None:
    return func


def is_top_level(stmt: Stmt) -> bool:
    """Whether the statement is directly in the program, not inside any block."""
    holder = stmt.parent.parent if stmt.parent is not None else None
    return isinstance(holder, Program)


def is_void(func: FuncDecl) -> bool:
    return func.return_type.name == "void"


def _is_last_of_body(ret: Return, func: FuncDecl) -> bool:
    """The return statement is the last statement directly in the function's body."""
    body = func.body.stmt_list
    return len(body) > 0 and body[len(body) - 1] is ret


# ---------------------------------------------------------------- problems


def _nested(func: FuncDecl) -> bool:
    return not isinstance(func, PredefinedFunc) and not is_top_level(func)


@aspect.contribute("problems", on=FuncDecl, when=_nested, each=True)
def _nested_function(func: FuncDecl) -> list[Diagnostic]:
    return [error(span_of(func), "function-not-top-level",
                  f"function '{func.name}' is declared inside a block",
                  "function declarations are allowed only at top level")]


@aspect.contribute("problems", on=IsStmt, when=lambda s: not is_top_level(s), each=True)
def _nested_is(stmt: IsStmt) -> list[Diagnostic]:
    return [error(span_of(stmt), "is-not-top-level",
                  f"'{stmt.sub.name} is {stmt.super.name}' is inside a block",
                  "`is` statements are allowed only at top level")]


@aspect.contribute("problems", on=Return, each=True)
def _misplaced_return(ret: Return) -> list[Diagnostic]:
    func = enclosing_function(ret)
    if func is None:
        return [error(span_of(ret), "misplaced-return", "return outside a function")]
    if is_void(func):
        return [error(span_of(ret), "return-in-void",
                      f"void function '{func.name}' returns a value",
                      "a void function has no return statement")]
    if not _is_last_of_body(ret, func):
        return [error(span_of(ret), "misplaced-return",
                      f"return is not the last statement of function '{func.name}'",
                      "a return may appear only as the last statement of a function body")]
    return []


def _missing_return(func: FuncDecl) -> bool:
    if isinstance(func, PredefinedFunc) or is_void(func):
        return False
    body = func.body.stmt_list
    return len(body) == 0 or not isinstance(body[len(body) - 1], Return)


@aspect.contribute("problems", on=FuncDecl, when=_missing_return, each=True)
def _missing_return_problem(func: FuncDecl) -> list[Diagnostic]:
    return [error(span_of(func), "missing-return",
                  f"{func.return_type.name} function '{func.name}' does not end with a "
                  "return statement",
                  f"a non-void function ends with `return expr` of type "
                  f"{func.return_type.name}")]
