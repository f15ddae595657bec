"""The one table of unit suffixes (`rdsl.ir.units`): its kinds and factors, and the lexer,
the unit typing and literal values all reading it."""

from __future__ import annotations

import math
import subprocess
import sys
from pathlib import Path

import pytest

from rdsl.analysis.constants import literal_value
from rdsl.ir.units import UNITS, factor_of, kind_of
from rdsl.syntax.lexer import tokenize

ROOT = Path(__file__).resolve().parents[2]


def test_the_table() -> None:
    assert list(UNITS) == ["deg", "rad", "m", "cm", "mm"]
    assert {s: (u.kind, u.factor) for s, u in UNITS.items()} == {
        "deg": ("angle", 1.0), "rad": ("angle", 180.0 / math.pi), "m": ("length", 1.0),
        "cm": ("length", 0.01), "mm": ("length", 0.001)}
    assert kind_of("") is None and factor_of("") == 1.0


@pytest.mark.parametrize("suffix", sorted(UNITS))
def test_every_suffix_is_a_unit_token_and_scales_its_literal(suffix: str) -> None:
    for text in (f"2 {suffix}", f"2{suffix}"):
        tokens, diagnostics = tokenize(text, "t.rdsl")
        assert [(t.type, t.value) for t in tokens] == [("NUMBER", "2"), ("UNIT", suffix)]
        assert diagnostics == []
    assert literal_value("2", True, suffix) == 2 * UNITS[suffix].factor


def test_a_word_outside_the_table_is_a_name_or_a_bad_number() -> None:
    tokens, _ = tokenize("2 km", "t.rdsl")
    assert [t.type for t in tokens] == ["NUMBER", "NAME"]
    _, (bad,) = tokenize("2km", "t.rdsl")
    assert bad.code == "bad-number" and bad.message.endswith("(deg rad m cm mm)")


def test_ir_imports_nothing_of_the_project() -> None:
    probe = ("import sys, rdsl.ir.units; "
             "print(sorted(m for m in sys.modules if m.startswith('rdsl.')))")
    out = subprocess.run([sys.executable, "-c", probe], cwd=ROOT, capture_output=True,
                         text=True, check=True).stdout
    assert out.strip() == "['rdsl.ir', 'rdsl.ir.units']"
