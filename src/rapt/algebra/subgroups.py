"""Hervé's twelve subgroups of the displacement group, as values with geometric data.

A subgroup is its kind plus a unit ``direction`` (axis of R, H, C, T(u), X, Y; normal of
T(P), G), a ``point`` (on the axis of R, H, C; centre of S) and a ``pitch`` (H, Y; mm/rad),
all in one frame. Unused data is stored as zeros. Conjugation is the one way to move it.

Every kind is described by three things used throughout the algebra: its rotations (none,
about one direction, or all of SO(3)), the fixed offset a rotation drags along (an axis
point, a pitch) and its subspace L of pure translations (0, a line, a plane or all of R^3).

>>> H = cylinder((0, 0, 0), (0, 0, 1))
>>> H.dim, H.contains(translation((0, 0, 5)))
(2, True)
"""
from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import field
from enum import Enum

import numpy as np

from . import _vec as V
from rapt.constructors import field_writer, fields_constructor
from ._vec import Mat, Vec
from .tolerance import DEFAULT_TOL, Tolerance
from .transforms import ArrayLike, exp, translation

from rapt.records import record


class SubgroupKind(Enum):
    """The twelve kinds; the value is the usual symbol."""

    E = "E"
    TU = "T(u)"
    R = "R"
    H = "H"
    TP = "T(P)"
    C = "C"
    T = "T"
    G = "G"
    S = "S"
    Y = "Y"
    X = "X"
    D = "D"

    # a member hashes by identity, in C (members are singletons compared by identity):
    # Enum's own __hash__ is a Python-level call, too dear on the inner loop's lookups
    __hash__ = object.__hash__


K = SubgroupKind
# (rotation dimension, translation-subspace dimension) per kind; dim = rot + trans except
# for H, R, C, Y, S where a rotation also moves the origin (still counted once).
ROT_DIM: dict[SubgroupKind, int] = {
    K.E: 0, K.TU: 0, K.TP: 0, K.T: 0,
    K.R: 1, K.H: 1, K.C: 1, K.G: 1, K.Y: 1, K.X: 1,
    K.S: 3, K.D: 3,
}
L_DIM: dict[SubgroupKind, int] = {
    K.E: 0, K.TU: 1, K.TP: 2, K.T: 3,
    K.R: 0, K.H: 0, K.C: 1, K.G: 2, K.Y: 2, K.X: 3,
    K.S: 0, K.D: 3,
}
DIM: dict[SubgroupKind, int] = {k: ROT_DIM[k] + L_DIM[k] for k in K}
HAS_DIRECTION = frozenset({K.TU, K.R, K.H, K.TP, K.C, K.G, K.Y, K.X})
HAS_POINT = frozenset({K.R, K.H, K.C, K.S})
HAS_PITCH = frozenset({K.H, K.Y})

Subspace = tuple[int, Vec]
"""A linear subspace of R^3: (dim, vec), vec = direction of a line or normal of a plane."""


def _ro(a: Vec) -> np.ndarray:
    arr = np.array(a, dtype=float)
    arr.setflags(write=False)
    return arr


def _floats3(a: ArrayLike) -> tuple[float, ...]:
    """The numbers of `a`, flattened, as floats; tuples and float arrays of 3 skip numpy."""
    if type(a) is tuple and len(a) == 3:
        x, y, z = a
        if type(x) is float and type(y) is float and type(z) is float:
            return a
    elif type(a) is np.ndarray and a.shape == (3,) and a.dtype == np.float64:
        x, y, z = a.tolist()
        return (x, y, z)
    return tuple(float(x) for x in np.asarray(a, dtype=float).reshape(-1))


def _fmt(x: float) -> str:
    s = f"{x:.6g}"
    return "0" if s in ("-0", "0") else s


def _fmtv(v: Vec) -> str:
    return "(" + ", ".join(_fmt(c) for c in v) + ")"


def split(T: np.ndarray) -> tuple[Mat, Vec]:
    """A 4x4 array as (rotation rows, translation) tuples."""
    a0, a1, a2, a3, b0, b1, b2, b3, c0, c1, c2, c3, _, _, _, _ = T.ravel().tolist()
    return ((a0, a1, a2), (b0, b1, b2), (c0, c1, c2)), (a3, b3, c3)


_fromiter = np.fromiter
_FLOAT = np.dtype(float)


def join(R: Mat, t: Vec) -> np.ndarray:
    """(rotation rows, translation) as a 4x4 array."""
    (a0, a1, a2), (b0, b1, b2), (c0, c1, c2) = R
    # np.fromiter over a flat tuple is the cheapest way to a fresh 4x4 float array
    return _fromiter((a0, a1, a2, t[0], b0, b1, b2, t[1], c0, c1, c2, t[2], 0.0, 0.0, 0.0, 1.0),
                     _FLOAT, 16).reshape(4, 4)


