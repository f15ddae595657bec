"""`build --backend pybullet -o DIR`: three files, written only where it may write."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
from PIL import Image

from rdsl.backends.errors import RunError
from rdsl.backends.pybullet.build import MARKER, BuildDirectoryError, build_pybullet
from rdsl.backends.registry import RunOptions
from rdsl.backends.trace_format import read_trace
from rdsl.ir import program as ir
from rdsl.robots.model import RobotModel
from tests.backends.programs import Builder, cv, jv


def short_program(model: RobotModel, reachable: bool = True) -> ir.Program:
    b = Builder(model)
    target = (0.40, 0.20, 0.22, 180, 0, 90) if reachable else (0.2, 0.9, 0.1, 180, 0, 90)
    return b.program(b.state("left_gripper", "open", 2), b.move("left_arm", cv(*target), 3))


def test_build_writes_trace_timeline_and_final_image(yumi: RobotModel, tmp_path: Path) -> None:
    out = tmp_path / "out" / "sim"
    result = build_pybullet(short_program(yumi), yumi, out, RunOptions())
    assert sorted(p.name for p in out.iterdir()) == [MARKER, "final.png", "timeline.svg",
                                                     "trace.json"]
    trace = read_trace(out / "trace.json")
    assert trace == result.trace and trace.time_model == "physics"
    assert "<svg" in (out / "timeline.svg").read_text()
    with Image.open(out / "final.png") as image:
        assert image.format == "PNG" and image.size == (640, 480)
    assert not [p for p in out.iterdir() if p.name.startswith(".trace")]  # no temporaries
    # its own directory may be built again
    build_pybullet(short_program(yumi), yumi, out, RunOptions())


def test_build_refuses_a_directory_it_did_not_create(yumi: RobotModel, tmp_path: Path) -> None:
    foreign = tmp_path / "mine"
    foreign.mkdir()
    (foreign / "notes.txt").write_text("keep me")
    with pytest.raises(BuildDirectoryError, match="not empty"):
        build_pybullet(short_program(yumi), yumi, foreign, RunOptions())
    assert sorted(p.name for p in foreign.iterdir()) == ["notes.txt"]
    build_pybullet(short_program(yumi), yumi, foreign, RunOptions(),
                   force=True)
    assert (foreign / "notes.txt").read_text() == "keep me"
    assert (foreign / "trace.json").is_file()
    a_file = tmp_path / "file"
    a_file.write_text("x")
    with pytest.raises(NotADirectoryError, match="not a directory"):
        build_pybullet(short_program(yumi), yumi, a_file, RunOptions())


def test_a_run_time_error_still_writes_the_run_so_far(yumi: RobotModel, tmp_path: Path) -> None:
    out = tmp_path / "failed"
    with pytest.raises(RunError):
        build_pybullet(short_program(yumi, reachable=False), yumi, out,
                       RunOptions())
    data = json.loads((out / "trace.json").read_text())
    assert [m["line"] for m in data["motions"]] == [2]
    assert (out / "timeline.svg").is_file() and (out / "final.png").is_file()


def test_a_collision_stop_still_writes_all_three_files(yumi: RobotModel, tmp_path: Path) -> None:
    b = Builder(yumi)
    crossing = b.program(b.move("left_arm", jv(-80, -130, 135, 30, 0, 40, 0), 3),
                         b.move("right_arm", jv(80, -130, -135, 30, 0, 40, 0), 4))
    out = tmp_path / "stopped"
    with pytest.raises(RunError) as caught:
        build_pybullet(crossing, yumi, out, RunOptions(on_collision="stop"))
    assert caught.value.diagnostic.code == "collision"
    trace = read_trace(out / "trace.json")
    assert any(e.kind == "collision" for e in trace.events)
    assert all((out / name).is_file() for name in ("timeline.svg", "final.png"))
