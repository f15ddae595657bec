"""The state of one attribute evaluation in progress: the stack of attributes being evaluated,
the circle (fixpoint iteration) if one is running, and the bookkeeping for deep chains.

One `EvalState` per context, kept in a context variable and created on first use: threads
the user starts get their own; the helper threads the engine starts for deep chains run in a
copy of the context and so share it (they are one logical evaluation).
"""

from __future__ import annotations

import sys
from contextvars import ContextVar
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from rdsl.aspects.aspect import Attribute

MISS: Any = type("Miss", (), {"__repr__": lambda self: "<not yet computed>"})()
"""The marker of an absent memo entry. An entry *holding* MISS is an evaluation in progress:
the hot path treats it as absent and the evaluator reports the cycle."""

ABSENT: Any = type("Absent", (), {"__repr__": lambda self: "<absent>"})()
"""The content of a memo slot with nothing memoised (memo.py)."""

FIRST_CHECK = 24
"""Attribute levels a fresh segment evaluates before the engine first measures its frames."""


class Circle:
    """A fixpoint iteration in progress (JastAdd-style: all circular attributes demanded
    while it runs iterate together until none changes)."""

    __slots__ = ("active", "changed", "changes", "iterations", "tentative", "values")

    def __init__(self) -> None:
        self.changed = False
        self.changes: list[tuple[Any, Attribute, tuple[Any, ...]]] = []
        """(node, attribute, args) of each circular value that changed in this iteration
        (named by the error of an iteration that does not converge)."""
        self.iterations = 0
        self.active: list[list[Any]] = []
        """[memo, key, saved] of each circular attribute whose equation is running; `saved`
        is its approximation while a non-circular evaluation hides it (else MISS)."""
        self.tentative: list[tuple[Any, Any]] = []
        """Memo entries made in the current iteration; dropped before the next one."""
        self.values: dict[tuple[int, Any], tuple[Any, Any]] = {}
        """(id(memo), key) -> (memo, approximation) of each circular attribute (a memo and
        key as `memo.peek` takes them)."""


    def mask(self) -> list[list[Any]] | None:
        """Hide the approximations of the circular attributes now running from a
        non-circular evaluation starting inside the circle: demanding one of them from it
        is a cycle through a non-circular attribute, an error in any demand order."""
        hidden: list[list[Any]] | None = None
        for entry in self.active:
            if entry[2] is MISS:
                memo, key = entry[0], entry[1]
                # memo.peek, inlined (memo.py imports this module)
                entry[2] = memo[key] if memo.__class__ is list else memo.get(key, ABSENT)
                memo[key] = MISS
                if hidden is None:
                    hidden = []
                hidden.append(entry)
        return hidden

    @staticmethod
    def unmask(hidden: list[list[Any]]) -> None:
        """Undo `mask`."""
        for entry in hidden:
            memo, key, saved = entry
            if saved is ABSENT and memo.__class__ is not list:
                del memo[key]
            else:
                memo[key] = saved
            entry[2] = MISS


LIMIT_MARGIN = 150
"""Frames kept free below the recursion limit for the engine's own calls and messages."""


class EvalState:
    """The evaluation stack and the deep-chain segment of the current thread."""

    __slots__ = ("stack", "circle", "check_at", "seg_len", "seg_frames", "frame_limit")

    def __init__(self) -> None:
        self.stack: list[tuple[Any, Attribute, tuple[Any, ...]]] = []
        """(node, attribute, args) of every evaluation in progress, outermost first."""
        self.circle: Circle | None = None
        self.check_at = FIRST_CHECK
        """At this stack length the engine measures how many frames are left (deep.py)."""
        self.seg_len = 0
        """Stack length where the current thread's segment of the evaluation began."""
        self.seg_frames = 0
        """Python frames in use when the segment began (0: unknown, the main segment)."""
        self.frame_limit = min(sys.getrecursionlimit(), 2000) - LIMIT_MARGIN


STATE: ContextVar[EvalState | None] = ContextVar("rdsl_aspects_state", default=None)
"""The evaluation state of the current context (read it with `current_state()`)."""


LANGUAGE: ContextVar[Any] = ContextVar("rdsl_aspects_language", default=None)
"""The `Language` a `with language:` block made active in this context (None: the default
language, whose evaluators `weave` installs into the accessors themselves)."""

active_language = LANGUAGE.get
"""The active `Language` of this context, or None (read on every attribute miss)."""


def current_state() -> EvalState:
    """The evaluation state of this context, created on first use."""
    state = STATE.get()
    if state is None:
        state = EvalState()
        STATE.set(state)
    return state
