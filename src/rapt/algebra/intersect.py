"""The paper's solution rule: the intersection of two cosets H1 a1 ∩ H2 a2.

With d = a2 a1^-1, a common member is x = h1 a1 with h1 = h2 d (h1 in H1, h2 in H2). The
rotation part is solved first (each group's rotations are none, about one direction, or
all of SO(3)), then the translation part, which is linear except for the cosine and sine of
an angle the rotations left free, and a screw's travel, linear in its angle. What no
choice removes is the violation. The result is (H1 ∩ H2) x, or empty.

>>> from .relations import against_faces, fits
>>> import numpy as np
>>> r = intersect(against_faces(np.eye(4), np.eye(4)), against_faces(np.eye(4), np.eye(4)))
>>> r.consistent, r.redundant, r.conditions
(True, True, 3)
"""
from __future__ import annotations

import math
from math import atan2, remainder, sqrt

import numpy as np

from . import _vec as V
from rapt.constructors import fast_constructor
from ._structure import decompose, intersect_subgroups, residual, rotation_group, sub_sum
from ._vec import Mat, Vec
from .cosets import Coset, _coset
from .subgroups import IDENTITY as _IDENTITY, Subgroup, SubgroupKind, Subspace, join, split
from .tolerance import DEFAULT_TOL, Tolerance

from rapt.records import record

K = SubgroupKind
_TURNS = sorted(range(-8, 9), key=abs)  # 0, -1, 1, -2, 2, ...


@record(frozen=True, eq=False, slots=True)
class Intersection:
    """Outcome of intersecting two cosets.

    ``conditions`` = 6 - dim(H1 H2), the scalar conditions the pair imposes on the
    representatives; ``violation_linear`` (mm) and ``violation_angular`` (rad) are the
    remainders no choice of members removes, ``violation`` the larger of the two;
    ``consistent`` = both within tolerance (then ``coset`` is the intersection, else None);
    ``redundant`` = consistent and one coset contains the other (nothing new is learnt).
    """

    coset: Coset | None
    conditions: int
    violation: float
    consistent: bool
    redundant: bool
    violation_linear: float = 0.0
    violation_angular: float = 0.0

    @property
    def empty(self) -> bool:
        return self.coset is None


def intersect(c1: Coset, c2: Coset, tol: Tolerance = DEFAULT_TOL) -> Intersection:
    """c1 ∩ c2, with the count of conditions it imposes and how far they are from holding.

    The representative is ``h1 @ c1.rep`` for the h1 found: where an angle is free it is
    taken as 0 (h1's rotation part the identity when possible), and the translation the
    least one in H1's translation subspace; so when c1 ⊆ c2 the result keeps c1's rep.
    """
    H1, H2 = c1.group, c2.group
    if H1.kind is _R and H2.kind is _R:
        fast = _meet_revolutes(c1, c2, tol)
        if fast is not None:
            return fast
    return intersect_general(c1, c2, tol)


def intersect_general(c1: Coset, c2: Coset, tol: Tolerance = DEFAULT_TOL) -> Intersection:
    """intersect without the special cases: what each of them is tested against."""
    H1, H2 = c1.group, c2.group
    Kg = intersect_subgroups(H1, H2, tol)
    conditions = 6 - (H1.dim + H2.dim - Kg.dim)
    R1, t1 = split(c1.rep)
    R2, t2 = split(c2.rep)
    Rd = V.matmul_t(R2, R1)
    td = V.sub(t2, V.matvec(Rd, t1))
    r, t, ang, lin = solve(H1, H2, Rd, td, tol)
    ok = ang <= tol.angular and lin <= tol.linear
    coset = None
    if ok:
        coset = _coset(Kg, join(V.matmul(r, R1), V.add(V.matvec(r, t1), t)))
    return _intersection(
        coset=coset,
        conditions=conditions,
        violation=max(lin, ang),
        consistent=ok,
        redundant=ok and (Kg.dim == H1.dim or Kg.dim == H2.dim),
        violation_linear=lin,
        violation_angular=ang,
    )


# frozen: the generated constructor is cheaper than its __init__ (one per intersection)
_intersection = fast_constructor(Intersection)
_R = K.R
_L0: Subspace = (0, V.ZERO)
_fromiter = np.fromiter
_FLOAT = np.dtype(float)
TWO_PI = V.TWO_PI


