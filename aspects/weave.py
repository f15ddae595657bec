"""Weaving: check the aspects against the node classes, then install the attributes.

`weave(nodes_module, *aspects)` works before any tree exists. It collects every problem and
raises one `WeaveError` listing all of them (each names the aspect module, file and line),
and installs nothing then. The checks:
- an attribute declared twice (in one or several aspects);
- an attribute whose name clashes with a child or token of a node class it is declared on,
  or with a member of `Node` itself;
- an equation for an unknown attribute, on a class the attribute is not declared on
  (synthesized), or for a child the class does not have (inherited);
- two equations for one attribute and node class (and child);
- equations whose number of parameters differs from the attribute's;
- an inherited attribute that some node type can demand while some possible chain of
  ancestors (by the grammar's child types) reaches a root with no equation for it;
- a grammar NTA component `/N:X/` no `nta` attribute (of this weave or an earlier one)
  defines.
Then each attribute gets its precomputed dispatch (per concrete class) and evaluator, and its
accessor is installed as a method on the generated classes it is declared on (not on `Node`,
`List` or `Opt`, which other languages share).
"""

from __future__ import annotations

import functools
import inspect
import threading
import typing
from collections.abc import Callable, Mapping, Sequence
from types import ModuleType
from typing import Any

from rdsl.aspects.aspect import Aspect, Attribute, Contribution, Equation
from rdsl.aspects.collection import Contributors, ThroughNtas, coll_evaluator
from rdsl.aspects.errors import AttributeEvaluationError, WeaveError, WeaveProblem
from rdsl.aspects.evaluation import Evaluator, positional_arity, where
from rdsl.aspects.inherited import ALL_CHILDREN, TRANSPARENT, InhTable, inh_evaluator
from rdsl.aspects.state import LANGUAGE
from rdsl.aspects.synthesized import Dispatch, nta_equation, syn_evaluator
from rdsl.ast_spec.node import List, Node, Opt


class Language:
    """A woven language: node classes, aspects, and the evaluators of their attributes.

    `Language(nodes_module, *aspects)` checks and weaves like `weave` but installs nothing
    process-wide: its evaluators are used inside `with language:` blocks only, so several
    languages, or two variants of one (a base and an extension of the same node classes),
    live side by side in one process, each with its own equations. Memoised values live on
    the trees, so each language's trees have their own caches; a tree is evaluated by one
    language (flush it, or `copy()` it, before evaluating it with another).

    Outside any `with` block the *default* language answers: the union of every `weave`
    call of the process, one set of equations per node module (a second `weave` of the
    same node module replaces the first one's attributes it redeclares).
    """

    def __init__(self, nodes: ModuleType, *aspects: ModuleType | Aspect,
                 name: str | None = None) -> None:
        weaver = _Weaver(nodes, [_as_aspect(a) for a in aspects])
        weaver.check()
        if weaver.problems:  # in source order: file, then line
            raise WeaveError(sorted(weaver.problems, key=lambda p: (p.file, p.line)))
        self.nodes = nodes
        self.aspects: tuple[Aspect, ...] = tuple(weaver.aspects)
        self.attributes: Mapping[str, Attribute] = dict(weaver.attributes)
        self.name = name or f"Language({nodes.__name__})"
        self.evaluators: dict[Attribute, Evaluator] = weaver.evaluators()
        """Attribute -> its evaluator in this language (the miss path of its accessor)."""
        weaver.install_methods()
        self._tokens = threading.local()

    def __repr__(self) -> str:
        return f"<{self.name}: {len(self.attributes)} attributes>"

    def attribute(self, name: str) -> Attribute:
        """The record of attribute `name` (KeyError if this weave has none)."""
        return self.attributes[name]

    def miss(self, attribute: Attribute, node: Any, args: tuple[Any, ...]) -> Any:
        """Evaluate `attribute(node, *args)` with this language's equations (called by the
        accessors on a miss while this language is active)."""
        evaluator = self.evaluators.get(attribute)
        if evaluator is None:
            raise AttributeEvaluationError(
                f"attribute {attribute.qualified_name} (declared at {attribute.file}:"
                f"{attribute.line}) is not part of {self.name}, the active language; it was "
                f"demanded on {where(node)}")
        return evaluator(node, args)

    def __enter__(self) -> Language:
        stack = getattr(self._tokens, "stack", None)
        if stack is None:
            stack = self._tokens.stack = []
        stack.append(LANGUAGE.set(self))
        return self

    def __exit__(self, *exc: object) -> None:
        LANGUAGE.reset(self._tokens.stack.pop())