def project_onto(L: Subspace, x: Vec) -> Vec:
    """Orthogonal projection of x onto the subspace L."""
    d, a = L
    if d == 0:
        return V.ZERO
    if d == 3:
        return x
    if d == 1:
        return V.scale(V.dot(x, a), a)
    return V.perp(x, a)


_KIND_DATA: dict[SubgroupKind, tuple[int, int, int, bool, bool, bool]] = {
    k: (ROT_DIM[k], L_DIM[k], DIM[k], k in HAS_DIRECTION, k in HAS_POINT, k in HAS_PITCH) for k in K
}


@record(frozen=True, eq=False, init=False, slots=True)
class Subgroup:
    """A displacement subgroup: ``kind`` plus geometric data in one frame.

    ``Subgroup(kind, direction, point, pitch=0.0)``; ``direction`` and ``point`` read back
    as read-only float arrays (unit direction; zeros where the kind has no such datum), and
    as tuples of floats (``direction_tuple``, ``point_tuple``). The kind's structure is
    stored with it, since the inner loop reads it at every step: ``dim``, ``rot_dim`` (0: no
    rotation; 1: rotations about ``direction``; 3: all of SO(3)) and ``translations`` (L,
    the subspace of pure translations in the group).
    """

    kind: SubgroupKind
    pitch: float
    _u: Vec = field(repr=False)
    _c: Vec = field(repr=False)
    dim: int = field(repr=False)
    rot_dim: int = field(repr=False)
    _ld: int = field(repr=False)
    translations: Subspace = field(repr=False)

    def __init__(self, kind: SubgroupKind, direction: ArrayLike, point: ArrayLike, pitch: float = 0.0) -> None:
        if not isinstance(kind, SubgroupKind):
            raise ValueError(f"not a subgroup kind: {kind!r}")
        u = _floats3(direction)
        c = _floats3(point)
        if len(u) != 3 or len(c) != 3:
            raise ValueError("direction and point must be 3-vectors")
        pitch = float(pitch)
        isf = math.isfinite
        if not (isf(u[0]) and isf(u[1]) and isf(u[2]) and isf(c[0]) and isf(c[1]) and isf(c[2])
                and isf(pitch)):
            raise ValueError("subgroup data must be finite")
        rd, ld, dim, has_dir, has_point, has_pitch = _KIND_DATA[kind]
        if has_dir:
            n = V.norm(u)
            if not n > 1e-12:
                raise ValueError(f"{kind.value} needs a non-zero direction")
            u = (u[0] / n, u[1] / n, u[2] / n)
        else:
            u = V.ZERO
        _fill(self, kind, pitch if has_pitch else 0.0, u, c if has_point else V.ZERO, dim, rd, ld,
              (ld, u if ld == 1 or ld == 2 else V.ZERO))

    @staticmethod
    def _fast(kind: SubgroupKind, u: Vec = V.ZERO, c: Vec = V.ZERO, pitch: float = 0.0) -> Subgroup:
        """Trusted constructor for the inner loop: u already unit, unused data zero."""
        rd, ld, dim, _, _, _ = _KIND_DATA[kind]
        return _make(kind, pitch, u, c, dim, rd, ld, (ld, u if ld == 1 or ld == 2 else V.ZERO))

    @property
    def direction(self) -> np.ndarray:
        """Unit axis (R, H, C, T(u), X, Y) or plane normal (T(P), G); zeros otherwise."""
        return _ro(self._u)

    @property
    def point(self) -> np.ndarray:
        """A point on the axis (R, H, C) or the centre (S); zeros otherwise."""
        return _ro(self._c)

    @property
    def direction_tuple(self) -> Vec:
        """``direction`` as a tuple of floats."""
        return self._u

    @property
    def point_tuple(self) -> Vec:
        """``point`` as a tuple of floats."""
        return self._c

    # -- structure -----------------------------------------------------------------
    @property
    def screw_offset(self) -> Vec:
        """v0 = c x u + p u: the linear part of the unit rotation twist (rot_dim 1)."""
        return V.axpy(self.pitch, self._u, V.cross(self._c, self._u))

    def __repr__(self) -> str:
        return f"Subgroup({self.describe()})"

    # -- parameterisation ----------------------------------------------------------
    def basis(self) -> np.ndarray:
        """k x 6 twists (v, w) spanning the Lie algebra; k = dim."""
        u, c, k = self._u, self._c, self.kind
        rows: list[Sequence[float]] = []
        if self.rot_dim == 1:
            rows.append(self.screw_offset + u)
        elif k is K.S:
            rows.extend(V.cross(c, e) + e for e in (V.EX, V.EY, V.EZ))
        elif k is K.D:
            rows.extend(V.ZERO + e for e in (V.EX, V.EY, V.EZ))
        d, a = self.translations
        if d == 1:
            rows.append(a + V.ZERO)
        elif d == 2:
            e1 = V.any_perp(a)
            rows.extend((e1 + V.ZERO, V.cross(a, e1) + V.ZERO))
        elif d == 3:
            rows.extend(e + V.ZERO for e in (V.EX, V.EY, V.EZ))
        return np.array(rows, dtype=float).reshape(len(rows), 6)

    def element(self, params: ArrayLike) -> np.ndarray:
        """exp(params @ basis()): the member with these Lie-algebra coordinates."""
        x = np.asarray(params, dtype=float).reshape(-1)
        if x.shape != (self.dim,):
            raise ValueError(f"{self.kind.value} takes {self.dim} parameters, got {x.shape[0]}")
        if self.dim == 0:
            return np.eye(4)
        return exp(x @ self.basis())

    # -- membership and projection ---------------------------------------------------
    def _project(self, R: Mat, t: Vec) -> tuple[Mat, Vec]:
        """Nearest member: nearest allowed rotation (Frobenius), then nearest translation."""
        rd = self.rot_dim
        u, c = self._u, self._c
        if rd == 0:
            Rm: Mat = V.IDENTITY
            off = V.ZERO
        elif rd == 1:
            th = V.angle_about(R, u)
            Rm = V.rot(u, th)
            off = V.sub(c, V.matvec(Rm, c))  # (I - R) c, perpendicular to u
            if self.pitch != 0.0:
                if self._ld != 3:
                    # The angle is only known mod 2 pi; the axial travel picks the turn.
                    th += V.TWO_PI * round((V.dot(t, u) / self.pitch - th) / V.TWO_PI)
                off = V.axpy(self.pitch * th, u, off)
        else:
            Rm = R
            off = V.sub(c, V.matvec(R, c))
        tm = V.add(off, project_onto(self.translations, V.sub(t, off)))
        return Rm, tm

    def project(self, T: np.ndarray) -> np.ndarray:
        """The member nearest T: rotation first, then translation (see ``_project``)."""
        R, t = split(T)
        return join(*self._project(R, t))

    def _contains(self, R: Mat, t: Vec, tol: Tolerance) -> bool:
        Rm, tm = self._project(R, t)
        return V.norm(V.sub(t, tm)) <= tol.linear and V.angle_between(R, Rm) <= tol.angular

    def contains(self, T: np.ndarray, tol: Tolerance = DEFAULT_TOL) -> bool:
        """T is a member within tol (its nearest member is that close)."""
        return self._contains(*split(T), tol)

    # -- moving it ---------------------------------------------------------------------
    def _conjugate(self, R: Mat, t: Vec) -> Subgroup:
        kind = self.kind
        if kind is K.E or kind is K.D or kind is K.T:  # invariant under conjugation
            return self
        _, _, _, has_dir, has_point, _ = _KIND_DATA[kind]
        u = V.matvec(R, self._u) if has_dir else V.ZERO
        c = V.add(V.matvec(R, self._c), t) if has_point else V.ZERO
        return Subgroup._fast(kind, u, c, self.pitch)

    def conjugate(self, g: np.ndarray) -> Subgroup:
        """g H g^-1: the same subgroup moved by g (its data expressed after g)."""
        kind = self.kind
        if kind is K.E or kind is K.D or kind is K.T:
            return self
        # _conjugate(*split(g)), inlined: the same products in the same order
        r0, r1, r2, t0, r3, r4, r5, t1, r6, r7, r8, t2, _, _, _, _ = g.ravel().tolist()
        _, _, _, has_dir, has_point, _ = _KIND_DATA[kind]
        if has_dir:
            x, y, z = self._u
            u = (r0 * x + r1 * y + r2 * z, r3 * x + r4 * y + r5 * z, r6 * x + r7 * y + r8 * z)
        else:
            u = V.ZERO
        if has_point:
            x, y, z = self._c
            c = (r0 * x + r1 * y + r2 * z + t0, r3 * x + r4 * y + r5 * z + t1, r6 * x + r7 * y + r8 * z + t2)
        else:
            c = V.ZERO
        rd, ld, dim, _, _, _ = _KIND_DATA[kind]   # Subgroup._fast, inlined
        return _make(kind, self.pitch, u, c, dim, rd, ld, (ld, u if ld == 1 or ld == 2 else V.ZERO))

    # -- comparisons ---------------------------------------------------------------------
    def includes(self, other: Subgroup, tol: Tolerance = DEFAULT_TOL) -> bool:
        """other is a subgroup of self (identity components)."""
        from ._structure import intersect_subgroups

        return intersect_subgroups(self, other, tol).dim == other.dim

    def same_as(self, other: Subgroup, tol: Tolerance = DEFAULT_TOL) -> bool:
        """self and other are the same set."""
        return self.dim == other.dim and self.includes(other, tol)

    def describe(self) -> str:
        """Plain English, e.g. 'rotation about the line through (50, 50, 0) along (0, 0, 1)'."""
        k = self.kind
        if k is K.E:
            return "no motion"
        if k is K.T:
            return "any translation"
        if k is K.D:
            return "any motion"
        if k is K.S:
            return f"rotation about the point {_fmtv(self._c)}"
        u = _fmtv(self._u)
        if k is K.TU:
            return f"translation along {u}"
        if k is K.TP:
            return f"translation in the plane normal to {u}"
        if k is K.G:
            return f"planar motion: translation perpendicular to {u} and rotation about any axis along it"
        if k is K.Y:
            return (f"translation perpendicular to {u} and screw motion along it, "
                    f"pitch {_fmt(self.pitch)} mm/rad")
        if k is K.X:
            return f"any translation and rotation about any axis along {u}"
        line = f"the line through {_fmtv(self._c)} along {u}"
        if k is K.R:
            return f"rotation about {line}"
        if k is K.H:
            return f"screw motion about {line}, pitch {_fmt(self.pitch)} mm/rad"
        return f"rotation about and translation along {line}"  # C


