"""Re-evaluation with cut-off: after an edit, recompute what the edit may have changed and
keep every memoised value whose inputs came out equal.

`Recorder.invalidate` flushes transitively: every value that read a flushed one goes too.
For a statement spliced into the program's list that is most of the tree, since everything
hosted on the root (the inherited lookups the program answers, the global tables) may read
the list and is flushed, and nearly every value reads one of those. Yet most of them come
out the same: a lookup of `x` still finds the same declaration when a line is inserted
elsewhere. `reevaluate` therefore works as a change propagation with cut-off (the
"early cut-off" of build systems and of Salsa):

1. The *suspects* (the transitive readers of the `seeds` and of the `dead` entries) are
   taken out of the memo tables, their old values kept aside. Every value still memoised
   then depends on nothing the edit touched, so whatever is computed from here on is
   computed from correct inputs only.
2. The suspects are visited in the order their recorded runs ended (`Recorder.finished`),
   which puts every entry after the entries it read. A seed is recomputed (demanded again);
   so is a suspect that read an entry that changed. Any other suspect read only entries
   that came out equal: its old value is put back. A recomputed entry whose value differs
   from its old one (`==`; an incomparable value counts as different) makes its readers
   change candidates. An entry that cannot be demanded by name (a collection's survey or
   survey part: demanding the collection recomputes them) stays out of the memo table and
   counts as changed; a dead entry (of a node no longer in the tree) is dropped.

A suspect demanded by a recomputation before its turn (a new dependency) is computed then,
from correct inputs (step 1), and at its turn only compared. Recomputations record into the
recorder as any evaluation does (the caller runs this inside `resumed(recorder)`).
"""

from __future__ import annotations

import heapq
import itertools
import sys
from collections.abc import Iterable, Mapping
from typing import Any

import attrs

from rdsl.aspects import Attribute, Recorder
from rdsl.ast_spec.node import Node

Entry = tuple[Any, Any]
_ABSENT: Any = object()
_DEBUG: list[Entry] | None = None


@attrs.frozen
class Outcome:
    """What one re-evaluation did: how many memoised values it took out, how many of them it
    recomputed, and how many came out different (or could not be recomputed by name)."""

    taken: int
    recomputed: int
    changed: int


def _same(new: Any, old: Any) -> bool:
    if new is old:
        return True
    try:
        return bool(new == old)
    except Exception:  # noqa: BLE001 - an incomparable value (an array) counts as changed
        return False


def _demand(attributes: Mapping[str, Attribute], entry: Entry,
            previous: Any) -> tuple[bool, Any]:
    """(True, value) after demanding `entry` again, or (False, None) when it has no
    attribute by that name (a survey or a survey part). A recomputed NTA whose tree equals
    the `previous` one keeps the previous tree (its nodes are what the readers of the old
    value hold, with their memoised values): a new copy of the same tree is no change."""
    node, key = entry
    if isinstance(key, tuple):
        name, count = key[0], (len(key) - 1) // 2
        args = key[1:1 + count]
    else:
        name, args = key, ()
    attribute = attributes.get(name)
    if attribute is None:
        return False, None
    value = attribute.accessor(node, *args)
    if attribute.kind == "nta" and isinstance(value, Node) and isinstance(previous, Node) \
            and value is not previous and value.tree_equal(previous):
        node._cache[key] = value = previous
    return True, value


def reevaluate(recorder: Recorder, attributes: Mapping[str, Attribute],
               seeds: Iterable[Entry], dead: Iterable[Entry] = ()) -> Outcome:
    """Bring the memo tables up to date after an edit (module docs): `seeds` are the
    entries that read the edited part directly and must be recomputed, `dead` the entries
    of nodes no longer in the tree. Run it inside `resumed(recorder)`."""
    recorder.index()
    readers, finished = recorder.readers, recorder.finished
    start = recorder.ended
    old: dict[Entry, Any] = {}
    taken_at: dict[Entry, int] = {}
    pending: set[Entry] = set()
    heap: list[tuple[int, int, Entry]] = []
    ticks = itertools.count()

    def take(entry: Entry) -> None:
        """Take `entry`'s value out of its memo table (kept in `old` to compare) and
        schedule it for its turn."""
        if entry in pending:
            return
        pending.add(entry)
        cache = entry[0]._cache
        if cache is not None:
            value = cache.pop(entry[1], _ABSENT)
            if value is not _ABSENT:
                old.setdefault(entry, value)
        taken_at[entry] = recorder.ended
        heapq.heappush(heap, (finished.get(entry, sys.maxsize), next(ticks), entry))

    dead = set(dead)
    for entry in dead:
        cache = entry[0]._cache
        if cache is not None:
            cache.pop(entry[1], None)
        finished.pop(entry, None)
    for entry in dead:
        for reader in readers.pop(entry, ()):
            if reader not in dead:
                take(reader)
    for entry in set(seeds) - dead:
        take(entry)
    changed: list[Entry] = []
    recomputed = 0
    while True:
        while heap:
            entry = heapq.heappop(heap)[2]
            pending.discard(entry)
            node, key = entry
            previous = old.pop(entry, _ABSENT)
            cache = node._cache
            if cache is not None and key in cache:  # demanded by a recomputation already
                value, demanded = cache[key], True
            elif previous is _ABSENT:  # nothing memoised to recompute
                value, demanded = None, False
            else:
                demanded, value = _demand(attributes, entry, previous)
                recomputed += demanded
                recorder.index()  # its runs numbered now: `taken_at` compares with them
            if demanded and previous is not _ABSENT and _same(value, previous):
                continue
            if not demanded:
                finished.pop(entry, None)  # not memoised: a reader's demand computes it
            changed.append(entry)
            if _DEBUG is not None:
                _DEBUG.append(entry)
            for reader in readers.get(entry, ()):
                take(reader)
        # A value computed during the pass may have read an entry that had not had its
        # turn yet and then changed (a dependency the old run did not have): such a
        # reader ran after the pass began and before the entry was taken out.
        recorder.index()
        late = {reader for entry in changed for reader in readers.get(entry, ())
                if start <= finished.get(reader, -1) < taken_at.get(entry, start)}
        if not late:
            break
        for reader in late:
            take(reader)
    for entry in dead:
        finished.pop(entry, None)
    return Outcome(len(taken_at), recomputed, len(changed))