class _DefaultLanguage:
    """What `weave` installs into the accessors: per attribute, the evaluator of each node
    module it was woven for (a dispatch by node class when there are several)."""

    def __init__(self) -> None:
        self.woven: dict[Attribute, dict[ModuleType, Evaluator]] = {}

    def adopt(self, language: Language) -> None:
        for attribute, evaluator in language.evaluators.items():
            per_module = self.woven.setdefault(attribute, {})
            per_module.pop(language.nodes, None)  # the latest weave of a module goes last
            per_module[language.nodes] = evaluator
            if len(per_module) == 1:
                attribute.install(evaluator)
            else:
                attribute.install(_by_module(per_module))


def _by_module(per_module: Mapping[ModuleType, Evaluator]) -> Evaluator:
    """One evaluator over several node modules: by the class of the node (of its nearest
    ancestor that is not a `List`/`Opt`, which all modules share; else the latest weave)."""
    table: dict[type, Evaluator] = {}
    for module, evaluator in per_module.items():
        for cls in getattr(module, "NODE_CLASSES", {}).values():
            table[cls] = evaluator
    latest = list(per_module.values())[-1]

    def evaluate(node: Any, args: tuple[Any, ...]) -> Any:
        evaluator = table.get(node.__class__)
        if evaluator is None:
            evaluator = _resolve(node)
        return evaluator(node, args)

    def _resolve(node: Any) -> Evaluator:
        for klass in type(node).__mro__:
            found = table.get(klass)
            if found is not None:
                return found
        current = node.parent
        while current is not None:
            found = table.get(current.__class__)
            if found is not None:
                return found
            current = current.parent
        return latest

    return evaluate


DEFAULT = _DefaultLanguage()
"""The process-global language `weave` adds to."""


def weave(nodes_module: ModuleType, *aspects: ModuleType | Aspect) -> Language:
    """Check `aspects` (modules with an `aspect` attribute, or `Aspect`s) against the node
    classes of `nodes_module` (a generated module with `NODE_CLASSES`) and install them in
    the default language (see `Language`), which answers outside `with language:` blocks."""
    language = Language(nodes_module, *aspects, name=f"the default language "
                                                    f"({nodes_module.__name__})")
    DEFAULT.adopt(language)
    return language


def _as_aspect(item: ModuleType | Aspect) -> Aspect:
    if isinstance(item, Aspect):
        return item
    found = getattr(item, "aspect", None)
    if isinstance(found, Aspect):
        return found
    raise TypeError(f"{item!r} is neither an Aspect nor a module with an `aspect = Aspect(...)`")


def _components(cls: type) -> tuple[Any, ...]:
    return tuple(getattr(cls, "__ast_children__", ()))


