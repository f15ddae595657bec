"""`rdsl build FILE --backend cpp -o DIR [--executor ...] [--force]` from the command line."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

from rdsl.backends.cpp import MARKER

EXAMPLE = Path(__file__).resolve().parents[3] / "examples" / "language_tour.rdsl"


def rdsl(*args: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "rdsl", *args], capture_output=True, text=True,
                          timeout=300)


def test_build_writes_the_package_and_refuses_a_foreign_directory(tmp_path: Path) -> None:
    out = tmp_path / "tour"
    done = rdsl("build", str(EXAMPLE), "--backend", "cpp", "-o", str(out), "--executor", "trace")
    assert done.returncode == 0, done.stderr
    assert (out / MARKER).is_file() and (out / "src" / "language_tour.cpp").is_file()
    assert "trace_executor.hpp" in (out / "src" / "main.cpp").read_text()

    foreign = tmp_path / "mine"
    foreign.mkdir()
    (foreign / "keep.txt").write_text("mine")
    refused = rdsl("build", str(EXAMPLE), "--backend", "cpp", "-o", str(foreign))
    assert refused.returncode == 2 and "--force" in refused.stderr
    assert [p.name for p in foreign.iterdir()] == ["keep.txt"]
    forced = rdsl("build", str(EXAMPLE), "--backend", "cpp", "-o", str(foreign), "--force")
    assert forced.returncode == 0, forced.stderr
    assert "moveit_executor.hpp" in (foreign / "src" / "main.cpp").read_text()