def _meet_revolutes(c1: Coset, c2: Coset, tol: Tolerance) -> Intersection | None:
    """intersect for two revolute cosets (kind R) about parallel axes; None when the axes
    are not parallel (the general path then applies).

    The general path specialised, step for step and in the same floating-point order (its
    rotations and offsets by the same helpers, the rest of the _vec arithmetic written out
    in scalars): no translations (L1 = L2 = 0) and no pitch, so H1 ∩ H2 is
    R (the same axis) or E, and solve() is _family's parallel case with L1 + L2 = 0 (the
    axial and the perpendicular parts both active) and no screw turns to pick.
    """
    H1, H2 = c1.group, c2.group
    u = H1._u
    ux, uy, uz = u
    vx, vy, vz = H2._u
    ang_tol, lin_tol = tol.angular, tol.linear
    # V.parallel(u, u2)
    wx, wy, wz = uy * vz - uz * vy, uz * vx - ux * vz, ux * vy - uy * vx
    if not sqrt(wx * wx + wy * wy + wz * wz) <= ang_tol:
        return None
    c1p, c2p = H1._c, H2._c
    px, py, pz = c1p
    qx, qy, qz = c2p
    # intersect_subgroups: a common rotation needs the (aligned) offsets c x u to agree
    ax, ay, az = py * uz - pz * uy, pz * ux - px * uz, px * uy - py * ux
    bx, by, bz = qy * vz - qz * vy, qz * vx - qx * vz, qx * vy - qy * vx
    if ux * vx + uy * vy + uz * vz <= 0.0:
        wx, wy, wz = -bx - ax, -by - ay, -bz - az
    else:
        wx, wy, wz = bx - ax, by - ay, bz - az
    if sqrt(wx * wx + wy * wy + wz * wz) > lin_tol:
        Kg: Subgroup = _IDENTITY
    else:
        Kg = rotation_group(u, V.add(H1.screw_offset, V.ZERO), _L0, tol)
    (a00, a01, a02, t10, a10, a11, a12, t11, a20, a21, a22, t12,
     _, _, _, _) = c1.rep.ravel().tolist()
    (x0, y0, z0, t20, x1, y1, z1, t21, x2, y2, z2, t22,
     _, _, _, _) = c2.rep.ravel().tolist()
    # Rd = R2 R1^T, td = t2 - Rd t1
    d00 = x0 * a00 + y0 * a01 + z0 * a02
    d01 = x0 * a10 + y0 * a11 + z0 * a12
    d02 = x0 * a20 + y0 * a21 + z0 * a22
    d10 = x1 * a00 + y1 * a01 + z1 * a02
    d11 = x1 * a10 + y1 * a11 + z1 * a12
    d12 = x1 * a20 + y1 * a21 + z1 * a22
    d20 = x2 * a00 + y2 * a01 + z2 * a02
    d21 = x2 * a10 + y2 * a11 + z2 * a12
    d22 = x2 * a20 + y2 * a21 + z2 * a22
    e0 = t20 - (d00 * t10 + d01 * t11 + d02 * t12)
    e1 = t21 - (d10 * t10 + d11 * t11 + d12 * t12)
    e2 = t22 - (d20 * t10 + d21 * t11 + d22 * t12)
    # phi = V.angle_about(Rd, u)
    tr = d00 + d11 + d22
    m0 = d00 * ux + d01 * uy + d02 * uz
    m1 = d10 * ux + d11 * uy + d12 * uz
    m2 = d20 * ux + d21 * uy + d22 * uz
    phi = atan2(ux * (d21 - d12) + uy * (d02 - d20) + uz * (d10 - d01), tr - (ux * m0 + uy * m1 + uz * m2))
    # P = V.rot(u, phi); ang = V.angle_between(P, Rd) = V.angle(Rd P^T)
    (p00, p01, p02), (p10, p11, p12), (p20, p21, p22) = V.rot(u, phi)
    g0 = (d20 * p10 + d21 * p11 + d22 * p12) - (d10 * p20 + d11 * p21 + d12 * p22)
    g1 = (d00 * p20 + d01 * p21 + d02 * p22) - (d20 * p00 + d21 * p01 + d22 * p02)
    g2 = (d10 * p00 + d11 * p01 + d12 * p02) - (d00 * p10 + d01 * p11 + d02 * p12)
    trq = (d00 * p00 + d01 * p01 + d02 * p02) + (d10 * p10 + d11 * p11 + d12 * p12) + (d20 * p20 + d21 * p21 + d22 * p22)
    ang = atan2(0.5 * sqrt(g0 * g0 + g1 * g1 + g2 * g2), 0.5 * (trq - 1.0))
    # x = V.rot(u, -phi) (td - c2) + c1; rot(u, -phi) is P^T to the bit (cos is even, sin
    # odd, and a - (-b) c is a + b c exactly)
    hx, hy, hz = e0 - qx, e1 - qy, e2 - qz
    xx = p00 * hx + p10 * hy + p20 * hz + px
    xy = p01 * hx + p11 * hy + p21 * hz + py
    xz = p02 * hx + p12 * hy + p22 * hz + pz
    # xp = V.perp(x, u); t fixed by the perpendicular part when xp is not 0
    sd = xx * ux + xy * uy + xz * uz
    xx, xy, xz = xx - sd * ux, xy - sd * uy, xz - sd * uz
    t = 0.0
    if sqrt(xx * xx + xy * xy + xz * xz) > lin_tol:
        # V.signed_angle(xp, -V.perp(c2 - c1, u), u)
        yx, yy, yz = qx - px, qy - py, qz - pz
        sd = yx * ux + yy * uy + yz * uz
        yx, yy, yz = -1.0 * (yx - sd * ux), -1.0 * (yy - sd * uy), -1.0 * (yz - sd * uz)
        cx, cy, cz = xy * yz - xz * yy, xz * yx - xx * yz, xx * yy - xy * yx
        t = atan2(ux * cx + uy * cy + uz * cz,
                  (xx * yx + xy * yy + xz * yz) - (xx * ux + xy * uy + xz * uz) * (yx * ux + yy * uy + yz * uz))
    # r1 = V.rot(u, t), r2 = V.rot(u, remainder(t - phi, 2 pi))
    t2 = remainder(t - phi, TWO_PI)
    r1, r2 = V.rot(u, t), V.rot(u, t2)
    (r00, r01, r02), (r10, r11, r12), (r20, r21, r22) = r1
    (q00, q01, q02), (q10, q11, q12), (q20, q21, q22) = r2
    # off = (I - r) c for each side (0 for an axis through the origin)
    o0, o1, o2 = _offset(H1, r1, t)
    f0, f1, f2 = _offset(H2, r2, t2)
    # the remainder r2 td - off1 + off2: L1 + L2 = 0 keeps all of it
    e0, e1, e2 = (q00 * e0 + q01 * e1 + q02 * e2) - o0 + f0, (q10 * e0 + q11 * e1 + q12 * e2) - o1 + f1, \
        (q20 * e0 + q21 * e1 + q22 * e2) - o2 + f2
    lin = sqrt(e0 * e0 + e1 * e1 + e2 * e2)
    ok = ang <= ang_tol and lin <= lin_tol
    kd = Kg.dim
    coset = None
    if ok:
        # (r1 R1, r1 t1 + off1)
        coset = _coset(Kg, _fromiter((
            r00 * a00 + r01 * a10 + r02 * a20, r00 * a01 + r01 * a11 + r02 * a21, r00 * a02 + r01 * a12 + r02 * a22,
            (r00 * t10 + r01 * t11 + r02 * t12) + o0,
            r10 * a00 + r11 * a10 + r12 * a20, r10 * a01 + r11 * a11 + r12 * a21, r10 * a02 + r11 * a12 + r12 * a22,
            (r10 * t10 + r11 * t11 + r12 * t12) + o1,
            r20 * a00 + r21 * a10 + r22 * a20, r20 * a01 + r21 * a11 + r22 * a21, r20 * a02 + r21 * a12 + r22 * a22,
            (r20 * t10 + r21 * t11 + r22 * t12) + o2,
            0.0, 0.0, 0.0, 1.0), _FLOAT, 16).reshape(4, 4))
    return _intersection(
        coset=coset,
        conditions=4 + kd,
        violation=max(lin, ang),
        consistent=ok,
        redundant=ok and kd == 1,
        violation_linear=lin,
        violation_angular=ang,
    )