class _Weaver:
    """One weave: the checks, and then the installation (kept apart so that a failing weave
    installs nothing)."""

    def __init__(self, nodes_module: ModuleType, aspects: Sequence[Aspect]) -> None:
        classes = getattr(nodes_module, "NODE_CLASSES", None)
        if not isinstance(classes, Mapping):
            raise TypeError(f"{nodes_module!r} is not a generated node module (no NODE_CLASSES)")
        self.nodes_module = nodes_module
        self.node_classes: dict[str, type] = dict(classes)
        self.classes: list[type] = list(self.node_classes.values())
        self.concrete = [c for c in self.classes if not getattr(c, "__ast_abstract__", True)]
        self.aspects = list(aspects)
        self.problems: list[WeaveProblem] = []
        self.attributes: dict[str, Attribute] = {}
        self.equations: dict[str, list[Equation]] = {}
        self.contributions: dict[str, list[Contribution]] = {}
        self.nta_slots: dict[str, str] = {}
        """NTA attribute name -> the component name its values fill."""

    # ------------------------------------------------------------ problems

    def problem(self, module: str, file: str, line: int, message: str) -> None:
        self.problems.append(WeaveProblem(module, file, line, message))

    def attr_problem(self, a: Attribute, message: str) -> None:
        self.problem(a.module, a.file, a.line, message)

    def eq_problem(self, e: Equation | Contribution, message: str) -> None:
        self.problem(e.module, e.file, e.line, message)

    # ------------------------------------------------------------ checks

    def check(self) -> None:
        self.collect_declarations()
        for a in self.attributes.values():
            if a.kind == "nta" and isinstance(a.on, type):
                self.nta_slots[a.name] = next(
                    (s.name for s in _components(a.on) if s.kind == "nta" and s.accessor == a.name),
                    a.name)
        for a in self.attributes.values():
            if not (isinstance(a.on, type) and issubclass(a.on, Node)):
                self.attr_problem(a, f"attribute `{a.name}` is declared on {a.on!r}, "
                                     "which is not a node class")
                continue
            self.check_name_clash(a)
            if a.kind == "inh":
                self.check_inh_equations(a)
            elif a.kind == "coll":
                self.check_contributions(a)
            else:
                self.check_syn_equations(a)
        self.check_grammar_ntas()
        inherited = [a for a in self.attributes.values()
                     if a.kind == "inh" and isinstance(a.on, type) and issubclass(a.on, Node)]
        if inherited:  # the parent graph does not depend on the attribute: built once
            parents = self.possible_parents()
            roots = {c for c, ps in self.possible_parents(unknown_ntas=False).items() if not ps}
            for a in inherited:
                self.check_inh_defined(a, parents, roots)

    def collect_declarations(self) -> None:
        for aspect in self.aspects:
            for a in aspect.attributes:
                other = self.attributes.get(a.name)
                if other is not None and other is not a:
                    self.attr_problem(a, f"attribute `{a.name}` is declared twice: also at "
                                         f"{other.file}:{other.line} (aspect {other.module})")
                    continue
                self.attributes[a.name] = a
                self.equations[a.name] = list(a.equations)
                self.contributions[a.name] = list(a.contributions)
        for aspect in self.aspects:
            for e in aspect.equations:
                if e.attribute not in self.attributes:
                    self.eq_problem(e, f"equation for unknown attribute `{e.attribute}` "
                                       f"(no woven aspect declares it)")
                    continue
                target = self.attributes[e.attribute]
                if target.kind == "coll":
                    self.eq_problem(e, f"`{e.attribute}` is a collection: give contributions, "
                                       "not equations")
                    continue
                self.equations[e.attribute].append(e)
            for c in aspect.contributions:  # (refinements below, once all equations are in)
                target_attr = self.attributes.get(c.attribute)
                if target_attr is None or target_attr.kind != "coll":
                    what = "unknown" if target_attr is None else "non-collection"
                    self.eq_problem(c, f"contribution to {what} attribute `{c.attribute}`")
                    continue
                self.contributions[c.attribute].append(c)
        for aspect in self.aspects:
            for r in aspect.refinements:
                self.apply_refinement(r)

    def apply_refinement(self, r: Equation) -> None:
        """Replace the equation `r` refines by one that calls `r.fn(refined, ...)`."""
        equations = self.equations.get(r.attribute)
        if equations is None:
            self.eq_problem(r, f"refinement of unknown attribute `{r.attribute}` (no woven "
                               "aspect declares it)")
            return
        for i, e in enumerate(equations):
            if e.on is r.on and e.child == r.child:
                refined = functools.partial(r.fn, e.fn)
                functools.update_wrapper(refined, r.fn)
                del refined.__wrapped__  # type: ignore[attr-defined]  # signature: no `refined`
                equations[i] = Equation(r.attribute, r.on, r.child, refined, r.module,
                                        (r.file, r.line))
                return
        child = f", child `{r.child}`" if r.child is not None else ""
        self.eq_problem(r, f"refinement of `{r.attribute}` on {_name(r.on)}{child}: no woven "
                           "aspect declares an equation there to refine (refine names the "
                           "class of an existing equation; add a new one with `eq`)")

    def classes_under(self, base: type) -> list[type]:
        return [c for c in self.classes if issubclass(c, base)]

    def check_name_clash(self, a: Attribute) -> None:
        if hasattr(Node, a.name):
            self.attr_problem(a, f"attribute `{a.name}` clashes with the member `{a.name}` "
                                 "of every node")
            return
        clashes: list[str] = []
        for cls in self.classes_under(a.on):
            for spec in _components(cls):
                if spec.accessor == a.name and not (a.kind == "nta" and spec.kind == "nta"):
                    clashes.append(f"child `{spec.accessor}` of {cls.__name__}")
            for token in getattr(cls, "__ast_tokens__", ()):
                if token.accessor == a.name:
                    clashes.append(f"token `{token.accessor}` of {cls.__name__}")
        if clashes:
            unique = list(dict.fromkeys(clashes))
            self.attr_problem(a, f"attribute `{a.name}` clashes with the "
                                 f"{', '.join(unique)}")

    def check_syn_equations(self, a: Attribute) -> None:
        seen: dict[type, Equation] = {}
        for e in self.equations[a.name]:
            if e.child is not None:
                self.eq_problem(e, f"`{a.name}` is not inherited: its equations take no child")
            if not (isinstance(e.on, type) and issubclass(e.on, a.on)):
                self.eq_problem(e, f"equation for `{a.name}` on {_name(e.on)}, which is not a "
                                   f"{a.on.__name__} (where `{a.name}` is declared)")
                continue
            if e.on in seen:
                first = seen[e.on]
                self.eq_problem(e, f"second equation for `{a.name}` on {e.on.__name__} "
                                   f"(the first is at {first.file}:{first.line})")
                continue
            seen[e.on] = e
            arity = positional_arity(e.fn, 1)
            if a.arity is not None and arity is not None and arity != a.arity:
                self.eq_problem(e, f"equation for `{a.name}` on {e.on.__name__} takes {arity} "
                                   f"parameter(s) after the node, the attribute {a.arity}")

    def child_slots(self, cls: type) -> dict[str, str]:
        """Accessor or component name -> component name, for the children of `cls`
        (grammar components and NTA attributes declared on it)."""
        slots: dict[str, str] = {}
        for spec in _components(cls):
            slots[spec.accessor] = spec.name
            slots[spec.name] = spec.name
        for name, slot in self.nta_slots.items():
            if issubclass(cls, self.attributes[name].on):
                slots.setdefault(name, slot)
                slots.setdefault(slot, slot)
        return slots

    def check_inh_equations(self, a: Attribute) -> None:
        seen: dict[tuple[type, str], Equation] = {}
        arities: dict[int, Equation] = {}
        for e in self.equations[a.name]:
            if not (isinstance(e.on, type) and issubclass(e.on, Node)):
                self.eq_problem(e, f"equation for `{a.name}` on {_name(e.on)}, which is not "
                                   "a node class")
                continue
            slot = ALL_CHILDREN
            if e.child is not None:
                slots = self.child_slots(e.on)
                if e.child not in slots:
                    known = ", ".join(sorted({s.accessor for s in _components(e.on)})) or "none"
                    self.eq_problem(e, f"equation for `{a.name}` on {e.on.__name__} names "
                                       f"unknown child `{e.child}` (its children: {known})")
                    continue
                slot = slots[e.child]
            if (e.on, slot) in seen:
                first = seen[(e.on, slot)]
                which = "all children" if slot == ALL_CHILDREN else f"child `{e.child}`"
                self.eq_problem(e, f"second equation for `{a.name}` on {e.on.__name__}, "
                                   f"{which} (the first is at {first.file}:{first.line})")
                continue
            seen[(e.on, slot)] = e
            if not self.check_child_parameter(a, e):
                continue
            arity = positional_arity(e.fn, 2)
            if arity is None:
                continue
            expected = a.arity if a.arity is not None else next(iter(arities), arity)
            if arity != expected:
                self.eq_problem(e, f"equation for `{a.name}` on {e.on.__name__} takes {arity} "
                                   f"parameter(s) after (node, child), others take {expected}")
            arities.setdefault(arity, e)

    def check_child_parameter(self, a: Attribute, e: Equation) -> bool:
        """An inherited equation takes (node, child, *params): report one whose second
        parameter is missing or is annotated with a type that is not a node class (a
        forgotten `child`), naming the equation by module and line. False if reported."""
        where = f"(equation {getattr(e.fn, '__qualname__', '?')})"
        try:
            params = list(inspect.signature(e.fn).parameters.values())
        except (TypeError, ValueError):
            return True
        positional = [p for p in params if p.kind in (inspect.Parameter.POSITIONAL_ONLY,
                                                      inspect.Parameter.POSITIONAL_OR_KEYWORD)]
        if len(positional) < 2 and not any(p.kind is inspect.Parameter.VAR_POSITIONAL
                                           for p in params):
            self.eq_problem(e, f"inherited equation for `{a.name}` on {_name(e.on)} takes "
                               f"{len(positional)} parameter(s): it must take (node, child, "
                               f"*params) {where}")
            return False
        if len(positional) < 2:
            return True
        hint = _parameter_hint(e.fn, positional[1].name)
        if isinstance(hint, type) and hint not in (object, Any) and not issubclass(hint, Node):
            self.eq_problem(e, f"inherited equation for `{a.name}` on {_name(e.on)}: its "
                               f"second parameter `{positional[1].name}` is annotated "
                               f"{hint.__name__}, but it receives the child the demand comes "
                               f"through (a node); was the `child` parameter forgotten? "
                               f"{where}")
            return False
        return True

    def check_contributions(self, a: Attribute) -> None:
        for c in self.contributions[a.name]:
            if not (isinstance(c.on, type) and issubclass(c.on, Node)):
                self.eq_problem(c, f"contribution to `{a.name}` from {_name(c.on)}, which is "
                                   "not a node class")
        for on, nta, file, line in a.through_ntas:
            record = getattr(nta, "attribute", None)
            if not isinstance(record, Attribute) or record.kind != "nta":
                self.problem(a.module, file, line, f"`{a.name}.through_nta({_name(on)}, "
                             f"{getattr(nta, '__name__', nta)!r})`: not an NTA attribute "
                             "(declare it with aspect.nta)")
            elif not (isinstance(on, type) and issubclass(on, record.on)):
                self.problem(a.module, file, line, f"`{a.name}.through_nta({_name(on)}, "
                             f"{record.name})`: the NTA is declared on {record.on.__name__}, "
                             f"not on {_name(on)}")
            elif record.arity not in (0, None):
                self.problem(a.module, file, line, f"`{a.name}.through_nta({_name(on)}, "
                             f"{record.name})`: the NTA takes parameters; the survey can "
                             "only enter a parameterless one")

    def check_grammar_ntas(self) -> None:
        file = getattr(self.nodes_module, "__file__", None) or self.nodes_module.__name__
        for cls in self.classes:
            for spec in _components(cls):
                if spec.kind != "nta":
                    continue
                a = self.attributes.get(spec.accessor)
                if a is None:  # an earlier weave may have installed it
                    a = getattr(getattr(cls, spec.accessor, None), "attribute", None)
                if not isinstance(a, Attribute) or a.kind != "nta" or not issubclass(cls, a.on):
                    self.problem(self.nodes_module.__name__, file, 1,
                                 f"the grammar's NTA component /{spec.name}:{spec.type_name}/ "
                                 f"of {cls.__name__} has no woven `nta` attribute "
                                 f"`{spec.accessor}` declared on it")

    # ------------------------------------------------------------ inherited reachability

    def inh_table(self, a: Attribute) -> InhTable:
        declared: dict[type, dict[str, Callable[..., Any]]] = {}
        for e in self.equations[a.name]:
            slot = ALL_CHILDREN
            if e.child is not None:
                slot = self.child_slots(e.on).get(e.child, e.child)
            declared.setdefault(e.on, {})[slot] = e.fn
        return InhTable(declared, lambda cls: self.child_slots(cls).values(),
                        [*self.classes, List, Opt])

    def possible_parents(self, unknown_ntas: bool = True) -> dict[type, list[tuple[type, str]]]:
        """Concrete class -> (concrete parent class, component name) it can fill. An NTA
        whose node type cannot be told from its return annotation may hold any node type
        (`unknown_ntas`), so its host is a possible parent of every class."""
        parents: dict[type, list[tuple[type, str]]] = {c: [] for c in self.concrete}
        for p in self.concrete:
            for spec in _components(p):
                self._add_edges(parents, p, spec.name, self.node_classes.get(spec.type_name))
            for name, slot in self.nta_slots.items():
                nta = self.attributes[name]
                if issubclass(p, nta.on) and not any(s.kind == "nta" and s.accessor == name
                                                     for s in _components(p)):
                    element = _nta_element_type(nta)
                    if element is None and unknown_ntas:
                        element = Node
                    self._add_edges(parents, p, slot, element)
        return parents

    def _add_edges(self, parents: dict[type, list[tuple[type, str]]], parent: type, slot: str,
                   child_type: type | None) -> None:
        if child_type is None:
            return
        for c in self.concrete:
            if issubclass(c, child_type):
                parents[c].append((parent, slot))

    def check_inh_defined(self, a: Attribute, parents: dict[type, list[tuple[type, str]]],
                          roots: set[type]) -> None:
        """Report a root from which `a` can be demanded with no equation on the way down.
        `parents` and `roots` are `possible_parents()` and the classes without a parent when
        NTAs of unknown type hold nothing (the caller builds them once for every attribute)."""
        table = self.inh_table(a)

        def defines(parent: type, slot: str) -> bool:
            entry = table[parent]
            if entry is None or entry is TRANSPARENT:
                return False
            fn = entry.get(slot, entry.get(ALL_CHILDREN))
            return fn is not None

        demanding = [c for c in self.concrete if issubclass(c, a.on)]
        via: dict[type, tuple[type, str] | None] = {c: None for c in demanding}
        """class -> (a child class that needs the attribute through it, component)"""
        broadcast: set[type] = set()
        work = list(demanding)
        while work:
            cls = work.pop()
            for parent, slot in parents[cls]:
                if defines(parent, slot):
                    continue
                broadcast.add(parent)
                if parent not in via:
                    via[parent] = (cls, slot)
                    work.append(parent)
                elif via[parent] is None:
                    via[parent] = (cls, slot)
        for root in self.concrete:
            if root in broadcast and root in roots:
                steps: list[str] = []
                node: type = root
                seen = {root}
                while (step := via.get(node)) is not None and step[0] not in seen:
                    child, slot = step
                    steps.append(f"{node.__name__}.{_accessor(node, slot)}")
                    seen.add(child)
                    node = child
                steps.append(node.__name__)
                self.attr_problem(
                    a, f"inherited attribute `{a.name}` can be demanded by {node.__name__} "
                       f"with no equation on any ancestor along {' > '.join(steps)} "
                       f"({root.__name__} is a root)")

    # ------------------------------------------------------------ installation

    def evaluators(self) -> dict[Attribute, Evaluator]:
        """The evaluator of every attribute of this weave."""
        everything = [*self.classes, List, Opt]
        out: dict[Attribute, Evaluator] = {}
        for a in self.attributes.values():
            if a.kind == "inh":
                out[a] = inh_evaluator(a, self.inh_table(a))
            elif a.kind == "coll":
                out[a] = coll_evaluator(a, Contributors(self.contributions[a.name], everything),
                                        ThroughNtas((on, nta) for on, nta, _, _ in
                                                    a.through_ntas))
            else:
                by_class: dict[type, Callable[..., Any]] = {}
                for e in self.equations[a.name]:
                    fn = e.fn
                    if a.kind == "nta":
                        fn = nta_equation(fn, self.nta_slots.get(a.name, a.name), a)
                    by_class[e.on] = fn
                out[a] = syn_evaluator(a, Dispatch(a, by_class, everything))
        return out

    def install_methods(self) -> None:
        """Make every attribute a method of the generated classes it is declared on (the
        accessor is the same in every language: it finds the evaluator on a miss)."""
        for a in self.attributes.values():
            for cls in self.classes_under(a.on):
                setattr(cls, a.name, a.accessor)


