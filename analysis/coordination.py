"""The static checks of coordinated motion: `follows`, `together`, sync lists (docs/language.md
B4), where the components involved are known statically (motions.py says when).

`S follows M` + block:
- S and M are different chains that share no joints (`follows-itself`, `follows-not-chain`,
  `follows-shared-joints`);
- the block issues no motion whose joints overlap S's: every motion of the block and of the
  functions it calls whose component is known (`follower-moved`, reported at the call in the
  block, naming the function that moves S when it is not the call itself). A motion on a
  receiver known only at run time is left to the run time.

`together [A B ...]` + block:
- every listed component issues the same number of motions in the block, where those numbers
  are static (`motions.motion_counts`): two static numbers that differ are
  `together-motion-count`; the other cases are left to the run time;
- no getter and no `locate` in the block or in the functions it calls
  (`getter-in-together`): the getter would wait for a step that cannot complete;
- no component listed twice (`duplicate-member`; a warning in `sync` lists, where a repeated
  member changes nothing), and no two that share joints (`together-shared-joints`: their
  motions of a step cannot start together, A9).

(An abstract component as a member of `follows` or `together` outside a function declared
on it is function_lookup.py's `abstract-receiver`, as for `sync` members.)
"""

from __future__ import annotations

from collections.abc import Sequence

from rdsl.analysis import motions as motions_
from rdsl.analysis import robot as robot_
from rdsl.analysis.diagnostics import span_of
from rdsl.aspects import Aspect
from rdsl.ast_spec.node import Node
from rdsl.ast_spec.rdsl_nodes import Call, CompUse, Follows, Sync, SyncAfter, Together
from rdsl.ast_spec.source import Diagnostic, Span, error, warning

aspect = Aspect(__name__)


def _line(node: Node) -> str:
    return f"line {node.span.line}" if node.span is not None else "the robot model"


def _call_text(call: Call) -> str:
    receiver = f"{call.receiver.name}." if call.receiver is not None else ""
    return f"{receiver}{call.name}(...)"


def head_span(stmt: Follows | Together) -> Span:
    """The first line of a block statement, up to its last member."""
    assert stmt.span is not None
    members = [stmt.follower, stmt.master] if isinstance(stmt, Follows) \
        else list(stmt.component_list)
    end = members[-1].span if members else None
    if end is None or end.end_line != stmt.span.line:
        return Span(stmt.span.file, stmt.span.line, stmt.span.col, stmt.span.line,
                    stmt.span.col + 1)
    return Span(stmt.span.file, stmt.span.line, stmt.span.col, end.end_line, end.end_col)


# ---------------------------------------------------------------- follows


def follows_problems(stmt: Follows) -> list[Diagnostic]:
    """The problems of one `follows` statement: its two members, and the follower's motions
    inside the block."""
    model = robot_.robot_model(stmt)
    follower = motions_.static_component(stmt.follower)
    master = motions_.static_component(stmt.master)
    problems: list[Diagnostic] = []
    if follower is not None and follower == master:
        problems.append(error(span_of(stmt.follower), "follows-itself",
                              f"'{follower}' cannot follow itself",
                              "the follower and the master are two different chains"))
        return problems
    for use, name, role in ((stmt.follower, follower, "follower"),
                            (stmt.master, master, "master")):
        if name is not None and not model.groups[name].is_chain:
            problems.append(error(span_of(use), "follows-not-chain",
                                  f"the {role} '{name}' of follows is not a chain",
                                  "follows keeps the pose of one TCP relative to another: "
                                  f"both must be chains (the robot's chains: "
                                  f"{', '.join(model.chain_groups())})"))
    if follower is not None and master is not None and not problems \
            and model.joints_overlap(follower, master):
        problems.append(error(span_of(stmt.master), "follows-shared-joints",
                              f"'{follower}' cannot follow '{master}': they share joints",
                              "a follower moves with its master, so the two must be "
                              "chains without common joints"))
    if follower is not None:
        problems.extend(_follower_moved(stmt, follower, master))
    return problems


def _follower_moved(stmt: Follows, follower: str, master: str | None) -> list[Diagnostic]:
    """The motions of the block that move the follower's joints (not the master's own: if
    the two share joints, `follows-shared-joints` says so)."""
    model = robot_.robot_model(stmt)
    problems = []
    reported: set[Call] = set()
    for effect in motions_.effects(stmt.body):
        moved = effect.component
        if effect.kind != "motion" or moved is None or moved == master \
                or effect.issued_by in reported \
                or not model.joints_overlap(moved, follower):
            continue
        reported.add(effect.issued_by)  # one problem per call in the block
        via = "" if effect.call is effect.issued_by else (
            f" (through '{_call_text(effect.call)}' at {_line(effect.call)})")
        whom = f"'{follower}'" if moved == follower else f"'{moved}', which shares joints " \
            f"with '{follower}',"
        problems.append(error(
            span_of(effect.issued_by), "follower-moved",
            f"this moves {whom} inside '{follower} follows {stmt.master.name}'{via}",
            f"in the block, {follower} moves only with its master {stmt.master.name}: move "
            f"{stmt.master.name}, or issue this motion after the block"))
    return problems


