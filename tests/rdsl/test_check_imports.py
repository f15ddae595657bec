"""`rdsl check` imports only what a check needs (issue 10, "A fast rdsl check").

Each test runs the CLI's `main(["check", FILE])` in a fresh interpreter and prints the
modules loaded at the end. Never, for any program: yourdfpy, trimesh, scipy (joint data comes
from the URDF's XML), pybullet or any back end (the CLI imports none for `check`), nor lark
once its tables are cached; nor numpy or pinocchio (Transformations fold in plain floats,
the reach sphere comes from the URDF's joint origins) or networkx (only an `is` cycle is
reported through it).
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
#: Not needed by a check either (importlib.metadata: rdsl's version is looked up only for
#: --version).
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


def test_a_cartesian_program_with_inheritance_and_transforms_loads_none_either(
        tmp_path: Path) -> None:
    program = ("left_arm is Arm\n"
               "void Arm.reach(CVector p)\n"
               "    Arm.moveTo(p)\n"
               "transform RotateZ 10\n"
               "    left_arm.reach([0.40, 0.20, 0.25, 180, 0, 90])\n"
               "left_arm.moveTo([0.40, 0.20, 0.25, 180, 0, 90])\n")
    code, modules = _check_modules(program, tmp_path)
    assert code == 0
    assert {"rdsl.robots.reach", "rdsl.ir.transformation"} <= modules  # they ran
    assert _loaded(modules, NEVER + LIGHT) == set()


def test_an_is_cycle_is_reported_through_networkx(tmp_path: Path) -> None:
    code, modules = _check_modules("A is B\nB is A\n", tmp_path)
    assert code == 1
    assert "networkx" in modules
    assert _loaded(modules, NEVER + ("lark", "numpy", "pinocchio")) == set()


def test_a_program_with_an_error_is_reported_without_heavy_packages(tmp_path: Path) -> None:
    code, modules = _check_modules("left_arm.moveTo(<0, -130, 135, 30, 0, 40>)\nfloat = 1\n",
                                   tmp_path)
    assert code == 1  # a syntax error: the error recovery runs on the cached tables
    assert _loaded(modules, NEVER + LIGHT) == set()
