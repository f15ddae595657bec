"""What the features say about functions, components and calls, from the analysis attributes.

Shared by hover, completion and navigation: a declaration's signature with parameter
names, its doc comment (the `//` lines just above it), the declarations a call may run
(dispatch per concrete component), and where an SRDF group or state is written.
"""

from __future__ import annotations

import functools
import re
from collections.abc import Sequence
from pathlib import Path

import attrs

from rdsl.analysis import components as components_
from rdsl.analysis import function_lookup as lookup_
from rdsl.analysis import predefined as predefined_
from rdsl.ast_spec.rdsl_nodes import Call, Compilation, FuncDecl, PredefinedFunc
from rdsl.lsp.settings import ROBOT_COMMENT


def signature(f: FuncDecl) -> str:
    """`void Arm.reach(CVector at)`: the head of a declaration as written."""
    receiver = "" if f.receiver is None else f"{f.receiver.name}."
    params = ", ".join(f"{p.type.name} {p.name}" for p in f.param_list)
    return f"{f.return_type.name} {receiver}{f.name}({params})"


def doc_comment(f: FuncDecl, lines: Sequence[str]) -> str:
    """The `//` comment lines just above a declaration, without the slashes ("" if none;
    a `// robot:` first line is no doc comment)."""
    if f.span is None:
        return ""
    found: list[str] = []
    index = f.span.line - 2
    while index >= 0:
        text = lines[index].strip() if index < len(lines) else ""
        if not text.startswith("//") or (index == 0 and ROBOT_COMMENT.match(text)):
            break
        found.append(text[2:].strip())
        index -= 1
    return "\n".join(reversed(found))


def predefined_text(f: PredefinedFunc) -> str:
    """What a predefined function does, in one sentence."""
    receiver = f.receiver.name if f.receiver is not None else ""
    if f.kind == predefined_.STATE:
        return f"predefined: moves {receiver} to its SRDF state '{f.name}'"
    if f.kind == predefined_.MOVE_JOINTS:
        return f"predefined: moves the joints of {receiver} to a JVector (degrees, metres)"
    if f.kind == predefined_.MOVE_POSE:
        return f"predefined: moves the TCP of {receiver} to a CVector pose (m, degrees)"
    return "predefined: the length of the position part of a CVector (m)"


def where(f: FuncDecl) -> str:
    """`declared at line 8`, or what a predefined function is."""
    if isinstance(f, PredefinedFunc):
        return predefined_text(f)
    return f"declared at line {f.span.line}" if f.span is not None else "declared"


@attrs.frozen
class Reached:
    """One declaration a call may run: on which concrete component (None: no receiver or
    not known statically), and the `is` path the dispatch walked."""

    component: str | None
    target: lookup_.Target


def call_targets(call: Call) -> list[Reached]:
    """The declarations a call may run: one for a concrete receiver or a plain call, one per
    concrete member for an abstract receiver (dispatch at run time), none if unresolved."""
    found = lookup_.call_lookup(call)
    if not isinstance(found, lookup_.Target):
        return []
    if call.receiver is None:
        return [Reached(None, found)]
    component = components_.component_of(call.receiver)
    if component is None:
        return []
    if component.is_concrete:
        return [Reached(component.name, found)]
    root = components_.compilation_of(call)
    reached = []
    for member in components_.concrete_members(root, component.name):
        target = lookup_.dispatch_target(call, member)
        if target is not None:
            reached.append(Reached(member, target))
    return reached or [Reached(None, found)]


def path_text(path: Sequence[str]) -> str:
    """`left_arm is Arm`."""
    return " is ".join(path)


@functools.lru_cache(maxsize=16)
def _srdf_lines(path: str) -> tuple[str, ...]:
    try:
        return tuple(Path(path).read_text(encoding="utf-8", errors="replace").split("\n"))
    except OSError:
        return ()


def srdf_line(root: Compilation, group: str, state: str | None = None) -> tuple[str, int] | None:
    """The SRDF file and 1-based line where a group (or one of its states) is declared."""
    path = root.model.srdf_path
    if state is None:
        pattern = re.compile(r"<group\s[^>]*name\s*=\s*[\"']" + re.escape(group) + r"[\"']")
    else:
        pattern = re.compile(r"<group_state\s[^>]*name\s*=\s*[\"']" + re.escape(state)
                             + r"[\"'][^>]*group\s*=\s*[\"']" + re.escape(group) + r"[\"']"
                             r"|<group_state\s[^>]*group\s*=\s*[\"']" + re.escape(group)
                             + r"[\"'][^>]*name\s*=\s*[\"']" + re.escape(state) + r"[\"']")
    for number, text in enumerate(_srdf_lines(path), start=1):
        if pattern.search(text):
            return path, number
    return None
