"""Dependency recording and incremental evaluation: `recording()` and `Recorder.invalidate`.

    with recording() as deps:
        errors(program)                 # evaluations record what they read
        let.name = "y"                  # edit the tree (a token, a child, a list)
        deps.invalidate(let)            # flush what depended on the edit, transitively
        errors(program)                 # recomputes only that

What is recorded, per memo entry computed inside the block (an entry is a node and its
memo key): the entries its equation read (memoised or computed), and its *host*, the node
the equation ran on (the node itself for synthesized attributes, NTAs and collections; the
ancestor whose equation answered for inherited ones). The rule the engine relies on: an
equation reads the tree *below its host* directly (children, tokens, further down) and
anything else through attributes (an inherited attribute to look up, a reference attribute
to jump). Under that rule `invalidate(changed)` is sound: it flushes every entry hosted on
`changed` or one of its ancestors (they may have read the edited part), every collection
value and survey of the tree (a contribution may come from anywhere), every entry of a node
no longer in the tree (a removed subtree, an NTA's old value), and then, transitively,
every entry that read a flushed one. Entries hosted elsewhere that read nothing flushed
stay memoised. Values memoised before the block began have no record: start from a fresh
or flushed tree.

Recording rides on the profiling hook (one context variable read per demand, as profiling
does): it costs nothing when off. Inside a `profiling()` block it counts for it too.
`graph()` is the dependency graph; `to_json()` and `to_dot()` export it.
"""

from __future__ import annotations

import json
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import TYPE_CHECKING, Any

from rdsl.aspects.evaluation import memo_key, path_of
from rdsl.aspects.profiling import _ACTIVE, Profile
from rdsl.aspects.state import STATE, current_state

if TYPE_CHECKING:
    from rdsl.aspects.aspect import Attribute

Entry = tuple[Any, Any]
"""(node, memo key) of one memoised value."""


