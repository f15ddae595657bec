"""Smoke tests of the front-end benchmark (`bench/check_bench.py`) on small programs.

They keep the bench from rotting without timing large programs: the generator is
deterministic and exact in length, a generated program checks clean (and would not if it
were wrong: a misspelt name in it is reported), it checks fast, and the report has the
figures and verdict lines the issue asks for. Two tests cover the collector tuning of the
parser that the bench's large programs rely on (`gc_pause.tenure`): a large program parses and
checks the same with and without it, and objects the process froze itself stay frozen. Whether
the tree was tenured is a figure of the bench (`tenure_line`), not asserted here.
"""

from __future__ import annotations

import gc
import importlib
import re
import time
from collections.abc import Iterator
from pathlib import Path
from types import ModuleType

import pytest

from rdsl.api import check_source
from rdsl.robots.model import RobotModel
from rdsl.syntax import parse

BENCH_DIR = Path(__file__).resolve().parents[2] / "bench"


@pytest.fixture(scope="module")
def bench() -> Iterator[ModuleType]:
    """The bench module (bench/ is a folder, not a package: on sys.path for the import)."""
    with pytest.MonkeyPatch.context() as patch:
        patch.syspath_prepend(str(BENCH_DIR))
        yield importlib.import_module("check_bench")


def test_generator_is_deterministic_and_exact(bench: ModuleType) -> None:
    source = bench.generate(200, seed=3)
    assert source == bench.generate(200, seed=3)
    assert source != bench.generate(200, seed=4)
    assert len(source.splitlines()) == 200
    assert len(bench.generate(1_000).splitlines()) == 1_000


def test_generated_program_uses_the_constructs(bench: ModuleType) -> None:
    source = bench.generate(200)
    for construct in ("left_arm is Arm", "void Arm.", "MirrorY", "transform (RotateZ",
                      "Transformation ", "sync [", "repeat (", "//", "/*", " mm"):
        assert construct in source, construct
    # repeats nest: an indented repeat inside a repeat's block
    assert re.search(r"^ *repeat \(.*\)\n( +).*\n(\1 *)repeat", source, re.MULTILINE)


def test_200_lines_check_clean_and_fast(bench: ModuleType, yumi: RobotModel) -> None:
    source = bench.generate(200)
    check_source(source, yumi, "<warm-up>")  # weave and build the parser tables once
    start = time.process_time()
    result = check_source(source, yumi, "<bench>")
    seconds = time.process_time() - start
    assert result.diagnostics == []
    assert result.compilation is not None
    assert seconds < 2.0  # about 0.02 s on the development machine


def test_a_misspelt_name_in_a_generated_program_is_reported(bench: ModuleType,
                                                            yumi: RobotModel) -> None:
    source = bench.generate(200).replace("left_arm.work_0(pick_0", "left_arm.work_0(pikc_0")
    codes = [d.code for d in check_source(source, yumi).diagnostics]
    assert codes == ["unknown-variable"]


def test_a_read_before_its_assignment_is_reported(bench: ModuleType,
                                                  yumi: RobotModel) -> None:
    """The generated programs declare variables without a value, assigned before they are
    read: definite assignment has real work to do (and finds a read that comes first)."""
    source = bench.generate(200)
    assert "    CVector back  //" in source and "\nfloat lifted_0\n" in source
    broken = source.replace("    back = q + lift\n", "", 1)
    codes = [d.code for d in check_source(broken, yumi).diagnostics]
    assert codes == ["read-before-assignment"]


def test_bench_size_asserts_clean_and_reports(bench: ModuleType, yumi: RobotModel) -> None:
    result = bench.bench_size(300, yumi, runs=2, seed=1)
    assert result.lines == 300 and result.runs == 2
    assert 0 < result.parse <= result.total and result.cpu > 0
    line = bench.report_line(result)
    assert re.match(r" +300 lines: +\d+\.\d{3} s \(parse \d+\.\d{3} s, analysis \d+\.\d{3} s\), "
                    r" *[\d,]+ lines/s, cpu \d+\.\d{3} s, median of 2$", line)


def test_goal_lines(bench: ModuleType) -> None:
    small = bench.SizeResult(10_000, 3, 0.2, 0.3, 0.5, 0.4)
    within = bench.SizeResult(100_000, 1, 2.0, 3.5, 5.5, 4.4)
    beyond = bench.SizeResult(100_000, 1, 2.0, 4.5, 6.5, 6.0)
    assert bench.goal_lines([small, within]) == [
        "goal 10,000 lines < 1 s: met (0.500 s, cpu 0.400 s)",
        "ratio t(100k)/t(10k): 11.00 (goal <= 12: met; cpu ratio 11.00)",
    ]
    assert bench.goal_lines([small, beyond])[1] == (
        "ratio t(100k)/t(10k): 13.00 (goal <= 12: NOT met; cpu ratio 15.00)")
    slow = bench.SizeResult(10_000, 3, 0.5, 0.7, 1.2, 1.1)
    assert bench.goal_lines([slow])[0].startswith("goal 10,000 lines < 1 s: NOT met")
    assert bench.goal_lines([within]) == []


def test_a_large_tree_parses_and_checks_the_same_with_and_without_tenuring(
        bench: ModuleType, yumi: RobotModel) -> None:
    """A large program's tree skips the collector's young generations (`gc_pause.tenure`);
    parsing and checking it give what they give untenured (a larger LARGE_SOURCE): the same
    tree, spans and diagnostics, none at all."""
    source = bench.generate(6_000)
    assert len(source) >= parse.LARGE_SOURCE
    tuned = parse.parse_program(source, "<bench>")
    tuned_check = check_source(source, yumi).diagnostics
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(parse, "LARGE_SOURCE", len(source) + 1)  # this source is not tenured
        plain = parse.parse_program(source, "<bench>")
        plain_check = check_source(source, yumi).diagnostics
    assert tuned.program is not None and plain.program is not None
    assert tuned.program.tree_equal(plain.program)
    assert [n.span for n in tuned.program.walk()] == [n.span for n in plain.program.walk()]
    assert tuned.diagnostics == plain.diagnostics == []
    assert tuned_check == plain_check == []


def test_tenure_line_reports_the_young_generation(bench: ModuleType) -> None:
    line = bench.tenure_line(6_000, seed=1)
    assert re.match(r"gc: [\d,]+ objects in the youngest generation after parsing 6,000 lines "
                    r"\([\d,]+ characters\): tree (tenured|NOT tenured)$", line), line
    small = bench.tenure_line(300, seed=1)
    assert small.endswith("tree not tenured: below LARGE_SOURCE (150,000 characters)"), small


def test_objects_frozen_by_the_process_stay_frozen(bench: ModuleType) -> None:
    source = bench.generate(6_000)
    gc.collect()
    gc.freeze()
    try:
        frozen = gc.get_freeze_count()
        assert frozen > 0
        assert parse.parse_program(source, "<bench>").program is not None
        assert gc.get_freeze_count() == frozen
    finally:
        gc.unfreeze()
