"""Every program in examples/ runs in PyBullet through `rdsl.running.run_file`, reaching every
target within 1 mm and 0.5 degree, in about the planned time."""

from __future__ import annotations

from pathlib import Path

import pytest
from PIL import Image

from rdsl.backends.registry import RunOptions
from rdsl.backends.trace_format import Trace, read_trace
from rdsl.running import run_file
from tests.backends.programs import (
    assert_accurate,
    assert_dependencies_respected,
    critical_path,
)
from tests.robot_models import model

EXAMPLES = sorted((Path(__file__).resolve().parents[3] / "examples").glob("*.rdsl"))


def robot_of(path: Path) -> str:
    return "panda" if path.read_text().startswith("// robot: panda") else "yumi"


def run_example(path: Path) -> Trace:
    outcome = run_file(path, model(robot_of(path)), "pybullet", RunOptions())
    errors = [d for d in outcome.diagnostics if d.severity.value == "error"]
    assert not outcome.failed and not errors, errors
    assert outcome.trace is not None
    return outcome.trace


@pytest.mark.parametrize("path", EXAMPLES, ids=[p.name for p in EXAMPLES])
def test_example_runs_accurately_in_about_the_planned_time(path: Path) -> None:
    trace = run_example(path)
    assert trace.time_model == "physics" and trace.motions
    assert assert_accurate(trace) > 0
    assert_dependencies_respected(trace)
    path_time = critical_path(trace)
    assert abs(trace.makespan - path_time) <= 0.05 * path_time, (trace.makespan, path_time)


def test_the_handover_moves_both_arms_at_the_same_time() -> None:
    trace = run_example(next(p for p in EXAMPLES if p.name == "handover.rdsl"))
    left = [m for m in trace.motions if m.component == "left_arm"]
    right = [m for m in trace.motions if m.component == "right_arm"]
    overlaps = [min(a.end, b.end) - max(a.start, b.start) for a in left for b in right]
    assert sum(o for o in overlaps if o > 0) > 2.0  # seconds with both arms moving


def test_rdsl_run_records_the_language_tour(tmp_path: Path) -> None:
    from rdsl.cli import main

    tour = next(p for p in EXAMPLES if p.name == "language_tour.rdsl")
    trace_path, gif = tmp_path / "trace.json", tmp_path / "tour.gif"
    code = main(["run", str(tour), "--trace", str(trace_path), "--record", str(gif)])
    assert code == 0
    trace = read_trace(trace_path)
    assert trace.time_model == "physics" and trace.makespan > 1.0
    with Image.open(gif) as image:
        assert int(getattr(image, "n_frames", 1)) >= 10


def test_rdsl_build_pybullet_writes_its_directory_and_refuses_a_foreign_one(
        tmp_path: Path) -> None:
    from rdsl.cli import main

    tour = str(next(p for p in EXAMPLES if p.name == "language_tour.rdsl"))
    out = tmp_path / "build"
    assert main(["build", tour, "--backend", "pybullet", "-o", str(out)]) == 0
    assert {"trace.json", "timeline.svg", "final.png"} <= {p.name for p in out.iterdir()}
    assert read_trace(out / "trace.json").time_model == "physics"
    foreign = tmp_path / "mine"
    foreign.mkdir()
    (foreign / "keep.txt").write_text("mine")
    assert main(["build", tour, "--backend", "pybullet", "-o", str(foreign)]) == 2
    assert [p.name for p in foreign.iterdir()] == ["keep.txt"]
