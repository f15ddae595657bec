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

FIRST_CHECK = 24
"""Attribute levels a fresh segment evaluates before the engine first measures its frames."""


class Circle:
    """A fixpoint iteration in progress (JastAdd-style: all circular attributes demanded
    while it runs iterate together until none changes)."""

    __slots__ = ("changed", "tentative", "values")

    def __init__(self) -> None:
        self.changed = False
        self.tentative: list[tuple[dict[Any, Any], Any]] = []
        """Memo entries made in the current iteration; dropped before the next one."""
        self.values: dict[tuple[int, Any], tuple[dict[Any, Any], Any]] = {}
        """(id(memo dict), key) -> (memo dict, approximation) of each circular attribute."""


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
        self.frame_limit = min(sys.getrecursionlimit(), 2000) - 150


STATE: ContextVar[EvalState | None] = ContextVar("rdsl_aspects_state", default=None)
"""The evaluation state of the current context (read it with `current_state()`)."""


def current_state() -> EvalState:
    """The evaluation state of this context, created on first use."""
    state = STATE.get()
    if state is None:
        state = EvalState()
        STATE.set(state)
    return state
