"""Memoisation and cycle detection: the hot path of every attribute.

Memo layout: one dict per node, its `_cache` (None until the first value):
- an attribute declared without parameters: `_cache[name] -> value`;
- with parameters (or a generic `*args` signature): `_cache[(name, *args)] -> value`.
One dict per node rather than one per node and attribute: fewer allocations, and fewer
objects for the cyclic garbage collector to track (it costs more than the lookups).

The *accessor* of an attribute (the callable a declaration returns, also installed as a
method on the node classes) looks the value up and returns it; only on a miss does it call
the attribute's *evaluator*, which weaving installs (before weaving it raises). The evaluator
marks the entry as in progress (`MISS` stored in it), pushes the demand on the evaluation
stack, runs the equation and memoises the result. Demanding an entry that is in progress is
a cycle: `AttributeCycleError` lists the stack from the first demand of it. Equations run
inside an iteration of circular attributes (see circular.py) are memoised tentatively.

Hot path on a hit: one dict `get`, one identity test, and one read of the profiling context
variable. No allocation except the key tuple of a parameterised attribute. The evaluators of
synthesized and inherited attributes (synthesized.py, inherited.py) inline `run` below for
speed; collections use it as is.

One tree is evaluated by one thread at a time (an entry in progress in one thread would look
like a cycle to another); separate trees may be evaluated in separate threads.
"""

from __future__ import annotations

import inspect
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from rdsl.aspects.deep import continue_deep
from rdsl.aspects.errors import AttributeCycleError, AttributeEvaluationError, CycleStep
from rdsl.aspects.profiling import active_profile
from rdsl.aspects.state import MISS, STATE, current_state

if TYPE_CHECKING:
    from rdsl.aspects.aspect import Attribute
    from rdsl.ast_spec.node import Node

_state = STATE.get

Evaluator = Callable[[Any, tuple[Any, ...]], Any]
"""What weaving installs for an attribute: `evaluator(node, args) -> value` on a miss."""


def positional_arity(fn: Callable[..., Any], skip: int) -> int | None:
    """How many plain positional parameters `fn` takes after its first `skip` ones, or None
    if its signature has defaults, `*args` or keyword-only parameters (then the generic
    accessor is used and the arity is not checked)."""
    try:
        params = list(inspect.signature(fn).parameters.values())
    except (TypeError, ValueError):
        return None
    plain = (inspect.Parameter.POSITIONAL_ONLY, inspect.Parameter.POSITIONAL_OR_KEYWORD)
    if any(p.kind not in plain or p.default is not p.empty for p in params):
        return None
    return len(params) - skip if len(params) >= skip else None


def not_woven(attribute: Attribute) -> Evaluator:
    """The evaluator of an attribute whose aspect has not been woven yet."""

    def evaluator(node: Any, args: tuple[Any, ...]) -> Any:
        raise AttributeEvaluationError(
            f"attribute {attribute.qualified_name} (declared at {attribute.file}:"
            f"{attribute.line}) was demanded before its aspect was woven: call "
            "rdsl.aspects.weave(nodes_module, aspect_module, ...) first")

    return evaluator


