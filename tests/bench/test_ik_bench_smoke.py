"""A smoke test of `bench/ik_bench.py` on a few targets, so that the benchmark cannot rot."""

from __future__ import annotations

import importlib.util
import re
from pathlib import Path

import pytest

BENCH = Path(__file__).resolve().parents[2] / "bench" / "ik_bench.py"


def test_ik_bench_runs_and_prints_every_row(capsys: pytest.CaptureFixture[str]) -> None:
    spec = importlib.util.spec_from_file_location("ik_bench", BENCH)
    assert spec is not None and spec.loader is not None
    bench = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(bench)
    assert bench.main(["--n", "5", "--robots", "yumi,panda"]) == 0
    out = capsys.readouterr().out
    rows = [line for line in out.splitlines() if re.match(r"\s*(yumi|panda)\.", line)]
    assert len(rows) == 3 * 6  # three arms x (rdsl, pybullet, pybullet-ns) x two seeds
    ours = [line.split() for line in rows if line.split()[1] == "rdsl"]
    assert all(cells[4] == "100.0%" for cells in ours)  # five easy targets: all solved
    assert "goal (rdsl" in out
