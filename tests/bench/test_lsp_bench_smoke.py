"""Smoke test of the editor-server benchmark (`bench/lsp_bench.py`) on a small program: it
drives a real `rdsl lsp`, times the edits (a number changed, a line inserted) and prints the
figures and the verdict lines."""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]


def test_the_bench_prints_its_figures() -> None:
    done = subprocess.run([sys.executable, "bench/lsp_bench.py", "--lines", "200",
                           "--repeat", "2"], cwd=ROOT, capture_output=True, text=True,
                          timeout=300)
    assert done.returncode in (0, 1), done.stderr
    out = done.stdout
    assert "program: 200 lines" in out
    edit = re.search(r"one-line edit to diagnostics \(median of 2\): ([\d.]+) s", out)
    full = re.search(r"full rdsl check of the same text \(median of 2\): ([\d.]+) s", out)
    insert = re.search(r"inserted line to diagnostics \(median of 2\): ([\d.]+) s", out)
    ratios = re.findall(r"ratio (edit|insert)/check: ([\d.]+) \(goal: at most 0.25\): "
                        r"(met|not met)", out)
    assert edit and insert and full and [r[0] for r in ratios] == ["edit", "insert"], out
    assert float(edit.group(1)) > 0 and float(insert.group(1)) > 0 and float(full.group(1)) > 0
    assert all(r[2] == "met" for r in ratios) == (done.returncode == 0)