def _parameter_hint(fn: Callable[..., Any], name: str) -> Any:
    """The annotation of parameter `name` of `fn`, resolved in the function's globals (a
    string annotation that does not resolve gives None: nothing to check)."""
    annotation = getattr(fn, "__annotations__", {}).get(name)
    if isinstance(annotation, str):
        try:
            return eval(annotation, getattr(fn, "__globals__", {}))  # noqa: S307 - own code
        except Exception:  # noqa: BLE001 - unresolvable: nothing to check
            return None
    return annotation


def _accessor(cls: type, slot: str) -> str:
    """The accessor of component `slot` of `cls` (the slot itself for an NTA attribute)."""
    return next((s.accessor for s in _components(cls) if s.name == slot), slot)


def _name(obj: object) -> str:
    return obj.__name__ if isinstance(obj, type) else repr(obj)


def _nta_element_type(a: Attribute) -> type | None:
    """The node type an NTA attribute's values hold (its return annotation; the element
    type for `List[X]`/`Opt[X]`), or None when it cannot be told."""
    fn = a.equations[0].fn if a.equations else None
    if fn is None:
        return None
    try:
        hint = typing.get_type_hints(fn).get("return")
    except Exception:  # noqa: BLE001 - an unresolvable annotation just gives no edges
        return None
    origin = typing.get_origin(hint)
    if origin in (List, Opt):
        args = typing.get_args(hint)
        hint = args[0] if args else None
    return hint if isinstance(hint, type) and issubclass(hint, Node) else None
