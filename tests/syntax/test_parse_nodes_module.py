"""The generated node module `rdsl_nodes.py` matches `rdsl.ast` (regenerate with
`python -m rdsl.ast_spec.codegen ast_spec/rdsl.ast -o ast_spec/rdsl_nodes.py`)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

from rdsl.ast_spec import rdsl_nodes as ast
from rdsl.ast_spec.codegen import check_generated

AST_SPEC = Path(ast.__file__).parent
ROOT = Path(__file__).resolve().parents[2]


def test_rdsl_nodes_is_up_to_date() -> None:
    assert check_generated(AST_SPEC / "rdsl.ast", AST_SPEC / "rdsl_nodes.py")


def test_the_node_module_imports_the_robot_model_for_type_checking_only() -> None:
    """`Compilation`'s `<Model:rdsl.robots.model.RobotModel>` token is annotated, never
    imported at run time: the node classes load without the robot package."""
    probe = ("import sys, rdsl.ast_spec.rdsl_nodes; "
             "print(sorted(m for m in sys.modules if m.startswith('rdsl.robots')))")
    out = subprocess.run([sys.executable, "-c", probe], cwd=ROOT, capture_output=True,
                         text=True, check=True).stdout
    assert out.strip() == "[]"


@pytest.mark.parametrize("name", ["Stmt", "Expr", "Binary", "Unary", "TransformLit",
                                  "RotateLit", "MirrorLit", "Compare", "Logic"])
def test_abstract_node_kinds_cannot_be_built(name: str) -> None:
    with pytest.raises(TypeError):
        ast.NODE_CLASSES[name]()


def test_every_transformation_constructor_is_its_own_node_kind() -> None:
    kinds = {cls.__name__ for cls in ast.NODE_CLASSES.values()
             if issubclass(cls, ast.TransformLit) and not cls.__ast_abstract__}
    assert kinds == {"ScaleLit", "TranslateLit", "RotateXLit", "RotateYLit", "RotateZLit",
                     "MirrorXLit", "MirrorYLit", "MirrorZLit", "PoseLit"}
