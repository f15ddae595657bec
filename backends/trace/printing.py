"""`print` formatting (docs/language.md B7), shared by every back end that prints.

The line is the arguments concatenated with no separator: strings as they are, ints in full,
floats as C's `%g`, bools `true`/`false`, components by name, CVectors `[x, y, z, roll,
pitch, yaw]` and JVectors `<a, b, ...>` in the program's units (metres, degrees) with every
angle of a CVector normalised into (-180, 180] (within 1e-9 degrees of -180 counts as 180),
and -0 printed as 0; an angle that `%g` rounds to -180 (-179.9999996) prints as 180, so a
printed angle is always in (-180, 180] as written. JVector elements are printed as they are
(a joint may turn beyond 180 degrees). The clock prefix is `[12.000 s] `.
"""

from __future__ import annotations

import math

from rdsl.ir.transformation import Transformation
from rdsl.ir.vectors import ComponentValue, CVectorValue, JVectorValue, ObjectValue

ANGLE_TOLERANCE = 1e-9  # degrees: an angle this close to -180 prints as 180


def format_float(value: float) -> str:
    """`%g`, with -0 as 0."""
    text = f"{value:g}"
    return "0" if text == "-0" else text


def normalise_angle(degrees: float) -> float:
    """An angle in degrees mapped into (-180, 180]; within 1e-9 of -180 it is 180."""
    if not math.isfinite(degrees):
        return degrees
    wrapped = math.fmod(degrees, 360.0)
    if wrapped > 180.0:
        wrapped -= 360.0
    elif wrapped <= -180.0:
        wrapped += 360.0
    if wrapped <= -180.0 + ANGLE_TOLERANCE:
        wrapped = 180.0
    return wrapped


def format_angle(degrees: float) -> str:
    """A CVector angle: normalised, then `%g`; a text of -180 (rounded up from just above
    -180) is 180, the same direction, so the printed text stays in (-180, 180]."""
    text = format_float(normalise_angle(degrees))
    return "180" if text == "-180" else text


def format_value(value: object) -> str:
    """One `print` argument as B7 writes it."""
    if isinstance(value, str):
        return value
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return format_float(value)
    if isinstance(value, CVectorValue):
        position = [format_float(v) for v in value.values[:3]]
        angles = [format_angle(v) for v in value.values[3:]]
        return "[" + ", ".join(position + angles) + "]"
    if isinstance(value, JVectorValue):
        return "<" + ", ".join(format_float(v) for v in value.values) + ">"
    if isinstance(value, ComponentValue | ObjectValue):
        return value.name
    if isinstance(value, Transformation):
        return repr(value)
    return str(value)


def print_line(values: list[object]) -> str:
    """The text of a `print` event: the arguments concatenated."""
    return "".join(format_value(v) for v in values)


def clock_prefix(seconds: float) -> str:
    """`[12.000 s] `: the program clock in front of a printed line."""
    return f"[{seconds:.3f} s] "
