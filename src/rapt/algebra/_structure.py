"""Intersections and products of subgroups, computed from their geometric data.

Every subgroup is (rotations, screw offset v0, translation subspace L): its Lie algebra is
span{(v0, u)} + L for rotations about u, {(c x w, w)} + L for all rotations about c, or L
alone. Intersections and sums of these algebras are worked out case by case on that data;
the result is classified back into one of the twelve kinds. This covers every pair of
kinds, not a table of names. Intersections are of identity components: screws can add a
discrete part (e.g. H ∩ T(u) = {2 pi k p u}) that is deliberately ignored.
"""
from __future__ import annotations

from . import _vec as V
from ._vec import Vec
from .subgroups import IDENTITY, TRANSLATIONS, WHOLE, Subgroup, SubgroupKind, Subspace
from .tolerance import Tolerance

K = SubgroupKind
_L0: Subspace = (0, V.ZERO)
_L3: Subspace = (3, V.ZERO)


# -- linear subspaces of R^3 ------------------------------------------------------------
def sub_sum(L1: Subspace, L2: Subspace, tol: Tolerance) -> Subspace:
    """L1 + L2."""
    d1, a = L1
    d2, b = L2
    if d1 == 0 or d2 == 3:
        return L2
    if d2 == 0 or d1 == 3:
        return L1
    if d1 == 1 and d2 == 1:
        n = V.cross(a, b)
        s = V.norm(n)
        return L1 if s <= tol.angular else (2, V.scale(1.0 / s, n))
    if d1 == 2 and d2 == 2:
        return L1 if V.parallel(a, b, tol.angular) else _L3
    line, n = (a, b) if d1 == 1 else (b, a)
    return (L2 if d1 == 1 else L1) if abs(V.dot(line, n)) <= tol.angular else _L3


def sub_intersect(L1: Subspace, L2: Subspace, tol: Tolerance) -> Subspace:
    """L1 ∩ L2."""
    d1, a = L1
    d2, b = L2
    if d1 == 0 or d2 == 3:
        return L1
    if d2 == 0 or d1 == 3:
        return L2
    if d1 == 1 and d2 == 1:
        return L1 if V.parallel(a, b, tol.angular) else _L0
    if d1 == 2 and d2 == 2:
        n = V.cross(a, b)
        s = V.norm(n)
        return L1 if s <= tol.angular else (1, V.scale(1.0 / s, n))
    line, n = (a, b) if d1 == 1 else (b, a)
    return (1, line) if abs(V.dot(line, n)) <= tol.angular else _L0


def sub_add_vector(L: Subspace, w: Vec, tol: Tolerance) -> Subspace:
    """L + span{w} (w of length in mm: ignored below tol.linear)."""
    d, a = L
    if d == 3:
        return L
    r = w if d == 0 else (V.sub(w, V.scale(V.dot(w, a), a)) if d == 1 else V.scale(V.dot(w, a), a))
    n = V.norm(r)
    if n <= tol.linear:
        return L
    return sub_sum(L, (1, V.scale(1.0 / n, r)), tol)


def residual(L: Subspace, w: Vec) -> Vec:
    """w minus its projection onto L."""
    d, a = L
    if d == 3:
        return V.ZERO
    if d == 0:
        return w
    if d == 1:
        return V.sub(w, V.scale(V.dot(w, a), a))
    return V.scale(V.dot(w, a), a)


def decompose(L1: Subspace, L2: Subspace, w: Vec, tol: Tolerance) -> tuple[Vec, Vec]:
    """(l1, r): l1 in L1 of least norm with w - r - l1 in L2, r = the part of w outside L1 + L2."""
    d1, a = L1
    d2, b = L2
    r = residual(sub_sum(L1, L2, tol), w)
    if d1 == 0 or d2 == 3:
        return V.ZERO, r
    w = V.sub(w, r)
    if d2 == 0:
        return (w if d1 == 3 else (V.scale(V.dot(w, a), a) if d1 == 1 else V.perp(w, a))), r
    if d1 == 3:
        return V.sub(w, V.scale(V.dot(w, b), b)) if d2 == 1 else V.scale(V.dot(w, b), b), r
    if d1 == 1 and d2 == 1:
        ab = V.dot(a, b)
        den = 1.0 - ab * ab
        if den <= tol.angular ** 2:
            return V.ZERO, r
        return V.scale((V.dot(w, a) - ab * V.dot(w, b)) / den, a), r
    if d1 == 1:  # line a, plane with normal b
        an = V.dot(a, b)
        if abs(an) <= tol.angular:
            return V.ZERO, r
        return V.scale(V.dot(w, b) / an, a), r
    if d2 == 1:  # plane with normal a, line b
        bn = V.dot(b, a)
        if abs(bn) <= tol.angular:
            p = V.perp(w, a)
            return V.perp(p, b), r
        return V.axpy(-V.dot(w, a) / bn, b, w), r
    # two planes: l1 in plane 1, perpendicular to their common line m
    m = V.cross(a, b)
    s = V.norm(m)
    if s <= tol.angular:
        return V.ZERO, r
    v = V.cross(V.scale(1.0 / s, m), a)
    return V.scale(V.dot(b, w) / V.dot(b, v), v), r


