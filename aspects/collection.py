"""Collection attributes: contributions gathered from the tree, survey then collect.

The first demand of a collection on any target of a tree *surveys* the whole tree containing
it once (preorder, parsed children; JastAdd's default collection root): every node with
contributions for the collection evaluates their `when` condition and, if it holds, their
target (`to`, default the root) and value, and adds the value to that target's collection
(`add(value, contribution)`, starting from `initial()`). Surveying the whole tree rather than
only the subtree under the target is a superset of JastAdd's rule: a contribution whose `to`
names a target outside its own ancestors is still counted.

The survey is itself an attribute of the root (`#survey NAME`, memoised on the root's memo
table, flushed with it): so it takes part in cycle detection, circles and dependency
recording like any other value, and demanding the collection on another target of the same
tree costs one lookup.

A non-circular survey memoises its *parts*: the contributions (target and items, in survey
order) made in the subtree of each element of a long list (`PART_MIN` elements or
more: the statements of a program, of a long function body), on that element
(`#survey NAME part`); the survey replays them in order, so the values are the same. Under
dependency recording (`incremental`) an edit then re-surveys only the parts that read what
it flushed, and the survey itself only replays the others (the editor server relies on it).

NTAs are not part of the survey (they are not parsed children) unless the collection says
so: `coll.through_nta(Host, nta_accessor)` makes the survey evaluate that NTA on every `Host`
node and survey its subtree too (JastAdd's `Host contributes nta nta() to Target.coll()`).

A *circular* collection (`aspect.coll(..., circular=True)`, JastAdd's `coll ... circular`)
may have contributions that depend on circular attributes or on the collection itself (on
any target): its survey and its values are circular attributes, bottom `initial()`, so they
iterate with everything they read to the least fixpoint. `add` must then be monotonic (set
union, max, ...) and the values must compare with `==` meaningfully.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Sequence
from typing import TYPE_CHECKING, Any

from rdsl.aspects.circular import run_circular
from rdsl.aspects.errors import AttributeEvaluationError
from rdsl.aspects.evaluation import Evaluator, run, where
from rdsl.aspects.memo import ABSENT, MISS, memo_of, slot_of
from rdsl.aspects.profiling import active_profile
from rdsl.ast_spec.node import List

if TYPE_CHECKING:
    from rdsl.aspects.aspect import Attribute, Contribution

Survey = dict[int, tuple[Any, Any]]
"""id(target) -> (target, collected value), for every target with a contribution."""


Plan = tuple[Any, Any, Any, bool, "Contribution"]
"""A contribution as the survey runs it: (when, to, fn, each, the contribution), its fields
unpacked once (the survey runs millions of contributions on a large tree)."""


class Contributors(dict[type, tuple[Plan, ...]]):
    """Node class -> the contributions its nodes make (declared on it or a superclass), as
    `Plan`s."""

    def __init__(self, contributions: Iterable[Contribution], classes: Iterable[type]) -> None:
        super().__init__()
        self.contributions = tuple(contributions)
        for cls in classes:
            self[cls] = self._resolve(cls)

    def _resolve(self, cls: type) -> tuple[Plan, ...]:
        return tuple((c.when, c.to, c.fn, c.each, c) for c in self.contributions
                     if issubclass(cls, c.on))

    def __missing__(self, cls: type) -> tuple[Plan, ...]:
        entry = self[cls] = self._resolve(cls)
        return entry


class ThroughNtas(dict[type, tuple[Callable[[Any], Any], ...]]):
    """Node class -> the NTA accessors whose values the survey enters on its nodes."""

    def __init__(self, declared: Iterable[tuple[type, Callable[[Any], Any]]]) -> None:
        super().__init__()
        self.declared = tuple(declared)

    def __missing__(self, cls: type) -> tuple[Callable[[Any], Any], ...]:
        entry = self[cls] = tuple(nta for on, nta in self.declared if issubclass(cls, on))
        return entry


def survey_attribute(attribute: Attribute) -> Attribute:
    """The record of the survey of collection `attribute` (an attribute of the root)."""
    from rdsl.aspects.aspect import Attribute  # noqa: PLC0415 - aspect imports evaluation

    return Attribute(f"#survey {attribute.name}", "survey", object, attribute.module,
                     (attribute.file, attribute.line), 0, circular=attribute.circular,
                     bottom=dict)


PART_MIN = 64
"""An element of a list of at least this many elements is a *part* of a survey (below)."""


def part_attribute(attribute: Attribute) -> Attribute:
    """The record of a survey's part: the contributions in the subtree of one element of a
    long list (an attribute of that element)."""
    from rdsl.aspects.aspect import Attribute  # noqa: PLC0415 - aspect imports evaluation

    return Attribute(f"#survey {attribute.name} part", "survey", object, attribute.module,
                     (attribute.file, attribute.line), 0, bottom=list)


def coll_evaluator(attribute: Attribute, contributors: Contributors,
                   through: ThroughNtas | None = None) -> Evaluator:
    """The miss path of a collection attribute (circular or not)."""
    survey_attr = survey_attribute(attribute)
    survey_key = survey_attr.name  # not an identifier: cannot clash with an attribute
    target_type: Any = attribute.on
    initial = attribute.initial
    add = attribute.add
    circular = attribute.circular
    entering = through if through is not None and through.declared else None
    assert initial is not None and add is not None

    part_attr = part_attribute(attribute)
    part_key = part_attr.name

    def contributions_in(start: Any, root: Any) -> Sequence[tuple[Any, Sequence[Any]]]:
        """(target, items) of every contribution in the subtree of `start`, in survey order;
        the subtrees of parts below `start` come from their memo. Only contributions with
        items are kept, and one empty entry per target (it makes the target's slot, as an
        empty `each` contribution does); a part without any, most statements of a clean
        program, memoises one shared empty tuple."""
        made: list[tuple[Any, Sequence[Any]]] = []
        put = made.append
        seen: set[int] = set()  # the targets with an entry (the root: `root_seen`)
        root_seen = False
        root_ok = isinstance(root, target_type)
        stack = [start]
        pop, extend = stack.pop, stack.extend
        while stack:
            node = pop()
            if entering is not None:
                for nta in entering[node.__class__]:
                    value = nta(node)
                    if value is not None:
                        stack.append(value)
            kids = node._kids
            parts = None
            if kids:
                if node.__class__ is List and len(kids) >= PART_MIN and not circular:
                    parts = kids  # surveyed below, right after the list's own contributions
                else:
                    extend(reversed(kids))
            for when, to, fn, each, contribution in contributors[node.__class__]:
                if when is not None and not when(node):
                    continue
                if to is None:
                    target = root
                    if not root_ok:
                        raise _bad_target(attribute, contribution, node, target)
                else:
                    target = to(node)
                    if not isinstance(target, target_type):
                        raise _bad_target(attribute, contribution, node, target)
                value = fn(node)
                if not each:
                    put((target, (value,)))
                    continue
                # materialised now (a generator would run at replay, and only once)
                cls = value.__class__
                items = value if cls is tuple or cls is list or isinstance(value, list | tuple) \
                    else tuple(value)
                if to is None:
                    if items:
                        put((root, items))
                    elif not root_seen:
                        put((root, ()))
                    root_seen = True
                    continue
                if items:
                    put((target, items))
                elif id(target) not in seen:
                    put((target, ()))
                seen.add(id(target))
            if parts is not None:
                for kid in parts:
                    made.extend(part_of(kid, root))
        return made or ()

    part_slots = part_attr.slots

    def part_of(node: Any, root: Any) -> Sequence[tuple[Any, Sequence[Any]]]:
        index = part_slots.get(node.__class__)
        if index is None:
            index = slot_of(part_attr, False, node.__class__)
        cache = memo_of(node, index)
        found = cache[index]
        if found is not ABSENT and found is not MISS:
            profiler = active_profile()
            if profiler is not None:
                profiler.hit(part_attr, node, part_key)
            return found
        return run(part_attr, cache, index, node, (), contributions_in,
                   (node, root))

    def survey(root: Any) -> Survey:
        collected: Survey = {}
        get = collected.get
        for target, items in contributions_in(root, root):
            key = id(target)
            slot = get(key)
            accumulated = initial() if slot is None else slot[1]
            for item in items:
                result = add(accumulated, item)
                if result is not None:
                    accumulated = result
            if slot is None or accumulated is not slot[1]:
                collected[key] = (target, accumulated)
        return collected

    survey_slots = survey_attr.slots

    def survey_of(root: Any) -> Survey:
        index = survey_slots.get(root.__class__)
        if index is None:
            index = slot_of(survey_attr, False, root.__class__)
        cache = memo_of(root, index)
        found = cache[index]
        if found is not ABSENT and found is not MISS:
            profiler = active_profile()
            if profiler is not None:
                profiler.hit(survey_attr, root, survey_key)
            return found
        if circular:
            return run_circular(survey_attr, cache, index, root, (), survey, (root,))
        return run(survey_attr, cache, index, root, (), survey, (root,))

    def collect(node: Any) -> Any:
        found = survey_of(node.root()).get(id(node))
        return initial() if found is None else found[1]

    def evaluate(node: Any, args: tuple[Any, ...]) -> Any:
        if not isinstance(node, target_type):
            raise AttributeEvaluationError(
                f"collection {attribute.qualified_name} is declared on {target_type.__name__} "
                f"({attribute.file}:{attribute.line}) and was demanded on {where(node)}, "
                "which is not one of its targets")
        index = slot_of(attribute, False, node.__class__)
        cache = memo_of(node, index)
        if circular:
            return run_circular(attribute, cache, index, node, args, collect, (node,))
        return run(attribute, cache, index, node, args, collect, (node,))

    return evaluate


def _bad_target(attribute: Attribute, contribution: Contribution, node: Any,
                target: Any) -> AttributeEvaluationError:
    return AttributeEvaluationError(
        f"contribution to collection {attribute.qualified_name} from {where(node)} "
        f"(declared at {contribution.file}:{contribution.line}, aspect "
        f"{contribution.module}): its `to` gave {_describe(target)}, not a "
        f"{attribute.on.__name__} (the collection's targets)")


def _describe(value: Any) -> str:
    if value is None:
        return "None"
    if hasattr(value, "_kids"):
        return where(value)
    return f"a {type(value).__name__}"