_make: Callable[[SubgroupKind, float, Vec, Vec, int, int, int, Subspace], Subgroup] = fields_constructor(Subgroup)
_fill: Callable[[Subgroup, SubgroupKind, float, Vec, Vec, int, int, int, Subspace], None] = field_writer(Subgroup)


# -- constructors ---------------------------------------------------------------------------
_Z = (0.0, 0.0, 0.0)


def identity() -> Subgroup:
    """E = {I}."""
    return IDENTITY


def translation_line(u: ArrayLike) -> Subgroup:
    """T(u): translations along u."""
    return Subgroup(K.TU, u, _Z)


def rotation(point: ArrayLike, u: ArrayLike) -> Subgroup:
    """R(N, u): rotations about the line through point along u."""
    return Subgroup(K.R, u, point)


def screw(point: ArrayLike, u: ArrayLike, pitch: float) -> Subgroup:
    """H(N, u, p): rotation by t about the line with translation p t along u."""
    return Subgroup(K.H, u, point, float(pitch))


def translation_plane(normal: ArrayLike) -> Subgroup:
    """T(P): translations perpendicular to normal."""
    return Subgroup(K.TP, normal, _Z)


def cylinder(point: ArrayLike, u: ArrayLike) -> Subgroup:
    """C(N, u): rotation about and translation along the line through point along u."""
    return Subgroup(K.C, u, point)


