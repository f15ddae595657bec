"""The memo layout: where each memoised attribute value of a node lives.

A node's memo is one Python list, its `_cache` (None until the first value), with one slot
per attribute *of its class*: each node class has a `Layout` that numbers the attributes
memoised on nodes of that class in the order they were first demanded there. An attribute
has, per class, a *value slot* (`attribute.slots[cls]`: the value of a demand without
arguments) and a *table slot* (`attribute.table_slots[cls]`: the demands with arguments);
most attributes use one kind only. A slot holds
- `ABSENT`: nothing memoised;
- `MISS` (state.py): the evaluation is in progress;
- in a value slot, the value;
- in a table slot, a `Table` of `{arg_key(args): value}` (the arguments, then their
  classes, so that `1`, `True` and `1.0` stay apart); a key absent is a value absent.

Why a list per node rather than one dict per node (the earlier layout): a dict costs 184
bytes for up to five entries, a list 56 bytes plus 8 per slot; on a 4 MB long sum (a
million `Add` nodes, two values each) the dicts were 184 MB of 591. Nodes of one class get
the same attributes, so the lists are dense: a node's list is made as long as its class's
layout is then (the first nodes of a class extend theirs while the layout grows).
Per-attribute tables keyed by node would cost 45 to 90 bytes an entry (a hash table's spare
room), more than the list's 8. The slot number is one lookup in an exact dict keyed by the
node's class, as cheap as the old lookup keyed by name. A `Table` keeps a single entry
inline (64 bytes; a dict of one entry is 224), the usual case: a name looked up with the
node's own name, a call's target for its one receiver.

Layouts are process-wide and only grow (a class's layout holds every attribute ever
memoised on one of its nodes): they say where values live, like the dispatch tables of
weaving, and hold no values. Two attributes of the same name (two languages, a second
`weave`) have different slots, so a tree's values never leak from one to the other.

The dependency recorder and profiles name entries as before (`name`, or `(name,
*arg_key)`); `locate` maps such a name back to its places for the recorder's flushes.
"""

from __future__ import annotations

import threading
from typing import TYPE_CHECKING, Any

from rdsl.aspects.state import ABSENT, MISS

if TYPE_CHECKING:
    from rdsl.aspects.aspect import Attribute

__all__ = ["ABSENT", "MISS", "Layout", "Memo", "arg_key", "entries", "forget",
           "layout_of", "locate", "memo_of", "new_slot", "peek", "slot_of", "Table"]

Memo = list[Any]
"""A node's memo (`Node._cache`): one slot per attribute of its class's `Layout`."""

_LOCK = threading.Lock()


class Layout:
    """The slots of the memos of one node class: slot number -> attribute and whether the
    slot holds a table (a dict of parameterised entries) or a value; name -> slot numbers
    (for the recorder, which names entries)."""

    __slots__ = ("attributes", "tables", "by_name")

    def __init__(self) -> None:
        self.attributes: list[Attribute] = []
        self.tables: list[bool] = []
        self.by_name: dict[tuple[str, bool], list[int]] = {}

    def slots_named(self, name: str, table: bool) -> list[int]:
        """The value (or table) slots of the attributes called `name` (usually one)."""
        return self.by_name.get((name, table), [])


LAYOUTS: dict[type, Layout] = {}
"""Node class -> its layout (made on first use)."""


def layout_of(cls: type) -> Layout:
    """The layout of node class `cls`."""
    layout = LAYOUTS.get(cls)
    if layout is None:
        with _LOCK:
            layout = LAYOUTS.setdefault(cls, Layout())
    return layout


def new_slot(attribute: Attribute, table: bool, cls: type) -> int:
    """Give `attribute` a value slot (or, with `table`, a table slot) in the memos of node
    class `cls`: the next one of its layout. Each attribute has both kinds of slot numbers,
    per class, in plain dicts (`Attribute.slots`, `Attribute.table_slots`: exact dicts, for
    the interpreter's fast subscript); an attribute declared without a fixed number of
    parameters may use both."""
    slots = attribute.table_slots if table else attribute.slots
    layout = layout_of(cls)
    with _LOCK:
        found = slots.get(cls)
        if found is not None:
            return found
        index = len(layout.attributes)
        layout.attributes.append(attribute)
        layout.tables.append(table)
        layout.by_name.setdefault((attribute.name, table), []).append(index)
        slots[cls] = index
        return index


def slot_of(attribute: Attribute, table: bool, cls: type) -> int:
    """The value (or table) slot of `attribute` in class `cls`, made if need be."""
    found = (attribute.table_slots if table else attribute.slots).get(cls)
    return new_slot(attribute, table, cls) if found is None else found


