"""docs/diagnostics.md: every code has a wrong and a corrected example, and both are true.

The wrong example must report its code (and its inline expectations must hold); the corrected
example must check clean. Every code the analysis can emit must have a section.
"""

from __future__ import annotations

import ast
import re
from pathlib import Path

import pytest

from tests.analysis.expectations import codes_reported, mismatches

ROOT = Path(__file__).resolve().parents[2]
DOC = ROOT / "docs" / "diagnostics.md"
_SECTION = re.compile(r"^## `([a-z0-9-]+)`\s*$", re.M)
_BLOCK = re.compile(r"(Wrong|Corrected):\s*\n```rdsl\n(.*?)```", re.S)


def sections() -> dict[str, dict[str, str]]:
    text = DOC.read_text()
    heads = list(_SECTION.finditer(text))
    found: dict[str, dict[str, str]] = {}
    for head, nxt in zip(heads, [*heads[1:], None], strict=True):
        body = text[head.end(): nxt.start() if nxt else len(text)]
        found[head.group(1)] = {kind: code for kind, code in _BLOCK.findall(body)}
    return found


SECTIONS = sections() if DOC.exists() else {}


@pytest.mark.parametrize("code", sorted(SECTIONS))
def test_section_has_a_wrong_and_a_corrected_example(code: str) -> None:
    assert set(SECTIONS[code]) == {"Wrong", "Corrected"}, f"{code}: needs both examples"


@pytest.mark.parametrize("code", sorted(SECTIONS))
def test_wrong_example_reports_its_code(code: str) -> None:
    wrong = SECTIONS[code]["Wrong"]
    assert code in codes_reported(wrong)
    assert not mismatches(wrong, f"<{code} wrong>"), mismatches(wrong, f"<{code} wrong>")


@pytest.mark.parametrize("code", sorted(SECTIONS))
def test_corrected_example_checks_clean(code: str) -> None:
    corrected = SECTIONS[code]["Corrected"]
    assert not mismatches(corrected, f"<{code} corrected>")
    assert not codes_reported(corrected)


def emitted_codes() -> set[str]:
    """Codes passed as string literals to error()/warning() in the program-facing stages."""
    codes: set[str] = set()
    # The framework's own modules (ast_spec/: grammar reader, codegen, nodes) report on .ast
    # files, not on rdsl programs; their codes are documented in docs/framework.md.
    for folder in ("syntax", "analysis"):
        for path in (ROOT / folder).glob("*.py"):
            for node in ast.walk(ast.parse(path.read_text())):
                if (isinstance(node, ast.Call) and isinstance(node.func, ast.Name)
                        and node.func.id in {"error", "warning"} and len(node.args) >= 2
                        and isinstance(node.args[1], ast.Constant)
                        and isinstance(node.args[1].value, str)):
                    codes.add(node.args[1].value)
    return codes


# Reported only when the tool itself fails, or by the command line before any program exists.
UNDOCUMENTABLE = {"internal-error", "usage", "unreadable-file", "file-too-large"}


def test_every_emitted_code_is_documented() -> None:
    missing = emitted_codes() - set(SECTIONS) - UNDOCUMENTABLE
    assert not missing, f"codes without a section in docs/diagnostics.md: {sorted(missing)}"