# -- the solver -----------------------------------------------------------------------------
def _offset(H: Subgroup, r: Mat, th: float) -> Vec:
    """The translation a member of H with rotation r (angle th) must have, mod H's L."""
    c = H._c
    if H.rot_dim == 0 or c == V.ZERO:  # no rotation, or about the origin: (I - r) c = 0
        return V.scale(H.pitch * th, H._u) if H.pitch != 0.0 else V.ZERO
    off = V.sub(c, V.matvec(r, c))
    return V.axpy(H.pitch * th, H._u, off) if H.pitch != 0.0 else off


def solve(H1: Subgroup, H2: Subgroup, Rd: Mat, td: Vec, tol: Tolerance) -> tuple[Mat, Vec, float, float]:
    """h1 = (r, t) in H1 with h1 d^-1 in H2 as nearly as possible; (r, t, angular, linear)."""
    k1, k2 = H1.rot_dim, H2.rot_dim
    u1, u2 = H1._u, H2._u
    if k1 == 3 and k2 == 3:
        return _two_full(H1, H2, Rd, td, tol)
    th1 = th2 = 0.0
    ang = 0.0
    L1, L2 = H1.translations, H2.translations
    Ls = sub_sum(L1, L2, tol)
    if k1 == 0 and k2 == 0:
        r1 = r2 = V.IDENTITY
        ang = V.angle(Rd)
    elif k1 == 0:
        r1 = V.IDENTITY
        if k2 == 3:
            r2 = V.transpose(Rd)
        else:
            th2 = V.angle_about(V.transpose(Rd), u2)
            r2 = V.rot(u2, th2)
            ang = V.angle(V.matmul(r2, Rd))
    elif k2 == 0:
        r2 = V.IDENTITY
        if k1 == 3:
            r1 = Rd
        else:
            th1 = V.angle_about(Rd, u1)
            r1 = V.rot(u1, th1)
            ang = V.angle_between(r1, Rd)
    elif k1 == 1 and k2 == 1 and not V.parallel(u1, u2, tol.angular):
        # Rd = rot(u2, -b) rot(u1, a): rot(u2, -b) must carry u1 to Rd u1.
        th2 = -V.signed_angle(u1, V.matvec(Rd, u1), u2)
        r2 = V.rot(u2, th2)
        M = V.matmul(r2, Rd)
        th1 = V.angle_about(M, u1)
        r1 = V.rot(u1, th1)
        ang = V.angle_between(r1, M)
    else:  # rotations about one direction on both sides (parallel axes, or S / D)
        r1, th1, r2, th2, ang = _family(H1, H2, Rd, td, Ls, tol)
    off1 = _offset(H1, r1, th1)
    off2 = _offset(H2, r2, th2)
    e = V.add(V.sub(V.matvec(r2, td), off1), off2)
    e, off1 = _best_turns(H1, H2, Ls, e, off1, tol)
    l1, rem = decompose(L1, L2, e, tol)
    return r1, V.add(off1, l1), ang, V.norm(rem)


