"""The unit suffixes of number literals (docs/language.md A1, A4): the one table of them.

Each suffix makes a literal a length or an angle, and has a factor to the user unit of its
kind: metres for lengths, degrees for angles (`25 mm` is 0.025, `1 rad` 57.29...). The lexer
reads it (which words after a number are units), analysis too (the kind of a literal,
`analysis/units.py`; its value, `analysis/constants.literal_value`), and lowering.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from types import MappingProxyType
from typing import Final, Literal, NamedTuple, TypeAlias

UnitKind: TypeAlias = Literal["length", "angle"]


class Unit(NamedTuple):
    """A unit suffix, its kind, and the factor to the user unit of that kind."""

    suffix: str
    kind: UnitKind
    factor: float


UNITS: Final[Mapping[str, Unit]] = MappingProxyType({unit.suffix: unit for unit in (
    Unit("deg", "angle", 1.0),
    Unit("rad", "angle", 180.0 / math.pi),
    Unit("m", "length", 1.0),
    Unit("cm", "length", 0.01),
    Unit("mm", "length", 0.001),
)})
"""Every unit suffix -> its `Unit`, in the order the language documents them."""

def kind_of(suffix: str) -> UnitKind | None:
    """Whether `suffix` makes a literal a length or an angle; None for no (or no known)
    unit."""
    unit = UNITS.get(suffix)
    return None if unit is None else unit.kind


def factor_of(suffix: str) -> float:
    """The factor from `suffix` to the user unit of its kind; 1 for no (or no known) unit."""
    unit = UNITS.get(suffix)
    return 1.0 if unit is None else unit.factor
