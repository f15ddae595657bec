"""Components and the `is` graph (docs/language.md A6).

- Every SRDF group is a *concrete* component. A name that is not one becomes an *abstract*
  component where it first occurs in an `is` statement (either side) or as the receiver of a
  function declaration; call receivers and `sync` members never introduce a component, so a
  misspelt one is `unknown-component`, with "did you mean".
- `A is B` adds the edge A -> B to the `is` graph (a networkx DiGraph) unless B is concrete
  (`is-concrete-super`). Inheritance is the transitive closure of the graph; a cycle is
  `is-cycle`, shown as its path (`Arm is Limb is Arm`) at the statement that closes it.
- Part B (B2): `abstract Arm` declares an abstract component explicitly, and so does the
  receiver of `abstract float Arm.reachOf(...)`; a component named as a type (`Arm other`,
  `JVector<left_arm>`) must exist (`unknown-component`, with "did you mean"), as must a
  receiver or coordination member that names no variable (name_binding.comp_use_variable).
- The order of the `is` statements is kept on the edges: `parents_in_order` lists a
  component's parents in program order, which is what dispatch walks (A7).
- An abstract component that no concrete component inherits from is a warning
  (`abstract-without-members`): its functions can never run.

Everything is an attribute of the `Compilation` root, computed once from the tree and the
robot model (`robot.robot_model`); `component_of(use)` binds one written name. The graph
is plain data (`inheritance`); networkx (`is_graph`) is imported only to report a cycle, as
it finds it: importing it costs a tenth of a second or more, a third of `rdsl check`'s
start-up. Tests hold the plain-data answers against networkx's algorithms.
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import TYPE_CHECKING

import attrs

from rdsl.analysis import diagnostics as diagnostics_
from rdsl.analysis import name_binding as name_binding_
from rdsl.analysis import robot as robot_
from rdsl.aspects import Aspect
from rdsl.ast_spec.node import List, Node, Opt
from rdsl.ast_spec.rdsl_nodes import (
    AbstractComp,
    AbstractFunc,
    Call,
    Compilation,
    ComponentTypeUse,
    CompUse,
    Follows,
    FuncDecl,
    IsStmt,
    JVectorTypeUse,
    Stmt,
    Sync,
    Together,
)
from rdsl.ast_spec.source import Diagnostic, Span, error, warning
from rdsl.robots.library import library_robot_of_component
from rdsl.robots.model import Group

if TYPE_CHECKING:
    import networkx as nx

aspect = Aspect(__name__)


@attrs.frozen
class Component:
    """A component of the program: an SRDF group (`is_concrete`, `group` set) or an abstract
    component implied by the program (`group` None). `span` is where an abstract component
    first occurs (None for a concrete one: it comes from the SRDF)."""

    name: str
    is_concrete: bool
    group: Group | None
    span: Span | None = None


def compilation_of(node: Node) -> Compilation:
    """The `Compilation` root above `node` (analysis always runs under one)."""
    root = node.root()
    if not isinstance(root, Compilation):
        raise TypeError(f"{node!r} is not part of an analysed program (no Compilation root)")
    return root


def context_of(node: Node) -> Node | None:
    """The nearest ancestor that is not a `List`/`Opt` node: what a name is written in."""
    parent = node.parent
    while isinstance(parent, List | Opt):
        parent = parent.parent
    return parent


@attrs.frozen
class Declarations:
    """The `is` statements and function declarations of a program, in program order:
    everything components and function lookup are built from."""

    in_order: tuple[IsStmt | FuncDecl | AbstractComp | AbstractFunc, ...]
    is_stmts: tuple[IsStmt, ...]
    functions: tuple[FuncDecl, ...]
    abstract_functions: tuple[AbstractFunc, ...] = ()


@aspect.syn(Stmt)
def statement_declarations(stmt: Stmt) -> tuple[IsStmt | FuncDecl | AbstractComp | AbstractFunc,
                                                ...]:
    """The declarations in one top-level statement (itself or nested), in program order.
    Per statement (and memoised) so that after an edit of the program's statement list
    `rdsl lsp` visits only the new statements, and `declarations`, recombined equal, is cut
    off (issue 14)."""
    found: list[IsStmt | FuncDecl | AbstractComp | AbstractFunc] = []
    pending: list[Stmt] = [stmt]
    while pending:
        stmt = pending.pop()
        if isinstance(stmt, IsStmt | FuncDecl | AbstractComp | AbstractFunc):
            found.append(stmt)
        for block in reversed(name_binding_.nested_blocks(stmt)):
            pending.extend(reversed(block.stmt_list))
    return tuple(found)


@aspect.syn(Compilation)
def declarations(root: Compilation) -> Declarations:
    """One pass over the statements (not the expressions) of the program. Nested ones count
    too: misplaced declarations are placement errors, reported elsewhere, and must not
    cascade into unknown components or functions here."""
    found = [d for stmt in root.program.stmt_list for d in statement_declarations(stmt)]
    return Declarations(tuple(found), tuple(s for s in found if isinstance(s, IsStmt)),
                        tuple(s for s in found if isinstance(s, FuncDecl)),
                        tuple(s for s in found if isinstance(s, AbstractFunc)))


def _implying_uses(root: Compilation) -> Iterator[CompUse]:
    """Component names that introduce an abstract component, in program order: both sides of
    `is` statements and function receivers."""
    for stmt in declarations(root).in_order:
        if isinstance(stmt, IsStmt):
            yield stmt.sub
            yield stmt.super
        elif isinstance(stmt, AbstractComp):
            yield stmt.name
        elif stmt.receiver is not None:
            yield stmt.receiver


# ---------------------------------------------------------------- the components


@aspect.syn(Compilation)
def components(root: Compilation) -> dict[str, Component]:
    """Every component by name: the SRDF groups in SRDF order, then the abstract components
    in the order of their first occurrence."""
    model = robot_.robot_model(root.program)
    found = {name: Component(name, True, group) for name, group in model.groups.items()}
    for use in _implying_uses(root):
        if use.name not in found:
            found[use.name] = Component(use.name, False, None, use.span)
    return found


@aspect.syn(CompUse)
def component_of(use: CompUse) -> Component | None:
    """The component a written name denotes, or None for an unknown name and for a
    receiver or coordination member that names a variable (B1 `comp_expr`)."""
    if name_binding_.comp_use_variable(use) is not None:
        return None
    return components(compilation_of(use)).get(use.name)


# ---------------------------------------------------------------- the `is` graph


@attrs.frozen
class Inheritance:
    """The `is` graph as plain data: the edges `sub -> super` of the valid `is` statements
    (the super is abstract), each once, in the order of their first statement."""

    parents: dict[str, tuple[str, ...]]
    """The direct supers of each component that has one, in `is` order."""
    children: dict[str, tuple[str, ...]]
    """The direct subs of each component that has one."""
    edges: tuple[tuple[str, str, IsStmt], ...]
    """(sub, super, its first statement), in program order."""


@aspect.syn(Compilation)
def inheritance(root: Compilation) -> Inheritance:
    """The `is` graph of the program (see `Inheritance`)."""
    known = components(root)
    edges: dict[tuple[str, str], IsStmt] = {}
    for node in declarations(root).is_stmts:
        sub, sup = node.sub.name, node.super.name
        if not known[sup].is_concrete and (sub, sup) not in edges:
            edges[sub, sup] = node
    parents: dict[str, list[str]] = {}
    children: dict[str, list[str]] = {}
    for sub, sup in edges:
        parents.setdefault(sub, []).append(sup)
        children.setdefault(sup, []).append(sub)
    return Inheritance({k: tuple(v) for k, v in parents.items()},
                       {k: tuple(v) for k, v in children.items()},
                       tuple((sub, sup, stmt) for (sub, sup), stmt in edges.items()))


@aspect.syn(Compilation)
def is_graph(root: Compilation) -> nx.DiGraph[str]:
    """The `is` graph as a networkx DiGraph. Nodes: every component; an edge `sub -> super`
    per edge of `inheritance`, with `order` (its position among them) and `stmt`. Only a
    program with an `is` cycle needs it (`cycles`), and tests that hold `inheritance` against
    networkx's algorithms."""
    import networkx as nx

    graph: nx.DiGraph[str] = nx.DiGraph()
    graph.add_nodes_from(components(root))
    for order, (sub, sup, stmt) in enumerate(inheritance(root).edges):
        graph.add_edge(sub, sup, order=order, stmt=stmt)
    return graph


