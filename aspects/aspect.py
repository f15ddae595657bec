"""Declaring attributes: an `Aspect` per module, and the records weaving works from.

    aspect = Aspect(__name__)

    @aspect.syn(Expr)
    def type_of(node: Expr) -> Type: ...
    @type_of.equation(IntLit)
    def _(node: IntLit) -> Type: ...

    lookup = aspect.inh("lookup", on=Node)
    @lookup.equation(Block, child="stmt_list")
    def _(block: Block, child: Node, name: str) -> Decl | None: ...

Each declaration returns the attribute's *accessor*: a plain function `attr(node, *args)`
(fast: see evaluation.py) that also carries `equation`, `contribution` (collections) and
`attribute` (the `Attribute` record). Weaving also installs it as a method of the node
classes it is declared on, so `node.attr(*args)` works too.

Equations given through an accessor (`type_of.equation(...)`) belong to the attribute;
`aspect.eq("name", ...)` and `aspect.contribute("name", ...)` belong to the aspect that says
them and are only part of weaves that include that aspect (weaving checks the name).
Every record keeps the module, file and line it was declared at, for weave-time messages.
"""

from __future__ import annotations

import copy
import sys
from collections.abc import Callable
from typing import Any, ParamSpec, Protocol, TypeVar, cast

from rdsl.aspects.evaluation import make_accessor, positional_arity

P = ParamSpec("P")
R = TypeVar("R")
R_co = TypeVar("R_co", covariant=True)
F = TypeVar("F", bound=Callable[..., Any])
V_co = TypeVar("V_co", covariant=True)
A = TypeVar("A")


class Equation:
    """One equation: for attribute `attribute` (a name) on node class `on`; for inherited
    attributes `child` names the child component it is for (None: all children)."""

    __slots__ = ("attribute", "on", "child", "fn", "module", "file", "line")

    def __init__(self, attribute: str, on: type, child: str | None, fn: Callable[..., Any],
                 module: str, where: tuple[str, int] | None = None) -> None:
        self.attribute = attribute
        self.on = on
        self.child = child
        self.fn = fn
        self.module = module
        self.file, self.line = where if where is not None else source_of(fn)


class Contribution:
    """A contribution to collection attribute `attribute` by nodes of class `on`."""

    __slots__ = ("attribute", "on", "fn", "when", "to", "each", "module", "file", "line")

    def __init__(self, attribute: str, on: type, fn: Callable[[Any], Any],
                 when: Callable[[Any], object] | None, to: Callable[[Any], Any] | None,
                 each: bool, module: str) -> None:
        self.attribute = attribute
        self.on = on
        self.fn = fn
        self.when = when
        self.to = to
        self.each = each
        self.module = module
        self.file, self.line = source_of(fn)


class Attribute:
    """The record of one declared attribute. `kind` is "syn", "inh", "coll" or "nta";
    `circular` with a `bottom` for fixpoint attributes (syn or inh)."""

    __slots__ = ("name", "kind", "on", "module", "file", "line", "arity", "circular", "bottom",
                 "initial", "add", "equations", "contributions", "accessor", "install",
                 "qualified_name", "make_bottom", "max_iterations", "through_ntas",
                 "logs_args", "slots", "table_slots")

    def __init__(self, name: str, kind: str, on: type, module: str, where: tuple[str, int],
                 arity: int | None, *, circular: bool = False, bottom: Any = None,
                 initial: Callable[[], Any] | None = None,
                 add: Callable[[Any, Any], Any] | None = None,
                 max_iterations: int | None = None) -> None:
        self.name = name
        self.kind = kind
        self.on = on
        self.module = module
        self.file, self.line = where
        self.arity = arity
        self.circular = circular
        self.bottom = bottom
        self.make_bottom = bottom_factory(bottom)
        """A fresh bottom value per circular entry (see `bottom_factory`)."""
        self.max_iterations = max_iterations
        self.initial = initial
        self.add = add
        self.equations: list[Equation] = []
        self.contributions: list[Contribution] = []
        self.through_ntas: list[tuple[type, Callable[[Any], Any], str, int]] = []
        """Collections: (host class, NTA accessor, file, line) of each NTA the survey
        enters (`through_nta`)."""
        self.qualified_name = f"{module}.{name}"
        self.logs_args = arity != 0 or kind == "inh"
        """Whether a dependency recorder logs this attribute's arguments and host (a
        parameterless non-inherited attribute's entry is its node and name, its host the
        node: the recorder logs less for it)."""
        self.slots: dict[type, int] = {}
        """Its value slot in the memos of each node class (memo.py)."""
        self.table_slots: dict[type, int] = {}
        """Its table slot (the entries of demands with arguments) in each node class."""
        self.accessor, self.install = make_accessor(self, arity)

    def __repr__(self) -> str:
        return f"<{self.kind} attribute {self.qualified_name}>"


