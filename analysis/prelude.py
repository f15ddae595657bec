"""The prelude directions of Part B (docs/language.md B2): unit vectors of the base frame.

`up down forward backward left right` are visible everywhere, as if declared before the
program; any user declaration of the name shadows them (name_binding.py). They are plain
data: constant folding (constants.py) gives a use its value, so lowering folds it to a
`Const` and no back end knows them.
"""

from __future__ import annotations

from collections.abc import Mapping
from types import MappingProxyType
from typing import Final

from rdsl.ir.vectors import CVectorValue

DIRECTIONS: Final[Mapping[str, CVectorValue]] = MappingProxyType({
    "up": CVectorValue((0.0, 0.0, 1.0, 0.0, 0.0, 0.0)),
    "down": CVectorValue((0.0, 0.0, -1.0, 0.0, 0.0, 0.0)),
    "forward": CVectorValue((1.0, 0.0, 0.0, 0.0, 0.0, 0.0)),
    "backward": CVectorValue((-1.0, 0.0, 0.0, 0.0, 0.0, 0.0)),
    "left": CVectorValue((0.0, 1.0, 0.0, 0.0, 0.0, 0.0)),
    "right": CVectorValue((0.0, -1.0, 0.0, 0.0, 0.0, 0.0)),
})
"""Each direction's value: a CVector of metres (a unit step) and zero angles."""