@aspect.syn(Compilation)
def parents_in_order(root: Compilation, name: str) -> tuple[str, ...]:
    """The direct supers of a component, in the order of their `is` statements (A7)."""
    return inheritance(root).parents.get(name, ())


def _reachable(start: str, step: dict[str, tuple[str, ...]]) -> set[str]:
    """Every name reachable from `start` by one or more steps (`start` only through a
    cycle)."""
    found: set[str] = set()
    pending = list(step.get(start, ()))
    while pending:
        name = pending.pop()
        if name not in found:
            found.add(name)
            pending.extend(step.get(name, ()))
    return found


@aspect.syn(Compilation)
def supers(root: Compilation, name: str) -> frozenset[str]:
    """Every component `name` inherits from, transitively (itself only through a cycle)."""
    return frozenset(_reachable(name, inheritance(root).parents))


def inherits(root: Compilation, sub: str, sup: str) -> bool:
    """Whether `sub` is `sup` or inherits from it (reflexive, transitive)."""
    return sub == sup or sup in supers(root, sub)


@aspect.syn(Compilation)
def concrete_members(root: Compilation, name: str) -> tuple[str, ...]:
    """The concrete components that are `name` or inherit from it, in SRDF order."""
    known = components(root)
    if name not in known:
        return ()
    below = _reachable(name, inheritance(root).children) | {name}
    return tuple(n for n, c in known.items() if c.is_concrete and n in below)


