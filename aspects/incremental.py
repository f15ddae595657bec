"""Dependency recording and incremental evaluation: `recording()` and `Recorder.invalidate`.

    with recording() as deps:
        errors(program)                 # evaluations record what they read
        let.name = "y"                  # edit a token ...
        deps.invalidate(let, token="name")  # ... flush exactly what read it, transitively
        let.expr = Num(3)               # edit a child (or a list) ...
        deps.invalidate(let)            # ... flush what depended on the node's subtree
        errors(program)                 # recomputes only that

What is recorded, per memo entry computed inside the block (an entry is a node and its
memo key): the entries its equation read (memoised or computed), the tokens it read (node
and token name), and its *host*, the node the equation ran on (the node itself for
synthesized attributes, NTAs and collection values; the root for a collection's survey; the
ancestor whose equation answered for inherited ones).

Token edits are exact: `invalidate(node, token="name")` flushes the entries that read that
token of that node, and then, transitively, every entry that read a flushed one; nothing
else. `invalidate()` with no arguments does the same for every token assigned (through the
node's attribute) since the last `invalidate`.

Child edits rely on a rule: an equation reads the tree *below its host* directly (children,
further down) and anything else through attributes (an inherited attribute to look up, a
reference attribute to jump). Under that rule `invalidate(changed)` is sound: it flushes
every entry hosted on `changed` or one of its ancestors (they may have read the edited
part; a collection's survey is hosted on the root, so every child edit redoes the surveys
and the collection values that read them), every entry that read a token of `changed`,
every entry of a node no longer in the tree (a removed subtree, an NTA's old value), and
then, transitively, every entry that read a flushed one. Entries hosted elsewhere that read
nothing flushed stay memoised. Values memoised before the block began have no record: start
from a fresh or flushed tree.

Recording rides on the profiling hook (one context variable read per demand, as profiling
does): it costs nothing when off. Inside a `profiling()` block it counts for it too (a
`profiling()` block opened *inside* a recording hides it: values computed there are not
recorded). Token reads are seen by a property (`TokenSlot`) that replaces each token slot
of the node classes while any `recording()` block is open (and is removed when the last one
closes), so outside recording a token read is a plain slot read. A node's span is recorded
as a token too, named `SPAN` (the packed slot `Node._span` that `Node.span` reads): an edit
that moves nodes without changing them (lines inserted above) assigns their spans and
`invalidate(*moved, token=SPAN)` flushes what read them (a diagnostic, a message naming a
line). `graph()` is the dependency graph; `to_json()` and `to_dot()` export it.
"""

from __future__ import annotations

import json
import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from contextvars import ContextVar
from typing import Any

from rdsl.aspects.aspect import Attribute
from rdsl.aspects.collection import PART_MIN
from rdsl.aspects.evaluation import memo_key, path_of
from rdsl.aspects.memo import ABSENT, forget, layout_of, locate
from rdsl.aspects.profiling import _ACTIVE, Profile
from rdsl.ast_spec.node import List, Node

Entry = tuple[Any, Any]
"""(node, memo key) of one memoised value."""