# -- classification -----------------------------------------------------------------------
def translation_group(L: Subspace) -> Subgroup:
    d, a = L
    if d == 0:
        return IDENTITY
    if d == 3:
        return TRANSLATIONS
    return Subgroup._fast(K.TU if d == 1 else K.TP, a)


def rotation_group(u: Vec, v0: Vec, L: Subspace, tol: Tolerance) -> Subgroup:
    """The subgroup with algebra span{(v0, u)} + L, L invariant under rotation about u."""
    d = L[0]
    p = V.dot(u, v0)
    if d == 3:
        return Subgroup._fast(K.X, u)
    if d == 2:
        return Subgroup._fast(K.Y, u, V.ZERO, p) if abs(p) > tol.linear else Subgroup._fast(K.G, u)
    c = V.cross(u, v0)  # the axis point nearest the origin
    if d == 1:
        return Subgroup._fast(K.C, u, c)
    return Subgroup._fast(K.H, u, c, p) if abs(p) > tol.linear else Subgroup._fast(K.R, u, c)


def _aligned(H: Subgroup, u: Vec) -> Vec:
    """H's rotation twist offset v0 for direction u (= ±H's direction)."""
    v0 = H.screw_offset
    return v0 if V.dot(H._u, u) > 0.0 else V.scale(-1.0, v0)


def _invariant(L: Subspace, u: Vec, tol: Tolerance) -> bool:
    d, a = L
    return d in (0, 3) or V.parallel(a, u, tol.angular)


# -- intersection and product -------------------------------------------------------------
def intersect_subgroups(H1: Subgroup, H2: Subgroup, tol: Tolerance) -> Subgroup:
    """H1 ∩ H2 (identity component)."""
    r1, r2 = H1.rot_dim, H2.rot_dim
    L1, L2 = H1.translations, H2.translations
    L = sub_intersect(L1, L2, tol)
    if r1 == 0 or r2 == 0:
        return translation_group(L)
    if r1 == 3 and r2 == 3:
        if H1.kind is K.D:
            return H2
        if H2.kind is K.D:
            return H1
        d = V.sub(H2._c, H1._c)
        n = V.norm(d)
        if n <= tol.linear:
            return H1
        u = V.scale(1.0 / n, d)
        return Subgroup._fast(K.R, u, V.add(H1._c, V.scale(-V.dot(H1._c, u), u)))
    if r1 == 3:
        H1, H2, L1, L2 = H2, H1, L2, L1
    u = H1._u
    v1 = H1.screw_offset
    if H2.rot_dim == 1:
        if not V.parallel(u, H2._u, tol.angular):
            return translation_group(L)
        v2 = _aligned(H2, u)
    else:  # S: rotation about its centre c has v = c x u; D: L2 = R^3 absorbs anything
        v2 = V.cross(H2._c, u)
    # A common rotation needs v1 + l1 = v2 + l2 for some l1 in L1, l2 in L2.
    l1, r = decompose(L1, L2, V.sub(v2, v1), tol)
    if V.norm(r) > tol.linear:
        return translation_group(L)
    return rotation_group(u, V.add(v1, l1), L, tol)


def product_subgroup(H1: Subgroup, H2: Subgroup, tol: Tolerance) -> Subgroup | None:
    """H1 H2 when that set is a subgroup (the algebra sum is closed), else None."""
    r1, r2 = H1.rot_dim, H2.rot_dim
    L1, L2 = H1.translations, H2.translations
    if r1 == 0 and r2 == 0:
        return translation_group(sub_sum(L1, L2, tol))
    if r1 == 3 or r2 == 3:
        if H1.kind is K.D or H2.kind is K.D:
            return WHOLE
        S, O = (H1, H2) if r1 == 3 else (H2, H1)
        c = S._c
        if O.rot_dim == 0:
            Ls = O.translations
        elif O.rot_dim == 1:
            Ls = sub_add_vector(O.translations, V.sub(O.screw_offset, V.cross(c, O._u)), tol)
        else:  # two spheres: (c' - c) x w for all w spans the plane normal to c' - c
            d = V.sub(O._c, c)
            n = V.norm(d)
            Ls = _L0 if n <= tol.linear else (2, V.scale(1.0 / n, d))
        if Ls[0] == 0:
            return S
        return WHOLE if Ls[0] == 3 else None
    if r1 == 1 and r2 == 1:
        u = H1._u
        if not V.parallel(u, H2._u, tol.angular):
            return None
        v0 = H1.screw_offset
        Ls = sub_add_vector(sub_sum(L1, L2, tol), V.sub(_aligned(H2, u), v0), tol)
    else:
        Hr = H1 if r1 == 1 else H2
        u, v0 = Hr._u, Hr.screw_offset
        Ls = sub_sum(L1, L2, tol)
    if not _invariant(Ls, u, tol):
        return None
    return rotation_group(u, v0, Ls, tol)


def product_dim(H1: Subgroup, H2: Subgroup, tol: Tolerance) -> int:
    """Dimension of the product set H1 H2 = dim H1 + dim H2 - dim(H1 ∩ H2)."""
    return H1.dim + H2.dim - intersect_subgroups(H1, H2, tol).dim
