"""The scheduling rules of docs/language.md A9 as pure functions over an immutable state.

A motion of component C on joints J may start when
- every earlier motion whose joints overlap J has ended (the last motion on each joint of J;
  earlier ones ended before it), and the previous motion of C itself has ended;
- every motion covered by a `sync` barrier that names C and was issued since C's previous
  motion has ended (a sync covers, for each component it names, that component's motions
  issued before it: their last one is the one that matters);
- the program has issued it (`not_before`: the program clock when it was issued, B6; always 0
  in Part A, where nothing waits).
Those motions are its `after` list (docs/design.md trace format); it starts at the latest of their
ends and ends `duration` later. A sync releases when the motions it covers have ended.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping

import attrs

Done = tuple[int, float]
"""A scheduled motion as the rules need it: (motion id, end time in seconds)."""


@attrs.frozen
class Placement:
    """Where a motion landed: `after` are the ids it waited for, sorted."""

    id: int
    start: float
    end: float
    after: tuple[int, ...]


@attrs.frozen
class ScheduleState:
    """What later motions can wait for. Never mutated: each step returns a new state."""

    last_on_joint: Mapping[str, Done] = attrs.field(factory=dict)
    last_of_component: Mapping[str, Done] = attrs.field(factory=dict)
    barrier: Mapping[str, Mapping[str, Done]] = attrs.field(factory=dict)
    """Per component C: the motions C's next motion must wait for because of syncs, as the
    latest covered motion per covered component (an earlier one of the same component ended
    before it, so the state stays bounded however many syncs run)."""


def _latest(done: Iterable[Done], default: float) -> float:
    return max([default, *(end for _, end in done)])  # `default` is a lower bound (not_before)


def waits_for(state: ScheduleState, component: str, joints: Iterable[str]) -> frozenset[Done]:
    """Every motion a new motion of `component` on `joints` must wait for (its `after`)."""
    names = tuple(joints)
    found = {state.last_on_joint[j] for j in names if j in state.last_on_joint}
    if not names and component in state.last_of_component:  # a component without joints
        found.add(state.last_of_component[component])
    found.update(state.barrier.get(component, {}).values())
    return frozenset(found)


def place_motion(
    state: ScheduleState,
    motion_id: int,
    component: str,
    joints: tuple[str, ...],
    duration: float,
    not_before: float = 0.0,
) -> tuple[Placement, ScheduleState]:
    """Schedule one motion (issued in program order); return it and the new state."""
    if not (duration >= 0.0 and duration != float("inf")):
        raise ValueError(f"a motion duration must be finite and >= 0, got {duration}")
    after = waits_for(state, component, joints)
    start = _latest(after, not_before)
    placement = Placement(motion_id, start, start + duration, tuple(sorted(i for i, _ in after)))
    done: Done = (motion_id, placement.end)
    barrier = {c: b for c, b in state.barrier.items() if c != component}
    new_state = ScheduleState(
        last_on_joint={**state.last_on_joint, **{j: done for j in joints}},
        last_of_component={**state.last_of_component, component: done},
        barrier=barrier,
    )
    return placement, new_state


def earliest_start(state: ScheduleState, component: str, joints: Iterable[str],
                   not_before: float = 0.0) -> float:
    """When a motion of `component` on `joints` issued now could start at the earliest."""
    return _latest(waits_for(state, component, joints), not_before)


def finished(state: ScheduleState, component: str, joints: Iterable[str]) -> float:
    """When every motion queued so far on `component` or on its joints has ended (what a
    getter waits for, B6; the motions a sync makes its next motion wait for do not count)."""
    names = tuple(joints)
    done = [state.last_on_joint[j] for j in names if j in state.last_on_joint]
    if component in state.last_of_component:
        done.append(state.last_of_component[component])
    return _latest(done, 0.0)


def all_finished(state: ScheduleState) -> float:
    """When every motion queued so far has ended (what `locate` waits for, B5)."""
    return _latest([*state.last_of_component.values(), *state.last_on_joint.values()], 0.0)


def place_sync(
    state: ScheduleState, components: Iterable[str], not_before: float = 0.0,
    after: Iterable[str] | None = None,
) -> tuple[float, ScheduleState]:
    """A `sync` barrier over `components`: its release time and the new state.

    `after` (B4, `sync [A B] after [C D]`) names the components whose earlier motions the
    later motions of `components` wait for; None: `components` themselves (A9)."""
    names = tuple(components)
    waited = names if after is None else tuple(after)
    covered = {c: state.last_of_component[c] for c in waited if c in state.last_of_component}
    barrier = dict(state.barrier)
    for c in names:
        barrier[c] = {**barrier.get(c, {}), **covered}
    return _latest(covered.values(), not_before), attrs.evolve(state, barrier=barrier)