class Recorder:
    """The dependencies recorded by one `recording()` block (see the module docs).

    While evaluating, the recorder only appends existing objects to one flat log (cheap: no
    new container per demand, so the cyclic collector has nothing new to scan); the indexes
    `invalidate` and `graph` need are built from it on first use after evaluation. The log:
    an equation run is its attribute, node, arguments and host (the attribute and node
    alone for a parameterless attribute that is not inherited), then, when the equation
    ends, True or False (whether it returned; items, not the stack's tuple: a kept tuple
    of nodes is one more object for the cyclic collector to scan, which costs more than
    the appends); a reuse of a memoised value is its node and memo key; a token read is
    its `TokenRead` and the node. Whatever is read belongs to the innermost run open at
    that point of the log."""

    def __init__(self, inner: Profile | None) -> None:
        self.inner = inner
        self._log: list[Any] = []
        self._put = self._log.append
        self.log: Callable[[Any], None] | None = None
        """The log's append when no profile is inside: the engine then writes the events
        of `enter` and `hit` to it directly, saving a Python call per event."""
        if inner is None:
            self.leave = self._put  # type: ignore[method-assign,assignment]
            self.log = self._put
        self._open: list[Entry] = []
        """The entries of the runs open at the end of the log indexed so far."""
        self.written: list[tuple[Any, str]] = []
        """(node, token name) of every token assigned since the last `invalidate`."""
        self.readers: dict[Entry, set[Entry]] = {}
        """entry -> the entries whose equations read it."""
        self.token_readers: dict[tuple[Any, str], set[Entry]] = {}
        """(node, token name) -> the entries whose equations read that token."""
        self.hosted: dict[Any, set[Entry]] = {}
        """node -> the entries whose equations ran on it."""
        self.keys: dict[Any, set[Any]] = {}
        """node -> the memo keys recorded on it."""
        self.flushed = 0
        """How many entries the last `invalidate` flushed."""
        self.finished: dict[Entry, int] = {}
        """entry -> when its last recorded run ended (its end's `position` in the log): a
        run ends after every entry it read was computed, so this order puts what an entry
        read before it (a topological order of the graph, which re-evaluation with cut-off
        walks)."""
        self._folded = 0
        """How many items of the log the indexes hold (folded and cleared)."""

    # ------------------------------------------------------------ the profiling hook

    def hit(self, attribute: Attribute, node: Any = None, key: Any = None) -> None:
        """A memoised value was read: an edge from the running evaluation to it."""
        put = self._put
        put(node)
        put(key)
        if self.inner is not None:
            self.inner.hit(attribute, node, key)

    def enter(self, attribute: Attribute, node: Any, args: tuple[Any, ...],
              host: Any) -> None:
        """An equation run starts: log its entry and host."""
        put = self._put
        put(attribute)
        put(node)
        if attribute.logs_args:
            put(args)
            put(host)
        if self.inner is not None:
            self.inner.enter(attribute, node, args, host)

    def leave(self, ok: bool) -> None:
        """The equation run `enter` logged last ended: its end marker is `ok` itself. (With
        no inner profile, `__init__` replaces this method by the log's own `append`, so
        the engine's call costs no Python frame.)"""
        self._put(ok)
        if self.inner is not None:
            self.inner.leave(ok)

    def fixpoint(self, attribute: Attribute, iterations: int) -> None:
        """A circle finished (passed on to an enclosing profile)."""
        if self.inner is not None:
            self.inner.fixpoint(attribute, iterations)

    @property
    def position(self) -> int:
        """How much has been recorded so far (the log's length since the block began): a
        clock that `finished` is read on."""
        return self._folded + len(self._log)

    def index(self) -> None:
        """Fold what was recorded so far into the indexes now (at an idle moment: after the
        editor server published a document's diagnostics), so that the next `invalidate`
        has only what was recorded since to fold."""
        self._index()

    def _index(self) -> None:
        """Fold the log into the indexes and empty it."""
        readers, token_readers = self.readers, self.token_readers
        hosted, keys, open_runs = self.hosted, self.keys, self._open
        finished, folded = self.finished, self._folded
        log = self._log
        i, end = 0, len(log)
        while i < end:
            item = log[i]
            if item is True or item is False:  # the end of a run
                finished[open_runs.pop()] = folded + i
                i += 1
                continue
            if item.__class__ is TokenRead:  # a token read: its marker, the node
                if open_runs:
                    _add(token_readers, (log[i + 1], item.name), open_runs[-1])
                i += 2
                continue
            if item.__class__ is Attribute:  # a run: attribute, node[, args, host]
                node = log[i + 1]
                if not item.logs_args:
                    key: Any = item.name
                    host = node
                    i += 2
                else:
                    key = item.name if item.arity == 0 else memo_key(item.name, log[i + 2])
                    host = log[i + 3]
                    i += 4
                entry = (node, key)
                _add(hosted, host, entry)
                _add(keys, node, key)
                if open_runs:
                    _add(readers, entry, open_runs[-1])
                open_runs.append(entry)
                continue
            if open_runs:  # a reuse: node, key
                _add(readers, (item, log[i + 1]), open_runs[-1])
            i += 2
        self._folded = folded + end
        log.clear()

    def reads_since_index(self, targets: set[Entry]) -> list[tuple[Entry, Entry, int]]:
        """(reader, target, position) for every read of an entry of `targets` (a reuse of
        its memoised value, or a run of it) inside a run, recorded since the last `index`,
        with the `position` of the read: what `index` would add to `readers` for them,
        without folding the whole log (re-evaluation asks this of the few entries that
        changed, before the log is indexed at an idle moment)."""
        log, found = self._log, []
        base = self._folded
        open_runs: list[Any] = list(self._open)  # entries, or (attribute, node, args)
        i, end = 0, len(log)
        while i < end:
            item = log[i]
            if item is True or item is False:
                open_runs.pop()
                i += 1
                continue
            if item.__class__ is TokenRead:
                i += 2
                continue
            if item.__class__ is Attribute:
                node = log[i + 1]
                args = log[i + 2] if item.logs_args else None
                entry_of = (item, node, args)
                if open_runs:
                    entry = (node, _run_key(entry_of))
                    if entry in targets:
                        found.append((_entry(open_runs[-1]), entry, base + i))
                i += 4 if item.logs_args else 2
                open_runs.append(entry_of)
                continue
            if open_runs:
                entry = (item, log[i + 1])
                if entry in targets:
                    found.append((_entry(open_runs[-1]), entry, base + i))
            i += 2
        return found

    # ------------------------------------------------------------ invalidation

    def invalidate(self, *changed: Any, token: str | None = None) -> int:
        """Flush exactly what may depend on an edit (see the module docs) and return how
        many memoised values were flushed: with `token`, after assigning that token of the
        `changed` nodes; with no arguments, after the token assignments made since the last
        call; else after editing the children of the `changed` nodes (for a list edit, the
        `List` or its owner)."""
        self._index()
        work: list[Entry] = []
        if token is not None or not changed:
            written = [(node, token) for node in changed] if token is not None \
                else list(dict.fromkeys(self.written))
            self.written.clear()
            for read in written:
                work.extend(self.token_readers.pop(read, ()))
            return self._flush(work)
        for node in changed:
            current = node
            while current is not None:
                work.extend(self.hosted.get(current, ()))
                current = current.parent
        changed_ids = {id(node) for node in changed}
        for read in [r for r in self.token_readers if id(r[0]) in changed_ids]:
            work.extend(self.token_readers.pop(read))
        roots = {id(node.root()): node.root() for node in changed}
        live = {id(n) for root in roots.values() for n in root.walk()}
        for node, node_keys in self.keys.items():
            if id(node) not in live:
                work.extend((node, k) for k in node_keys)
        for root in roots.values():  # surveys memoised before recording began, too
            memo = root._cache
            if memo is not None:
                for index, attribute in enumerate(layout_of(root.__class__).attributes):
                    if attribute.name.startswith("#survey ") and index < len(memo):
                        memo[index] = ABSENT
        return self._flush(work)

    def _flush(self, work: list[Entry]) -> int:
        """Flush the entries of `work` and, transitively, their readers."""
        done: set[Entry] = set()
        flushed = 0
        while work:
            entry = work.pop()
            if entry in done:
                continue
            done.add(entry)
            node, key = entry
            for memo, place in locate(node, key):
                if forget(memo, place):
                    flushed += 1
            work.extend(self.readers.pop(entry, ()))
            recorded = self.keys.get(node)
            if recorded is not None:
                recorded.discard(key)
        if done:
            for entries in self.hosted.values():
                entries -= done
        self.flushed = flushed
        return flushed

    # ------------------------------------------------------------ export

    def graph(self) -> tuple[list[str], list[tuple[str, str]]]:
        """(entries, edges read -> reader) of the recorded graph, entries as
        `Type@path.attribute(args)` labels and tokens as `Type@path.<token>`, sorted."""
        self._index()
        labels: dict[Entry, str] = {}

        def label(entry: Entry) -> str:
            found = labels.get(entry)
            if found is None:
                node, key = entry
                found = labels[entry] = f"{type(node).__name__}@{path_of(node)}.{_key(key)}"
            return found

        edges = sorted({(label(read), label(reader))
                        for read, readers in self.readers.items() for reader in readers}
                       | {(f"{type(node).__name__}@{path_of(node)}.<{token}>", label(reader))
                          for (node, token), readers in self.token_readers.items()
                          for reader in readers})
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


