"""The base of every AST node: `Node`, the `List` and `Opt` nodes, and the component specs.

Generated node classes (see `codegen`) subclass `Node`. Every node keeps its children in one
sequence (`_kids`: a list for a `List`, else a tuple) in component order, JastAdd style: a
list component is one `List` child, an optional component one `Opt` child holding zero or
one node. Parent links, the component name (`_slot`) and the index among the parent's
children (`_index`) are set when a node is adopted: passed to a constructor,
`List.append`/`insert`, `Opt.set` or `set_child`. A node has at most one parent; adopting a
node that already has one raises `ValueError` (use `copy()`), so a tree never silently
becomes a DAG.

Tree operations (`walk`, `copy`, `tree_equal`, `pretty`, `root`) use explicit stacks, never
recursion, so a chain of 100,000 nested nodes is as fine as a flat one.

`_cache` belongs to the attribute engine (`rdsl.aspects`): None until it memoises a value;
`copy()` leaves it None. NTA values live there too, so `children()`, `walk()` and `copy()` see
parsed children only.
"""

from __future__ import annotations

from collections.abc import Iterable, Iterator, Mapping, Sequence
from typing import Any, ClassVar, Final, Generic, Literal, TypeVar, cast

import attrs

from rdsl.ast_spec.source import Span

#: Packed spans (`Node.span`) come in two formats, told apart by size. *Narrow*, below
#: `_NARROW` (a 60-bit int, two 30-bit digits: 32 bytes): line (20 bits), col (12), the
#: number of lines to the end (16), end_col (12): nearly every node of a program. *Wide*,
#: with bit 128 set (48 bytes): 32 bits for each of line, col, end_line, end_col.
_NARROW: Final = 1 << 60
_WIDE: Final = 1 << 128
_MASK: Final = (1 << 32) - 1
_LOW: Final = (1 << 64) - 1  # the end fields (end_line, end_col) of the wide packing


def _pack(line: int, col: int, end_line: int, end_col: int) -> int | None:
    """The packed span of these positions, or None when they do not fit (then the node
    keeps a `Span`)."""
    lines = end_line - line
    if 0 <= line < 1 << 20 and 0 <= col < 1 << 12 and 0 <= lines < 1 << 16 \
            and 0 <= end_col < 1 << 12:
        return (line << 40) | (col << 28) | (lines << 12) | end_col
    if 0 <= line <= _MASK and 0 <= col <= _MASK and 0 <= end_line <= _MASK \
            and 0 <= end_col <= _MASK:
        return _WIDE | (line << 96) | (col << 64) | (end_line << 32) | end_col
    return None


def _unpack(packed: int) -> tuple[int, int, int, int]:
    """(line, col, end_line, end_col) of a packed span."""
    if packed < _NARROW:
        line = packed >> 40
        return line, (packed >> 28) & 0xFFF, line + ((packed >> 12) & 0xFFFF), packed & 0xFFF
    return (packed >> 96) & _MASK, (packed >> 64) & _MASK, (packed >> 32) & _MASK, \
        packed & _MASK

def shift_packed(packed: int, lines: int) -> int | None:
    """A packed span moved down by `lines` lines (up when negative), in whichever packing
    fits the result (None when none does): for an edit that inserts or deletes lines above
    a node (the editor server's splice)."""
    if packed < _NARROW:  # the line is the top field; the line count stays
        line = (packed >> 40) + lines
        if 0 <= line < 1 << 20:
            return packed + (lines << 40)
    line, col, end_line, end_col = _unpack(packed)
    return _pack(line + lines, col, end_line + lines, end_col)


T = TypeVar("T", bound="Node")

#: Depth beyond which `Node.pretty` stops indenting further (see there).
PRETTY_MAX_INDENT = 32

#: The children of every node that has none (a leaf, an empty `Opt`): one shared empty
#: tuple, typed as the list it stands for, instead of an empty list per node (72 bytes each,
#: an eighth of a large tree). A tuple, so that a mutation fails loudly: nothing mutates the
#: children of a leaf, and `Opt.set` and `List` replace or own theirs. The children of other
#: nodes are tuples too, except a `List`'s (it grows): their number is fixed by the class,
#: `set_child` replaces the tuple, and a tuple costs 32 bytes less than a list per node.
NO_KIDS: Final = cast("list[Node]", ())