def _family(H1: Subgroup, H2: Subgroup, Rd: Mat, td: Vec, Ls: Subspace,
            tol: Tolerance) -> tuple[Mat, float, Mat, float, float]:
    """Rotations about one direction u on both sides: one angle is free; fix it.

    The translation condition reads y + rot(u, t) x + q t u ∈ L1 + L2; L1 + L2 is one of
    0, span u, u-perp, R^3, so the u part (linear in t) and the perpendicular part (a
    rotated vector) separate and each is solved in closed form.
    """
    k1, k2 = H1.rot_dim, H2.rot_dim
    c1, c2, p1, p2 = H1._c, H2._c, H1.pitch, H2.pitch
    ang = 0.0
    phi = 0.0
    if k1 == 1 and k2 == 1:  # parallel axes: rot(u, a) = rot(u, a - phi) Rd
        u = H1._u
        # (a screw's pitch does not depend on the sense of its axis, so p2 is kept)
        phi = V.angle_about(Rd, u)
        ang = V.angle_between(V.rot(u, phi), Rd)
        M = V.rot(u, -phi)
        x = V.add(V.matvec(M, V.sub(td, c2)), c1)
        y = V.axpy(-p2 * phi, u, V.sub(c2, c1))
        q = p2 - p1
    elif k1 == 1:  # H2 = S or D: r1 = rot(u, a) free, r2 = r1 Rd^T
        u = H1._u
        x = V.add(V.tmatvec(Rd, V.sub(td, c2)), c1)
        y = V.sub(c2, c1)
        q = -p1
    else:  # H1 = S or D: r2 = rot(u, b) free, r1 = r2 Rd
        u = H2._u
        x = V.sub(V.add(td, V.matvec(Rd, c1)), c2)
        y = V.sub(c2, c1)
        q = p2
    u_active = Ls[0] in (0, 2)   # u not in L1 + L2
    perp_active = Ls[0] in (0, 1)  # u-perp not in L1 + L2
    # The perpendicular part fixes t mod 2 pi; then the screws' turns (_best_turns) fit
    # the u part. Only if it leaves t free does the u part fix t, as a real number.
    t: float | None = None
    if perp_active:
        xp = V.perp(x, u)
        if V.norm(xp) > tol.linear:
            t = V.signed_angle(xp, V.scale(-1.0, V.perp(y, u)), u)
    if t is None and u_active and abs(q) > tol.linear:
        t = -(V.dot(y, u) + V.dot(x, u)) / q
    if t is None:
        t = 0.0
    if k1 == 1 and k2 == 1:
        s2 = 1.0 if V.dot(u, H2._u) > 0.0 else -1.0
        t2 = math.remainder(t - phi, V.TWO_PI)  # principal turn; _best_turns may move it
        return V.rot(u, t), t, V.rot(u, t2), s2 * t2, ang
    if k1 == 1:
        r1 = V.rot(u, t)
        return r1, t, V.matmul(r1, V.transpose(Rd)), 0.0, ang
    r2 = V.rot(u, t)
    return V.matmul(r2, Rd), 0.0, r2, t, ang


