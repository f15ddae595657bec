"""Circular attributes: fixpoints from a bottom value, JastAdd-style.

The first circular attribute demanded outside any iteration *drives* a circle: it memoises
its bottom value, runs its equation, and repeats while anything changed. Every circular
attribute demanded while the circle runs joins it: in each iteration its equation runs once,
starting from its approximation of the previous iteration (bottom at first), and a changed
value marks the iteration as changed. So all circular attributes of one strongly connected
component iterate to a common fixpoint. Recursive demands inside an iteration read the
current approximation straight from the memo table (the hot path needs no extra test).

Every value memoised during an iteration (circular or not) is tentative: before the next
iteration the circle drops it, so non-circular attributes that read approximations are
recomputed. When an iteration changes nothing, all values from it are final and stay.
Values are compared with `!=`: return values with a meaningful equality (bool, frozenset,
tuples, ...), and make the equations monotonic so the iteration terminates.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from rdsl.aspects.deep import continue_deep
from rdsl.aspects.profiling import active_profile
from rdsl.aspects.state import Circle, EvalState, current_state

if TYPE_CHECKING:
    from rdsl.aspects.aspect import Attribute
    from rdsl.ast_spec.node import Node


def run_circular(attribute: Attribute, memo: dict[Any, Any], key: Any, node: Node,
                 args: tuple[Any, ...], equation: Callable[..., Any],
                 call_args: tuple[Any, ...]) -> Any:
    """Evaluate a circular attribute whose memo entry `memo[key]` is absent."""
    state = current_state()
    if len(state.stack) >= state.check_at:
        return continue_deep(state, run_circular,
                             (attribute, memo, key, node, args, equation, call_args))
    circle = state.circle
    if circle is None:
        return _drive(state, attribute, memo, key, node, args, equation, call_args)
    # Joining the running circle: one evaluation in this iteration, from the last value.
    slot = (id(memo), key)
    previous = circle.values.get(slot)
    approximation = attribute.bottom if previous is None else previous[1]
    memo[key] = approximation
    circle.tentative.append((memo, key))
    value = _step(state, attribute, node, args, equation, call_args)
    if value != approximation:
        circle.changed = True
    memo[key] = value
    circle.values[slot] = (memo, value)
    return value


def _step(state: EvalState, attribute: Attribute, node: Node, args: tuple[Any, ...],
          equation: Callable[..., Any], call_args: tuple[Any, ...]) -> Any:
    """One run of a circular attribute's equation, on the evaluation stack and profiled."""
    stack = state.stack
    stack.append((node, attribute, args))
    try:
        profiler = active_profile()
        if profiler is None:
            return equation(*call_args)
        return profiler.timed(attribute, equation, call_args)
    finally:
        stack.pop()


def _drive(state: EvalState, attribute: Attribute, memo: dict[Any, Any], key: Any, node: Node,
           args: tuple[Any, ...], equation: Callable[..., Any],
           call_args: tuple[Any, ...]) -> Any:
    circle = state.circle = Circle()
    value = attribute.bottom
    try:
        while True:
            for tentative_memo, tentative_key in circle.tentative:
                tentative_memo.pop(tentative_key, None)
            circle.tentative.clear()
            circle.changed = False
            memo[key] = value
            new = _step(state, attribute, node, args, equation, call_args)
            if new != value:
                value = new
                circle.changed = True
            if not circle.changed:
                break
        memo[key] = value
        return value
    except BaseException:
        for tentative_memo, tentative_key in circle.tentative:
            tentative_memo.pop(tentative_key, None)
        memo.pop(key, None)
        raise
    finally:
        state.circle = None