ChildKind = Literal["one", "list", "opt", "nta"]
Shape = Literal["one", "list", "opt"]


@attrs.frozen
class ChildSpec:
    """A child component of a node class.

    `name` is the component name from the grammar (`Args` in `Args:Expr*`, `Stmt` in
    `Stmt*`), `accessor` the Python property (`args_list`, `stmt_list`), `type_name` the node
    type (the element type for a list or optional child). `shape` says, for an NTA, whether
    the attribute yields one node, a `List` or an `Opt`; for other kinds it equals `kind`.
    """

    name: str
    accessor: str
    type_name: str
    kind: ChildKind
    shape: Shape = "one"


@attrs.frozen
class TokenSpec:
    """A token component: `name` as in the grammar, `accessor` the attribute, `type_name` the
    Python type as written (`str`, `int`, `fractions.Fraction`, ...)."""

    name: str
    accessor: str
    type_name: str


class Node:
    """An AST node. Abstract: only generated concrete classes, `List` and `Opt` are built.

    Identity is the node: `==` and `hash` are by identity (attribute caches are keyed by
    node); structural comparison is `tree_equal`.
    """

    __slots__ = ("parent", "_span", "_file", "_slot", "_index", "_cache", "_kids")

    parent: Node | None
    #: The span, stored compactly (see `span`): None, its four positions packed into one int
    #: (`_pack`: 32 bytes for nearly every node), or a `Span` whose positions do not fit the
    #: packing; `_file` its file.
    _span: int | Span | None
    _file: str | None
    _slot: str | None
    _index: int
    _cache: list[Any] | None
    _kids: Sequence[Node]  # a list in a `List`, else a tuple

    __ast_children__: ClassVar[tuple[ChildSpec, ...]] = ()
    __ast_tokens__: ClassVar[tuple[TokenSpec, ...]] = ()
    __ast_abstract__: ClassVar[bool] = True
    __ast_super__: ClassVar[str | None] = None

    #: Derived per class by `__init_subclass__`: the specs of `_kids` in order (NTAs left
    #: out) and the token attribute names.
    _kid_specs: ClassVar[tuple[ChildSpec, ...]] = ()
    _token_attrs: ClassVar[tuple[str, ...]] = ()
    #: Set by `bind_node_classes`: per kid, the class a replacement must be an instance of
    #: (`List`/`Opt` for those kinds), and the node type of the element(s).
    _kid_types: ClassVar[tuple[type[Node], ...]] = ()
    _elem_types: ClassVar[tuple[type[Node], ...]] = ()

    def __init_subclass__(cls, **kwargs: Any) -> None:
        super().__init_subclass__(**kwargs)
        cls._kid_specs = tuple(c for c in cls.__ast_children__ if c.kind != "nta")
        cls._token_attrs = tuple(t.accessor for t in cls.__ast_tokens__)

    def __init__(self, *args: object, **kwargs: object) -> None:
        raise TypeError(f"{type(self).__name__} is abstract and cannot be instantiated")

    @property
    def span(self) -> Span | None:
        """The region of source this node was parsed from (None if built without one).

        Kept as one int and the file name rather than a `Span` per node: a large tree's
        spans were a quarter of its memory (issue 10); the `Span` is built on demand."""
        packed = self._span
        if packed.__class__ is int:
            if packed < _NARROW:  # _unpack, inlined
                line = packed >> 40
                return Span(self._file, line, (packed >> 28) & 0xFFF,  # type: ignore
                            line + ((packed >> 12) & 0xFFFF), packed & 0xFFF)
            return Span(self._file, (packed >> 96) & _MASK,  # type: ignore
                        (packed >> 64) & _MASK, (packed >> 32) & _MASK, packed & _MASK)
        return packed  # type: ignore[return-value]

    @span.setter
    def span(self, span: Span | None) -> None:
        if span is None:
            self._span = self._file = None
            return
        packed = _pack(span.line, span.col, span.end_line, span.end_col)
        self._span = span if packed is None else packed
        self._file = span.file

    # ------------------------------------------------------------------ navigation

    def children(self) -> tuple[Node, ...]:
        """The parsed children in component order (`List`/`Opt` nodes included)."""
        return tuple(self._kids)

    @property
    def child_index(self) -> int:
        """This node's index among its parent's children (0 for a root)."""
        return self._index

    @property
    def child_slot(self) -> str | None:
        """The name of the component this node fills in its parent, as in the grammar (`Args`
        for an element of `Args:Expr*` and for that `List` itself; for an NTA value its
        component, or the attribute's name); None for a root."""
        return self._slot

    def root(self) -> Node:
        """The topmost ancestor (the node itself if it has no parent)."""
        node = self
        while node.parent is not None:
            node = node.parent
        return node

    def walk(self) -> Iterator[Node]:
        """This node and all below it, preorder, children left to right."""
        stack: list[Node] = [self]
        pop, extend = stack.pop, stack.extend
        while stack:
            node = pop()
            yield node
            kids = node._kids
            if kids:
                extend(reversed(kids))

    # ------------------------------------------------------------------ editing

    def set_child(self, index: int, node: Node) -> None:
        """Replace child `index` by `node` (which must have no parent); the old child is
        detached. Raises `TypeError` if `node` is not of the component's type."""
        kids = self._kids
        if not -len(kids) <= index < len(kids):
            raise IndexError(f"{type(self).__name__} has no child {index}")
        index %= len(kids)
        expected = self._expected_type(index)
        if expected is not None and not isinstance(node, expected):
            raise TypeError(f"child {index} of {type(self).__name__} must be "
                            f"{expected.__name__}, not {type(node).__name__}")
        _check_free(node)
        old = kids[index]
        _adopt(self, node, self._slot_name(index), index)
        if isinstance(kids, list):  # a `List`'s
            kids[index] = node
        else:  # the fixed children of a generated class's node
            self._kids = (*kids[:index], node, *kids[index + 1:])
        _detach(old)

    def replace_child(self, old: Node, new: Node) -> None:
        """Replace the child `old` by `new`; `ValueError` if `old` is not a child."""
        kids = self._kids
        index = old._index
        if old.parent is not self or not 0 <= index < len(kids) or kids[index] is not old:
            # (an NTA value has this node as parent but is no parsed child)
            raise ValueError(f"{old!r} is not a child of {self!r}")
        self.set_child(old._index, new)

    def _slot_name(self, index: int) -> str | None:
        return self._kid_specs[index].name

    def _expected_type(self, index: int) -> type[Node] | None:
        types = self._kid_types
        return types[index] if types else None

    # ------------------------------------------------------------------ whole trees

    def copy(self: T) -> T:
        """A deep copy of this subtree: new nodes, same tokens and spans, no caches. The copy
        is a root (no parent); NTA values are not copied (they are recomputed on demand)."""
        new_root = _shallow_copy(self)
        new_root._slot = None
        new_root._index = 0
        stack: list[tuple[Node, Node]] = [(self, new_root)]
        pop, push = stack.pop, stack.append
        while stack:
            old, new = pop()
            kids: list[Node] = []
            for kid in old._kids:
                fresh = _shallow_copy(kid)
                fresh.parent = new
                kids.append(fresh)
                if kid._kids:
                    push((kid, fresh))
            # the same container kind: a `List`'s list grows, other nodes' tuples are fixed
            new._kids = kids if old._kids.__class__ is list else tuple(kids)
        return new_root

    def tree_equal(self, other: object) -> bool:
        """Structural equality: same classes, equal tokens, equal children, recursively.
        Spans, parents above the two roots, and caches are ignored."""
        if not isinstance(other, Node):
            return False
        stack: list[tuple[Node, Node]] = [(self, other)]
        pop, extend = stack.pop, stack.extend
        while stack:
            a, b = pop()
            cls = type(a)
            if cls is not type(b) or len(a._kids) != len(b._kids):
                return False
            for name in cls._token_attrs:
                x, y = getattr(a, name), getattr(b, name)
                if x is not y and x != y:
                    return False
            extend(zip(a._kids, b._kids, strict=True))
        return True

    def pretty(self, *, spans: bool = False) -> str:
        """An indented multi-line rendering of this subtree, one node per line:
        `accessor: Class tok=value ...`, two spaces per level; with `spans=True` each line
        ends with `@ file:line:col`. Deterministic: equal trees print equally.

        Below depth `PRETTY_MAX_INDENT` the indentation stops growing and the line says its
        depth instead (`[depth 40] ...`), so a chain of 100,000 nodes prints in linear size.
        """
        lines: list[str] = []
        stack: list[tuple[Node, int, str]] = [(self, 0, "")]
        deep_indent = "  " * PRETTY_MAX_INDENT
        while stack:
            node, depth, label = stack.pop()
            indent = "  " * depth if depth <= PRETTY_MAX_INDENT else \
                f"{deep_indent}[depth {depth}] "
            lines.append(indent + label + node._pretty_head(spans))
            kids = node._kids
            if not kids:
                continue
            transparent = isinstance(node, (List, Opt))
            for i in range(len(kids) - 1, -1, -1):
                kid_label = "" if transparent else node._kid_specs[i].accessor + ": "
                stack.append((kids[i], depth + 1, kid_label))
        return "\n".join(lines)

    def _pretty_head(self, spans: bool) -> str:
        cls = type(self)
        parts = [cls.__name__]
        parts.extend(f"{name}={getattr(self, name)!r}" for name in cls._token_attrs)
        if spans and self.span is not None:
            s = self.span
            parts.append(f"@ {s.file}:{s.line}:{s.col}")
        return " ".join(parts)

    def __repr__(self) -> str:
        """One line, never the subtree: class, tokens, and the start of the span."""
        cls = type(self)
        tokens = ", ".join(f"{name}={getattr(self, name)!r}" for name in cls._token_attrs)
        where = f" @ {self.span.file}:{self.span.line}:{self.span.col}" if self.span else ""
        return f"<{cls.__name__}({tokens}){where}>"


