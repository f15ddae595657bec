"""Re-evaluation with cut-off: after an edit, recompute what the edit may have changed and
stop wherever a recomputed value comes out equal to the old one.

`Recorder.invalidate` flushes transitively: every value that read a flushed one goes too.
After a statement is spliced into the program's list that is most of the tree: nearly every
value reads, through a few steps, the scope of the globals, and the scope changes with every
statement added (the positions of the declarations after it). Yet almost nothing else does:
a lookup of `x` still finds the same declaration. `reevaluate` is a change propagation with
cut-off (the "early cut-off" of build systems and of Salsa):

- The `seeds` (the entries that read what the edit changed directly) are taken out of their
  memo tables and scheduled; so are the readers of the `dead` entries (of removed nodes).
- Scheduled entries get their turn in the order their recorded runs ended
  (`Recorder.finished`: a run ends after everything it read, so an entry comes after the
  entries it read). At its turn an entry is demanded again; if the value equals the old
  one (`==`; an incomparable value counts as different; an NTA whose new tree equals the
  old keeps the old tree, which its readers hold), nothing more happens. Otherwise its
  recorded readers are taken out and scheduled in turn. An entry that cannot be demanded
  by name (a collection's survey or survey part) stays out of its memo table and counts as
  changed: its reader, the collection, demands it again.
- Values never scheduled stay memoised: they read nothing that changed.

A recomputation can read an entry it did not read before, or have its turn before an entry
it reads (the order is that of the runs recorded last, and a value recomputed equal keeps
its readers' places). When that entry is scheduled but
has not had its turn, it is out of its memo table and is computed afresh; when it is not
(yet) scheduled, its memoised value is read, and if a later turn finds that entry changed,
the reader read a stale value. After the pass the recorder's new edges tell: a reader that
ran after the pass began and before a changed entry was taken out is scheduled again, and
the pass repeats until there is none (each repeat runs the late reader after the change).
A recomputation that fails (a stale value led it into a removed subtree) leaves the entry
out of its memo table, counted as changed: it is computed again when it is next demanded.
Recomputations record into the recorder as any evaluation does (the caller runs this
inside `resumed(recorder)`).
"""

from __future__ import annotations

import heapq
import itertools
import sys
from collections.abc import Iterable, Mapping
from typing import Any

import attrs

from rdsl.aspects import Attribute, Recorder
from rdsl.aspects.memo import ABSENT, MISS, forget, locate, peek
from rdsl.ast_spec.node import Node

Entry = tuple[Any, Any]
_ABSENT: Any = object()

MAX_PASSES = 50
"""Passes after which `reevaluate` gives up (each pass runs late readers again; one or two
are the rule)."""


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
        for memo, place in locate(node, key):
            if peek(memo, place) is value:
                memo[place] = value = previous
    return True, value


def _held(entry: Entry) -> Any:
    """The value memoised for `entry` (the recorder's name of it), or `_ABSENT`."""
    for memo, place in locate(*entry):
        held = peek(memo, place)
        if held is not ABSENT and held is not MISS:
            return held
    return _ABSENT


def _take_out(entry: Entry) -> Any:
    """Empty `entry`'s places in its node's memo; the value it held, or `_ABSENT`."""
    value = _ABSENT
    for memo, place in locate(*entry):
        held = peek(memo, place)
        if forget(memo, place) and value is _ABSENT:
            value = held
    return value


def reevaluate(recorder: Recorder, attributes: Mapping[str, Attribute], root: Node,
               seeds: Iterable[Entry], dead: Iterable[Entry] = ()) -> Outcome:
    """Bring the memo tables of the tree `root` up to date after an edit (module docs):
    `seeds` are the entries that read the edited part directly and must be recomputed,
    `dead` the entries of nodes no longer in the tree (a scheduled entry of a node that is
    no longer under `root` counts as dead too: a value that read a stale one may have
    reached into a removed subtree). Run it inside `resumed(recorder)`."""
    recorder.index()
    readers, finished = recorder.readers, recorder.finished
    start = recorder.position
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
        value = _take_out(entry)
        if value is not _ABSENT:
            old.setdefault(entry, value)
        taken_at[entry] = recorder.position
        heapq.heappush(heap, (finished.get(entry, sys.maxsize), next(ticks), entry))

    dead = set(dead)
    for entry in dead:
        _take_out(entry)
        finished.pop(entry, None)
    for entry in dead:
        for reader in readers.pop(entry, ()):
            if reader not in dead:
                take(reader)
    for entry in set(seeds) - dead:
        take(entry)
    changed: list[Entry] = []
    recomputed = 0
    for _ in range(MAX_PASSES):
        while heap:
            entry = heapq.heappop(heap)[2]
            pending.discard(entry)
            node, key = entry
            previous = old.pop(entry, _ABSENT)
            held = _held(entry)
            if held is not _ABSENT:  # demanded by a recomputation already
                value, demanded = held, True
            elif previous is _ABSENT or node.root() is not root:  # nothing to recompute
                value, demanded = None, False
            else:
                try:
                    demanded, value = _demand(attributes, entry, previous)
                except Exception:  # noqa: BLE001 - it read a stale value (see below)
                    demanded, value = False, None  # left out: demanded again when needed
                recomputed += demanded
            if demanded and previous is not _ABSENT and _same(value, previous):
                continue
            if not demanded:
                finished.pop(entry, None)  # not memoised: a reader's demand computes it
            changed.append(entry)
            for reader in readers.get(entry, ()):
                take(reader)
        # A value computed during the pass may have read an entry that had not had its
        # turn yet and then changed (a dependency the old run did not have): it read it
        # before the entry was taken out. (The log is searched for reads of the changed
        # entries only; it is indexed later, after the diagnostics are out.)
        late = {reader for reader, entry, at in recorder.reads_since_index(set(changed))
                if taken_at.get(reader, start) <= at < taken_at.get(entry, start)}
        # (a read before the reader itself was last taken out belongs to a run whose value
        # is gone: the reader was computed again after it)
        if not late:
            break
        for reader in late:
            take(reader)
    else:  # the caller checks the text afresh (and logs this)
        raise RuntimeError(f"re-evaluation did not settle in {MAX_PASSES} passes")
    for entry in dead:
        finished.pop(entry, None)
    return Outcome(len(taken_at), recomputed, len(changed))
