"""Name binding of variables: scopes, declarations, uses (docs/language.md A8, thesis 3.2.2).

Scopes. The top level (`Program`) is a scope, every `Block` is a scope, and the parameter
list of a function is a scope of its own around the function body, so a local of the body
may shadow a parameter. Two declarations of one name in one scope are an error
(`duplicate-variable`).

Uses. A `VarUse` (a read, or the target of an assignment) refers to the nearest declaration
that comes textually *before the statement holding the use*, in the same scope or an
enclosing one. So a declaration is visible from the statement after it on, and the
initialiser of `float x = x + 1` does not see the `x` it declares (it sees an outer `x`, if
there is one). A use with no such declaration is an error (`unknown-variable`) with a
"did you mean" suggestion, and a note when the name is declared, but only later.

Functions and globals (a decision; A8 and the thesis are read literally). A function body's
enclosing scope is the top level *at the point of the function declaration*: a function sees
the globals declared textually before it, and not those declared after it, exactly as a
block does. Functions themselves may still be declared in any order (A7), so a function can
be called before a global it reads has been declared and run:

    f()                                   // runs before `p`'s declaration
    CVector p = [0.4, 0.2, 0.25, 180, 0, 90]
    void f()
        left_arm.moveTo(p)

That read is the dynamic case of A8: it is not decided here (nor in definite_assignment),
but at run time, where reading a global before its declaration ran is an error naming it.

Part B (B1, B2). A name in an expression that no variable declares may name a component
(a component value: `Arm other = right_arm`) or a prelude direction (`up down forward backward
left right`, analysis/prelude.py); a user declaration shadows both. A `CompUse` that is a call
receiver or a member of `sync`, `sync ... after`, `follows` or `together` names the variable
in scope of that name, if there is one (`comp_use_variable`), else a component.

Attributes:
- `lookup_var(node, name)` (inh): the declaration `name` denotes at `node`.
- `decl(use)`: the declaration a `VarUse` refers to, or None.
- `comp_use_variable(use)`: the variable a receiver or coordination member names, or None.
- `declared_type(d)`: the type name a `VarDecl` or `Param` declares.
- `assignments(d)` (on `VarDecl`): the `Assign` statements whose target is `d`.
"""

from __future__ import annotations

import bisect
from collections.abc import Iterable, Iterator
from typing import TypeAlias

import attrs

from rdsl.analysis import diagnostics as diagnostics_
from rdsl.analysis import prelude as prelude_
from rdsl.analysis.diagnostics import span_of
from rdsl.aspects import Aspect
from rdsl.ast_spec.node import List, Node, Opt
from rdsl.ast_spec.rdsl_nodes import (
    Assign,
    Block,
    Call,
    Compilation,
    CompUse,
    Follows,
    FuncDecl,
    If,
    JVectorTypeUse,
    Param,
    Program,
    Repeat,
    Stmt,
    Sync,
    Together,
    TransformBlock,
    TypeUse,
    VarDecl,
    VarUse,
    While,
)
from rdsl.ast_spec.source import Diagnostic, error

aspect = Aspect(__name__)

Declaration: TypeAlias = VarDecl | Param
"""What a variable name can be bound to."""


# ---------------------------------------------------------------- scopes


@attrs.frozen
class Scope:
    """The variable declarations made directly in one statement list (top level or a
    block): name -> the positions (statement indices, ascending) and declarations."""

    positions: dict[str, list[int]]
    declarations: dict[str, list[VarDecl]]

    def before(self, name: str, index: int) -> VarDecl | None:
        """The last declaration of `name` at a statement index below `index`."""
        positions = self.positions.get(name)
        if not positions:
            return None
        i = bisect.bisect_left(positions, index)
        return self.declarations[name][i - 1] if i > 0 else None

    def first(self, name: str) -> VarDecl | None:
        """The first declaration of `name` in this scope, wherever it is."""
        found = self.declarations.get(name)
        return found[0] if found else None

    def names_before(self, index: int) -> Iterator[str]:
        """Every name declared at a statement index below `index`."""
        for name, positions in self.positions.items():
            if positions[0] < index:
                yield name


