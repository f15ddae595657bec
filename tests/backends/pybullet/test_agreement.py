"""The simulator agrees with the trace model (the reference semantics) on the 13 programs of
examples/stenmark/: the same grasps, releases and contacts in the same order with the same
objects, every object's end position within 1 cm, and the same printed lines (numbers, which
may print measured values, within 0.02: 2 cm or 0.02 degree).

The nine programs that agree run with the default `--on-collision stop`: they are
collision-free in the simulator (B5; the trace model checks no collisions), so a collision
fails the test. The four flap programs run with `warn`: a hinge-less flap let go falls onto
the open fingers, and a finger pinching a flap folded flat lies in the parcel's top (see
docs/decisions.md, "Stenmark's programs in the simulator").

Four programs disagree for a physical reason the trace model leaves out, and the test says
exactly how (it fails once they agree, or disagree otherwise): their parcel flaps are 3 mm
cards with no hinge, which gravity topples once they are let go half-way, and the open hand,
not a point, touches a standing flap first."""

from __future__ import annotations

import re
from functools import cache
from pathlib import Path

import numpy as np
import pytest

from rdsl.backends.registry import RunOptions
from rdsl.backends.trace_format import Trace
from rdsl.running import run_file
from tests.robot_models import model

FOLDER = Path(__file__).resolve().parents[3] / "examples" / "stenmark"
AGREE = ("bagge", "exp", "flavius", "give", "maxSkill", "paket", "presen", "WorkspaceMajLego",
         "WorkspaceMajUseMe")
DISAGREE = {  # why: hinge-less 3 mm flaps, which the trace model (no gravity) keeps standing
    "paket1": "the flap let go lying on the parcel slides off, and the open hand (not a point) "
              "brushes the standing flaps",
    "sidefold1": "the flap let go at 45 degrees falls (no hinge): the next grasp finds nothing",
    "sidefold2": "the flap let go half-way falls (no hinge); the hand pushes the parcel",
    "sidefold3": "the flap let go half-way falls (no hinge); the hand pushes the parcel",
}
WORLD = ("grasp", "release", "contact", "no-contact")
NUMBER = re.compile(r"-?\d+(?:\.\d+)?(?:e[-+]?\d+)?")


@cache
def traces(name: str) -> tuple[Trace, Trace]:
    path, yumi = FOLDER / f"{name}.rdsl", model("yumi")
    reference = run_file(path, yumi, "trace", RunOptions(time_model="model"))
    options = RunOptions() if name in AGREE else RunOptions(on_collision="warn")
    simulated = run_file(path, yumi, "pybullet", options)
    assert not reference.failed and not simulated.failed, simulated.diagnostics
    assert reference.trace is not None and simulated.trace is not None
    return reference.trace, simulated.trace


def world(trace: Trace) -> list[tuple[str, str | None, str | None]]:
    return [(e.kind, e.component, e.object) for e in trace.events if e.kind in WORLD]


def printed(trace: Trace) -> list[tuple[str, list[float]]]:
    """Each printed line as its text with the numbers taken out, and the numbers."""
    texts = [e.text or "" for e in trace.events if e.kind == "print"]
    return [(NUMBER.sub("#", t), [float(v) for v in NUMBER.findall(t)]) for t in texts]


def disagreement(name: str) -> str | None:
    """What differs between the two runs of a program: "world" (the grasps, releases and
    contacts), "positions" (an object's end position by more than 1 cm), "prints", or
    None when they agree."""
    reference, simulated = traces(name)
    if world(simulated) != world(reference):
        return "world"
    for a, b in zip(reference.objects, simulated.objects, strict=True):
        assert a.name == b.name
        if float(np.linalg.norm(np.subtract(a.final_pose[:3], b.final_pose[:3]))) > 0.01:
            return "positions"
    lines_a, lines_b = printed(reference), printed(simulated)
    if [t for t, _ in lines_a] != [t for t, _ in lines_b] or not all(
            len(xs) == len(ys) and np.allclose(xs, ys, atol=0.02, rtol=0)
            for (_, xs), (_, ys) in zip(lines_a, lines_b, strict=True)):
        return "prints"
    return None


def explain(name: str) -> str:
    reference, simulated = traces(name)
    moved = {a.name: round(float(np.linalg.norm(np.subtract(a.final_pose[:3],
                                                            b.final_pose[:3]))), 4)
             for a, b in zip(reference.objects, simulated.objects, strict=True)}
    return (f"world: {world(reference)} vs {world(simulated)}; end positions apart (m): "
            f"{moved}; prints: {printed(reference)} vs {printed(simulated)}")


@pytest.mark.parametrize("name", AGREE)
def test_the_simulator_agrees_with_the_trace_model(name: str) -> None:
    assert disagreement(name) is None, explain(name)


@pytest.mark.parametrize("name", sorted(DISAGREE))
def test_the_flap_programs_disagree_for_a_physical_reason(name: str) -> None:
    """Not a wish: the simulation does not keep a hinge-less flap where the trace model
    does (see DISAGREE); which of the three checks fails first depends on how it falls."""
    assert disagreement(name) in ("world", "positions"), (DISAGREE[name], explain(name))


def test_every_program_is_compared() -> None:
    programs = {p.stem for p in FOLDER.glob("*.rdsl")}
    assert programs == set(AGREE) | set(DISAGREE)
