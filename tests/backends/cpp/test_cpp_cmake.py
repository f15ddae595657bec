"""The trace-executor package builds with plain CMake, exactly as documented:
`cmake -S DIR -B DIR/build && cmake --build DIR/build` gives `DIR/build/rdsl_program`."""

from __future__ import annotations

import shutil
import subprocess
import sys
from pathlib import Path

from rdsl.backends.cpp import build_cpp
from rdsl.backends.cpp.package import eigen_cmake_dir
from rdsl.robots.model import RobotModel
from rdsl.running import compile_program
from tests.backends.cpp.harness import assert_same_run, run_cpp, run_python

EXAMPLE = Path(__file__).resolve().parents[3] / "examples" / "language_tour.rdsl"


def test_plain_cmake_build_runs_and_prints_the_trace(yumi: RobotModel, tmp_path: Path) -> None:
    assert shutil.which("cmake"), "the documented build uses cmake"
    _, program = compile_program(EXAMPLE, yumi)
    assert program is not None
    out = tmp_path / "tour"
    build_cpp(program, yumi, out, executor="trace")
    cmake_lists = (out / "CMakeLists.txt").read_text()
    assert "HINTS" not in cmake_lists and str(tmp_path) not in cmake_lists
    # as documented: -DEigen3_DIR="$(python -m rdsl.backends.cpp.eigen)"
    eigen_dir = eigen_cmake_dir()
    printed = subprocess.run([sys.executable, "-m", "rdsl.backends.cpp.eigen"], capture_output=True,
                             text=True, timeout=60).stdout.strip()
    assert eigen_dir is not None and printed == str(eigen_dir)
    for command in (["cmake", "-S", str(out), "-B", str(out / "build"), f"-DEigen3_DIR={printed}"],
                    ["cmake", "--build", str(out / "build")]):
        result = subprocess.run(command, capture_output=True, text=True, timeout=600)
        assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-3000:]
    exe = out / "build" / "rdsl_program"
    assert exe.is_file()
    # Building the package again keeps DIR/build; unchanged files keep their times, so the
    # CMake build there has nothing to redo.
    compiled = exe.stat().st_mtime_ns
    build_cpp(program, yumi, out, executor="trace")
    assert (out / "build" / "CMakeCache.txt").is_file()
    again = subprocess.run(["cmake", "--build", str(out / "build")], capture_output=True,
                           text=True, timeout=600)
    assert again.returncode == 0, again.stdout[-3000:] + again.stderr[-3000:]
    assert exe.stat().st_mtime_ns == compiled
    cpp, status = run_cpp(exe)
    assert status == 0
    assert_same_run(cpp, run_python(program, yumi, None))