def scope_of_statements(statements: Iterable[Stmt]) -> Scope:
    """The scope made by the `VarDecl`s directly in one statement list."""
    positions: dict[str, list[int]] = {}
    declarations: dict[str, list[VarDecl]] = {}
    for index, stmt in enumerate(statements):
        if isinstance(stmt, VarDecl):
            positions.setdefault(stmt.name, []).append(index)
            declarations.setdefault(stmt.name, []).append(stmt)
    return Scope(positions, declarations)


@aspect.syn(Program)
def top_level_scope(program: Program) -> Scope:
    """The global variables: the declarations among the top-level statements."""
    return scope_of_statements(program.stmt_list)


@aspect.syn(Block)
def block_scope(block: Block) -> Scope:
    """The locals declared directly in this block (not in blocks nested in it)."""
    return scope_of_statements(block.stmt_list)


@aspect.syn(FuncDecl)
def parameter_scope(func: FuncDecl) -> dict[str, Param]:
    """The parameters by name (the first one of each name: a repeated one is an error)."""
    params: dict[str, Param] = {}
    for param in func.param_list:
        params.setdefault(param.name, param)
    return params


# ---------------------------------------------------------------- lookup

lookup_var = aspect.inh("lookup_var", on=Node, params=1)
"""`lookup_var(node, name)`: the declaration `name` refers to at `node` (None if none)."""


@lookup_var.equation(Compilation)
def _lookup_at_root(root: Compilation, child: Node, name: str) -> Declaration | None:
    return None  # nothing is declared outside the program (predefined nodes hang here)


@lookup_var.equation(Program, child="stmt_list")
def _lookup_at_top_level(program: Program, child: Node, name: str) -> Declaration | None:
    return top_level_scope(program).before(name, child.child_index)


@lookup_var.equation(Block, child="stmt_list")
def _lookup_in_block(block: Block, child: Node, name: str) -> Declaration | None:
    found = block_scope(block).before(name, child.child_index)
    return found if found is not None else lookup_var(block, name)


@lookup_var.equation(FuncDecl, child="body")
def _lookup_in_function(func: FuncDecl, child: Node, name: str) -> Declaration | None:
    found = parameter_scope(func).get(name)
    return found if found is not None else lookup_var(func, name)


@aspect.syn(VarUse)
def decl(use: VarUse) -> Declaration | None:
    """The declaration this use refers to (A8), or None (reported: `unknown-variable`)."""
    found: Declaration | None = lookup_var(use, use.name)
    return found


def declared_type(declaration: Declaration) -> str:
    """The type written in a variable or parameter declaration: its name, and for
    `JVector<C>` the text `JVector<C>` (B2)."""
    return written_type(declaration.type)


def written_type(type_use: TypeUse) -> str:
    """The type a `TypeUse` denotes, as analysis names types: the keyword (`float`,
    `bool`, `Object`, ...), a component name (B2 component types), or `JVector<C>`."""
    if isinstance(type_use, JVectorTypeUse):
        return f"JVector<{type_use.of.name}>"
    return type_use.name


def _names_a_value(use: CompUse) -> bool:
    """Whether a `CompUse` stands where B1's `comp_expr` may name a variable: a call
    receiver, a member of `sync`/`after`/`together`, either side of `follows`."""
    holder = use.parent
    while isinstance(holder, List | Opt):
        holder = holder.parent
    if isinstance(holder, Call):
        return holder.receiver is use
    return isinstance(holder, Sync | Follows | Together)


