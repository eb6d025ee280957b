"""Two faces in one plane: AGAINST (normals opposed) and COPLANAR (normals the same way),
each with an optional `OFFSET, d`: "a's face in b's plane moved d along b's normal".

Planar gliding G (3 DOF): translation in the plane and rotation about its normal. Residual:
the normals' sum (AGAINST) or difference (COPLANAR), then b's origin's distance from a's
plane less the offset, ``(ob - oa) . za - s d`` with s = +1 for AGAINST, -1 for COPLANAR.
The one parameter is the offset d (mm; 0 without OFFSET).

Why that last row: the relation with offset d wants ``(oa - ob) . zb = d`` (a's origin d in
front of b's plane, along b's normal) with ``zb = -s za``; then
``(ob - oa) . za = -s (ob - oa) . zb = s d``.

The coset is the plain relation's with b's frame moved d along its own normal,
``Fb' = Fb @ translation(0, 0, d)``: a's face in the plane of Fb' is exactly a's origin at
``ob + d zb + (a vector in the plane)``, normals as the plain relation wants them, so the
set of relative poses is ``against_faces(Fa, Fb')`` (``coplanar(Fa, Fb')``).
tests/relations/test_offset.py holds the residual to vanish on that coset, and a to stand on
the side b's normal points to for d > 0.

>>> import numpy as np
>>> W = np.eye(4)[None]
>>> Wb = np.diag([1.0, -1, -1, 1])[None]             # b's normal down: against a's, in its plane
>>> AGAINST_FACES.residual(W, Wb, np.zeros((1, 1))).tolist()
[[0.0, 0.0, 0.0, 0.0]]
>>> Wb[0, 2, 3] = 2.0                               # b's plane 2 above a's: a is 2 below b, along b's normal
>>> AGAINST_FACES.residual(W, Wb, np.array([[2.0]])).tolist()
[[0.0, 0.0, 0.0, 0.0]]
"""
from __future__ import annotations

import numpy as np

from rapt.algebra import Coset
from rapt.algebra import relations as rel
from rapt.relations.geometry import dir_jac, dot, point_jac
from rapt.relations.spec import FeatureLike, Jacobian, JacobianFn, ResidualFn, Variant
from rapt.vocabulary import FeatureKind

__all__ = ["AGAINST_FACES", "COPLANAR_FACES", "moved_along_normal"]

_FACE = FeatureKind.FACE
_ROWS = (False, False, False, True)


def _residual(sign: float) -> ResidualFn:
    def residual(Wa: np.ndarray, Wb: np.ndarray, p: np.ndarray) -> np.ndarray:
        za, zb = Wa[:, :3, 2], Wb[:, :3, 2]
        out = np.empty((Wa.shape[0], 4))
        out[:, :3] = za + sign * zb
        out[:, 3] = dot(Wb[:, :3, 3] - Wa[:, :3, 3], za) - sign * p[:, 0]
        return out
    return residual


def _jacobian(sign: float) -> JacobianFn:
    def jacobian(Wa: np.ndarray, Wb: np.ndarray, p: np.ndarray) -> Jacobian:
        oa, za, ob, zb = Wa[:, :3, 3], Wa[:, :3, 2], Wb[:, :3, 3], Wb[:, :3, 2]
        n = Wa.shape[0]
        d = ob - oa
        r = np.empty((n, 4))
        r[:, :3] = za + sign * zb
        r[:, 3] = dot(d, za) - sign * p[:, 0]
        Ja = np.zeros((n, 4, 6))
        Jb = np.zeros((n, 4, 6))
        Dza = dir_jac(za)
        Ja[:, :3] = Dza
        Jb[:, :3] = sign * dir_jac(zb)
        Ja[:, 3] = -np.einsum("ni,nij->nj", za, point_jac(oa)) + np.einsum("ni,nij->nj", d, Dza)
        Jb[:, 3] = np.einsum("ni,nij->nj", za, point_jac(ob))
        Jp = np.zeros((n, 4, 1))
        Jp[:, 3, 0] = -sign
        return r, Ja, Jb, Jp
    return jacobian


def moved_along_normal(F: np.ndarray, d: float) -> np.ndarray:
    """The frame F (feature2body, 4x4) moved d along its own z: ``F @ translation(0, 0, d)``;
    F itself when d is 0."""
    if d == 0.0:
        return F
    out = F.copy()
    out[:3, 3] += d * F[:3, 2]
    return out


def _against(Fa: np.ndarray, Fb: np.ndarray, params: tuple[float, ...]) -> Coset:
    return rel.against_faces(Fa, moved_along_normal(Fb, params[0]))


def _coplanar(Fa: np.ndarray, Fb: np.ndarray, params: tuple[float, ...]) -> Coset:
    return rel.coplanar(Fa, moved_along_normal(Fb, params[0]))


def _offset(fa: FeatureLike, fb: FeatureLike, offset: float | None) -> tuple[float, ...]:
    return (0.0 if offset is None else float(offset),)


AGAINST_FACES = Variant(frozenset({_FACE}), _FACE, 3, _ROWS, _residual(1.0), _jacobian(1.0), coset=_against,
                        param_names=("offset",), params=_offset)
COPLANAR_FACES = Variant(frozenset({_FACE}), _FACE, 3, _ROWS, _residual(-1.0), _jacobian(-1.0), coset=_coplanar,
                         param_names=("offset",), params=_offset)
