"""The language's relations and actions as cosets of the relative position.

A relation between feature frames F_a (feature2body of a) and F_b says
``W_b = W_a @ c @ g`` with ``W = body2world @ feature2body``, g in a standard subgroup G0
(expressed in a's feature frame, z = the feature's normal or axis) and a fixed frame change
c. Hence ``b2a = P_a^-1 P_b = F_a c g F_b^-1``, in the coset
``conjugate(F_a c, G0) @ (F_a c F_b^-1)``.

Action links relate a body's instance in situation k to k+1 (``b2a = P_k^-1 P_{k+1}``), with
the feature frame F in that body's coordinates.

>>> import numpy as np
>>> c = against_faces(np.eye(4), np.eye(4))
>>> c.dim, c.contains(np.diag([1.0, -1, -1, 1]))
(3, True)
"""
from __future__ import annotations

import math

import numpy as np

from . import _vec as V
from . import subgroups as sg
from .cosets import Coset
from .subgroups import Subgroup, join
from .transforms import check_transform, checked_rows, rotation, translation

_EZ = (0.0, 0.0, 1.0)
_O = (0.0, 0.0, 0.0)
# The standard subgroups, in the first feature's frame (z = its normal or axis). Subgroups
# are immutable values, so one of each is shared by every relation.
_G_Z = sg.planar(_EZ)
_C_Z = sg.cylinder(_O, _EZ)
_X_Z = sg.schoenflies(_EZ)
_E = sg.identity()


def _relation(G0: Subgroup, Fa: np.ndarray, Fb: np.ndarray, opposed: bool) -> Coset:
    (a0, a1, a2, a3), (b0, b1, b2, b3), (c0, c1, c2, c3), _ = checked_rows(Fa, "feature frame of a")
    (d0, d1, d2, d3), (e0, e1, e2, e3), (f0, f1, f2, f3), _ = checked_rows(Fb, "feature frame of b")
    # A = Fa (@ half turn about x when opposed), rep = A Fb^-1: in plain floats, which for
    # 4x4 is much cheaper than numpy (the half turn negates A's y and z columns).
    if opposed:
        a1, a2, b1, b2, c1, c2 = -a1, -a2, -b1, -b2, -c1, -c2
    Ra = ((a0, a1, a2), (b0, b1, b2), (c0, c1, c2))
    ta = (a3, b3, c3)
    R = V.matmul_t(Ra, ((d0, d1, d2), (e0, e1, e2), (f0, f1, f2)))
    return Coset(G0._conjugate(Ra, ta), join(R, V.sub(ta, V.matvec(R, (d3, e3, f3)))))


def against_faces(Fa: np.ndarray, Fb: np.ndarray) -> Coset:
    """AGAINST face, face: one plane, normals opposed (planar gliding G, 3 DOF)."""
    return _relation(_G_Z, Fa, Fb, opposed=True)


def coplanar(Fa: np.ndarray, Fb: np.ndarray) -> Coset:
    """COPLANAR face, face: one plane, normals the same way (G, 3 DOF)."""
    return _relation(_G_Z, Fa, Fb, opposed=False)


def fits(Fa: np.ndarray, Fb: np.ndarray) -> Coset:
    """FITS shaft, hole: axes on one line, pointing opposite ways (cylinder C, 2 DOF)."""
    return _relation(_C_Z, Fa, Fb, opposed=True)


def coaxial(Fa: np.ndarray, Fb: np.ndarray) -> Coset:
    """COAXIAL: axes on one line, pointing the same way (C, 2 DOF)."""
    return _relation(_C_Z, Fa, Fb, opposed=False)


def parlel(Fa: np.ndarray, Fb: np.ndarray) -> Coset:
    """PARLEL: z axes point the same way (Schoenflies X, 4 DOF)."""
    return _relation(_X_Z, Fa, Fb, opposed=False)


def fix(Fa: np.ndarray, Fb: np.ndarray) -> Coset:
    """FIX feature, feature: the two feature frames coincide (E, 0 DOF)."""
    return _relation(_E, Fa, Fb, opposed=False)


def _axis(F: np.ndarray) -> np.ndarray:
    F = check_transform(F, "feature frame")
    return F[:3, 2].copy()


def prismatic(F: np.ndarray, d: float | None = None) -> Coset:
    """MOVE ... PARLEL, F [, d]: translation along F's z axis (body coordinates)."""
    u = _axis(F)
    if d is None:
        return Coset(sg.translation_line(u), np.eye(4))
    if not math.isfinite(d):
        raise ValueError(f"distance must be finite, got {d}")
    return Coset(sg.identity(), translation(float(d) * u))


def twist(F: np.ndarray, angle: float | None = None) -> Coset:
    """TWIST ... F [, angle in rad]: rotation about F's z axis through F's origin."""
    u = _axis(F)
    p = np.asarray(F[:3, 3], dtype=float)
    if angle is None:
        return Coset(sg.rotation(p, u), np.eye(4))
    if not math.isfinite(angle):
        raise ValueError(f"angle must be finite, got {angle}")
    return Coset(sg.identity(), rotation(u, float(angle), point=p))


def free() -> Coset:
    """MOVE / B: any motion (D, 6 DOF)."""
    return Coset(sg.whole(), np.eye(4))


def identity_link() -> Coset:
    """A body that stays put: b2a = I."""
    return Coset(sg.identity(), np.eye(4))
