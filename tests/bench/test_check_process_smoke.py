"""Smoke tests of the process-level figures of `bench/check_bench.py` (`check_inputs.py`,
`check_process.py`) on small inputs: the generators are exact, their programs check clean
(and a broken one does not), and a measured `rdsl check` process reports its exit status,
diagnostics, CPU time and peak memory."""

from __future__ import annotations

import importlib
import re
from collections.abc import Iterator
from pathlib import Path
from types import ModuleType

import pytest

from rdsl.api import check_source
from rdsl.robots.model import RobotModel

BENCH_DIR = Path(__file__).resolve().parents[2] / "bench"


@pytest.fixture(scope="module")
def inputs() -> Iterator[ModuleType]:
    with pytest.MonkeyPatch.context() as patch:
        patch.syspath_prepend(str(BENCH_DIR))
        yield importlib.import_module("check_inputs")


@pytest.fixture(scope="module")
def process(inputs: ModuleType) -> Iterator[ModuleType]:
    with pytest.MonkeyPatch.context() as patch:
        patch.syspath_prepend(str(BENCH_DIR))
        yield importlib.import_module("check_process")


def test_the_diamond_program_is_exact_deep_and_clean(inputs: ModuleType,
                                                     yumi: RobotModel) -> None:
    source = inputs.diamond_program(400)
    assert len(source.splitlines()) == 400
    assert source == inputs.diamond_program(400)
    for k in (1, inputs.DEPTH):
        assert f"D{k} is A{k}\nD{k} is B{k}\n" in source
    assert f"left_arm is D{inputs.DEPTH}\n" in source
    assert check_source(source, yumi).diagnostics == []
    broken = source.replace("left_arm.step0(", "left_arm.stpe0(", 1)
    assert [d.code for d in check_source(broken, yumi).diagnostics] == ["unknown-function"]


def test_the_large_inputs_have_their_size_and_check_clean(inputs: ModuleType,
                                                          yumi: RobotModel) -> None:
    total = inputs.long_sum(40_000)
    assert 40_000 <= len(total) < 40_010 and total.count("\n") == 1
    moves = inputs.many_moves(400)
    assert len(moves.splitlines()) == 400
    assert check_source(total, yumi).diagnostics == []
    assert check_source(moves, yumi).diagnostics == []


def test_a_check_process_is_measured(process: ModuleType, tmp_path: Path) -> None:
    good = tmp_path / "good.rdsl"
    good.write_text(process.ONE_LINE)
    run = process.check_process(good)
    assert (run.status, run.diagnostics) == (0, 0)
    assert 0 < run.cpu and 0 < run.wall and 5 < run.peak_mb < 2_000
    bad = tmp_path / "bad.rdsl"
    bad.write_text("left_arm.moveTo(targt)\n")
    assert (process.check_process(bad).status, process.check_process(bad).diagnostics) == (1, 1)


def test_the_startup_lines(process: ModuleType, tmp_path: Path) -> None:
    first, verdict = process.startup_lines(tmp_path, runs=2)
    assert re.match(r"start-up \(one-line program, 2 processes\): best \d+\.\d{3} s, median "
                    r"\d+\.\d{3} s \(cpu \d+\.\d{3} s\), peak \d+ MB, exit 0, 0 diagnostics$",
                    first), first
    assert re.match(r"goal start-up < 0\.3 s \(median\): (met|NOT met)$", verdict), verdict
