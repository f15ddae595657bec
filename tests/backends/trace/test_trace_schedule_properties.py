"""The A9 rules checked against a brute-force oracle written straight from docs/language.md A9."""

from __future__ import annotations

from hypothesis import given, settings
from hypothesis import strategies as st

from rdsl.backends.trace.schedule import Placement, ScheduleState, place_motion, place_sync
from tests.backends.trace_builders import COMPONENT_JOINTS, COMPONENTS

Op = tuple[str, tuple[str, ...], float]  # ("move", (component,), duration) | ("sync", names, 0)

ops = st.lists(
    st.one_of(
        st.tuples(st.just("move"), st.tuples(st.sampled_from(COMPONENTS)),
                  st.integers(0, 6).map(lambda k: k / 2)),
        st.tuples(st.just("sync"),
                  st.lists(st.sampled_from(COMPONENTS), min_size=1, max_size=3, unique=True)
                  .map(tuple), st.just(0.0)),
    ),
    max_size=25,
)


def oracle(program: list[Op]) -> tuple[list[tuple[float, float]], list[float]]:
    """Start/end per motion and release time per sync, from the definitions (quadratic)."""
    motions: list[tuple[str, float, float]] = []  # (component, start, end)
    issued_before_sync: list[tuple[tuple[str, ...], int]] = []  # (names, motions issued before)
    sync_times: list[float] = []
    for kind, names, duration in program:
        if kind == "sync":
            covered = [e for c, _, e in motions if c in names]
            sync_times.append(max(covered, default=0.0))
            issued_before_sync.append((names, len(motions)))
            continue
        (component,) = names
        joints = set(COMPONENT_JOINTS[component])
        ends = [e for c, _, e in motions if joints & set(COMPONENT_JOINTS[c])]
        for sync_names, count in issued_before_sync:
            if component in sync_names:
                ends += [e for c, _, e in motions[:count] if c in sync_names]
        start = max(ends, default=0.0)
        motions.append((component, start, start + duration))
    return [(s, e) for _, s, e in motions], sync_times


@settings(max_examples=300, deadline=None)
@given(ops)
def test_schedule_matches_the_a9_oracle(program: list[Op]) -> None:
    state = ScheduleState()
    placed: list[Placement] = []
    sync_times: list[float] = []
    for kind, names, duration in program:
        if kind == "sync":
            time, state = place_sync(state, names)
            sync_times.append(time)
        else:
            placement, state = place_motion(state, len(placed), names[0],
                                            COMPONENT_JOINTS[names[0]], duration)
            placed.append(placement)
    expected_motions, expected_syncs = oracle(program)
    assert [(p.start, p.end) for p in placed] == expected_motions
    assert sync_times == expected_syncs
    for p in placed:
        # `after` names only earlier motions, and the start is exactly the last of their ends
        assert all(a < p.id for a in p.after)
        assert p.start == max((placed[a].end for a in p.after), default=0.0)


@settings(max_examples=200, deadline=None)
@given(ops)
def test_motions_on_shared_joints_never_overlap_in_time(program: list[Op]) -> None:
    state = ScheduleState()
    placed: list[tuple[str, Placement]] = []
    for kind, names, duration in program:
        if kind == "sync":
            _, state = place_sync(state, names)
        else:
            p, state = place_motion(state, len(placed), names[0], COMPONENT_JOINTS[names[0]],
                                    duration)
            placed.append((names[0], p))
    for i, (ci, pi) in enumerate(placed):
        for cj, pj in placed[:i]:
            if set(COMPONENT_JOINTS[ci]) & set(COMPONENT_JOINTS[cj]):
                assert pi.start >= pj.end  # later in program order, so strictly after
