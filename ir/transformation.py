"""The Transformation algebra of docs/language.md A5: the one implementation every stage shares.

A Transformation is the value `(s, Q, t, F)`: a positive scale `s`, an orthogonal 3x3 matrix
`Q`, a translation `t` (metres) and an orthogonal right factor `F`. It maps a pose with position
`p` and orientation `R` to `(s·Q·p + t, Q·R·F)`. The constructors of A5 are:

| constructor            | s | Q          | t     | F |
|------------------------|---|------------|-------|---|
| Translate v            | 1 | I          | v.xyz | I |
| Scale s                | s | I          | 0     | I |
| RotateX/Y/Z a (deg)    | 1 | Rot(a)     | 0     | I |
| MirrorX/Y/Z            | 1 | M          | 0     | M |

Composition `A << B` (B first, then A) is `(sA·sB, QA·QB, sA·QA·tB + tA, FB·FA)`. Every
constructor has `det Q = det F`, and composition keeps it, so every mapped orientation
`Q·R·F` is a proper rotation; the constructor of the class checks that invariant.

The value is immutable (plain tuples of floats); equality is within a tolerance, and the
hash is therefore only the orientation class (`det Q`), the one discrete feature that equal
values always share. numpy is imported by the functions that compute, not by the module:
`rdsl check` of a program without transformations or Cartesian targets never loads it.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import TYPE_CHECKING, Literal, TypeAlias

import attrs

from rdsl.ir.vectors import CVectorValue

if TYPE_CHECKING:
    from rdsl.ir.poses import Matrix

Vec3: TypeAlias = tuple[float, float, float]
Mat3: TypeAlias = tuple[Vec3, Vec3, Vec3]
TransformationKind: TypeAlias = Literal[
    "Translate", "Scale", "RotateX", "RotateY", "RotateZ", "MirrorX", "MirrorY", "MirrorZ",
    "Pose",
]

REL_TOL = 1e-9
ABS_TOL = 1e-9
ORTHOGONALITY_TOL = 1e-6
TRANSLATE_ANGLES_WARNING = "the angles of a Translate vector are ignored (they should be 0)"


def _floats3(value: object) -> Vec3 | None:
    """Three Python numbers as floats, or None when `value` is not such a tuple or list
    (the common case, converted without numpy)."""
    if isinstance(value, tuple | list) and len(value) == 3:
        x, y, z = value
        if isinstance(x, int | float) and isinstance(y, int | float) and isinstance(z, int | float):
            return (float(x), float(y), float(z))
    return None


def _vec3(value: Sequence[float] | Matrix) -> Vec3:
    fast = _floats3(value)
    if fast is not None:
        return fast
    import numpy as np

    x, y, z = (float(v) for v in np.asarray(value, dtype=float).reshape(3))
    return (x, y, z)


def _mat3(value: Sequence[Sequence[float]] | Matrix) -> Mat3:
    if isinstance(value, tuple | list) and len(value) == 3:
        rows = (_floats3(value[0]), _floats3(value[1]), _floats3(value[2]))
        if rows[0] is not None and rows[1] is not None and rows[2] is not None:
            return rows  # type: ignore[return-value]
    import numpy as np

    array = np.asarray(value, dtype=float).reshape(3, 3)
    return (_vec3(array[0]), _vec3(array[1]), _vec3(array[2]))


_IDENTITY3: Mat3 = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))


def _check_orthogonal(name: str, m: Mat3) -> float:
    """Raise ValueError unless `m` is orthogonal (`m·mᵀ = I` within numpy's `allclose` with
    `atol=ORTHOGONALITY_TOL`); return its determinant (+1 or -1). In plain floats: for a
    3x3 matrix that is faster than through numpy, and needs no numpy import."""
    finite = all(math.isfinite(v) for row in m for v in row)
    for i in range(3):
        for j in range(3):
            dot = m[i][0] * m[j][0] + m[i][1] * m[j][1] + m[i][2] * m[j][2]
            want = 1.0 if i == j else 0.0
            if not (finite and abs(dot - want) <= ORTHOGONALITY_TOL + 1e-05 * want):
                raise ValueError(
                    f"the {name} matrix of a Transformation must be orthogonal, got {m}")
    return 1.0 if _det3(m) > 0 else -1.0


def _det3(m: Mat3) -> float:
    (a, b, c), (d, e, f), (g, h, k) = m
    return a * (e * k - f * h) - b * (d * k - f * g) + c * (d * h - e * g)


def _close(a: float, b: float) -> bool:
    return math.isclose(a, b, rel_tol=REL_TOL, abs_tol=ABS_TOL)


def _fmt(x: float) -> str:
    text = f"{x:.6g}"
    return "0" if text == "-0" else text


def _fmt_mat(m: Mat3) -> str:
    return "[" + ", ".join("[" + ", ".join(_fmt(v) for v in row) + "]" for row in m) + "]"


@attrs.frozen(eq=False, repr=False)
class Transformation:
    """`(scale, orthogonal, translation, right)`: maps (p, R) to (s·Q·p + t, Q·R·F)."""

    scale: float = attrs.field(converter=float)
    orthogonal: Mat3 = attrs.field(converter=_mat3)
    translation: Vec3 = attrs.field(converter=_vec3)
    right: Mat3 = attrs.field(converter=_mat3)

    def __attrs_post_init__(self) -> None:
        if not (math.isfinite(self.scale) and self.scale > 0):
            raise ValueError(f"the scale of a Transformation must be > 0, got {_fmt(self.scale)}")
        if not all(math.isfinite(v) for v in self.translation):
            raise ValueError(f"the translation must be finite, got {self.translation}")
        if _check_orthogonal("orthogonal", self.orthogonal) != _check_orthogonal(
            "right", self.right
        ):
            raise ValueError(
                "det(orthogonal) must equal det(right), or orientations would not stay rotations"
            )

    # --- the algebra ---------------------------------------------------------------------

    def __lshift__(self, inner: Transformation) -> Transformation:
        """`self << inner`: apply `inner` first, then `self` (A5)."""
        return compose(self, inner)

    def inverse(self) -> Transformation:
        """The transformation that undoes this one: `T << T.inverse()` is the identity."""
        q_t = _transpose(self.orthogonal)
        x, y, z = _matvec(q_t, self.translation)
        s = self.scale
        return Transformation(1.0 / s, q_t, (-x / s, -y / s, -z / s), _transpose(self.right))

    @property
    def reverses_orientation(self) -> bool:
        """True for an odd number of mirrors: det Q = det F = -1."""
        return _det3(self.orthogonal) < 0

    def is_identity(self) -> bool:
        return self == IDENTITY

    # --- application ---------------------------------------------------------------------

    def apply_position(self, p: Sequence[float] | Matrix) -> Vec3:
        """`s·Q·p + t`, metres."""
        x, y, z = _matvec(self.orthogonal, _vec3(p))
        s, t = self.scale, self.translation
        return (s * x + t[0], s * y + t[1], s * z + t[2])

    def apply_rotation(self, rotation: Matrix) -> Matrix:
        """`Q·R·F`: a proper rotation whenever R is one."""
        import numpy as np

        return np.array(self.orthogonal) @ np.asarray(rotation, dtype=float) @ np.array(self.right)

    # --- value semantics -----------------------------------------------------------------

    def is_close(
        self, other: Transformation, rel_tol: float = REL_TOL, abs_tol: float = ABS_TOL
    ) -> bool:
        """Every number of the two values agrees within the tolerances."""
        isclose = math.isclose
        for a, b in zip(self.flat(), other.flat(), strict=True):
            if a != b and not isclose(a, b, rel_tol=rel_tol, abs_tol=abs_tol):
                return False
        return True

    def flat(self) -> tuple[float, ...]:
        """The 22 numbers of the value: scale, Q by rows, translation, F by rows."""
        (q0, q1, q2), (f0, f1, f2) = self.orthogonal, self.right
        return (self.scale, *q0, *q1, *q2, *self.translation, *f0, *f1, *f2)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Transformation):
            return NotImplemented
        return self is other or self.is_close(other)

    def __hash__(self) -> int:
        # Tolerant equality is not transitive: only a discrete invariant hashes consistently.
        return hash(("Transformation", self.reverses_orientation))

    def __repr__(self) -> str:
        return (
            f"Transformation(scale={_fmt(self.scale)}, orthogonal={_fmt_mat(self.orthogonal)}, "
            f"translation=[{', '.join(_fmt(v) for v in self.translation)}], "
            f"right={_fmt_mat(self.right)})"
        )


IDENTITY = Transformation(1.0, _IDENTITY3, (0.0, 0.0, 0.0), _IDENTITY3)


def _transpose(a: Mat3) -> Mat3:
    (a0, a1, a2), (b0, b1, b2), (c0, c1, c2) = a
    return ((a0, b0, c0), (a1, b1, c1), (a2, b2, c2))


def _matmul(a: Mat3, b: Mat3) -> Mat3:
    (b0, b1, b2) = b
    rows = tuple((r[0] * b0[0] + r[1] * b1[0] + r[2] * b2[0],
                  r[0] * b0[1] + r[1] * b1[1] + r[2] * b2[1],
                  r[0] * b0[2] + r[1] * b1[2] + r[2] * b2[2]) for r in a)
    return rows  # type: ignore[return-value]


def _matvec(a: Mat3, v: Sequence[float]) -> Vec3:
    x, y, z = v
    r0, r1, r2 = a
    return (r0[0] * x + r0[1] * y + r0[2] * z, r1[0] * x + r1[1] * y + r1[2] * z,
            r2[0] * x + r2[1] * y + r2[2] * z)


def compose(outer: Transformation, inner: Transformation) -> Transformation:
    """`outer << inner`: `inner` applied first, then `outer` (A5; associative). In plain
    floats: 3x3 products are several times faster than through numpy arrays. The identity
    on either side gives the other operand itself."""
    if inner is IDENTITY:
        return outer
    if outer is IDENTITY:
        return inner
    s = outer.scale
    moved = _matvec(outer.orthogonal, inner.translation)
    t = outer.translation
    return Transformation(
        s * inner.scale,
        _matmul(outer.orthogonal, inner.orthogonal),
        (s * moved[0] + t[0], s * moved[1] + t[1], s * moved[2] + t[2]),
        _matmul(inner.right, outer.right),
    )


# --- constructors (A5) ---------------------------------------------------------------------


def identity() -> Transformation:
    return IDENTITY


def _xyz(v: CVectorValue | Sequence[float]) -> Sequence[float]:
    return v.values if isinstance(v, CVectorValue) else v


def translate(v: CVectorValue | Sequence[float]) -> Transformation:
    """`Translate v`: adds `v.xyz` (metres). Angles of v are ignored: see `translate_has_angles`,
    the caller reports the warning where it knows the source position."""
    values = _xyz(v)
    return Transformation(1.0, _IDENTITY3, tuple(values[:3]), _IDENTITY3)


def translate_has_angles(v: CVectorValue | Sequence[float]) -> bool:
    """True when a Translate vector has non-zero angles (A5: a warning, they are ignored)."""
    return any(float(a) != 0.0 for a in _xyz(v)[3:6])


def scale(s: float) -> Transformation:
    """`Scale s`: multiplies positions by s > 0; ValueError otherwise."""
    if not (math.isfinite(s) and s > 0):
        raise ValueError(f"Scale needs a factor greater than 0, found {_fmt(float(s))}")
    return Transformation(s, _IDENTITY3, (0.0, 0.0, 0.0), _IDENTITY3)


def _cos_sin_degrees(angle: float) -> tuple[float, float]:
    """cos and sin of an angle in degrees, exact at multiples of 90 (so RotateZ 90 is exact)."""
    if not math.isfinite(angle):
        raise ValueError(f"a rotation angle must be finite, got {angle}")
    quarter, rest = divmod(float(angle), 90.0)
    if rest == 0.0:
        return ((1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0))[int(quarter) % 4]
    radians = math.radians(angle)
    return math.cos(radians), math.sin(radians)


def _rotation(axis: int, degrees: float) -> Transformation:
    c, s = _cos_sin_degrees(degrees)
    i, j = [k for k in range(3) if k != axis]
    if axis == 1:  # about Y the cyclic order is (z, x): keep a right-handed rotation
        i, j = j, i
    m = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
    m[i][i], m[i][j], m[j][i], m[j][j] = c, -s, s, c
    return Transformation(1.0, m, (0.0, 0.0, 0.0), _IDENTITY3)


def rotate_x(degrees: float) -> Transformation:
    return _rotation(0, degrees)


def rotate_y(degrees: float) -> Transformation:
    return _rotation(1, degrees)


def rotate_z(degrees: float) -> Transformation:
    return _rotation(2, degrees)


def _mirror(axis: int) -> Transformation:
    m = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
    m[axis][axis] = -1.0
    return Transformation(1.0, m, (0.0, 0.0, 0.0), m)


def mirror_x() -> Transformation:
    """Reflection in the plane orthogonal to X (the YZ plane)."""
    return _mirror(0)


def mirror_y() -> Transformation:
    """Reflection in the plane orthogonal to Y (XZ): the YuMi's left workspace onto the right."""
    return _mirror(1)


