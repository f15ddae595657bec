"""The vector values of the language (docs/language.md A4), in the user units it writes them in."""

from __future__ import annotations

import attrs


@attrs.frozen
class CVectorValue:
    """A Cartesian pose `[x y z roll pitch yaw]`: metres and degrees (docs/language.md A4)."""

    values: tuple[float, float, float, float, float, float]


@attrs.frozen
class JVectorValue:
    """One value per joint, degrees for revolute and metres for prismatic joints."""

    values: tuple[float, ...]


@attrs.frozen
class ComponentValue:
    """A component as a value (docs/language.md B2): the name of a concrete component."""

    name: str


@attrs.frozen
class ObjectValue:
    """A world object as a value (B5): the object's name (its variable's name)."""

    name: str
