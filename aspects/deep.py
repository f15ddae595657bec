"""Deep chains: evaluating 100,000 nested attribute demands without a RecursionError.

Why threads: an attribute that demands an attribute of its parent (or child) recurses once
per tree level, and Python's recursion limit is per thread. Raising the limit would change
global state for the whole process and risk overflowing the C stack; converting every
equation into an explicit-stack machine would make equations unreadable. Instead, when the
evaluation stack has grown deep, the engine measures how many Python frames the current
thread has left and, if they run short, continues the demanded evaluation in a *fresh
thread* whose frame count starts near zero, waiting for its result (or exception) in the
current one. Each helper thread gets an explicit C stack of `THREAD_STACK_BYTES`, so a
segment never overflows its stack; the process-wide default (`threading.stack_size`) is only
set around the creation of the helper and restored right after, under a lock.

Cost: nothing on the hot path beyond one integer comparison per evaluated (not memoised)
attribute; a frame count (walking the frame chain) once in a while on deep stacks; one thread
per few hundred nested levels. The helper runs in a copy of the current context, so profiling
and the evaluation stack (cycle detection) carry over.
"""

from __future__ import annotations

import contextvars
import sys
import threading
from collections.abc import Callable
from typing import Any

from rdsl.aspects.state import FIRST_CHECK, LIMIT_MARGIN, EvalState

SEGMENT_FRAMES = 2000
"""At most this many Python frames per thread segment (keeps each C stack small)."""
MARGIN_FRAMES = 150
"""Frames kept free in a segment for the equation running at its deepest point."""
THREAD_STACK_BYTES = 16 * 1024 * 1024
"""The C stack of a helper thread (virtual memory; only touched pages are used)."""

_STACK_SIZE_LOCK = threading.Lock()


def frame_depth() -> int:
    """The number of Python frames of the current thread (this function's included).

    Found by probing `sys._getframe(k)` (exponential, then binary search) rather than by
    following `f_back`: Python builds a frame *object* only for the frame `_getframe`
    returns, while `f_back` builds one for every frame of the chain, and those live as long
    as their frames do. On a deep chain that was 250 bytes per frame, most of the memory
    the evaluation of a long sum took (bench/engine_memory.py)."""
    getframe = sys._getframe
    present, absent = 0, 64  # getframe(present) exists; getframe(absent) may not
    while True:
        try:
            getframe(absent)
        except ValueError:
            break
        present, absent = absent, absent * 2
    while absent - present > 1:
        middle = (present + absent) // 2
        try:
            getframe(middle)
            present = middle
        except ValueError:
            absent = middle
    return present + 1


def continue_deep(state: EvalState, run: Callable[..., Any], args: tuple[Any, ...]) -> Any:
    """Called when the stack reached `state.check_at`: run `run(*args)` here if enough frames
    are left (and schedule the next check), else in a fresh thread."""
    depth = frame_depth()
    levels = max(1, len(state.stack) - state.seg_len)
    per_level = max(1.0, (depth - state.seg_frames) / levels)
    # The recursion limit may have been lowered since the state was made (hypothesis raises
    # it while a test runs and restores it after): the current one bounds the room too.
    room = min(state.frame_limit, sys.getrecursionlimit() - LIMIT_MARGIN) - depth
    if room > 4 * per_level:
        # Enough frames here: check again halfway through them. The check point holds for
        # this demand only (a later one may start deeper or use more frames per level).
        saved = state.check_at
        state.check_at = len(state.stack) + max(1, int(room / per_level / 2))
        try:
            return run(*args)
        finally:
            state.check_at = saved
    return _in_fresh_thread(state, run, args)


def _in_fresh_thread(state: EvalState, run: Callable[..., Any], args: tuple[Any, ...]) -> Any:
    saved = (state.check_at, state.seg_len, state.seg_frames, state.frame_limit)
    outcome: list[tuple[bool, Any]] = []

    def segment() -> None:
        state.seg_len = len(state.stack)
        state.seg_frames = frame_depth()
        limit = min(sys.getrecursionlimit(), state.seg_frames + SEGMENT_FRAMES)
        state.frame_limit = limit - MARGIN_FRAMES
        state.check_at = state.seg_len + FIRST_CHECK
        try:
            outcome.append((True, run(*args)))
        except BaseException as exc:  # noqa: BLE001 - re-raised in the waiting thread
            outcome.append((False, exc))

    context = contextvars.copy_context()
    with _STACK_SIZE_LOCK:
        previous = threading.stack_size(THREAD_STACK_BYTES)
        try:
            helper = threading.Thread(target=context.run, args=(segment,),
                                      name="rdsl-deep-attribute", daemon=True)
            helper.start()
        finally:
            threading.stack_size(previous)
    helper.join()
    state.check_at, state.seg_len, state.seg_frames, state.frame_limit = saved
    ok, value = outcome[0]
    if ok:
        return value
    raise value
