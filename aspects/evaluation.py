"""Memoisation and cycle detection: the hot path of every attribute.

Memo layout (memo.py): one list per node, its `_cache` (None until the first value), with a
slot per attribute of the node's class; an attribute's slot number in a class is
`attribute.slots[cls]`. A slot holds the value of an attribute without parameters, or, for
one with parameters (or a generic `*args` signature), a dict `{arg_key(args): value}`.
`ABSENT` is an empty slot, `MISS` an evaluation in progress.

The *accessor* of an attribute (the callable a declaration returns, also installed as a
method on the node classes) looks the value up and returns it; only on a miss does it call
the attribute's *evaluator*, which weaving installs (before weaving it raises). The evaluator
marks the entry as in progress (`MISS` stored in it), pushes the demand on the evaluation
stack, runs the equation and memoises the result. Demanding an entry that is in progress is
a cycle: `AttributeCycleError` lists the stack from the first demand of it. Equations run
inside an iteration of circular attributes (see circular.py) are memoised tentatively.

Hot path on a hit: a dict lookup keyed by the node's class (the slot number), a list index,
two identity tests, and one read of the profiling context variable. No allocation except
the key tuple of a parameterised attribute. The evaluators of synthesized and inherited
attributes (synthesized.py, inherited.py) inline `run` below for speed; collections use it
as is.

One tree is evaluated by one thread at a time (an entry in progress in one thread would look
like a cycle to another); separate trees may be evaluated in separate threads.
"""

from __future__ import annotations

import inspect
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from rdsl.aspects.deep import continue_deep
from rdsl.aspects.errors import AttributeCycleError, AttributeEvaluationError, CycleStep
from rdsl.aspects.memo import ABSENT, Table, arg_key, entries, forget, memo_of, peek, slot_of
from rdsl.aspects.profiling import active_profile
from rdsl.aspects.state import MISS, STATE, active_language, current_state
from rdsl.ast_spec.node import List, Opt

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
            f"{attribute.line}) is not woven yet: it was demanded on {where(node)} before "
            "its aspect was woven; call rdsl.aspects.weave(nodes_module, aspect_module, ...) "
            "or build a rdsl.aspects.Language(...) and evaluate inside `with language:`")

    return evaluator


ALLOWED_ARGUMENTS = ("parameters must be hashable and positional: nodes, str, int, float, "
                     "bool, None, enums, or tuples/frozensets of them")


def bad_arguments(attribute: Attribute, node: Any, args: tuple[Any, ...],
                  problem: str) -> AttributeEvaluationError:
    """The error for a demand whose arguments cannot be memo keys (or are keywords)."""
    shown = ", ".join(f"{type(a).__name__}" for a in args)
    return AttributeEvaluationError(
        f"attribute {attribute.qualified_name} demanded on {where(node)} with arguments "
        f"({shown}): {problem}; {ALLOWED_ARGUMENTS}")


def memo_key(name: str, args: tuple[Any, ...]) -> Any:
    """The name of a parameterised entry for profiles and the dependency recorder: the
    attribute's name, then its `memo.arg_key` (the arguments, then their classes, so `1`,
    `True` and `1.0`, equal and of equal hash, stay apart)."""
    if len(args) == 1:
        arg = args[0]
        return (name, arg, arg.__class__)
    if not args:  # a demand without arguments has a value slot (memo.py), named by name
        return name
    return (name, *args, *[a.__class__ for a in args])


def path_of(node: Any) -> str:
    """The child path of `node` from its root: `Root.stmt_list[2].expr` (component accessor
    names, list positions in brackets; NTA values by their component name)."""
    steps: list[str] = []
    current = node
    while current.parent is not None:
        parent = current.parent
        if isinstance(parent, List):
            steps.append(f"[{current._index}]")
        elif isinstance(parent, Opt):
            pass
        else:
            steps.append("." + _component_accessor(parent, current))
        current = parent
    steps.append(type(current).__name__)
    return "".join(reversed(steps))