_IMMUTABLE = (bool, int, float, complex, str, bytes, frozenset, tuple, type(None))


def bottom_factory(bottom: Any) -> Callable[[], Any]:
    """How a circular attribute gets its bottom value for each entry: a callable `bottom`
    (`set`, `dict`, `lambda: [0]`) is a factory and is called; an immutable value is shared;
    any other value (a `set()`, a list) is shallow-copied, so equations that mutate their
    approximation cannot change the bottom of other nodes or trees."""
    if callable(bottom):
        return cast(Callable[[], Any], bottom)
    if isinstance(bottom, _IMMUTABLE):
        return lambda: bottom
    return lambda: copy.copy(bottom)


def source_of(fn: Callable[..., Any]) -> tuple[str, int]:
    """(file, first line) of a function, for messages; ("<unknown>", 0) if it has no code."""
    code = getattr(fn, "__code__", None)
    if code is None:
        return ("<unknown>", 0)
    return (code.co_filename, code.co_firstlineno)


def _caller(depth: int = 2) -> tuple[str, int]:
    """(file, line) of the declaration statement `depth` frames up."""
    frame = sys._getframe(depth)
    return (frame.f_code.co_filename, frame.f_lineno)


# ---------------------------------------------------------------- what declarations return


class Syn(Protocol[P, R_co]):
    """A synthesized (or circular, or NTA) attribute: call it like its default equation."""

    attribute: Attribute

    def __call__(self, *args: P.args, **kwargs: P.kwargs) -> R_co: ...

    def equation(self, on: type) -> Callable[[F], F]: ...


class Inh(Protocol):
    """An inherited attribute: `attr(node, *args)`; equations are on ancestors."""

    attribute: Attribute

    def __call__(self, node: Any, *args: Any) -> Any: ...

    def equation(self, on: type, child: str | None = None) -> Callable[[F], F]: ...


class Coll(Protocol[V_co]):
    """A collection attribute: `attr(target)` is the collected value."""

    attribute: Attribute

    def __call__(self, node: Any) -> V_co: ...

    def contribution(self, on: type, *, when: Callable[[Any], object] | None = None,
                     to: Callable[[Any], Any] | None = None,
                     each: bool = False) -> Callable[[F], F]: ...

    def through_nta(self, on: type, nta: Callable[[Any], Any]) -> None: ...