def _run_key(run: tuple[Attribute, Any, Any]) -> Any:
    """The memo key of a logged run (attribute, node, arguments or None)."""
    attribute, _, args = run
    if args is None or attribute.arity == 0:
        return attribute.name
    return memo_key(attribute.name, args)


def _entry(run: Any) -> Entry:
    """The entry of an open run: kept as is (indexed) or as a logged run."""
    if len(run) == 3:
        return (run[1], _run_key(run))
    return run


def _add(index: dict[Any, set[Entry]], key: Any, entry: Entry) -> None:
    found = index.get(key)
    if found is None:
        index[key] = {entry}
    else:
        found.add(entry)


def _key(key: Any) -> str:
    if isinstance(key, tuple):
        count = (len(key) - 1) // 2
        return f"{key[0]}({', '.join(repr(a) for a in key[1:1 + count])})"
    return str(key)


@contextmanager
def recording() -> Iterator[Recorder]:
    """Record the dependencies of every evaluation inside the block (an active
    `profiling()` block keeps counting)."""
    with resumed(Recorder(_ACTIVE.get())) as recorder:
        yield recorder


@contextmanager
def resumed(recorder: Recorder) -> Iterator[Recorder]:
    """Open a `recording()` block's recorder again, so that evaluations inside record into
    it as they did in its first block (a long-lived tree evaluated over many requests, as
    the editor server does: what a later request demands must be recorded too, or a later
    `invalidate` would not flush it)."""
    _install_token_readers()
    token = _ACTIVE.set(recorder)  # type: ignore[arg-type]
    log_token = _TOKEN_LOG.set(recorder._put)
    try:
        yield recorder
    finally:
        _TOKEN_LOG.reset(log_token)
        _ACTIVE.reset(token)
        _uninstall_token_readers()


