"""`build_cpp` and the output directory: never overwrite a foreign directory unless forced;
in rdsl's own, rewrite only the generated files (the marker lists them with their hashes),
keep every file of the user's and `build/`, refuse to overwrite an edited generated file
unless forced, remove stale generated files; leave the directory intact when a build fails."""

from __future__ import annotations

import hashlib
import json
from pathlib import Path

import pytest

from rdsl.backends.cpp import MARKER, build_cpp
from rdsl.backends.output_files import OutputConflict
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


def test_force_writes_beside_a_foreign_directory_and_deletes_nothing(
        yumi: RobotModel, tmp_path: Path) -> None:
    out = tmp_path / "mine"
    (out / "src").mkdir(parents=True)
    (out / "notes.txt").write_text("my work")
    (out / "src" / "extra.cpp").write_text("// mine")
    (out / "CMakeLists.txt").write_text("# my own CMakeLists")
    build_cpp(PROGRAM, yumi, out, force=True)
    assert (out / "notes.txt").read_text() == "my work"
    assert (out / "src" / "extra.cpp").read_text() == "// mine"
    assert "ament_package()" in (out / "CMakeLists.txt").read_text()  # forced: overwritten
    listed = marker_files(out)
    assert "notes.txt" not in listed and "src/extra.cpp" not in listed
    build_cpp(PROGRAM, yumi, out)  # now rdsl's directory: no --force needed, nothing lost
    assert (out / "notes.txt").read_text() == "my work"
    assert (out / "src" / "extra.cpp").read_text() == "// mine"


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


def marker_files(out: Path) -> dict[str, str]:
    data = json.loads((out / MARKER).read_text())
    assert data["format"] == 2 and data["backend"] == "cpp" and "pending" not in data
    files: dict[str, str] = data["files"]
    return files


def snapshot(out: Path) -> dict[str, bytes]:
    return {str(p.relative_to(out)): p.read_bytes() for p in out.rglob("*") if p.is_file()}


def named(name: str) -> ir.Program:
    return ir.Program(f"dir/{name}.rdsl", "yumi", PROGRAM.components, PROGRAM.component_joints,
                      {}, PROGRAM.body)


def test_the_marker_lists_every_generated_file_with_its_hash(yumi: RobotModel,
                                                             tmp_path: Path) -> None:
    out = tmp_path / "pkg"
    build_cpp(PROGRAM, yumi, out, executor="trace")
    files = {p.relative_to(out).as_posix(): hashlib.sha256(p.read_bytes()).hexdigest()
             for p in out.rglob("*") if p.is_file() and p.name != MARKER}
    assert marker_files(out) == files and "src/test.cpp" in files


def test_a_rebuild_keeps_the_users_files_and_build_folder(yumi: RobotModel,
                                                          tmp_path: Path) -> None:
    out = tmp_path / "pkg"
    build_cpp(PROGRAM, yumi, out, executor="trace")
    (out / "NOTES.md").write_text("# my notes\n")
    (out / "src" / "extra.cpp").write_text("int extra() { return 1; }\n")
    (out / "build" / "CMakeFiles").mkdir(parents=True)
    (out / "build" / "rdsl_program").write_bytes(b"\x7fELF compiled")
    (out / "build" / "CMakeFiles" / "x.o").write_bytes(b"object")
    mine = {k: v for k, v in snapshot(out).items()
            if k in ("NOTES.md", "src/extra.cpp") or k.startswith("build/")}
    assert len(mine) == 4
    build_cpp(PROGRAM, yumi, out)  # the MoveIt package this time: other generated contents
    after = snapshot(out)
    assert {k: after[k] for k in mine} == mine
    assert "ament_package()" in (out / "CMakeLists.txt").read_text()
    assert set(marker_files(out)) == set(after) - set(mine) - {MARKER}


def test_an_edited_generated_file_is_refused_and_named_unless_forced(
        yumi: RobotModel, tmp_path: Path) -> None:
    out = tmp_path / "pkg"
    build_cpp(PROGRAM, yumi, out, executor="trace")
    edited = out / "src" / "test.cpp"
    edited.write_text(edited.read_text() + "// my fix\n")
    before = snapshot(out)
    with pytest.raises(OutputConflict) as refused:
        build_cpp(PROGRAM, yumi, out)
    assert f"{edited} (generated by rdsl and edited since)" in str(refused.value)
    assert "--force" in str(refused.value) and refused.value.paths == (edited,)
    assert snapshot(out) == before  # refused before anything was written
    build_cpp(PROGRAM, yumi, out, force=True)
    assert "// my fix" not in edited.read_text()
    assert marker_files(out)["src/test.cpp"] == hashlib.sha256(edited.read_bytes()).hexdigest()
    build_cpp(PROGRAM, yumi, out)  # rdsl's again: no --force needed


