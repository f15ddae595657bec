"""Synthesized and nonterminal attributes: equations chosen by the node's class.

Dispatch is precomputed at weave time: for every generated class, the equation of the most
specific class on its MRO (`Dispatch`). A class weaving did not see (a user subclass) gets
its entry computed on first use, the same way.

An NTA's equation builds a fresh subtree; the evaluator adopts it under the node (parent
link, component name, index after the parsed children) before memoising it, so inherited
attributes reach into it and it is attributable like a parsed subtree. `flush` drops it.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable
from typing import TYPE_CHECKING, Any

from rdsl.aspects.circular import run_circular
from rdsl.aspects.deep import continue_deep
from rdsl.aspects.errors import AttributeEvaluationError
from rdsl.aspects.evaluation import Evaluator, bad_arguments, cycle_error, memo_slot, where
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
from rdsl.ast_spec.node import List, Node, Opt

if TYPE_CHECKING:
    from rdsl.aspects.aspect import Attribute


class Dispatch(dict[type, Callable[..., Any]]):
    """Node class -> the equation that applies to it (most specific class wins)."""

    def __init__(self, attribute: Attribute, by_class: dict[type, Callable[..., Any]],
                 classes: Iterable[type]) -> None:
        super().__init__()
        self.attribute = attribute
        self.by_class = by_class
        for cls in classes:
            fn = self._resolve(cls)
            if fn is not None:
                self[cls] = fn

    def _resolve(self, cls: type) -> Callable[..., Any] | None:
        for klass in cls.__mro__:
            fn = self.by_class.get(klass)
            if fn is not None:
                return fn
        return None

    def __missing__(self, cls: type) -> Callable[..., Any]:
        fn = self._resolve(cls)
        if fn is None:
            a = self.attribute
            raise AttributeEvaluationError(
                f"attribute {a.qualified_name} is declared on {a.on.__name__} "
                f"({a.file}:{a.line}), not on {cls.__name__}")
        self[cls] = fn
        return fn


def syn_evaluator(attribute: Attribute, dispatch: Dispatch) -> Evaluator:
    """The miss path of a synthesized (circular or not) or NTA attribute."""
    if attribute.circular:
        return _circular_syn_evaluator(attribute, dispatch)
    slots = attribute.slots
    table_slots = attribute.table_slots
    layouts = LAYOUTS
    absent = ABSENT
    state_of = STATE.get
    profile = active_profile

    def evaluate(node: Any, args: tuple[Any, ...]) -> Any:
        # evaluation.run, inlined: this is the hot miss path (see its comments)
        memo: Any
        key: Any
        if not args:  # the value slot
            try:
                index = slots[node.__class__]
            except KeyError:
                index = new_slot(attribute, False, node.__class__)
            cache = node._cache
            if cache is None:  # memo_of, inlined (the slot made the class's layout)
                cache = node._cache = [absent] * len(layouts[node.__class__].attributes)
            elif index >= len(cache):
                cache = memo_of(node, index)
            memo, key = cache, index
            if cache[index] is not absent:
                raise cycle_error(node, attribute, args)
        else:  # the table slot
            try:
                index = table_slots[node.__class__]
            except KeyError:
                index = new_slot(attribute, True, node.__class__)
            cache = node._cache
            if cache is None:  # memo_of, inlined (the slot made the class's layout)
                cache = node._cache = [absent] * len(layouts[node.__class__].attributes)
            elif index >= len(cache):
                cache = memo_of(node, index)
            memo = cache[index]
            if memo is absent:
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
            if in_progress:
                raise cycle_error(node, attribute, args)
        try:
            equation = dispatch[node.__class__]
        except AttributeEvaluationError as exc:
            raise AttributeEvaluationError(f"{exc} (demanded on {where(node)})") from None
        state = state_of()
        if state is None:
            state = current_state()
        stack = state.stack
        if len(stack) >= state.check_at:
            return continue_deep(state, evaluate, (node, args))
        if memo is cache:
            cache[index] = MISS
        elif memo.key is absent and memo.more is None:  # inline (Table.__setitem__, inlined)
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
                    profiler.enter(attribute, node, args, node)
                else:  # a recorder's log, written here: Recorder.enter, inlined
                    put(attribute)
                    put(node)
                    if attribute.logs_args:
                        put(args)
                        put(node)
            value = equation(node, *args) if args else equation(node)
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


def _circular_syn_evaluator(attribute: Attribute, dispatch: Dispatch) -> Evaluator:
    def evaluate(node: Any, args: tuple[Any, ...]) -> Any:
        memo, key = memo_slot(node, attribute, args)
        try:
            equation = dispatch[node.__class__]
        except AttributeEvaluationError as exc:
            raise AttributeEvaluationError(f"{exc} (demanded on {where(node)})") from None
        return run_circular(attribute, memo, key, node, args, equation, (node, *args))

    return evaluate


def nta_equation(fn: Callable[..., Any], slot: str, attribute: Attribute) -> Callable[..., Any]:
    """Wrap an NTA equation so that its result is adopted under the node it belongs to."""

    def equation(node: Node, *args: Any) -> Any:
        value = fn(node, *args)
        adopt(node, slot, value, attribute)
        return value

    equation.__name__ = getattr(fn, "__name__", "nta")
    return equation


def adopt(parent: Node, slot: str, value: Any, attribute: Attribute) -> None:
    """Make `value` (a fresh subtree, or None) the NTA child `slot` of `parent`."""
    if value is None:
        return
    if not isinstance(value, Node):
        raise AttributeEvaluationError(
            f"NTA {attribute.qualified_name} on {where(parent)} must return a node, got "
            f"{type(value).__name__}")
    if value.parent is not None:
        what = "a parsed child of the node it is computed on" if value.parent is parent \
            else f"a node that already has a parent ({type(value.parent).__name__})"
        raise AttributeEvaluationError(
            f"NTA {attribute.qualified_name} on {where(parent)} returned {value!r}, {what}: "
            "an NTA must return a fresh tree (build new nodes, or use copy())")
    top: Node | None = parent
    while top is not None:
        if top is value:
            raise AttributeEvaluationError(
                f"NTA {attribute.qualified_name} on {where(parent)} returned {value!r}, the "
                "root of the node's own tree: an NTA must return a fresh tree (use copy())")
        top = top.parent
    value.parent = parent
    value._slot = slot
    value._index = len(parent._kids)
    if isinstance(value, List | Opt):
        for kid in value._kids:
            kid._slot = slot
