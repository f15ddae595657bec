"""The back-end registry: every built-in back end runs and builds through one protocol."""

from __future__ import annotations

from pathlib import Path

import pytest

from rdsl.backends.registry import BUILTIN, BuildOptions, BuildUnsupported, get_backend
from rdsl.building import BuildError, build_file
from rdsl.ir import program as ir
from rdsl.robots.model import RobotModel

EXAMPLE = Path(__file__).resolve().parents[2] / "examples" / "stirring.rdsl"


@pytest.mark.parametrize("name", sorted(BUILTIN))
def test_builtin_back_ends_have_run_and_build(name: str) -> None:
    backend = get_backend(name)
    assert backend.name == name
    assert callable(backend.run) and callable(backend.build)


def test_trace_back_end_refuses_to_build(tmp_path: Path, yumi: RobotModel) -> None:
    empty = ir.Program("p.rdsl", "yumi", (), {}, {}, ())
    with pytest.raises(BuildUnsupported, match="builds nothing"):
        get_backend("trace").build(empty, yumi, tmp_path / "out", BuildOptions())
    assert not (tmp_path / "out").exists()


def test_build_file_goes_through_the_registry(tmp_path: Path, yumi: RobotModel) -> None:
    with pytest.raises(BuildError, match="builds nothing"):
        build_file(EXAMPLE, yumi, "trace", tmp_path / "out", BuildOptions().run)
    with pytest.raises(BuildError, match="unknown back end 'nope'"):
        build_file(EXAMPLE, yumi, "nope", tmp_path / "out", BuildOptions().run)
    outcome = build_file(EXAMPLE, yumi, "cpp", tmp_path / "pkg", BuildOptions().run,
                         executor="trace")
    assert not outcome.failed
    assert (tmp_path / "pkg" / "package.xml").is_file()