def make_accessor(attribute: Attribute, arity: int | None) -> tuple[Callable[..., Any],
                                                                     Callable[[Evaluator], None]]:
    """The accessor of `attribute` and the function that installs its evaluator.

    `arity` is the number of parameters after the node when known (0 and 1 get specialised
    accessors), None for the generic `(node, *args)` one. All share the memo layout above.
    """
    name = attribute.name
    evaluate: Evaluator = not_woven(attribute)
    profile = active_profile
    miss = MISS

    def install(evaluator: Evaluator) -> None:
        nonlocal evaluate
        evaluate = evaluator

    def hit(value: Any) -> Any:
        profiler = profile()
        if profiler is not None:
            profiler.hit(attribute)
        return value

    if arity == 0:

        def accessor0(node: Any) -> Any:
            cache = node._cache
            if cache is not None:
                value = cache.get(name, miss)
                if value is not miss:
                    return value if profile() is None else hit(value)
            return evaluate(node, ())

        return accessor0, install

    if arity == 1:

        def accessor1(node: Any, arg: Any) -> Any:
            cache = node._cache
            if cache is not None:
                value = cache.get((name, arg), miss)
                if value is not miss:
                    return value if profile() is None else hit(value)
            return evaluate(node, (arg,))

        return accessor1, install

    def accessor(node: Any, *args: Any) -> Any:
        cache = node._cache
        if cache is not None:
            value = cache.get((name, *args), miss)
            if value is not miss:
                return value if profile() is None else hit(value)
        return evaluate(node, args)

    return accessor, install


def memo_slot(node: Node, attribute: Attribute, args: tuple[Any, ...]) -> tuple[dict[Any, Any],
                                                                                Any]:
    """The dict and key where the value of `attribute` for `args` on `node` lives."""
    cache = node._cache
    if cache is None:
        cache = node._cache = {}
    if attribute.arity == 0:
        return cache, attribute.name
    return cache, (attribute.name, *args)


def run(attribute: Attribute, memo: dict[Any, Any], key: Any, node: Node,
        args: tuple[Any, ...], equation: Callable[..., Any], call_args: tuple[Any, ...]) -> Any:
    """Evaluate a non-circular attribute whose memo entry `memo[key]` is absent or in progress:
    run `equation(*call_args)` and memoise the value."""
    if key in memo:
        raise cycle_error(node, attribute, args)
    state = _state()
    if state is None:
        state = current_state()
    stack = state.stack
    if len(stack) >= state.check_at:
        # deep: continue here or in a fresh thread; `run` sees the raised check_at there
        return continue_deep(state, run, (attribute, memo, key, node, args, equation, call_args))
    memo[key] = MISS
    stack.append((node, attribute, args))
    try:
        profiler = active_profile()
        if profiler is None:
            value = equation(*call_args)
        else:
            value = profiler.timed(attribute, equation, call_args)
    except BaseException:
        if memo.get(key) is MISS:
            del memo[key]
        raise
    finally:
        stack.pop()
    memo[key] = value
    circle = state.circle
    if circle is not None:
        circle.tentative.append((memo, key))
    return value


def cycle_error(node: Node, attribute: Attribute, args: tuple[Any, ...]) -> AttributeCycleError:
    """The error for demanding `attribute(args)` on `node` while it is being evaluated."""
    stack = current_state().stack
    start = 0
    for i in range(len(stack) - 1, -1, -1):
        entry = stack[i]
        if entry[0] is node and entry[1] is attribute and entry[2] == args:
            start = i
            break
    steps = [CycleStep(type(n).__name__, a.name, tuple(a_args), n.span)
             for n, a, a_args in stack[start:]]
    steps.append(CycleStep(type(node).__name__, attribute.name, tuple(args), node.span))
    return AttributeCycleError(steps)


def flush(node: Node) -> None:
    """Forget every memoised attribute value in the subtree of `node` (the whole tree when
    `node` is the root), NTA values and collection surveys included: the next demand
    recomputes. Values memoised *outside* the subtree that depended on it are kept, so after
    editing a subtree flush the root unless you know better."""
    for descendant in node.walk():
        descendant._cache = None


def memoised(node: Node) -> dict[Any, Any]:
    """A copy of what is memoised on `node`, keyed as in the memo layout above (`name`, or
    `(name, *args)`; NTA values and, on a root, collection surveys included). Empty for a node
    nothing was demanded of, after `flush` and on a fresh `copy()`; the entries of evaluations
    in progress are left out. For tests and debugging: evaluation never calls it."""
    cache = node._cache
    if cache is None:
        return {}
    return {key: value for key, value in cache.items() if value is not MISS}