class Recorder:
    """The dependencies recorded by one `recording()` block (see the module docs).

    While evaluating, the recorder only appends to two flat lists (cheap); the indexes
    `invalidate` and `graph` need are built from them on first use after evaluation."""

    def __init__(self, inner: Profile | None) -> None:
        self.inner = inner
        # While evaluating, only flat lists of existing objects and ints grow: no new
        # container per demand, so the cyclic collector has nothing new to scan.
        self._nodes: list[Any] = []
        self._keys: list[Any] = []
        self._hosts: list[Any] = []
        self._kinds: list[str] = []
        self._parents: list[int] = []
        """Per equation run i: its entry (_nodes[i], _keys[i]), host, kind, and the index
        of the run that demanded it (-1: none)."""
        self._hit_nodes: list[Any] = []
        self._hit_keys: list[Any] = []
        self._hit_readers: list[int] = []
        """Per reuse of a memoised value: its entry and the index of the run that read it."""
        self._running: list[int] = []
        """The indices of the runs whose equations are running, innermost last."""
        self.readers: dict[Entry, set[Entry]] = {}
        """entry -> the entries whose equations read it."""
        self.hosted: dict[Any, set[Entry]] = {}
        """node -> the entries whose equations ran on it."""
        self.keys: dict[Any, set[Any]] = {}
        """node -> the memo keys recorded on it."""
        self.kinds: dict[Entry, str] = {}
        """entry -> its attribute's kind (collections are flushed by any edit)."""
        self.flushed = 0
        """How many entries the last `invalidate` flushed."""

    # ------------------------------------------------------------ the profiling hook

    def hit(self, attribute: Attribute, node: Any = None, key: Any = None) -> None:
        """A memoised value was read: an edge from the running evaluation to it."""
        running = self._running
        if running:
            self._hit_nodes.append(node)
            self._hit_keys.append(key)
            self._hit_readers.append(running[-1])
        if self.inner is not None:
            self.inner.hit(attribute, node, key)

    def timed(self, attribute: Attribute, equation: Callable[..., Any],
              call_args: tuple[Any, ...]) -> Any:
        """Run one equation, recording its entry, host and reader."""
        state = STATE.get() or current_state()
        node, _, args = state.stack[-1]
        kind = attribute.kind
        index = len(self._nodes)
        self._nodes.append(node)
        self._keys.append(attribute.name if attribute.arity == 0 else
                          memo_key(attribute.name, args))
        self._hosts.append(node if kind == "coll" else call_args[0])
        self._kinds.append(kind)
        running = self._running
        self._parents.append(running[-1] if running else -1)
        running.append(index)
        try:
            if self.inner is not None:
                return self.inner.timed(attribute, equation, call_args)
            return equation(*call_args)
        finally:
            running.pop()

    def fixpoint(self, attribute: Attribute, iterations: int) -> None:
        """A circle finished (passed on to an enclosing profile)."""
        if self.inner is not None:
            self.inner.fixpoint(attribute, iterations)

    def _index(self) -> None:
        """Fold what was recorded since the last call into the indexes (the run lists are
        kept while an evaluation is running, for the indices they hold)."""
        readers, hosted, keys, kinds = self.readers, self.hosted, self.keys, self.kinds
        entries = list(zip(self._nodes, self._keys, strict=True))

        def add(read: Entry, reader: Entry) -> None:
            found = readers.get(read)
            if found is None:
                readers[read] = {reader}
            else:
                found.add(reader)

        for i, entry in enumerate(entries):
            hosted.setdefault(self._hosts[i], set()).add(entry)
            keys.setdefault(entry[0], set()).add(entry[1])
            kinds[entry] = self._kinds[i]
            parent = self._parents[i]
            if parent >= 0:
                add(entry, entries[parent])
        for node, key, reader in zip(self._hit_nodes, self._hit_keys, self._hit_readers,
                                     strict=True):
            add((node, key), entries[reader])
        self._hit_nodes.clear()
        self._hit_keys.clear()
        self._hit_readers.clear()
        if not self._running:
            for run_list in (self._nodes, self._keys, self._hosts, self._kinds, self._parents):
                run_list.clear()

    # ------------------------------------------------------------ invalidation

    def invalidate(self, *changed: Any) -> int:
        """After editing the children or tokens of the `changed` nodes (for a list edit, the
        `List` or its owner), flush exactly what may have depended on the edit (see the
        module docs); returns how many memoised values were flushed."""
        if not changed:
            return 0
        self._index()
        work: list[Entry] = []
        for node in changed:
            current = node
            while current is not None:
                work.extend(self.hosted.get(current, ()))
                current = current.parent
        work.extend(e for e, kind in self.kinds.items() if kind == "coll")
        roots = {id(node.root()): node.root() for node in changed}
        live = {id(n) for root in roots.values() for n in root.walk()}
        for node, keys in self.keys.items():
            if id(node) not in live:
                work.extend((node, k) for k in keys)
        for root in roots.values():  # the surveys of every collection
            cache = root._cache
            if cache is not None:
                for key in [k for k in cache if isinstance(k, str) and k.startswith("#survey ")]:
                    del cache[key]
        done: set[Entry] = set()
        flushed = 0
        while work:
            entry = work.pop()
            if entry in done:
                continue
            done.add(entry)
            node, key = entry
            cache = node._cache
            if cache is not None and cache.pop(key, _ABSENT) is not _ABSENT:
                flushed += 1
            work.extend(self.readers.pop(entry, ()))
            self.kinds.pop(entry, None)
            recorded = self.keys.get(node)
            if recorded is not None:
                recorded.discard(key)
        for entries in self.hosted.values():
            entries -= done
        self.flushed = flushed
        return flushed

    # ------------------------------------------------------------ export

    def graph(self) -> tuple[list[str], list[tuple[str, str]]]:
        """(entries, edges read -> reader) of the recorded graph, entries as
        `Type@path.attribute(args)` labels, sorted."""
        self._index()
        labels: dict[Entry, str] = {}

        def label(entry: Entry) -> str:
            found = labels.get(entry)
            if found is None:
                node, key = entry
                found = labels[entry] = f"{type(node).__name__}@{path_of(node)}.{_key(key)}"
            return found

        edges = sorted({(label(read), label(reader))
                        for read, readers in self.readers.items() for reader in readers})
        nodes = sorted({label((n, k)) for n, keys in self.keys.items() for k in keys}
                       | {x for edge in edges for x in edge})
        return nodes, edges

    def to_json(self) -> str:
        """The graph as JSON: {"entries": [...], "edges": [[read, reader], ...]}."""
        nodes, edges = self.graph()
        return json.dumps({"entries": nodes, "edges": [list(e) for e in edges]}, indent=1)

    def to_dot(self) -> str:
        """The graph in Graphviz DOT: an edge from each value to what read it."""
        nodes, edges = self.graph()
        lines = ["digraph dependencies {", "  rankdir=LR;"]
        lines.extend(f"  {json.dumps(n)};" for n in nodes)
        lines.extend(f"  {json.dumps(a)} -> {json.dumps(b)};" for a, b in edges)
        lines.append("}")
        return "\n".join(lines)


_ABSENT: Any = object()


def _entry(step: tuple[Any, Attribute, tuple[Any, ...]]) -> Entry:
    node, attribute, args = step
    key = attribute.name if attribute.arity == 0 else memo_key(attribute.name, args)
    return (node, key)


def _key(key: Any) -> str:
    if isinstance(key, tuple):
        count = (len(key) - 1) // 2
        return f"{key[0]}({', '.join(repr(a) for a in key[1:1 + count])})"
    return str(key)


@contextmanager
def recording() -> Iterator[Recorder]:
    """Record the dependencies of every evaluation inside the block (an active
    `profiling()` block keeps counting)."""
    recorder = Recorder(_ACTIVE.get())
    token = _ACTIVE.set(recorder)  # type: ignore[arg-type]
    try:
        yield recorder
    finally:
        _ACTIVE.reset(token)