class List(Node, Generic[T]):
    """The node of a list component (`Stmt*`): a sequence of nodes of one type."""

    __slots__ = ()
    _kids: list[Node]
    __ast_abstract__ = False

    def __init__(self, items: Iterable[T] = (), *, span: Span | None = None) -> None:
        self.parent = None
        self.span = span
        self._slot = None
        self._index = 0
        self._cache = None
        kids: list[Node] = []
        for i, item in enumerate(items):
            _check_node(item)
            _check_free(item)
            item.parent = self
            item._index = i
            kids.append(item)
        self._kids = kids

    def __len__(self) -> int:
        return len(self._kids)

    def __iter__(self) -> Iterator[T]:
        return iter(self._kids)  # type: ignore[arg-type]

    def __getitem__(self, index: int) -> T:
        return self._kids[index]  # type: ignore[return-value]

    def append(self, node: T) -> None:
        """Add `node` at the end (it must have no parent)."""
        self._check_element(node)
        _adopt(self, node, self._slot, len(self._kids))
        self._kids.append(node)

    def extend(self, nodes: Iterable[T]) -> None:
        for node in nodes:
            self.append(node)

    def insert(self, index: int, node: T) -> None:
        """Insert `node` before position `index`; later elements shift right."""
        self._check_element(node)
        kids = self._kids
        index = max(0, min(len(kids), index if index >= 0 else len(kids) + index))
        kids.insert(index, node)
        _adopt(self, node, self._slot, index)
        for i in range(index + 1, len(kids)):
            kids[i]._index = i

    def remove(self, node: T) -> None:
        """Remove the element `node` (by identity) and detach it."""
        if node.parent is not self:
            raise ValueError(f"{node!r} is not an element of this List")
        kids = self._kids
        index = node._index
        del kids[index]
        for i in range(index, len(kids)):
            kids[i]._index = i
        _detach(node)

    def _check_element(self, node: Node) -> None:
        _check_node(node)
        expected = self._element_type()
        if expected is not None and not isinstance(node, expected):
            raise TypeError(f"this List holds {expected.__name__}, not {type(node).__name__}")
        _check_free(node)

    def _element_type(self) -> type[Node] | None:
        parent = self.parent
        if parent is None or not parent._elem_types or isinstance(parent, (List, Opt)):
            return None
        return parent._elem_types[self._index]

    def _slot_name(self, index: int) -> str | None:
        return self._slot

    def _expected_type(self, index: int) -> type[Node] | None:
        return self._element_type()


