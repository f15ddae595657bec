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
tuples, ...), and make the equations monotonic so the iteration terminates; a circle that
runs more than the iteration limit raises `CircularNonConvergence` naming what still changed.
`bottom` is copied for each entry (or called, when it is a factory such as `set`), so an
equation that mutates its approximation never changes another entry's bottom.
A non-circular attribute demanded inside a circle cannot read the approximation of a
circular attribute whose equation is still running (that would put it on a cycle): the
engine hides those entries while it runs, so the demand is an `AttributeCycleError`, the
same error as when the non-circular attribute is demanded first.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from rdsl.aspects.deep import continue_deep
from rdsl.aspects.errors import CircularNonConvergence
from rdsl.aspects.evaluation import cycle_error, where
from rdsl.aspects.memo import forget, peek
from rdsl.aspects.profiling import active_profile
from rdsl.aspects.state import MISS, Circle, EvalState, current_state

if TYPE_CHECKING:
    from rdsl.aspects.aspect import Attribute
    from rdsl.ast_spec.node import Node


DEFAULT_ITERATION_LIMIT = 100_000
"""Iterations a circle may run before `CircularNonConvergence` (a non-monotonic equation);
change it with `set_iteration_limit`, or per attribute with `max_iterations=`."""

_limit = [DEFAULT_ITERATION_LIMIT]


def set_iteration_limit(limit: int) -> int:
    """Set the process-wide iteration limit of circles (attributes declared with their own
    `max_iterations=` keep theirs); returns the previous limit."""
    if limit < 1:
        raise ValueError(f"the iteration limit must be at least 1, not {limit}")
    previous = _limit[0]
    _limit[0] = limit
    return previous


def bottom_of(attribute: Attribute) -> Any:
    """A fresh bottom value of a circular attribute: the factory's result, or a shallow copy
    of a mutable value (so no two entries, nodes or trees share one mutable object)."""
    return attribute.make_bottom()


def run_circular(attribute: Attribute, memo: Any, key: Any, node: Node,
                 args: tuple[Any, ...], equation: Callable[..., Any],
                 call_args: tuple[Any, ...]) -> Any:
    """Evaluate a circular attribute whose memo entry `memo[key]` (`memo.peek`) is absent (or
    hidden by a non-circular evaluation running inside its own equation: then it is a cycle
    error)."""
    if peek(memo, key) is MISS:
        raise cycle_error(node, attribute, args, through_non_circular=True)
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
    approximation = bottom_of(attribute) if previous is None else previous[1]
    memo[key] = approximation
    circle.tentative.append((memo, key))
    value = _step(state, circle, attribute, memo, key, node, args, equation, call_args)
    if value != approximation:
        circle.changed = True
        circle.changes.append((node, attribute, args))
    memo[key] = value
    circle.values[slot] = (memo, value)
    return value


def _step(state: EvalState, circle: Circle, attribute: Attribute, memo: Any,
          key: Any, node: Node, args: tuple[Any, ...], equation: Callable[..., Any],
          call_args: tuple[Any, ...]) -> Any:
    """One run of a circular attribute's equation, on the evaluation stack and profiled."""
    stack = state.stack
    stack.append((node, attribute, args))
    active = circle.active
    active.append([memo, key, MISS])
    profiler = active_profile()
    try:
        if profiler is not None:
            profiler.enter(attribute, node, args, call_args[0])
        value = equation(*call_args)
    except BaseException:
        if profiler is not None:
            profiler.leave(False)
        raise
    finally:
        active.pop()
        stack.pop()
    if profiler is not None:
        profiler.leave(True)
    return value


def _drive(state: EvalState, attribute: Attribute, memo: Any, key: Any, node: Node,
           args: tuple[Any, ...], equation: Callable[..., Any],
           call_args: tuple[Any, ...]) -> Any:
    circle = state.circle = Circle()
    value = bottom_of(attribute)
    limit = attribute.max_iterations or _limit[0]
    try:
        while True:
            for tentative_memo, tentative_key in circle.tentative:
                forget(tentative_memo, tentative_key)
            circle.tentative.clear()
            circle.changed = False
            circle.changes.clear()
            circle.iterations += 1
            memo[key] = value
            new = _step(state, circle, attribute, memo, key, node, args, equation, call_args)
            if new != value:
                value = new
                circle.changed = True
                circle.changes.append((node, attribute, args))
            if not circle.changed:
                profiler = active_profile()
                if profiler is not None:
                    profiler.fixpoint(attribute, circle.iterations)
                break
            if circle.iterations >= limit:
                raise _not_converging(circle, attribute, node, limit)
        memo[key] = value
        return value
    except BaseException:
        for tentative_memo, tentative_key in circle.tentative:
            forget(tentative_memo, tentative_key)
        forget(memo, key)
        raise
    finally:
        state.circle = None


def _not_converging(circle: Circle, attribute: Attribute, node: Node,
                    limit: int) -> CircularNonConvergence:
    changed = list(dict.fromkeys(
        (a.qualified_name, where(n), tuple(a_args)) for n, a, a_args in circle.changes))
    shown = [f"  {name}{'(' + ', '.join(map(repr, a_args)) + ')' if a_args else ''} "
             f"on {at}" for name, at, a_args in changed[:20]]
    if len(changed) > 20:
        shown.append(f"  ... and {len(changed) - 20} more")
    return CircularNonConvergence(
        "\n".join([f"circular attribute {attribute.qualified_name} on {where(node)} did not "
                   f"converge in {limit:,} iterations (is an equation non-monotonic?); "
                   "still changing in the last iteration:", *shown]),
        [(name, at) for name, at, _ in changed])