@aspect.syn(Compilation)
def is_walk(root: Compilation, name: str) -> tuple[str, ...]:
    """The component and its supers in dispatch order (A7): depth first from `name`, the
    parents of each component in the order of their `is` statements; each visited once."""
    parents = inheritance(root).parents
    seen: dict[str, None] = {}
    stack = [name]
    while stack:
        current = stack.pop()
        if current in seen:
            continue
        seen[current] = None
        stack.extend(reversed(parents.get(current, ())))
    return tuple(seen)


@aspect.syn(Compilation)
def is_tree(root: Compilation, sub: str) -> dict[str, str]:
    """The dispatch walk's tree from `sub`: each component the walk reaches (but `sub`) ->
    the component it was reached from (parents in `is` order, each reached once). Memoised
    per component, so that `is_path` on a deep diamond walks the graph once per `sub`, not
    once per call and overload (bench/check_inputs.diamond_program)."""
    parents_of = inheritance(root).parents
    parents: dict[str, str] = {}
    seen = {sub}
    stack = [sub]
    while stack:
        current = stack.pop()
        for parent in reversed(parents_of.get(current, ())):
            if parent not in seen:
                seen.add(parent)
                parents[parent] = current
                stack.append(parent)
    return parents


def is_path(root: Compilation, sub: str, sup: str) -> tuple[str, ...]:
    """The chain of components the dispatch walk goes through from `sub` to `sup`
    (`sub ... sup`), following parents in `is` order; () if `sup` is not reached."""
    if sup == sub:
        return (sub,)
    parents = is_tree(root, sub)
    if sup not in parents:
        return ()
    path = [sup]
    while path[-1] != sub:
        path.append(parents[path[-1]])
    return tuple(reversed(path))


# ---------------------------------------------------------------- problems


@aspect.syn(Compilation)
def cycles(root: Compilation) -> tuple[tuple[IsStmt, tuple[str, ...]], ...]:
    """One cycle per strongly connected part of the `is` graph that has one: the statement
    that closes it (the last in program order) and the path, starting where the first of its
    statements starts (`("Arm", "Limb", "Arm")`)."""
    if not _has_cycle(inheritance(root)):
        return ()
    import networkx as nx

    graph = is_graph(root)
    found: list[tuple[IsStmt, tuple[str, ...]]] = []
    for part in nx.strongly_connected_components(graph):
        start = next(iter(part))
        if len(part) == 1 and not graph.has_edge(start, start):
            continue
        edges = nx.find_cycle(graph.subgraph(part), source=start)
        ordered = sorted(edges, key=lambda e: graph.edges[e[0], e[1]]["order"])
        first, last = ordered[0], ordered[-1]
        successor = {u: v for u, v, *_ in edges}
        path = [first[0]]
        while len(path) == 1 or path[-1] != first[0]:
            path.append(successor[path[-1]])
        found.append((graph.edges[last[0], last[1]]["stmt"], tuple(path)))
    found.sort(key=lambda f: graph.edges[f[0].sub.name, f[0].super.name]["order"])
    return tuple(found)


def _has_cycle(graph: Inheritance) -> bool:
    """Whether the `is` graph has a cycle (Kahn's algorithm: some node is never freed)."""
    waiting = {name: len(subs) for name, subs in graph.children.items()}
    free = [name for name in graph.parents if name not in waiting]
    removed = 0
    while free:
        name = free.pop()
        removed += 1
        for parent in graph.parents.get(name, ()):
            waiting[parent] -= 1
            if waiting[parent] == 0:
                free.append(parent)
    return removed < len(set(graph.parents) | set(graph.children))