def test_a_users_file_where_a_new_build_writes_is_refused(yumi: RobotModel,
                                                           tmp_path: Path) -> None:
    out = tmp_path / "pkg"
    build_cpp(named("first"), yumi, out, executor="trace")
    mine = out / "src" / "second.cpp"
    mine.write_text("// my own second.cpp")
    with pytest.raises(OutputConflict, match=f"{mine} \\(not generated by rdsl\\)"):
        build_cpp(named("second"), yumi, out, executor="trace")
    assert mine.read_text() == "// my own second.cpp" and (out / "src" / "first.cpp").is_file()


def test_stale_generated_files_are_removed_only_if_unmodified(yumi: RobotModel,
                                                              tmp_path: Path) -> None:
    out = tmp_path / "pkg"
    build_cpp(named("first"), yumi, out, executor="trace")
    build_cpp(named("second"), yumi, out, executor="trace")
    assert sorted(p.name for p in (out / "src").iterdir()) == ["main.cpp", "second.cpp"]
    assert "src/first.cpp" not in marker_files(out)

    edited = out / "src" / "second.cpp"
    edited.write_text("// I rewrote the generated program by hand\n")
    build_cpp(named("third"), yumi, out, executor="trace")  # second.cpp is no longer generated
    assert edited.read_text() == "// I rewrote the generated program by hand\n"
    assert "src/second.cpp" not in marker_files(out)  # it is the user's now
    build_cpp(named("fourth"), yumi, out, executor="trace")
    assert edited.read_text() == "// I rewrote the generated program by hand\n"
    assert sorted(p.name for p in (out / "src").iterdir()) == ["fourth.cpp", "main.cpp",
                                                               "second.cpp"]


def test_a_user_file_with_the_name_of_a_no_longer_generated_file_is_kept(
        yumi: RobotModel, tmp_path: Path) -> None:
    out = tmp_path / "pkg"
    build_cpp(named("first"), yumi, out, executor="trace")
    replaced = out / "src" / "first.cpp"
    replaced.unlink()  # the user deletes the generated file and writes their own
    replaced.write_text("// mine, not rdsl's")
    build_cpp(named("second"), yumi, out, executor="trace")
    assert replaced.read_text() == "// mine, not rdsl's"


def test_an_old_marker_deletes_nothing_and_refuses_files_it_cannot_vouch_for(
        yumi: RobotModel, tmp_path: Path) -> None:
    """The one-line marker of earlier rdsl versions lists no files: rdsl rewrites what it
    would write anyway, refuses (naming it) an existing file that differs unless --force,
    and deletes nothing (docs/decisions.md)."""
    out = tmp_path / "pkg"
    build_cpp(named("old"), yumi, out, executor="trace")
    (out / MARKER).write_text("This directory was generated by rdsl (rdsl build --backend "
                              "cpp); rdsl may replace it.\n")
    (out / "NOTES.md").write_text("notes")
    build_cpp(named("old"), yumi, out, executor="trace")  # every file as it would be written
    assert (out / "NOTES.md").read_text() == "notes" and marker_files(out)
    (out / MARKER).write_text("This directory was generated by rdsl; rdsl may replace it.\n")
    with pytest.raises(OutputConflict) as refused:
        build_cpp(named("new"), yumi, out)  # MoveIt: CMakeLists.txt and others differ
    assert f"{out / 'CMakeLists.txt'} (the directory was written by an older rdsl" \
        in str(refused.value)
    assert out / "src" / "old.cpp" not in refused.value.paths  # not written by this build
    build_cpp(named("new"), yumi, out, force=True)
    assert (out / "src" / "old.cpp").is_file() and (out / "NOTES.md").read_text() == "notes"
    assert "ament_package()" in (out / "CMakeLists.txt").read_text()
    assert "src/old.cpp" not in marker_files(out)


def test_a_folder_where_a_file_is_generated_is_refused_even_when_forced(
        yumi: RobotModel, tmp_path: Path) -> None:
    out = tmp_path / "pkg"
    build_cpp(PROGRAM, yumi, out, executor="trace")
    (out / "src" / "test.cpp").unlink()
    (out / "src" / "test.cpp").mkdir()
    (out / "src" / "test.cpp" / "mine.txt").write_text("x")
    with pytest.raises(OutputConflict, match="a folder where rdsl writes a file"):
        build_cpp(PROGRAM, yumi, out, force=True)
    assert (out / "src" / "test.cpp" / "mine.txt").read_text() == "x"


def test_a_marker_cannot_make_rdsl_delete_outside_the_directory(yumi: RobotModel,
                                                                tmp_path: Path) -> None:
    victim = tmp_path / "victim.txt"
    victim.write_text("precious")
    out = tmp_path / "pkg"
    build_cpp(PROGRAM, yumi, out, executor="trace")
    data = json.loads((out / MARKER).read_text())
    data["files"]["../victim.txt"] = hashlib.sha256(b"precious").hexdigest()
    data["files"][str(victim)] = hashlib.sha256(b"precious").hexdigest()
    (out / MARKER).write_text(json.dumps(data))
    build_cpp(PROGRAM, yumi, out, executor="trace")
    assert victim.read_text() == "precious"