@aspect.syn(CompUse)
def comp_use_variable(use: CompUse) -> Declaration | None:
    """The variable in scope a receiver or coordination member names (B1 `comp_expr`:
    a variable shadows a component of the same name), or None: then it names a component."""
    if not _names_a_value(use):
        return None
    found: Declaration | None = lookup_var(use, use.name)
    return found


def nested_blocks(stmt: Stmt) -> tuple[Block, ...]:
    """The blocks a statement holds directly (a body, both branches of an `if`)."""
    if isinstance(stmt, If):
        return (stmt.then,) if stmt.else_ is None else (stmt.then, stmt.else_)
    if isinstance(stmt, FuncDecl | Repeat | TransformBlock | While | Follows | Together):
        return (stmt.body,)
    return ()


# ---------------------------------------------------------------- assignments

@aspect.syn(Stmt)
def statement_assignments(stmt: Stmt) -> tuple[tuple[VarDecl, Assign], ...]:
    """Every `Assign` in one top-level statement (itself or in its blocks), with the
    variable it writes, in program order. Per statement (and memoised) so that after an
    edit of the program's statement list `rdsl lsp` visits only the new statements, and
    `assignments_by_declaration`, recombined equal, is cut off (issue 14)."""
    found: list[tuple[VarDecl, Assign]] = []
    pending: list[Stmt] = [stmt]
    while pending:
        stmt = pending.pop()
        if isinstance(stmt, Assign):
            target = decl(stmt.target)
            if isinstance(target, VarDecl):
                found.append((target, stmt))
        else:
            for block in reversed(nested_blocks(stmt)):
                pending.extend(reversed(block.stmt_list))
    return tuple(found)


@aspect.syn(Program)
def assignments_by_declaration(program: Program) -> dict[VarDecl, list[Assign]]:
    """Every `Assign` of the program by the variable it writes, in program order: one pass
    over the statements only (an assignment is a statement), not a survey of every node."""
    found: dict[VarDecl, list[Assign]] = {}
    for stmt in program.stmt_list:
        for target, assign in statement_assignments(stmt):
            found.setdefault(target, []).append(assign)
    return found


@aspect.syn(VarDecl)
def assignments(declaration: VarDecl) -> list[Assign]:
    """Every `Assign` whose target is this variable, in program order (constants.py: a
    variable never assigned keeps the value of its initialiser)."""
    node: Node | None = declaration.parent
    while node is not None and not isinstance(node, Program):
        node = node.parent
    if node is None:
        return []
    return list(assignments_by_declaration(node).get(declaration, ()))


def is_assigned(declaration: VarDecl) -> bool:
    """Whether some assignment anywhere in the program writes this variable."""
    return bool(assignments(declaration))


# ---------------------------------------------------------------- problems


@aspect.syn(VarDecl)
def earlier_declaration(declaration: VarDecl) -> VarDecl | None:
    """An earlier declaration of the same name in the same scope (a duplicate), or None."""
    parent = declaration.parent.parent if declaration.parent is not None else None
    if isinstance(parent, Program):
        first = top_level_scope(parent).first(declaration.name)
    elif isinstance(parent, Block):
        first = block_scope(parent).first(declaration.name)
    else:
        return None
    return first if first is not None and first is not declaration else None


@aspect.syn(Param)
def earlier_parameter(param: Param) -> Param | None:
    """An earlier parameter of the same name in the same parameter list, or None."""
    func = param.parent.parent if param.parent is not None else None
    if not isinstance(func, FuncDecl):
        return None
    first = parameter_scope(func).get(param.name)
    return first if first is not None and first is not param else None


def _line(node: Node) -> str:
    return f"line {node.span.line}" if node.span is not None else "the robot model"


@aspect.contribute("problems", on=VarDecl, when=lambda d: earlier_declaration(d) is not None,
                   each=True)
def _duplicate_variable(declaration: VarDecl) -> list[Diagnostic]:
    first = earlier_declaration(declaration)
    assert first is not None
    return [error(span_of(declaration), "duplicate-variable",
                  f"variable '{declaration.name}' is already declared in this scope",
                  f"the first declaration is at {_line(first)}")]