class Opt(Node, Generic[T]):
    """The node of an optional component (`[Label]`): zero or one child."""

    __slots__ = ()
    __ast_abstract__ = False

    def __init__(self, value: T | None = None, *, span: Span | None = None) -> None:
        self.parent = None
        self.span = span
        self._slot = None
        self._index = 0
        self._cache = None
        if value is None:
            self._kids = NO_KIDS
        else:
            _check_node(value)
            _check_free(value)
            value.parent = self
            value._index = 0
            self._kids = (value,)

    @property
    def value(self) -> T | None:
        """The child, or None when absent."""
        kids = self._kids
        return kids[0] if kids else None  # type: ignore[return-value]

    def set(self, value: T | None) -> None:
        """Make `value` the child (None: remove it); the old child is detached."""
        if value is not None:
            _check_node(value)
            parent = self.parent
            if parent is not None and parent._elem_types and not isinstance(parent, List):
                expected = parent._elem_types[self._index]
                if not isinstance(value, expected):
                    raise TypeError(f"this Opt holds {expected.__name__}, "
                                    f"not {type(value).__name__}")
            _check_free(value)
        for old in self._kids:
            _detach(old)
        if value is None:
            self._kids = NO_KIDS
        else:
            _adopt(self, value, self._slot, 0)
            self._kids = (value,)

    def _slot_name(self, index: int) -> str | None:
        return self._slot

    def _expected_type(self, index: int) -> type[Node] | None:
        parent = self.parent
        if parent is None or not parent._elem_types or isinstance(parent, (List, Opt)):
            return None
        return parent._elem_types[self._index]


