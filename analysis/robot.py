"""The robot model and the source file, reached from any node through the `Compilation` root.

docs/design.md: the robot model is loaded once and reached through an attribute on the root. The
root of an analysed program is `Compilation ::= Program <Model:RobotModel> <File>`, so every
aspect asks `robot_model(node)` instead of keeping a model of its own beside the tree.
"""

from __future__ import annotations

from rdsl.aspects import Aspect
from rdsl.ast_spec.node import Node
from rdsl.ast_spec.rdsl_nodes import Compilation
from rdsl.robots.model import RobotModel

aspect = Aspect(__name__)

robot_model = aspect.inh("robot_model", on=Node)
"""The robot model the program is checked and run against (every node below the root)."""


@robot_model.equation(Compilation)
def _robot_model(root: Compilation, child: Node) -> RobotModel:
    return root.model


source_file = aspect.inh("source_file", on=Node)
"""The path of the program's source file, as diagnostics name it."""


@source_file.equation(Compilation)
def _source_file(root: Compilation, child: Node) -> str:
    return root.file
