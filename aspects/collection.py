"""Collection attributes: contributions gathered from the tree, survey then collect.

The first demand of a collection on any target of a tree *surveys* the whole tree containing
it once (preorder, parsed children; JastAdd's default collection root): every node with
contributions for the collection evaluates their `when` condition and, if it holds, their
target (`to`, default the root) and value, and adds the value to that target's collection
(`add(value, contribution)`, starting from `initial()`). The result for every target is kept
on the root's memo table, so demanding the collection on any other target of the same tree
costs one lookup; `flush(root)` forgets it. Surveying the whole tree rather than only the
subtree under the target is a superset of that rule: a contribution whose `to` names a
target outside its own ancestors is still counted.
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import TYPE_CHECKING, Any

from rdsl.aspects.errors import AttributeEvaluationError
from rdsl.aspects.evaluation import Evaluator, run, where
from rdsl.aspects.state import current_state

if TYPE_CHECKING:
    from rdsl.aspects.aspect import Attribute, Contribution


class Contributors(dict[type, tuple["Contribution", ...]]):
    """Node class -> the contributions its nodes make (declared on it or a superclass)."""

    def __init__(self, contributions: Iterable[Contribution], classes: Iterable[type]) -> None:
        super().__init__()
        self.contributions = tuple(contributions)
        for cls in classes:
            self[cls] = self._resolve(cls)

    def _resolve(self, cls: type) -> tuple[Contribution, ...]:
        return tuple(c for c in self.contributions if issubclass(cls, c.on))

    def __missing__(self, cls: type) -> tuple[Contribution, ...]:
        entry = self[cls] = self._resolve(cls)
        return entry


def coll_evaluator(attribute: Attribute, contributors: Contributors) -> Evaluator:
    """The miss path of a collection attribute."""
    name = attribute.name
    survey_key = f"#survey {name}"  # not an identifier: cannot clash with an attribute

    target_type: Any = attribute.on

    def evaluate(node: Any, args: tuple[Any, ...]) -> Any:
        if not isinstance(node, target_type):
            raise AttributeEvaluationError(
                f"collection {attribute.qualified_name} is declared on {target_type.__name__} "
                f"({attribute.file}:{attribute.line}) and was demanded on {where(node)}, "
                "which is not one of its targets")
        cache = node._cache
        if cache is None:
            cache = node._cache = {}
        return run(attribute, cache, name, node, args, _collect,
                   (attribute, contributors, survey_key, node))

    return evaluate


def _collect(attribute: Attribute, contributors: Contributors, survey_key: str,
             node: Any) -> Any:
    root = node.root()
    root_cache = root._cache
    if root_cache is None:
        root_cache = root._cache = {}
    survey = root_cache.get(survey_key)
    if survey is None:
        survey = root_cache[survey_key] = _survey(attribute, contributors, root)
        circle = current_state().circle
        if circle is not None:  # it may have read approximations: as tentative as they are
            circle.tentative.append((root_cache, survey_key))
    found = survey.get(id(node))
    if found is None:
        assert attribute.initial is not None
        return attribute.initial()
    return found[1]


def _survey(attribute: Attribute, contributors: Contributors,
            root: Any) -> dict[int, tuple[Any, Any]]:
    """id(target) -> (target, collected value) for every target with a contribution."""
    initial = attribute.initial
    add = attribute.add
    assert initial is not None and add is not None
    collected: dict[int, tuple[Any, Any]] = {}
    for node in root.walk():
        for contribution in contributors[node.__class__]:
            when = contribution.when
            if when is not None and not when(node):
                continue
            target = root if contribution.to is None else contribution.to(node)
            if not isinstance(target, attribute.on):
                raise AttributeEvaluationError(
                    f"contribution to collection {attribute.qualified_name} from {where(node)} "
                    f"(declared at {contribution.file}:{contribution.line}, aspect "
                    f"{contribution.module}): its `to` gave {_describe(target)}, not a "
                    f"{attribute.on.__name__} (the collection's targets)")
            value = contribution.fn(node)
            slot = collected.get(id(target))
            accumulated = initial() if slot is None else slot[1]
            for item in (value if contribution.each else (value,)):
                result = add(accumulated, item)
                if result is not None:
                    accumulated = result
            collected[id(target)] = (target, accumulated)
    return collected


def _describe(value: Any) -> str:
    if value is None:
        return "None"
    if hasattr(value, "_kids"):
        return where(value)
    return f"a {type(value).__name__}"
