"""The VS Code extension in editors/vscode agrees with the server and the lexer."""

from __future__ import annotations

import json
import re

from rdsl.lsp.tokens import TOKEN_TYPES
from rdsl.syntax.lexer import KEYWORDS
from tests.rdsl.lsp.conftest import ROOT

VSCODE = ROOT / "editors" / "vscode"


def _patterns(node: object) -> list[str]:
    if isinstance(node, dict):
        found = [v for k, v in node.items() if k in ("match", "begin", "end")]
        return found + [p for v in node.values() for p in _patterns(v)]
    if isinstance(node, list):
        return [p for v in node for p in _patterns(v)]
    return []


def test_the_extension_wires_its_files() -> None:
    package = json.loads((VSCODE / "package.json").read_text())
    assert (VSCODE / package["main"]).is_file()
    grammar_entry = package["contributes"]["grammars"][0]
    grammar = json.loads((VSCODE / grammar_entry["path"]).read_text())
    assert grammar["scopeName"] == grammar_entry["scopeName"]
    assert "rdsl lsp" in " ".join(json.loads((VSCODE / "package.json").read_text())
                                  ["contributes"]["configuration"]["properties"]
                                  ["rdsl.server.command"]["default"])
    custom = {t["id"] for t in package["contributes"]["semanticTokenTypes"]}
    assert custom == {"unit"} and "unit" in TOKEN_TYPES
    assert {"rdsl.robot", "rdsl.urdf", "rdsl.srdf", "rdsl.liveApi"} <= set(
        package["contributes"]["configuration"]["properties"])
    assert 'liveApi: config.get("liveApi")' in (VSCODE / "extension.js").read_text()


def test_the_grammar_compiles_and_knows_every_keyword() -> None:
    grammar = json.loads((VSCODE / "syntaxes" / "rdsl.tmLanguage.json").read_text())
    patterns = _patterns(grammar["repository"])
    for pattern in patterns:
        re.compile(pattern)
    words = set(re.findall(r"[A-Za-z]+", " ".join(patterns)))
    assert set(KEYWORDS) <= words, set(KEYWORDS) - words
    numbers = re.compile(grammar["repository"]["numbers"]["match"])
    match = numbers.search("turn(90 deg)")
    assert match is not None and match.group(1) == "90" and match.group(2) == "deg"
