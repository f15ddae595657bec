"""Test helper: generate a node module from grammar text into a folder and import it."""

from __future__ import annotations

import importlib.util
import sys
from pathlib import Path
from types import ModuleType

from rdsl.ast_spec.codegen import generate_source
from rdsl.ast_spec.grammar import parse_grammar


def import_module_from(path: Path, name: str) -> ModuleType:
    """Import the Python file `path` as a fresh module called `name`."""
    spec = importlib.util.spec_from_file_location(name, path)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    try:
        spec.loader.exec_module(module)
    except BaseException:
        del sys.modules[name]
        raise
    return module


def generate_and_import(text: str, folder: Path, name: str,
                        module_doc: str | None = None) -> ModuleType:
    """Generate the module for grammar `text` as `folder/name.py` and import it."""
    source = generate_source(parse_grammar(text, f"{name}.ast"), module_doc)
    path = folder / f"{name}.py"
    path.write_text(source, encoding="utf-8")
    return import_module_from(path, name)