# ---------------------------------------------------------------- token reads


_TOKEN_LOG: ContextVar[Callable[[Any], None] | None] = ContextVar("rdsl_aspects_token_log",
                                                                default=None)
"""The log append of the recorder of this context (token reads go straight to it)."""


class TokenRead:
    """What a recorder's log holds for a read of token `name` (then the node): one per token
    of a node class, made when recording installs its property."""

    __slots__ = ("name",)

    def __init__(self, name: str) -> None:
        self.name = name

    def __repr__(self) -> str:
        return f"<read of token {self.name}>"


class TokenSlot(property):
    """The property that stands for a token slot while recording: reads and writes go to
    the class's own slot (`slot`); inside a recording context a read is logged, and so is
    a write. A `property` whose getter is a closure costs less per read than a descriptor
    class with a Python `__get__` (the read is on every token access while recording)."""

    slot: Any

    @classmethod
    def over(cls, slot: Any, name: str, writes: bool = True) -> TokenSlot:
        """The property over `slot`; with `writes` False a write is not logged (the tree's
        structure: evaluation builds NTA subtrees, which `invalidate()` must not take for
        edits)."""
        read, write = slot.__get__, slot.__set__
        marker = TokenRead(name)

        def get(node: Any, _log: Any = _TOKEN_LOG.get) -> Any:
            put = _log()
            if put is not None:
                put(marker)
                put(node)
            return read(node)

        def set_(node: Any, value: Any) -> None:
            write(node, value)
            recorder = _ACTIVE.get()
            if recorder.__class__ is Recorder:
                recorder.written.append((node, name))

        made = cls(get, set_ if writes else write, slot.__delete__,
                   f"The token {name} (recorded).")
        made.slot = slot
        return made

    @classmethod
    def over_long_lists(cls, slot: Any, name: str) -> TokenSlot:
        """The property over the children slot of `List`: a read is logged only for a list
        of at least `LONG_LIST` elements (walks read every list of the tree; recording
        them all would double the log, and only a long list's elements are spliced)."""
        read = slot.__get__
        marker = TokenRead(name)

        def get(node: Any, _log: Any = _TOKEN_LOG.get) -> Any:
            kids = read(node)
            if len(kids) >= LONG_LIST:
                put = _log()
                if put is not None:
                    put(marker)
                    put(node)
            return kids

        made = cls(get, slot.__set__, slot.__delete__, f"The token {name} (recorded).")
        made.slot = slot
        return made