@aspect.contribute("problems", on=Param, when=lambda p: earlier_parameter(p) is not None,
                   each=True)
def _duplicate_parameter(param: Param) -> list[Diagnostic]:
    first = earlier_parameter(param)
    assert first is not None
    return [error(span_of(param), "duplicate-variable",
                  f"parameter '{param.name}' is already declared in this parameter list",
                  f"the first declaration is at {_line(first)}")]


def _enclosing_scopes(node: Node) -> Iterator[tuple[Node, int | None]]:
    """The scopes around `node`, innermost first: (Program or Block, index of the statement
    holding `node`), and (FuncDecl, None) for a parameter list around a body."""
    below, current = node, node.parent
    while current is not None:
        if isinstance(current, List | Opt):  # transparent: `below` stays the element
            current = current.parent
            continue
        if isinstance(current, Program | Block) and isinstance(below, Stmt):
            yield current, below.child_index
        elif isinstance(current, FuncDecl) and below is current.body:
            yield current, None
        below, current = current, current.parent


def visible_names(node: Node) -> set[str]:
    """Every variable name visible at `node` (for "did you mean")."""
    names: set[str] = set()
    for scope_node, index in _enclosing_scopes(node):
        if isinstance(scope_node, FuncDecl):
            names.update(parameter_scope(scope_node))
        elif isinstance(scope_node, Program):
            names.update(top_level_scope(scope_node).names_before(index or 0))
        elif isinstance(scope_node, Block):
            names.update(block_scope(scope_node).names_before(index or 0))
    return names


def _declared_later(use: VarUse) -> tuple[VarDecl, bool] | None:
    """A declaration of the use's name in an enclosing scope that comes after the use:
    (declaration, whether it is a global declared after the enclosing function)."""
    in_function = False
    for scope_node, _index in _enclosing_scopes(use):
        if isinstance(scope_node, FuncDecl):
            in_function = True
            continue
        scope = (top_level_scope(scope_node) if isinstance(scope_node, Program)
                 else block_scope(scope_node) if isinstance(scope_node, Block) else None)
        if scope is None:
            continue
        later = scope.first(use.name)
        if later is not None:
            return later, in_function and isinstance(scope_node, Program)
    return None


def names_component(use: VarUse) -> bool:
    """Whether an expression name that no variable declares names a component (a
    component value, B2): a concrete one, or an abstract one of the program."""
    from rdsl.analysis import components as components_  # components builds on this module

    return decl(use) is None and use.name in components_.components(
        components_.compilation_of(use))


def names_prelude(use: VarUse) -> bool:
    """Whether an expression name is a prelude direction (B2): no variable declares it
    and it names no component."""
    return use.name in prelude_.DIRECTIONS and decl(use) is None and not names_component(use)


def _is_unknown(use: VarUse) -> bool:
    return decl(use) is None and use.name not in prelude_.DIRECTIONS \
        and not names_component(use)


@aspect.contribute("problems", on=VarUse, when=_is_unknown, each=True)
def _unknown_variable(use: VarUse) -> list[Diagnostic]:
    from rdsl.analysis import components as components_

    message = f"unknown variable '{use.name}'"
    known = components_.components(components_.compilation_of(use))
    message += diagnostics_.suggestion(use.name, {*visible_names(use), *prelude_.DIRECTIONS,
                                                  *known})
    notes: list[str] = []
    later = _declared_later(use)
    if later is not None:
        declaration, global_after_function = later
        if global_after_function:
            notes.append(f"'{use.name}' is a global declared at {_line(declaration)}, after "
                         "this function: a function sees only the globals declared before it")
        else:
            notes.append(f"'{use.name}' is declared at {_line(declaration)}: a variable can "
                         "be used only after its declaration")
    return [error(span_of(use), "unknown-variable", message, *notes)]