def mirror_z() -> Transformation:
    """Reflection in the plane orthogonal to Z (the XY plane)."""
    return _mirror(2)


def construct(kind: TransformationKind, argument: object) -> Transformation:
    """The constructor named by the language keyword `kind` (lowered `MakeTransformation`).

    `argument` is a CVectorValue for Translate, a number for Scale and Rotate*, ignored for
    Mirror*. Raises ValueError for a bad argument (Scale <= 0, a missing or mistyped one).
    """
    if kind.startswith("Mirror"):
        return _mirror("XYZ".index(kind[-1]))
    if kind == "Translate":
        if not isinstance(argument, CVectorValue):
            raise ValueError(f"Translate needs a CVector, got {argument!r}")
        return translate(argument)
    if kind == "Pose":
        if not isinstance(argument, CVectorValue):
            raise ValueError(f"Pose needs a CVector, got {argument!r}")
        return pose_frame(argument)
    if not isinstance(argument, int | float) or isinstance(argument, bool):
        raise ValueError(f"{kind} needs a number, got {argument!r}")
    if kind == "Scale":
        return scale(float(argument))
    return _rotation("XYZ".index(kind[-1]), float(argument))


def pose_frame(frame: CVectorValue) -> Transformation:
    """`Pose p` (docs/language.md B5): the rigid map of the base frame onto the frame at p, so
    a pose q written in p's frame is p·q in the base frame (RAPID work objects)."""
    from rdsl.ir.poses import cvector_to_matrix  # numpy: only where a Pose is built

    m = cvector_to_matrix(frame.values)
    return Transformation(1.0, m[:3, :3], m[:3, 3], _IDENTITY3)


# --- application to poses ------------------------------------------------------------------


def apply_pose(t: Transformation, pose: Matrix) -> Matrix:
    """Map a 4x4 homogeneous pose (metres): position `s·Q·p + t`, orientation `Q·R·F`."""
    import numpy as np

    m = np.asarray(pose, dtype=float)
    out = np.eye(4)
    out[:3, :3] = t.apply_rotation(m[:3, :3])
    out[:3, 3] = t.apply_position(m[:3, 3])
    return out


def apply_cvector(t: Transformation, v: CVectorValue) -> CVectorValue:
    """Map a CVector (metres, degrees); the angles of the result are canonical URDF rpy."""
    from rdsl.ir.poses import cvector_to_matrix, matrix_to_cvector

    return CVectorValue(matrix_to_cvector(apply_pose(t, cvector_to_matrix(v.values))))