def _component_accessor(parent: Any, child: Any) -> str:
    specs = parent._kid_specs
    index = child._index
    if 0 <= index < len(specs) and index < len(parent._kids) and parent._kids[index] is child:
        return str(specs[index].accessor)
    slot = child._slot
    for spec in type(parent).__ast_children__:
        if spec.name == slot:
            return str(spec.accessor)
    return str(slot)


def where(node: Any) -> str:
    """A node as run-time messages name it: type, source span if any, tree path."""
    span = getattr(node, "span", None)
    at = f" at {span.file}:{span.line}:{span.col}" if span is not None else ""
    try:
        path = path_of(node)
    except AttributeError:  # not a node
        return f"{type(node).__name__} (not a node)"
    return f"{type(node).__name__}{at} (path {path})"


def make_accessor(attribute: Attribute, arity: int | None) -> tuple[Callable[..., Any],
                                                                     Callable[[Evaluator], None]]:
    """The accessor of `attribute` and the function that installs its evaluator.

    `arity` is the number of parameters after the node when known (0 and 1 get specialised
    accessors), None for the generic `(node, *args)` one. All share the memo layout above.
    On a miss, the evaluator comes from the active `Language` (a `with language:` block) if
    there is one, else from the default language (what `weave` installs).
    """
    name = attribute.name
    slots = attribute.slots
    table_slots = attribute.table_slots
    evaluate: Evaluator = not_woven(attribute)
    profile = active_profile
    language_of = active_language
    miss = MISS
    absent = ABSENT

    def install(evaluator: Evaluator) -> None:
        nonlocal evaluate
        evaluate = evaluator

    def unhashable(node: Any, args: tuple[Any, ...]) -> Any:
        raise bad_arguments(attribute, node, args, "an argument is unhashable") from None

    if arity == 0:

        def accessor0(node: Any) -> Any:
            cache = node._cache
            if cache is not None:
                try:
                    value = cache[slots[node.__class__]]
                except (KeyError, IndexError):  # no slot in the class yet, or a memo made
                    value = absent              # before the class's layout grew
                if value is not absent and value is not miss:
                    profiler = profile()
                    if profiler is not None:
                        put = profiler.log
                        if put is None:
                            profiler.hit(attribute, node, name)
                        else:  # a recorder's log: Recorder.hit, inlined
                            put(node)
                            put(name)
                    return value
            language = language_of()
            if language is not None:
                return language.miss(attribute, node, ())
            return evaluate(node, ())

        return _named(accessor0, name), install

    if arity == 1:

        def accessor1(node: Any, arg: Any) -> Any:
            cache = node._cache
            if cache is not None:
                try:
                    table = cache[table_slots[node.__class__]]
                except (KeyError, IndexError):
                    table = absent
                if table is not absent:  # a memo.Table: its get, inlined
                    key = (arg, arg.__class__)
                    more = table.more
                    if more is None:
                        value = table.value if table.key == key else miss
                    else:
                        try:
                            value = more.get(key, miss)
                        except TypeError:
                            return unhashable(node, (arg,))
                    if value is not miss:
                        profiler = profile()
                        if profiler is not None:
                            entry = (name, arg, arg.__class__)
                            put = profiler.log
                            if put is None:
                                profiler.hit(attribute, node, entry)
                            else:  # a recorder's log: Recorder.hit, inlined
                                put(node)
                                put(entry)
                        return value
            language = language_of()
            if language is not None:
                return language.miss(attribute, node, (arg,))
            return evaluate(node, (arg,))

        return _named(accessor1, name), install

    def accessor(node: Any, *args: Any) -> Any:
        cache = node._cache
        if cache is not None:
            if not args:  # accessor0's path: the value slot
                try:
                    value = cache[slots[node.__class__]]
                except (KeyError, IndexError):
                    value = absent
                if value is not absent and value is not miss:
                    profiler = profile()
                    if profiler is not None:
                        put = profiler.log
                        if put is None:
                            profiler.hit(attribute, node, name)
                        else:
                            put(node)
                            put(name)
                    return value
                table = absent
            else:
                try:
                    table = cache[table_slots[node.__class__]]
                except (KeyError, IndexError):
                    table = absent
            if table is not absent:
                key = arg_key(args)
                more = table.more  # a memo.Table: its get, inlined
                if more is None:
                    value = table.value if table.key == key else miss
                else:
                    try:
                        value = more.get(key, miss)
                    except TypeError:
                        return unhashable(node, args)
                if value is not miss:
                    profiler = profile()
                    if profiler is not None:
                        put = profiler.log
                        if put is None:
                            profiler.hit(attribute, node, (name, *key))
                        else:  # a recorder's log: Recorder.hit, inlined
                            put(node)
                            put((name, *key))
                    return value
        language = language_of()
        if language is not None:
            return language.miss(attribute, node, args)
        return evaluate(node, args)

    return _named(accessor, name), install