def translation_space() -> Subgroup:
    """T: all translations."""
    return TRANSLATIONS


def planar(normal: ArrayLike) -> Subgroup:
    """G(u): translations perpendicular to u and rotations about any axis along u."""
    return Subgroup(K.G, normal, _Z)


def sphere(centre: ArrayLike) -> Subgroup:
    """S(N): rotations about the point centre."""
    return Subgroup(K.S, _Z, centre)


def translating_screw(u: ArrayLike, pitch: float) -> Subgroup:
    """Y(u, p): translations perpendicular to u combined with screws of pitch p along u."""
    return Subgroup(K.Y, u, _Z, float(pitch))


def schoenflies(u: ArrayLike) -> Subgroup:
    """X(u): all translations and rotations about any axis along u."""
    return Subgroup(K.X, u, _Z)


def whole() -> Subgroup:
    """D: every displacement."""
    return WHOLE


# The data-free kinds are shared values (subgroups are immutable).
IDENTITY = Subgroup(K.E, _Z, _Z)
TRANSLATIONS = Subgroup(K.T, _Z, _Z)
WHOLE = Subgroup(K.D, _Z, _Z)


__all__ = [
    "SubgroupKind", "Subgroup", "DIM", "identity", "translation_line", "rotation", "screw",
    "translation_plane", "cylinder", "translation_space", "planar", "sphere",
    "translating_screw", "schoenflies", "whole",
]
