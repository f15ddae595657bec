"""Inherited attributes: the equation on the nearest ancestor that defines one for the child
the demand comes through.

`InhTable` is precomputed at weave time: per node class, the equation for each of its child
components (the most specific class on the MRO with an equation for that component, or else
for all children), `None` for a class with no equation at all (it broadcasts: the walk goes
on to its parent), and `TRANSPARENT` for `List`/`Opt` (the walk passes through them and the
equation receives the list element, whose `child_index` is its position in the list).

The walk up is a loop, not recursion, and only the demanding node memoises the value.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping
from typing import TYPE_CHECKING, Any

from rdsl.aspects.circular import run_circular
from rdsl.aspects.deep import continue_deep
from rdsl.aspects.errors import AttributeEvaluationError
from rdsl.aspects.evaluation import Evaluator, bad_arguments, cycle_error, where
from rdsl.aspects.memo import (
    ABSENT,
    LAYOUTS,
    Table,
    arg_key,
    forget,
    memo_of,
    new_slot,
    peek,
)
from rdsl.aspects.profiling import active_profile
from rdsl.aspects.state import MISS, STATE, current_state
from rdsl.ast_spec.node import List, Opt

if TYPE_CHECKING:
    from rdsl.aspects.aspect import Attribute

ALL_CHILDREN = "*"
"""The key of an all-children equation in `Equations` (no component is named `*`)."""
TRANSPARENT: dict[str | None, Callable[..., Any] | None] = {}
"""The table entry of `List` and `Opt`: the walk passes through (compared by identity)."""

Equations = Mapping[type, Mapping[str, Callable[..., Any]]]
"""Declared equations: node class -> component name (or ALL_CHILDREN) -> equation."""


class InhTable(dict[type, "dict[str | None, Callable[..., Any] | None] | None"]):
    """Node class -> {component name: equation or None}, None, or TRANSPARENT."""

    def __init__(self, equations: Equations, slots: Callable[[type], Iterable[str]],
                 classes: Iterable[type]) -> None:
        super().__init__()
        self.equations = equations
        self.slots = slots
        for cls in classes:
            self[cls] = self._resolve(cls)

    def _resolve(self, cls: type) -> dict[str | None, Callable[..., Any] | None] | None:
        if issubclass(cls, List | Opt):
            return TRANSPARENT
        mro = [self.equations.get(klass) for klass in cls.__mro__]
        if not any(mro):
            return None
        entry: dict[str | None, Callable[..., Any] | None] = {}
        for slot in (*self.slots(cls), ALL_CHILDREN):
            entry[slot] = resolve_child(mro, slot)
        return entry

    def __missing__(self, cls: type) -> dict[str | None, Callable[..., Any] | None] | None:
        entry = self[cls] = self._resolve(cls)
        return entry


def resolve_child(mro: list[Mapping[str, Callable[..., Any]] | None],
                  slot: str) -> Callable[..., Any] | None:
    """The equation for component `slot`: the most specific class with one for that child
    or for all children (a child-specific equation wins within one class)."""
    for equations in mro:
        if equations:
            fn = equations.get(slot) or equations.get(ALL_CHILDREN)
            if fn is not None:
                return fn
    return None


def inh_evaluator(attribute: Attribute, table: InhTable) -> Evaluator:
    """The miss path of an inherited attribute (circular or not)."""
    circular = attribute.circular
    slots = attribute.slots
    table_slots = attribute.table_slots
    layouts = LAYOUTS
    transparent = TRANSPARENT
    absent: Any = ALL_CHILDREN  # never a value in an entry
    empty = ABSENT
    state_of = STATE.get
    profile = active_profile

    def evaluate(node: Any, args: tuple[Any, ...]) -> Any:
        memo: Any
        key: Any
        if not args:  # the value slot
            try:
                index = slots[node.__class__]
            except KeyError:
                index = new_slot(attribute, False, node.__class__)
            cache = node._cache
            if cache is None:  # memo_of, inlined (the slot made the class's layout)
                cache = node._cache = [empty] * len(layouts[node.__class__].attributes)
            elif index >= len(cache):
                cache = memo_of(node, index)
            memo, key = cache, index
            in_progress = cache[index] is not empty
        else:  # the table slot
            try:
                index = table_slots[node.__class__]
            except KeyError:
                index = new_slot(attribute, True, node.__class__)
            cache = node._cache
            if cache is None:  # memo_of, inlined (the slot made the class's layout)
                cache = node._cache = [empty] * len(layouts[node.__class__].attributes)
            elif index >= len(cache):
                cache = memo_of(node, index)
            memo = cache[index]
            if memo is empty:
                memo = cache[index] = Table()
            if len(args) == 1:
                arg = args[0]
                key = (arg, arg.__class__)  # arg_key, inlined
            else:
                key = arg_key(args)
            try:  # `key in memo` (a memo.Table), inlined
                hash(key)
                more = memo.more
                in_progress = key in more if more is not None else memo.key == key
            except TypeError:
                raise bad_arguments(attribute, node, args, "an argument is unhashable") from None
        if in_progress:  # in progress (a circular attribute's entry is never absent here)
            raise cycle_error(node, attribute, args)
        # the walk up to the nearest equation for the child we come through
        child = current = node
        while True:
            parent = current.parent
            if parent is None:
                raise _no_equation(attribute, node, current)
            entry = table[parent.__class__]
            if entry is not None:
                if entry is transparent:
                    current = parent
                    continue
                equation = entry.get(current._slot, absent)
                if equation is absent:  # a component weaving did not know of
                    equation = entry[ALL_CHILDREN]
                if equation is not None:
                    break
            current = child = parent
        if circular:
            return run_circular(attribute, memo, key, node, args, equation,
                                (parent, child, *args))
        # evaluation.run, inlined: this is the hot miss path (see its comments)
        state = state_of()
        if state is None:
            state = current_state()
        stack = state.stack
        if len(stack) >= state.check_at:
            return continue_deep(state, evaluate, (node, args))
        if memo is cache:
            cache[index] = MISS
        elif memo.key is empty and memo.more is None:  # inline (Table.__setitem__, inlined)
            memo.key = key
            memo.value = MISS
        else:
            memo[key] = MISS
        stack.append((node, attribute, args))
        circle = state.circle
        hidden = circle.mask() if circle is not None and circle.active else None
        profiler = profile()
        try:
            if profiler is not None:
                put = profiler.log
                if put is None:
                    profiler.enter(attribute, node, args, parent)
                else:  # a recorder's log, written here: Recorder.enter, inlined
                    put(attribute)
                    put(node)
                    put(args)
                    put(parent)
            value = equation(parent, child, *args)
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
        if memo is cache:
            cache[index] = value
        elif memo.key is key:
            memo.value = value
        else:
            memo[key] = value
        if circle is not None:
            circle.tentative.append((memo, key))
        return value

    return evaluate


def _no_equation(attribute: Attribute, node: Any, top: Any) -> AttributeEvaluationError:
    return AttributeEvaluationError(
        f"no equation for inherited attribute {attribute.qualified_name} above "
        f"{where(node)}: the walk up ended at the root {type(top).__name__} "
        "(is the node in a complete tree?)")