SPAN = "_span"
"""The token name under which reads of a node's span are recorded (see the module docs)."""
INDEX = "_index"
"""... of a node's index among its parent's children (`Node.child_index`)."""
KIDS = "_kids"
"""... of the elements of a `List` of at least `LONG_LIST` elements (iterating it, its
length, an element by index): a caller that splices a list's elements relies on these
records only while the list stays that long (the LSP's statement splice)."""
LONG_LIST = PART_MIN
"""The length from which reads of a list's elements are recorded (as survey parts are
made: `rdsl.aspects.collection.PART_MIN`)."""
_STRUCTURE: tuple[tuple[type, str], ...] = ((Node, SPAN), (Node, INDEX), (List, KIDS))
"""The parts of the tree's structure whose reads are recorded as tokens: what a splice of
list elements changes besides the elements themselves (their siblings' indexes and spans,
the list's elements). The `List` property covers only `List` nodes (other nodes' children
change only when a node is replaced, which a splice records as its removal)."""

_INSTALL_LOCK = threading.Lock()
_open_recordings = [0]
"""How many `recording()` blocks are open in the process (the descriptors stay while any
is): the one piece of process state recording keeps, restored when the last block ends."""


def _token_classes() -> Iterator[type]:
    """Every node class (all generated modules), each once."""
    seen: set[type] = set()
    stack: list[type] = [Node]
    while stack:
        cls = stack.pop()
        sub: type
        for sub in cls.__subclasses__():
            if sub not in seen:
                seen.add(sub)
                stack.append(sub)
                yield sub


def _install_token_readers() -> None:
    with _INSTALL_LOCK:
        _open_recordings[0] += 1
        for cls in _token_classes():  # classes made since the last block, too
            for name in getattr(cls, "_token_attrs", ()):
                slot = cls.__dict__.get(name)
                if slot is not None and type(slot).__name__ == "member_descriptor":
                    setattr(cls, name, TokenSlot.over(slot, name))
        for cls, name in _STRUCTURE:
            if not isinstance(cls.__dict__.get(name), TokenSlot):
                setattr(cls, name, TokenSlot.over_long_lists(Node.__dict__[name], name)
                        if name == KIDS else
                        TokenSlot.over(Node.__dict__[name], name, writes=False))


def _uninstall_token_readers() -> None:
    with _INSTALL_LOCK:
        _open_recordings[0] -= 1
        if _open_recordings[0] > 0:
            return
        for cls, name in _STRUCTURE:
            if cls is Node:
                setattr(cls, name, Node.__dict__[name].slot)
            else:
                delattr(cls, name)
        for cls in _token_classes():
            for name, value in list(cls.__dict__.items()):
                if isinstance(value, TokenSlot):
                    setattr(cls, name, value.slot)