# ---------------------------------------------------------------------- helpers
# Used by generated constructors; kept here so generated modules stay small.


def _check_node(node: object) -> None:
    if not isinstance(node, Node):
        raise TypeError(f"expected a Node, got {type(node).__name__}")


def _check_free(node: Node) -> None:
    if node.parent is not None:
        raise ValueError(f"{node!r} already has a parent ({node.parent!r}); "
                         "a node belongs to one tree: pass node.copy()")


def _adopt(parent: Node, node: Node, slot: str | None, index: int) -> None:
    node.parent = parent
    node._slot = slot
    node._index = index
    if isinstance(node, (List, Opt)):
        for kid in node._kids:
            kid._slot = slot


def _detach(node: Node) -> None:
    node.parent = None
    node._slot = None
    node._index = 0


def place(node: Node, file: str, line: int, col: int, end_line: int, end_col: int) -> None:
    """Give `node` the span (`file`, `line`, `col`, `end_line`, `end_col`) without building a
    `Span`: the parser's hot path (`node.span = Span(...)` is the same, and slower)."""
    lines = end_line - line
    if 0 <= col < 4096 and 0 <= end_col < 4096 and 0 <= lines < 65536 and 0 <= line < 1 << 20:
        node._span = (line << 40) | (col << 28) | (lines << 12) | end_col  # _pack, inlined
        node._file = file
    elif 0 <= line <= _MASK and 0 <= col <= _MASK and 0 <= end_line <= _MASK \
            and 0 <= end_col <= _MASK:  # the wide packing
        node._span = _WIDE | (line << 96) | (col << 64) | (end_line << 32) | end_col
        node._file = file
    else:
        node.span = Span(file, line, col, end_line, end_col)


def start_of(node: Node) -> tuple[int, int]:
    """(line, col) of the start of `node`'s span (which it must have), without a `Span`."""
    packed = node._span
    if packed.__class__ is int:
        if packed < _NARROW:
            return packed >> 40, (packed >> 28) & 0xFFF
        return (packed >> 96) & _MASK, (packed >> 64) & _MASK
    span = node.span
    assert span is not None
    return span.line, span.col


def end_of(node: Node) -> tuple[int, int]:
    """(end_line, end_col) of `node`'s span (which it must have), without a `Span`."""
    packed = node._span
    if packed.__class__ is int:
        if packed < _NARROW:
            return (packed >> 40) + ((packed >> 12) & 0xFFFF), packed & 0xFFF
        return (packed >> 32) & _MASK, packed & _MASK
    span = node.span
    assert span is not None
    return span.end_line, span.end_col


