"""The node-class generator: the checked-in example is up to date."""

from __future__ import annotations

from pathlib import Path

from rdsl.ast_spec.codegen import check_generated

HERE = Path(__file__).parent


def test_checked_in_example_is_up_to_date() -> None:
    assert check_generated(HERE / "fixtures_nodes.ast", HERE / "fixtures_nodes.py")
