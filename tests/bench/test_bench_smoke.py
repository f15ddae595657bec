"""Smoke tests of the framework benchmark (`bench/`): the rdsl half on small trees.

They keep the bench from rotting without timing anything or creating pASTadd's venv: the tree
generator is deterministic and JSON-stable, the framework-free oracle gets a hand-checked
program right, rdsl's PicoJava analysis agrees with the oracle on generated programs, and the
report ends with the speedup line the issue asks for.
"""

from __future__ import annotations

import importlib
import re
from collections.abc import Iterator
from pathlib import Path
from types import ModuleType
from typing import Any

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

BENCH_DIR = Path(__file__).resolve().parents[2] / "bench"

# A program whose analysis was worked out by hand (see the comments): 23 IdUses, 4 errors.
HAND_CHECKED: list[Any] = [
    "Program",
    [
        ["ClassDecl", "A", None, [
            ["VarDecl", "a", ["Use", "boolean"]],
            ["VarDecl", "x", ["Use", "boolean"]],
        ]],
        ["ClassDecl", "B", "A", [
            ["VarDecl", "o", ["Use", "A"]],
            ["VarDecl", "x", ["Use", "boolean"]],  # shadows A.x
            ["AssignStmt", ["Use", "a"], ["Use", "x"]],  # inherited a, own x
            ["AssignStmt", ["Dot", ["Use", "o"], "x"], ["Dot", ["Use", "o"], "b"]],  # A has no b
            ["AssignStmt", ["Use", "y"], ["BooleanLiteral", "true"]],  # y used before declared
            ["VarDecl", "y", ["Use", "boolean"]],
            ["WhileStmt", ["Dot", ["Use", "a"], "x"],  # a is a boolean: no members
             ["AssignStmt", ["Use", "y"], ["Use", "nothere"]]],  # unknown name
        ]],
        ["ClassDecl", "C", None, [
            ["VarDecl", "c", ["Use", "boolean"]],
            ["ClassDecl", "In", "B", [  # B is found outside C
                ["AssignStmt", ["Use", "c"], ["Use", "a"]],  # c from around, a from A
                ["AssignStmt", ["Use", "o"], ["Use", "y"]],  # members of B, y included
            ]],
        ]],
    ],
]  # fmt: skip


@pytest.fixture(scope="module")
def tree() -> Iterator[ModuleType]:
    """The bench's tree generator and oracle module (bench/ is a folder, not a package:
    it is put on sys.path for the import only)."""
    with pytest.MonkeyPatch.context() as patch:
        patch.syspath_prepend(str(BENCH_DIR))
        yield importlib.import_module("picojava_tree")


@pytest.fixture(scope="module")
def bench(tree: ModuleType) -> Iterator[ModuleType]:
    """The bench driver module (it imports `picojava_tree`, already loaded by `tree`)."""
    with pytest.MonkeyPatch.context() as patch:
        patch.syspath_prepend(str(BENCH_DIR))
        yield importlib.import_module("framework_bench")


def test_generator_is_deterministic_and_json_stable(tree: ModuleType) -> None:
    spec = tree.generate(min_uses=300, seed=7)
    assert spec == tree.generate(min_uses=300, seed=7)
    assert spec != tree.generate(min_uses=300, seed=8)
    assert tree.loads(tree.dumps(spec)) == spec
    assert tree.count_variable_uses(spec) >= 300
    assert tree.count_uses(spec) > tree.count_variable_uses(spec)


def test_oracle_on_hand_checked_program(tree: ModuleType) -> None:
    result = tree.resolve(HAND_CHECKED)
    assert (result.uses, result.resolved, result.errors) == (23, 19, 4)


def test_generated_programs_have_some_but_few_errors(tree: ModuleType) -> None:
    result = tree.resolve(tree.generate(min_uses=2_000, seed=1))
    assert 0 < result.errors < result.uses * 0.05


def test_rdsl_agrees_with_oracle_on_hand_checked_program(bench: ModuleType) -> None:
    run = bench.rdsl_run(HAND_CHECKED)
    assert run.counts == (23, 19, 4)


@settings(max_examples=15, deadline=None)
@given(seed=st.integers(min_value=0, max_value=10_000))
def test_rdsl_agrees_with_oracle_on_generated_programs(bench: ModuleType, seed: int) -> None:
    spec = bench.generate(min_uses=80, seed=seed)
    expected = bench.resolve(spec)
    run = bench.rdsl_run(spec)
    assert run.counts == (expected.uses, expected.resolved, expected.errors)
    assert run.build_seconds > 0 and run.eval_seconds > 0


def test_report_ends_with_speedup_line(bench: ModuleType) -> None:
    spec = bench.generate(min_uses=200, seed=3)
    expected = bench.resolve(spec)
    counts = (expected.uses, expected.resolved, expected.errors)
    rdsl = bench.summarize("rdsl", [bench.rdsl_run(spec) for _ in range(3)])
    assert rdsl.counts == counts
    peer = bench.Summary("peer", 1.0, rdsl.eval_seconds * 4.0, counts)
    lines = bench.report_lines(spec, 3, 3, expected, [rdsl, peer])
    assert re.fullmatch(r"speedup over pASTadd: \d+\.\dx", lines[-1])
    assert lines[-1] == "speedup over pASTadd: 4.0x"
    assert bench.agreement_problems(expected, [rdsl, peer]) == []


def test_disagreement_is_reported(bench: ModuleType) -> None:
    expected = bench.resolve(HAND_CHECKED)
    wrong = bench.Summary("peer", 1.0, 1.0, (23, 20, 3))
    problems = bench.agreement_problems(expected, [wrong])
    assert len(problems) == 1 and "peer" in problems[0]


def test_missing_python313_is_a_clear_error(
    bench: ModuleType, monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    monkeypatch.setenv("PATH", str(tmp_path))
    monkeypatch.setenv("PYENV_ROOT", str(tmp_path))
    monkeypatch.setenv("RDSL_BENCH_PYTHON313", str(tmp_path / "no-such-python"))
    with pytest.raises(bench.BenchError, match="needs Python 3.13.*RDSL_BENCH_PYTHON313"):
        bench.find_python313()
