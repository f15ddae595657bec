"""`build --backend pybullet -o DIR`: three files, written only where it may write; a rebuild
rewrites only them and never loses a file of the user's."""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

import pytest
from PIL import Image

from rdsl.backends.cpp import build_cpp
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


def listed(out: Path) -> dict[str, str]:
    data = json.loads((out / MARKER).read_text())
    assert data["format"] == 2 and data["backend"] == "pybullet" and "pending" not in data
    files: dict[str, str] = data["files"]
    return files


def test_a_rebuild_keeps_the_users_files_and_lists_its_own(yumi: RobotModel,
                                                           tmp_path: Path) -> None:
    out = tmp_path / "sim"
    build_pybullet(short_program(yumi), yumi, out, RunOptions())
    assert listed(out) == {name: hashlib.sha256((out / name).read_bytes()).hexdigest()
                           for name in ("trace.json", "timeline.svg", "final.png")}
    (out / "NOTES.md").write_text("what I saw")
    (out / "build").mkdir()
    (out / "build" / "frame.png").write_bytes(b"mine")
    build_pybullet(short_program(yumi), yumi, out, RunOptions())
    assert (out / "NOTES.md").read_text() == "what I saw"
    assert (out / "build" / "frame.png").read_bytes() == b"mine"
    assert set(listed(out)) == {"trace.json", "timeline.svg", "final.png"}


def test_an_edited_output_is_refused_before_the_run_unless_forced(yumi: RobotModel,
                                                                   tmp_path: Path) -> None:
    out = tmp_path / "sim"
    build_pybullet(short_program(yumi), yumi, out, RunOptions())
    edited = out / "timeline.svg"
    edited.write_text("<svg><!-- annotated by me --></svg>")
    trace_before = (out / "trace.json").read_bytes()
    with pytest.raises(BuildDirectoryError) as refused:
        build_pybullet(short_program(yumi), yumi, out, RunOptions())
    assert f"{edited} (generated by rdsl and edited since)" in str(refused.value)
    assert edited.read_text() == "<svg><!-- annotated by me --></svg>"
    assert (out / "trace.json").read_bytes() == trace_before
    build_pybullet(short_program(yumi), yumi, out, RunOptions(), force=True)
    assert "annotated by me" not in edited.read_text()
    assert listed(out)["timeline.svg"] == hashlib.sha256(edited.read_bytes()).hexdigest()


def test_files_of_an_earlier_cpp_build_are_removed_only_if_unmodified(
        yumi: RobotModel, tmp_path: Path) -> None:
    """Stale generated files: a C++ package built into DIR, then a simulation record."""
    out = tmp_path / "both"
    program = short_program(yumi)
    build_cpp(program, yumi, out, executor="trace")
    stem = next(p.name for p in (out / "src").iterdir() if p.name != "main.cpp")
    (out / "src" / "main.cpp").write_text("// my own main\n")
    (out / "NOTES.md").write_text("notes")
    build_pybullet(program, yumi, out, RunOptions())
    assert (out / "src" / "main.cpp").read_text() == "// my own main\n"  # edited: kept
    assert not (out / "src" / stem).exists() and not (out / "include").exists()
    assert not (out / "CMakeLists.txt").exists() and (out / "NOTES.md").read_text() == "notes"
    assert set(listed(out)) == {"trace.json", "timeline.svg", "final.png"}


def test_an_old_marker_refuses_to_overwrite_outputs_it_cannot_vouch_for(
        yumi: RobotModel, tmp_path: Path) -> None:
    out = tmp_path / "sim"
    out.mkdir()
    (out / MARKER).write_text("This directory was generated by rdsl (rdsl build --backend "
                              "pybullet); rdsl may replace it.\n")
    (out / "trace.json").write_text("{}")
    (out / "NOTES.md").write_text("notes")
    with pytest.raises(BuildDirectoryError, match="trace.json .the directory was written by "
                       "an older rdsl"):
        build_pybullet(short_program(yumi), yumi, out, RunOptions())
    assert (out / "trace.json").read_text() == "{}"
    build_pybullet(short_program(yumi), yumi, out, RunOptions(), force=True)
    assert read_trace(out / "trace.json").time_model == "physics"
    assert (out / "NOTES.md").read_text() == "notes"