@aspect.contribute("problems", on=Follows, each=True)
def _follows_problems(stmt: Follows) -> list[Diagnostic]:
    return follows_problems(stmt)


# ---------------------------------------------------------------- together


def together_problems(stmt: Together) -> list[Diagnostic]:
    """Motion counts that statically differ, and getters in the block."""
    problems: list[Diagnostic] = []
    counts = motions_.motion_counts(stmt.body)
    static: list[tuple[str, int]] = []
    for use in stmt.component_list:
        name = motions_.static_component(use)
        if name is None or any(name == n for n, _ in static):
            continue
        count = counts.of(name)
        if count is not None:
            static.append((name, count))
    differing = [(n, k) for n, k in static if k != static[0][1]] if static else []
    if differing:
        (first, n1), (second, n2) = static[0], differing[0]
        problems.append(error(
            head_span(stmt), "together-motion-count",
            f"together: {first} issues {_motions(n1)} in the block, {second} {_motions(n2)}",
            "the k-th motions of the listed components form step k: every listed component "
            "issues the same number of motions"))
    for effect in motions_.effects(stmt.body):
        if effect.kind != "getter":
            continue
        via = "" if effect.call is effect.issued_by else (
            f" (through '{_call_text(effect.call)}' at {_line(effect.call)})")
        problems.append(error(
            span_of(effect.issued_by), "getter-in-together",
            f"'{effect.call.name}' inside a together block{via} would wait for a step of "
            f"together [{' '.join(u.name for u in stmt.component_list)}] that is not complete",
            "read the value before the together block, or after it"))
    return problems


def shared_joints(stmt: Together) -> list[Diagnostic]:
    """Two listed components that share joints: their motions of one step would have to
    start together, but components sharing joints never move at the same time (A9)."""
    model = robot_.robot_model(stmt)
    problems = []
    seen: list[tuple[str, CompUse]] = []
    for use in stmt.component_list:
        name = motions_.static_component(use)
        if name is None or any(name == n for n, _ in seen):
            continue
        other = next((n for n, _ in seen if model.joints_overlap(n, name)), None)
        seen.append((name, use))
        if other is not None:
            problems.append(error(span_of(use), "together-shared-joints",
                                  f"'{name}' and '{other}' share joints: they cannot move "
                                  "together",
                                  "components that share joints never move at the same time "
                                  "(A9); list components with their own joints"))
    return problems


@aspect.contribute("problems", on=Together, each=True)
def _shared_joints(stmt: Together) -> list[Diagnostic]:
    return shared_joints(stmt)


def _motions(n: int) -> str:
    return f"{n} motion" if n == 1 else f"{n} motions"


@aspect.contribute("problems", on=Together, each=True)
def _together_problems(stmt: Together) -> list[Diagnostic]:
    return together_problems(stmt)


# ---------------------------------------------------------------- members


def _lists(stmt: Node) -> Sequence[Sequence[CompUse]]:
    if isinstance(stmt, SyncAfter):
        return (list(stmt.component_list), list(stmt.after_list))
    if isinstance(stmt, Sync | Together):
        return (list(stmt.component_list),)
    return ()


def duplicate_members(stmt: Sync | Together) -> list[Diagnostic]:
    """A component named twice in one member list (variables compared by name)."""
    problems = []
    for members in _lists(stmt):
        seen: dict[str, CompUse] = {}
        for use in members:
            first = seen.setdefault(use.name, use)
            if first is use:
                continue
            where = "together" if isinstance(stmt, Together) else "sync"
            if isinstance(stmt, Together):
                problems.append(error(span_of(use), "duplicate-member",
                                      f"'{use.name}' is listed twice in this together",
                                      "a component issues one motion per step: list it once"))
            else:
                problems.append(warning(span_of(use), "duplicate-member",
                                        f"'{use.name}' is listed twice in this {where}",
                                        "listing it once has the same effect"))
    return problems


@aspect.contribute("problems", on=Sync, each=True)
def _duplicate_sync_members(stmt: Sync) -> list[Diagnostic]:
    return duplicate_members(stmt)


@aspect.contribute("problems", on=Together, each=True)
def _duplicate_together_members(stmt: Together) -> list[Diagnostic]:
    return duplicate_members(stmt)