class Table:
    """The entries of one attribute with parameters on one node (a table slot): a single
    entry inline, or, from the second on, all of them in a dict (`more`). Most nodes have
    one entry per such attribute (a name looked up with the node's own name, a call's
    target for its one receiver): this costs 64 bytes where a dict of one entry costs 224.
    The dict protocol that the engine uses on memos (`get`, `in`, `[]`, `pop`, `items`);
    keys are compared as a dict does (identity, then equality) and must be hashable. The
    hot paths inline `get`: `more` first, else the inline entry."""

    __slots__ = ("key", "value", "more")

    def __init__(self) -> None:
        self.key: Any = ABSENT
        self.value: Any = ABSENT
        self.more: dict[Any, Any] | None = None

    def get(self, key: Any, default: Any = None) -> Any:
        more = self.more
        if more is not None:
            return more.get(key, default)
        first = self.key
        return self.value if first is key or first == key else default

    def __contains__(self, key: Any) -> bool:
        hash(key)
        return self.get(key, ABSENT) is not ABSENT

    def __getitem__(self, key: Any) -> Any:
        found = self.get(key, ABSENT)
        if found is ABSENT:
            raise KeyError(key)
        return found

    def __setitem__(self, key: Any, value: Any) -> None:
        hash(key)
        more = self.more
        if more is not None:
            more[key] = value
            return
        first = self.key
        if first is ABSENT or first is key or first == key:
            self.key, self.value = key, value
        else:  # a second entry: both to the dict
            self.more = {first: self.value, key: value}
            self.key = self.value = ABSENT

    def __delitem__(self, key: Any) -> None:
        if self.pop(key, ABSENT) is ABSENT:
            raise KeyError(key)

    def pop(self, key: Any, default: Any = None) -> Any:
        more = self.more
        if more is not None:
            return more.pop(key, default)
        first = self.key
        if first is not ABSENT and (first is key or first == key):
            value = self.value
            self.key = self.value = ABSENT
            return value
        return default

    def items(self) -> list[tuple[Any, Any]]:
        if self.more is not None:
            return list(self.more.items())
        return [] if self.key is ABSENT else [(self.key, self.value)]


def memo_of(node: Any, index: int) -> Memo:
    """The memo of `node`, made (or extended) so that it has slot `index`."""
    memo = node._cache
    if memo is None:
        width = len(layout_of(node.__class__).attributes)
        memo = node._cache = [ABSENT] * (width if width > index else index + 1)
    elif index >= len(memo):
        width = len(layout_of(node.__class__).attributes)
        memo.extend([ABSENT] * ((width if width > index else index + 1) - len(memo)))
    return memo


def arg_key(args: tuple[Any, ...]) -> Any:
    """The key of a parameterised entry in its slot's dict: the arguments, then their
    classes (`1`, `True` and `1.0` are equal and of equal hash, and must stay apart)."""
    if len(args) == 1:
        arg = args[0]
        return (arg, arg.__class__)
    if len(args) == 2:
        first, second = args
        return (first, second, first.__class__, second.__class__)
    return (*args, *[a.__class__ for a in args])


def peek(memo: Any, key: Any) -> Any:
    """What the memo holds at `key`: a value, `MISS` (in progress) or `ABSENT`. `memo` is a
    node's memo (`key` a slot) or a parameterised slot's dict (`key` an argument key)."""
    if memo.__class__ is list:
        return memo[key] if key < len(memo) else ABSENT
    return memo.get(key, ABSENT)


def forget(memo: Any, key: Any) -> bool:
    """Empty the entry at `key` (as `peek` takes them); whether it held a value."""
    if memo.__class__ is list:
        if key >= len(memo):
            return False
        held = memo[key]
        memo[key] = ABSENT
        return held is not ABSENT and held is not MISS
    held = memo.pop(key, ABSENT)
    return held is not ABSENT and held is not MISS


def entries(node: Any) -> list[tuple[Attribute, tuple[Any, ...] | None, Any]]:
    """(attribute, arguments or None, value) of everything memoised on `node` (values in
    progress included), in layout order. For `memoised`, `dump` and the recorder."""
    memo = node._cache
    if not memo:
        return []
    layout = layout_of(node.__class__)
    found: list[tuple[Attribute, tuple[Any, ...] | None, Any]] = []
    for index, held in enumerate(memo):
        if held is ABSENT:
            continue
        attribute = layout.attributes[index]
        if not layout.tables[index]:
            found.append((attribute, None, held))
        elif held is not MISS:
            for key, value in held.items():
                count = len(key) // 2
                found.append((attribute, tuple(key[:count]), value))
    return found


def locate(node: Any, key: Any) -> list[tuple[Any, Any]]:
    """The places `(memo, key)` (as `peek` takes them) of the entry the recorder names
    `key` on `node` (`name`, or `(name, *arg_key)` for a demand with arguments): one per
    attribute of that name."""
    memo = node._cache
    if memo is None:
        return []
    layout = layout_of(node.__class__)
    if key.__class__ is tuple:
        places: list[tuple[Any, Any]] = []
        for index in layout.slots_named(key[0], True):
            held = memo[index] if index < len(memo) else ABSENT
            if held.__class__ is Table:
                places.append((held, key[1:]))
        return places
    return [(memo, index) for index in layout.slots_named(key, False)]
