"""Framework tests: put this folder on `sys.path`, so the checked-in example node module
(`fixtures_nodes.py`) and the helpers (`fixtures_loader.py`) import by their plain names
however pytest roots the suite."""

from __future__ import annotations

import sys
from pathlib import Path

HERE = str(Path(__file__).resolve().parent)
if HERE not in sys.path:
    sys.path.insert(0, HERE)
