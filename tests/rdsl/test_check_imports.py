"""`rdsl check` imports only what a check needs (issue 10, "A fast rdsl check").

Each test runs the CLI's `main(["check", FILE])` in a fresh interpreter and prints the
modules loaded at the end. Never, for any program: yourdfpy, trimesh, scipy (joint data comes
from the URDF's XML), pybullet or any back end (the CLI imports none for `check`), nor lark
once its tables are cached. A one-line program with a joint target also loads no numpy,
networkx or pinocchio: those come with Transformations and Cartesian targets (the reach
check's kinematics) and `is` statements.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
NEVER = ("yourdfpy", "trimesh", "scipy", "pybullet", "rdsl.backends.registry",
         "rdsl.backends.pybullet.camera", "rdsl.backends.trace")
#: Not needed by a program without Transformations, Cartesian targets or `is` statements
#: (importlib.metadata: pinocchio loads it; rdsl's version is looked up only for --version).
LIGHT = ("lark", "numpy", "networkx", "pinocchio", "importlib.metadata")
PROBE = ("import json, sys\n"
         "from rdsl.cli import main\n"
         "code = main(['check', sys.argv[1]])\n"
         "print(json.dumps([code, sorted(sys.modules)]))\n")


def _check_modules(program: str, tmp_path: Path) -> tuple[int, set[str]]:
    """The exit code of `rdsl check` on `program`, and the modules it left loaded (the
    parser's table cache warmed first, by a run of the same program)."""
    path = tmp_path / "p.rdsl"
    path.write_text(program, encoding="utf-8")
    env = dict(os.environ, RDSL_CACHE_DIR=str(tmp_path / "cache"), PYTHONPATH=str(ROOT))
    for _ in range(2):  # the first run fills the cache
        done = subprocess.run([sys.executable, "-c", PROBE, str(path)], env=env, cwd=ROOT,
                              capture_output=True, text=True, timeout=120, check=True)
    code, modules = json.loads(done.stdout.splitlines()[-1])
    return code, set(modules)


def _loaded(modules: set[str], names: tuple[str, ...]) -> set[str]:
    return {m for m in modules for n in names if m == n or m.startswith(n + ".")}


def test_a_one_line_program_loads_no_heavy_package(tmp_path: Path) -> None:
    code, modules = _check_modules("left_arm.moveTo(<0, -130, 135, 30, 0, 40, 0>)\n",
                                   tmp_path)
    assert code == 0
    assert "rdsl.analysis.reach" in modules  # the analysis did run
    assert _loaded(modules, NEVER + LIGHT) == set()


def test_a_cartesian_program_with_inheritance_loads_no_mesh_or_back_end(
        tmp_path: Path) -> None:
    program = ("left_arm is Arm\n"
               "void Arm.reach(CVector p)\n"
               "    Arm.moveTo(p)\n"
               "transform RotateZ 10\n"
               "    left_arm.reach([0.40, 0.20, 0.25, 180, 0, 90])\n"
               "left_arm.moveTo([0.40, 0.20, 0.25, 180, 0, 90])\n")
    code, modules = _check_modules(program, tmp_path)
    assert code == 0
    assert {"numpy", "networkx", "pinocchio"} <= modules  # what this program does need
    assert _loaded(modules, NEVER + ("lark",)) == set()


def test_a_program_with_an_error_is_reported_without_heavy_packages(tmp_path: Path) -> None:
    code, modules = _check_modules("left_arm.moveTo(<0, -130, 135, 30, 0, 40>)\nfloat = 1\n",
                                   tmp_path)
    assert code == 1  # a syntax error: the error recovery runs on the cached tables
    assert _loaded(modules, NEVER + LIGHT) == set()