def _best_turns(H1: Subgroup, H2: Subgroup, Ls: Subspace, e: Vec, off1: Vec,
                tol: Tolerance) -> tuple[Vec, Vec]:
    """A screw's angle is known mod 2 pi from its rotation: pick the turns that fit best.

    Shifting H1's angle by 2 pi k moves e by -2 pi k p1 u1, H2's by +2 pi k p2 u2; only the
    part outside L1 + L2 matters. (For screws the intersection can be a discrete family
    of cosets of the identity component; this returns the one nearest the principal turn.)
    """
    g1 = V.scale(-V.TWO_PI * H1.pitch, H1._u) if H1.pitch != 0.0 else None
    g2 = V.scale(V.TWO_PI * H2.pitch, H2._u) if H2.pitch != 0.0 else None
    if g1 is None and g2 is None:
        return e, off1
    a = residual(Ls, e)
    if V.norm(a) <= tol.linear:
        return e, off1
    gq1 = residual(Ls, g1) if g1 is not None else V.ZERO
    gq2 = residual(Ls, g2) if g2 is not None else V.ZERO
    n1, n2 = V.dot(gq1, gq1), V.dot(gq2, gq2)
    small = tol.linear ** 2
    k1 = k2 = 0
    if n1 > small and n2 > small:
        g12 = V.dot(gq1, gq2)
        det = n1 * n2 - g12 * g12
        if det > 1e-12 * n1 * n2:  # independent: the continuous fit rounds to the exact turns
            b1, b2 = -V.dot(a, gq1), -V.dot(a, gq2)
            k1 = round((n2 * b1 - g12 * b2) / det)
            k2 = round((n1 * b2 - g12 * b1) / det)
        else:  # both along one line: a short search over H1's turns
            best = V.norm(a)
            for j in _TURNS:  # fewest turns of H1 first: a tie keeps c1's representative
                aj = V.axpy(float(j), gq1, a)
                m = round(-V.dot(aj, gq2) / n2)
                nj = V.norm(V.axpy(float(m), gq2, aj))
                if nj < best - tol.linear:
                    best, k1, k2 = nj, j, m
    elif n1 > small:
        k1 = round(-V.dot(a, gq1) / n1)
    elif n2 > small:
        k2 = round(-V.dot(a, gq2) / n2)
    if k1 and g1 is not None:
        e = V.axpy(float(k1), g1, e)
        off1 = V.axpy(-float(k1), g1, off1)  # off1 holds +p1 th1 u1, g1 = -2 pi p1 u1
    if k2 and g2 is not None:
        e = V.axpy(float(k2), g2, e)
    return e, off1


def _two_full(H1: Subgroup, H2: Subgroup, Rd: Mat, td: Vec, tol: Tolerance) -> tuple[Mat, Vec, float, float]:
    """Both groups contain all rotations (S or D)."""
    if H2.kind is K.D:
        return V.IDENTITY, V.ZERO, 0.0, 0.0
    if H1.kind is K.D:
        return Rd, td, 0.0, 0.0
    # S(c1) ∩ S(c2) d: h1 fixes c1 and carries q = d^-1 c2 to c2.
    c1, c2 = H1._c, H2._c
    a = V.sub(V.tmatvec(Rd, V.sub(c2, td)), c1)
    b = V.sub(c2, c1)
    na, nb = V.norm(a), V.norm(b)
    if nb <= tol.linear or na <= tol.linear:
        r = V.IDENTITY
        lin = max(na, nb)
    else:
        r = V.min_rotation(a, b)
        lin = abs(na - nb)
    return r, V.sub(c1, V.matvec(r, c1)), 0.0, lin
