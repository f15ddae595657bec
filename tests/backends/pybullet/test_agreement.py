"""The simulator agrees with the trace model (the reference semantics) on the 13 programs of
examples/stenmark/: the same grasps, releases and contacts in the same order with the same
objects, every object's end position within 1 cm, and the same printed lines (numbers, which
may print measured values, within 0.02: 2 cm or 0.02 degree).

All thirteen run with the default `--on-collision stop`: they are collision-free in the
simulator (B5; the trace model checks no collisions), so a collision fails the test. The
flap programs (paket1, sidefold1-3) hold a hinge-less 3 mm flap until it lies (nearly) flat,
and a finger pinching it there, in the parcel's top, is part of the grasp (see
docs/decisions.md, "Flaps in the simulator")."""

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
AGREE = ("bagge", "exp", "flavius", "give", "maxSkill", "paket", "paket1", "presen",
         "sidefold1", "sidefold2", "sidefold3", "WorkspaceMajLego", "WorkspaceMajUseMe")
WORLD = ("grasp", "release", "contact", "no-contact")
NUMBER = re.compile(r"-?\d+(?:\.\d+)?(?:e[-+]?\d+)?")


@cache
def traces(name: str) -> tuple[Trace, Trace]:
    path, yumi = FOLDER / f"{name}.rdsl", model("yumi")
    reference = run_file(path, yumi, "trace", RunOptions(time_model="model"))
    simulated = run_file(path, yumi, "pybullet", RunOptions())  # on_collision="stop"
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


def test_every_program_is_compared() -> None:
    programs = {p.stem for p in FOLDER.glob("*.rdsl")}
    assert programs == set(AGREE)
