"""`build_cpp` and the output directory: never overwrite a foreign directory unless forced,
replace rdsl's own atomically, and leave the old directory intact when a build fails."""

from __future__ import annotations

from pathlib import Path

import pytest

from rdsl.backends.cpp import MARKER, build_cpp
from rdsl.ir import program as ir
from rdsl.robots.model import RobotModel
from tests.backends.trace_builders import cv, move, program

PROGRAM = program(move("left_arm", cv(0.4, 0.2, 0.25, 180, 0, 90), 1))


def test_writes_the_package_layout(yumi: RobotModel, tmp_path: Path) -> None:
    out = tmp_path / "pkg"
    build_cpp(PROGRAM, yumi, out)
    assert (out / MARKER).is_file()
    for name in ("package.xml", "CMakeLists.txt", "src/test.cpp", "src/main.cpp",
                 "config/controllers.yaml", "include/rdsl_runtime/program.hpp",
                 "include/rdsl_runtime/runtime.hpp", "include/rdsl_runtime/moveit_executor.hpp",
                 "include/rdsl_runtime/trace_executor.hpp"):
        assert (out / name).is_file(), name
    assert not [p for p in tmp_path.iterdir() if p.name != "pkg"], "no temporary left behind"


def test_refuses_a_foreign_non_empty_directory(yumi: RobotModel, tmp_path: Path) -> None:
    out = tmp_path / "mine"
    out.mkdir()
    (out / "notes.txt").write_text("my work")
    with pytest.raises(FileExistsError, match="not created by rdsl"):
        build_cpp(PROGRAM, yumi, out)
    assert [p.name for p in out.iterdir()] == ["notes.txt"]


def test_force_replaces_a_foreign_directory(yumi: RobotModel, tmp_path: Path) -> None:
    out = tmp_path / "mine"
    out.mkdir()
    (out / "notes.txt").write_text("my work")
    build_cpp(PROGRAM, yumi, out, force=True)
    assert (out / MARKER).is_file() and not (out / "notes.txt").exists()


def test_an_empty_directory_and_its_own_output_are_reused(yumi: RobotModel,
                                                         tmp_path: Path) -> None:
    out = tmp_path / "empty"
    out.mkdir()
    build_cpp(PROGRAM, yumi, out, executor="trace")
    first = (out / "CMakeLists.txt").read_text()
    build_cpp(PROGRAM, yumi, out)  # rdsl's own directory: replaced without --force
    assert (out / "CMakeLists.txt").read_text() != first  # now the MoveIt package
    assert "ament_package()" in (out / "CMakeLists.txt").read_text()


def test_refuses_a_file(yumi: RobotModel, tmp_path: Path) -> None:
    out = tmp_path / "file"
    out.write_text("x")
    with pytest.raises(NotADirectoryError):
        build_cpp(PROGRAM, yumi, out, force=True)
    assert out.read_text() == "x"


def test_a_failed_build_leaves_the_old_directory_intact(yumi: RobotModel,
                                                        tmp_path: Path) -> None:
    out = tmp_path / "pkg"
    build_cpp(PROGRAM, yumi, out, executor="trace")
    before = {p.relative_to(out): p.read_bytes() for p in out.rglob("*") if p.is_file()}
    with pytest.raises(ValueError, match="unknown executor"):
        build_cpp(PROGRAM, yumi, out, executor="ros1")
    no_joints: dict[str, tuple[str, ...]] = None  # type: ignore[assignment]
    broken = ir.Program("test.rdsl", "yumi", PROGRAM.components, no_joints, {}, PROGRAM.body)
    with pytest.raises(AttributeError):
        build_cpp(broken, yumi, out)
    after = {p.relative_to(out): p.read_bytes() for p in out.rglob("*") if p.is_file()}
    assert after == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["pkg"]


def test_a_program_called_main_does_not_replace_the_executor_main(yumi: RobotModel,
                                                                  tmp_path: Path) -> None:
    main = ir.Program("dir/main.rdsl", "yumi", PROGRAM.components, PROGRAM.component_joints,
                      {}, PROGRAM.body)
    build_cpp(main, yumi, tmp_path / "pkg", executor="trace")
    sources = sorted(p.name for p in (tmp_path / "pkg" / "src").iterdir())
    assert sources == ["main.cpp", "main_program.cpp"]
    assert "int main(" in (tmp_path / "pkg" / "src" / "main.cpp").read_text()
    assert "src/main_program.cpp src/main.cpp" in (tmp_path / "pkg" / "CMakeLists.txt").read_text()