def place_over(node: Node, first: Node, last: Node) -> None:
    """Give `node` the span from the start of `first`'s to the end of `last`'s (both have
    spans, in one file), without building a `Span`."""
    start, end = first._span, last._span
    if start.__class__ is int and end.__class__ is int:
        if start < _NARROW and end < _NARROW:
            # the start fields of one narrow packing, the end of another (end_line as lines)
            lines = (end >> 40) + ((end >> 12) & 0xFFFF) - (start >> 40)
            if 0 <= lines < 65536:
                node._span = (start & ~0xFFFFFFF) | (lines << 12) | (end & 0xFFF)
                node._file = first._file
                return
        elif start >= _NARROW and end >= _NARROW:  # both wide: start fields, end fields
            node._span = (start & ~_LOW) | (end & _LOW)
            node._file = first._file
            return
        line, col = start_of(first)
        end_line, end_col = end_of(last)
        place(node, first._file, line, col, end_line, end_col)  # type: ignore[arg-type]
    else:
        a, b = first.span, last.span
        assert a is not None and b is not None
        node.span = Span(a.file, a.line, a.col, b.end_line, b.end_col)


def copy_span(node: Node, source: Node) -> None:
    """Give `node` the span of `source` (None if it has none), without building a `Span`."""
    node._span = source._span
    node._file = source._file


def _shallow_copy(node: T) -> T:
    cls = type(node)
    new = cls.__new__(cls)
    new.parent = None
    new._span = node._span
    new._file = node._file
    new._slot = node._slot
    new._index = node._index
    new._cache = None
    # `copy` gives the new node a list of its own if the old one has children; an empty
    # `List` needs its own anyway (it may be appended to).
    new._kids = [] if isinstance(new, List) else NO_KIDS
    for name in cls._token_attrs:
        setattr(new, name, getattr(node, name))
    return new


def bad_child(owner: str, component: str, value: object, expected: type) -> Exception:
    """The error a generated constructor raises for a wrong child argument."""
    if isinstance(value, Node) and isinstance(value, expected):
        return ValueError(f"{owner}: the {component} child {value!r} already has a parent "
                          f"({value.parent!r}); a node belongs to one tree: pass a copy()")
    return TypeError(f"{owner}: the {component} child must be {expected.__name__}, "
                     f"not {type(value).__name__}")


def make_list(owner: Node, items: Iterable[Node], elem: type, slot: str, index: int) -> List[Any]:
    """The `List` child of a generated constructor: `items` itself if it is a parentless
    `List`, else a new `List` of them; every element is type-checked and adopted."""
    if type(items) is List and items.parent is None:
        lst = items
        for kid in lst._kids:
            if not isinstance(kid, elem):
                raise bad_child(type(owner).__name__, slot, kid, elem)
            kid._slot = slot
    else:
        lst = List.__new__(List)
        lst.span = None
        lst._cache = None
        kids: list[Node] = []
        i = 0
        for kid in items:
            if not isinstance(kid, elem) or kid.parent is not None:
                raise bad_child(type(owner).__name__, slot, kid, elem)
            kid.parent = lst
            kid._slot = slot
            kid._index = i
            kids.append(kid)
            i += 1
        lst._kids = kids
    lst.parent = owner
    lst._slot = slot
    lst._index = index
    return lst


def make_opt(owner: Node, value: Node | None, elem: type, slot: str, index: int) -> Opt[Any]:
    """The `Opt` child of a generated constructor, holding `value` (type-checked) if given."""
    opt = Opt.__new__(Opt)
    opt.span = None
    opt._cache = None
    if value is None:
        opt._kids = NO_KIDS
    else:
        if not isinstance(value, elem) or value.parent is not None:
            raise bad_child(type(owner).__name__, slot, value, elem)
        value.parent = opt
        value._slot = slot
        value._index = 0
        opt._kids = (value,)
    opt.parent = owner
    opt._slot = slot
    opt._index = index
    return opt


def bind_node_classes(classes: Mapping[str, type[Node]]) -> None:
    """Resolve every class's child type names to classes, for the type checks of
    `set_child`, `List.append` and `Opt.set`. Generated modules call this once at import."""
    for cls in classes.values():
        kid_types: list[type[Node]] = []
        elem_types: list[type[Node]] = []
        for spec in cls._kid_specs:
            elem = classes[spec.type_name]
            elem_types.append(elem)
            kid_types.append(List if spec.kind == "list" else Opt if spec.kind == "opt" else elem)
        cls._kid_types = tuple(kid_types)
        cls._elem_types = tuple(elem_types)