def _named(fn: Callable[..., Any], name: str) -> Callable[..., Any]:
    """`fn` with its code renamed to `name`, so that Python's own call errors (a keyword
    argument, a wrong number of arguments) name the attribute."""
    try:
        fn.__code__ = fn.__code__.replace(co_name=name, co_qualname=name)
    except (AttributeError, TypeError, ValueError):  # pragma: no cover - older Pythons
        pass
    return fn


def memo_slot(node: Node, attribute: Attribute, args: tuple[Any, ...]) -> tuple[Any, Any]:
    """The memo and key (as `memo.peek` takes them) where the value of `attribute` for
    `args` on `node` lives: the node's memo and the attribute's slot, or the slot's dict
    and the argument key."""
    if not args:
        index = slot_of(attribute, False, node.__class__)
        return memo_of(node, index), index
    index = slot_of(attribute, True, node.__class__)
    cache = memo_of(node, index)
    try:
        key = arg_key(args)
        hash(key)
    except TypeError:
        raise bad_arguments(attribute, node, args, "an argument is unhashable") from None
    table = cache[index]
    if table is ABSENT:
        table = cache[index] = Table()
    return table, key


def run(attribute: Attribute, memo: Any, key: Any, node: Node,
        args: tuple[Any, ...], equation: Callable[..., Any], call_args: tuple[Any, ...]) -> Any:
    """Evaluate a non-circular attribute whose memo entry `memo[key]` (see `memo_slot`) is
    absent or in progress: run `equation(*call_args)` and memoise the value."""
    if peek(memo, key) is not ABSENT:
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
    circle = state.circle
    hidden = circle.mask() if circle is not None and circle.active else None
    profiler = active_profile()
    try:
        if profiler is not None:
            profiler.enter(attribute, node, args, call_args[0])
        value = equation(*call_args)
    except BaseException:
        if profiler is not None:
            profiler.leave(False)
        if peek(memo, key) is MISS:
            forget(memo, key)
        raise
    finally:
        stack.pop()
        if hidden is not None:
            circle.unmask(hidden)  # type: ignore[union-attr]
    if profiler is not None:
        profiler.leave(True)
    memo[key] = value
    if circle is not None:
        circle.tentative.append((memo, key))
    return value


def cycle_error(node: Node, attribute: Attribute, args: tuple[Any, ...], *,
                through_non_circular: bool = False) -> AttributeCycleError:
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
    return AttributeCycleError(steps, path_of(node), through_non_circular=through_non_circular)


def flush(node: Node) -> None:
    """Forget every memoised attribute value in the subtree of `node` (the whole tree when
    `node` is the root), NTA values and collection surveys included: the next demand
    recomputes. Values memoised *outside* the subtree that depended on it are kept, so after
    editing a subtree flush the root unless you know better."""
    for descendant in node.walk():
        descendant._cache = None


def memoised(node: Node) -> dict[Any, Any]:
    """A copy of what is memoised on `node`, keyed by `name`, or `(name, *args)` for an
    attribute with parameters (NTA values and, on a root, collection surveys included).
    Empty for a node nothing was demanded of, after `flush` and on a fresh `copy()`; the
    entries of evaluations in progress are left out. For tests and debugging: evaluation
    never calls it."""
    return {attribute.name if args is None else (attribute.name, *args): value
            for attribute, args, value in entries(node) if value is not MISS}
