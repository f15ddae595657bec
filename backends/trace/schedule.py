"""The scheduling rules of docs/language.md A9 as pure functions over an immutable state.

A motion of component C on joints J may start when
- every earlier motion whose joints overlap J has ended (the last motion on each joint of J;
  earlier ones ended before it), and the previous motion of C itself has ended;
- every motion covered by a `sync` barrier that names C and was issued since C's previous
  motion has ended (a sync covers, for each component it names, that component's motions
  issued before it: their last one is the one that matters);
- the program has issued it (`not_before`: always 0 in Part A, where issuing never waits; Part
  B's getters will advance it).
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
    return max((end for _, end in done), default=default)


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


def place_sync(
    state: ScheduleState, components: Iterable[str], not_before: float = 0.0
) -> tuple[float, ScheduleState]:
    """A `sync` barrier over `components`: its release time and the new state."""
    names = tuple(components)
    covered = {c: state.last_of_component[c] for c in names if c in state.last_of_component}
    barrier = dict(state.barrier)
    for c in names:
        barrier[c] = {**barrier.get(c, {}), **covered}
    return _latest(covered.values(), not_before), attrs.evolve(state, barrier=barrier)