class Aspect:
    """The attributes and equations of one concern; one per module: `Aspect(__name__)`."""

    def __init__(self, module: str) -> None:
        self.module = module
        self.attributes: list[Attribute] = []
        self.equations: list[Equation] = []
        """Equations for attributes named by string (`eq`), resolved at weave time."""
        self.contributions: list[Contribution] = []
        """Contributions to collections named by string (`contribute`)."""
        self.refinements: list[Equation] = []
        """Equations that refine an equation of another aspect (`refine`); their `fn` takes
        the refined equation first."""

    def __repr__(self) -> str:
        return f"<Aspect {self.module}>"

    # ------------------------------------------------------------ declarations

    def syn(self, on: type, *, name: str | None = None) -> Callable[[Callable[P, R]], Syn[P, R]]:
        """Declare a synthesized attribute on `on` (and its subclasses) whose default
        equation is the decorated function; refine it per subclass with `.equation(cls)`."""

        def declare(fn: Callable[P, R]) -> Syn[P, R]:
            return cast(Syn[P, R], self._declare_syn(fn, on, name, "syn", False, None))

        return declare

    def circular(self, on: type, *, bottom: Any, name: str | None = None,
                 max_iterations: int | None = None) -> Callable[[Callable[P, R]], Syn[P, R]]:
        """Declare a circular synthesized attribute: the least fixpoint from `bottom` (a
        value, copied per entry if mutable, or a factory such as `set`). `max_iterations`
        overrides the process-wide iteration limit for circles this attribute drives."""

        def declare(fn: Callable[P, R]) -> Syn[P, R]:
            accessor = self._declare_syn(fn, on, name, "syn", True, bottom)
            accessor.attribute.max_iterations = max_iterations
            return cast(Syn[P, R], accessor)

        return declare

    def nta(self, on: type, *, name: str | None = None) -> Callable[[Callable[P, R]], Syn[P, R]]:
        """Declare a nonterminal attribute: the function builds a fresh subtree, which gets
        the node as parent (so inherited attributes reach it) and is memoised."""

        def declare(fn: Callable[P, R]) -> Syn[P, R]:
            return cast(Syn[P, R], self._declare_syn(fn, on, name, "nta", False, None))

        return declare

    def inh(self, name: str, on: type, *, circular: bool = False, bottom: Any = None,
            params: int | None = None, max_iterations: int | None = None) -> Inh:
        """Declare an inherited attribute `name` that nodes of class `on` can demand.
        `params` (optional) is its number of parameters, for a specialised accessor."""
        attribute = Attribute(name, "inh", on, self.module, _caller(), params,
                              circular=circular, bottom=bottom, max_iterations=max_iterations)
        self.attributes.append(attribute)
        accessor: Any = attribute.accessor

        def equation(eq_on: type, child: str | None = None) -> Callable[[F], F]:
            def add(fn: F) -> F:
                attribute.equations.append(Equation(name, eq_on, child, fn, fn.__module__))
                return fn
            return add

        _dress(accessor, attribute, name, equation=equation)
        return cast(Inh, accessor)

    def coll(self, name: str, on: type, *, initial: Callable[[], A],
             add: Callable[[A, Any], Any], circular: bool = False,
             max_iterations: int | None = None) -> Coll[A]:
        """Declare a collection attribute `name` on `on`: its value on a target starts as
        `initial()` and gets `add(value, contribution)` for every contribution to it (if
        `add` returns something other than None, that becomes the value). A `circular`
        collection (JastAdd's `coll ... circular`) may have contributions that read
        circular attributes or the collection itself: it is the least fixpoint from
        `initial()` (see collection.py). `coll.through_nta(Host, nta)` makes the survey
        enter the NTA `nta` of every `Host` node."""
        attribute = Attribute(name, "coll", on, self.module, _caller(), 0,
                              initial=initial, add=add, circular=circular,
                              bottom=initial if circular else None,
                              max_iterations=max_iterations)
        self.attributes.append(attribute)
        accessor: Any = attribute.accessor

        def contribution(c_on: type, *, when: Callable[[Any], object] | None = None,
                         to: Callable[[Any], Any] | None = None,
                         each: bool = False) -> Callable[[F], F]:
            def add_contribution(fn: F) -> F:
                attribute.contributions.append(
                    Contribution(name, c_on, fn, when, to, each, fn.__module__))
                return fn
            return add_contribution

        def through_nta(nta_on: type, nta: Callable[[Any], Any]) -> None:
            file, line = _caller()
            attribute.through_ntas.append((nta_on, nta, file, line))

        _dress(accessor, attribute, name, contribution=contribution, through_nta=through_nta)
        return cast(Coll[A], accessor)

    # ------------------------------------------------------------ by name

    def eq(self, attribute: str, on: type, child: str | None = None) -> Callable[[F], F]:
        """An equation for attribute `attribute`, declared in this or another woven aspect
        (checked at weave time)."""

        def add(fn: F) -> F:
            self.equations.append(Equation(attribute, on, child, fn, self.module))
            return fn

        return add

    def refine(self, attribute: str, on: type, child: str | None = None) -> Callable[[F], F]:
        """Refine the equation of `attribute` on class `on` (and `child`, for an inherited
        one) that another woven aspect declares, JastAdd's `refine ... refined()`: the
        decorated function takes the refined equation first, then the equation's own
        parameters, and may call it: `def _(refined, node, *params): ... refined(node)`.
        Refinements apply in weave order (a later aspect refines the earlier refinement)."""

        def add(fn: F) -> F:
            self.refinements.append(Equation(attribute, on, child, fn, self.module))
            return fn

        return add

    def contribute(self, attribute: str, on: type, *, when: Callable[[Any], object] | None = None,
                   to: Callable[[Any], Any] | None = None,
                   each: bool = False) -> Callable[[F], F]:
        """A contribution to collection `attribute` of this or another woven aspect."""

        def add(fn: F) -> F:
            self.contributions.append(Contribution(attribute, on, fn, when, to, each,
                                                   self.module))
            return fn

        return add

    # ------------------------------------------------------------ helpers

    def _declare_syn(self, fn: Callable[..., Any], on: type, name: str | None, kind: str,
                     circular: bool, bottom: Any) -> Any:
        attr_name = name or fn.__name__
        attribute = Attribute(attr_name, kind, on, self.module, source_of(fn),
                              positional_arity(fn, 1), circular=circular, bottom=bottom)
        attribute.equations.append(Equation(attr_name, on, None, fn, self.module))
        self.attributes.append(attribute)
        accessor: Any = attribute.accessor

        def equation(eq_on: type) -> Callable[[F], F]:
            def add(eq_fn: F) -> F:
                attribute.equations.append(Equation(attr_name, eq_on, None, eq_fn,
                                                    eq_fn.__module__))
                return eq_fn
            return add

        _dress(accessor, attribute, attr_name, equation=equation, doc=fn.__doc__)
        return accessor


def _dress(accessor: Any, attribute: Attribute, name: str, *, doc: str | None = None,
           **methods: Callable[..., Any]) -> None:
    """Give the accessor function its public face: name, docs, record, decorators."""
    accessor.__name__ = name
    accessor.__qualname__ = name
    accessor.__module__ = attribute.module
    accessor.__doc__ = doc or f"The {attribute.kind} attribute {attribute.qualified_name}."
    accessor.attribute = attribute
    for method_name, method in methods.items():
        setattr(accessor, method_name, method)