@aspect.syn(Compilation)
def component_problems(root: Compilation) -> list[Diagnostic]:
    """Cycles and abstract components without members (the whole-program problems)."""
    problems = [
        error(stmt.span or _no_span(root), "is-cycle",
              f"inheritance cycle: {' is '.join(path)}")
        for stmt, path in cycles(root)
    ]
    known = components(root)
    excused = _excused(root)
    for name, component in known.items():
        if component.is_concrete or name in excused or concrete_members(root, name):
            continue
        others = [n for n in known if n != name]
        other_robot = library_robot_of_component(name, exclude=root.model.name)
        hint = (f"'{name}' is a component of the {other_robot!r} robot: check the program "
                f"with --robot {other_robot}" if other_robot else
                f"make a component inherit from it, e.g. `{_example_member(root)} is {name}`")
        problems.append(warning(
            component.span or _no_span(root), "abstract-without-members",
            f"abstract component '{name}' has no concrete members, so its functions never run"
            f"{diagnostics_.suggestion(name, others)}", hint))
    return problems


def _excused(root: Compilation) -> set[str]:
    """Abstract components whose lack of members is a consequence of an error already
    reported: on an `is` cycle, or the sub of an `is` statement with a concrete super."""
    excused = {name for _, path in cycles(root) for name in path}
    known = components(root)
    excused.update(node.sub.name for node in declarations(root).is_stmts
                   if node.super.name in known
                   and known[node.super.name].is_concrete)
    return excused


def _example_member(root: Compilation) -> str:
    concrete = [n for n, c in components(root).items() if c.is_concrete]
    return concrete[0] if concrete else "component"


def _no_span(root: Compilation) -> Span:
    return Span.point(robot_.source_file(root.program), 1, 1)


@aspect.contribute("problems", on=Compilation, each=True)
def _whole_program_problems(root: Compilation) -> list[Diagnostic]:
    return component_problems(root)


def _is_unknown_use(use: CompUse) -> bool:
    return isinstance(context_of(use), Call | Sync | Follows | Together | ComponentTypeUse
                      | JVectorTypeUse) \
        and component_of(use) is None and name_binding_.comp_use_variable(use) is None


@aspect.contribute("problems", on=CompUse, when=_is_unknown_use)
def _unknown_component(use: CompUse) -> Diagnostic:
    known = components(compilation_of(use))
    candidates = set(known)
    if isinstance(context_of(use), Call | Sync | Follows | Together):
        candidates |= name_binding_.visible_names(use)  # B1: a variable may stand here
    close = diagnostics_.did_you_mean(use.name, candidates)
    concrete = ", ".join(n for n, c in known.items() if c.is_concrete)
    notes: tuple[str, ...] = () if close else (f"the robot's components are: {concrete}",)
    model = robot_.robot_model(use)
    skipped = model.skipped_groups.get(use.name)
    if skipped is not None:  # an SRDF group skipped while loading, as MoveIt skips it
        return error(use.span or _no_span(compilation_of(use)), "unknown-component",
                     f"unknown component '{use.name}': its SRDF group was skipped while "
                     f"loading the robot", f"{skipped}", *notes)
    other = None if close else library_robot_of_component(use.name, exclude=model.name)
    if other is not None:
        notes = (f"'{use.name}' is a component of the {other!r} robot: check the program "
                 f"with --robot {other}", *notes)
    hint = f"; did you mean '{close}'?" if close else ""
    return error(use.span or _no_span(compilation_of(use)), "unknown-component",
                 f"unknown component '{use.name}'{hint}", *notes)


def _is_concrete_super(use: CompUse) -> bool:
    stmt = context_of(use)
    if not isinstance(stmt, IsStmt) or stmt.super is not use:
        return False
    component = component_of(use)
    return component is not None and component.is_concrete


@aspect.contribute("problems", on=CompUse, when=_is_concrete_super)
def _concrete_super(use: CompUse) -> Diagnostic:
    stmt = context_of(use)
    assert isinstance(stmt, IsStmt)
    return error(use.span or _no_span(compilation_of(use)), "is-concrete-super",
                 f"'{use.name}' is a concrete component (an SRDF group); "
                 f"only an abstract component can be inherited from",
                 f"use a new name, e.g. `{stmt.sub.name} is {_abstract_name(use.name)}`")


def _abstract_name(concrete: str) -> str:
    """A suggested abstract name for a concrete one: `left_arm` -> `Arm`."""
    last = concrete.split("_")[-1] or concrete
    return last[:1].upper() + last[1:]
