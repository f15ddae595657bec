"""Poses as program text: CVector and JVector literals and a `moveVia(...)` call.

Program units (docs/language.md A4): a CVector is `[x, y, z, roll, pitch, yaw]` in metres
and degrees; a JVector is degrees per revolute joint and metres per prismatic joint. Numbers
are rounded to 0.1 mm and 0.01 degree (finer than the 1 mm and 1 degree that motions are
checked to), trailing zeros dropped, and -0 written as 0.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

LENGTH_DECIMALS = 4  # metres: 0.1 mm
ANGLE_DECIMALS = 2  # degrees: 0.01 degree


def number_text(value: float, decimals: int) -> str:
    """`value` rounded to `decimals` places, without trailing zeros or a minus on zero."""
    rounded = round(float(value), decimals)
    if rounded == 0 or not math.isfinite(rounded):
        return "0" if rounded == 0 else str(rounded)
    text = f"{rounded:.{decimals}f}".rstrip("0").rstrip(".")
    return text


def cvector_text(cvector: Sequence[float]) -> str:
    """The CVector literal of a pose in metres and degrees: `[0.3, 0.1, 0.2, 180, 0, 90]`."""
    x, y, z, roll, pitch, yaw = cvector
    parts = [number_text(v, LENGTH_DECIMALS) for v in (x, y, z)]
    # -180 and 180 degrees are one angle: written 180, as canonical angles are (A4)
    parts += [number_text(180.0 if round(v, ANGLE_DECIMALS) == -180 else v, ANGLE_DECIMALS)
              for v in (roll, pitch, yaw)]
    return "[" + ", ".join(parts) + "]"


def jvector_text(values: Sequence[float], prismatic: Sequence[bool]) -> str:
    """The JVector literal of joint values in program units (degrees, or metres where
    `prismatic`): `<0, -130, 135, 30, 0, 40, 0>`."""
    parts = [number_text(v, LENGTH_DECIMALS if p else ANGLE_DECIMALS)
             for v, p in zip(values, prismatic, strict=True)]
    return "<" + ", ".join(parts) + ">"


def move_via_text(component: str, cvectors: Sequence[Sequence[float]]) -> str | None:
    """`C.moveVia(v1, ..., vn, p)` through recorded poses, the last one the target; None for
    fewer than two poses (moveVia needs at least one via and a target, B3)."""
    if len(cvectors) < 2:
        return None
    return f"{component}.moveVia({', '.join(cvector_text(c) for c in cvectors)})"
