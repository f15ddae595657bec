"""The wheel: one package `rdsl` (the top-level folders through the symlinks in rdsl/), with
its data files, that installs and runs on its own (docs/design.md, "Layout").

Builds a wheel from a copy of this tree, so nothing is written into the checkout.
"""

from __future__ import annotations

import shutil
import subprocess
import sys
import venv
import zipfile
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[2]
PACKAGES = ("analysis", "aspects", "ast_spec", "backends", "ir", "robots", "syntax")
NOT_SOURCE = shutil.ignore_patterns(".git", "build", "dist", "*.egg-info", "__pycache__",
                                    ".hypothesis", ".venv*", ".mypy_cache", ".ruff_cache",
                                    ".pytest_cache", "tests", "bench", "out")


@pytest.fixture(scope="module")
def wheel(tmp_path_factory: pytest.TempPathFactory) -> Path:
    work = tmp_path_factory.mktemp("wheel")
    source = work / "src"
    shutil.copytree(ROOT, source, symlinks=True, ignore=NOT_SOURCE)
    subprocess.run([sys.executable, "-m", "pip", "wheel", "--no-deps", "-q", "-w",
                    str(work / "dist"), str(source)], check=True, capture_output=True)
    (built,) = (work / "dist").glob("rdsl-*.whl")
    return built


def _members(wheel: Path) -> set[str]:
    with zipfile.ZipFile(wheel) as archive:
        return {name for name in archive.namelist() if ".dist-info/" not in name}


def test_symlinks_make_the_sub_packages() -> None:
    for package in PACKAGES:
        link = ROOT / "rdsl" / package
        assert link.is_symlink() and link.readlink() == Path("..") / package


def test_wheel_holds_every_module_and_data_file_under_rdsl(wheel: Path) -> None:
    members = _members(wheel)
    assert all(name.startswith("rdsl/") for name in members), sorted(members)[:5]
    expected = {f"rdsl/{p.relative_to(ROOT)}" for package in PACKAGES
                for p in (ROOT / package).rglob("*.py") if "__pycache__" not in p.parts}
    expected |= {f"rdsl/{p.name}" for p in (ROOT / "rdsl").glob("*.py")}
    assert expected <= members, sorted(expected - members)
    data = {"rdsl/ast_spec/rdsl.ast", "rdsl/syntax/rdsl.lark", "rdsl/robots/yumi/yumi.urdf",
            "rdsl/robots/yumi/yumi.srdf", "rdsl/robots/panda/panda.srdf",
            "rdsl/backends/cpp/runtime/rdsl_runtime/runtime.hpp"}
    assert data <= members, sorted(data - members)


def test_wheel_installs_and_checks_an_example(wheel: Path, tmp_path: Path) -> None:
    env = tmp_path / "venv"
    # The dependencies come from this environment; the venv's own rdsl is the wheel's.
    venv.create(env, system_site_packages=True, with_pip=True)
    python = env / "bin" / "python"
    subprocess.run([str(python), "-m", "pip", "install", "-q", "--no-deps", str(wheel)],
                   check=True, capture_output=True)
    where = subprocess.run([str(python), "-c", "import rdsl.analysis; print(rdsl.__file__)"],
                           check=True, capture_output=True, text=True, cwd=tmp_path)
    assert where.stdout.strip().startswith(str(env)), where.stdout
    checked = subprocess.run([str(env / "bin" / "rdsl"), "check",
                              str(ROOT / "examples" / "handover.rdsl")],
                             capture_output=True, text=True, cwd=tmp_path)
    assert checked.returncode == 0, checked.stderr
    broken = tmp_path / "broken.rdsl"
    broken.write_text("left_arm.moveTo(nowhere)\n")
    failed = subprocess.run([str(env / "bin" / "rdsl"), "check", str(broken)],
                            capture_output=True, text=True, cwd=tmp_path)
    assert failed.returncode == 1 and "broken.rdsl:1:" in failed.stderr, failed.stderr
