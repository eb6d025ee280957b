"""A face against a shaft, an edge or a vertex: contacts that are no coset.

Each keeps 4 (shaft: the cylinder lies on the face; edge: the line lies in the plane) or 5
(vertex: the point lies in the plane) DOF but no subgroup: they go to the numeric back end.
The face comes first (a statement written the other way round is swapped). Residuals:
``zb . za`` (the axis parallel to the plane, shaft and edge) and the distance of b's
origin from a's plane, less the shaft's radius.

>>> import numpy as np
>>> Wb = np.eye(4)[None]; Wb[0, :3, :3] = [[0, 0, 1], [0, 1, 0], [-1, 0, 0]]; Wb[0, 2, 3] = 5.0
>>> FACE_SHAFT.residual(np.eye(4)[None], Wb, np.array([[5.0]])).tolist()   # lying on it, radius 5
[[0.0, 0.0]]
"""
from __future__ import annotations

import numpy as np

from rapt.relations.geometry import dir_jac, dot, point_jac
from rapt.relations.spec import FeatureLike, Jacobian, JacobianFn, ResidualFn, Variant
from rapt.vocabulary import FeatureKind

__all__ = ["FACE_SHAFT", "FACE_EDGE", "FACE_VERTEX"]

F = FeatureKind


def _line_residual(radius: bool) -> ResidualFn:
    def residual(Wa: np.ndarray, Wb: np.ndarray, p: np.ndarray) -> np.ndarray:
        za = Wa[:, :3, 2]
        out = np.empty((Wa.shape[0], 2))
        out[:, 0] = dot(Wb[:, :3, 2], za)
        out[:, 1] = dot(Wb[:, :3, 3] - Wa[:, :3, 3], za)
        if radius:
            out[:, 1] -= p[:, 0]
        return out
    return residual


def _line_jacobian(radius: bool) -> JacobianFn:
    def jacobian(Wa: np.ndarray, Wb: np.ndarray, p: np.ndarray) -> Jacobian:
        oa, za, ob, zb = Wa[:, :3, 3], Wa[:, :3, 2], Wb[:, :3, 3], Wb[:, :3, 2]
        n = Wa.shape[0]
        d = ob - oa
        r = np.empty((n, 2))
        r[:, 0] = dot(zb, za)
        r[:, 1] = dot(d, za)
        Jp = np.zeros((n, 2, 1 if radius else 0))
        if radius:
            r[:, 1] -= p[:, 0]
            Jp[:, 1, 0] = -1.0
        Dza = dir_jac(za)
        Ja = np.empty((n, 2, 6))
        Jb = np.empty((n, 2, 6))
        Ja[:, 0] = np.einsum("ni,nij->nj", zb, Dza)
        Jb[:, 0] = np.einsum("ni,nij->nj", za, dir_jac(zb))
        Ja[:, 1] = -np.einsum("ni,nij->nj", za, point_jac(oa)) + np.einsum("ni,nij->nj", d, Dza)
        Jb[:, 1] = np.einsum("ni,nij->nj", za, point_jac(ob))
        return r, Ja, Jb, Jp
    return jacobian


def _vertex_residual(Wa: np.ndarray, Wb: np.ndarray, p: np.ndarray) -> np.ndarray:
    out: np.ndarray = dot(Wb[:, :3, 3] - Wa[:, :3, 3], Wa[:, :3, 2])[:, None]
    return out


def _vertex_jacobian(Wa: np.ndarray, Wb: np.ndarray, p: np.ndarray) -> Jacobian:
    oa, za, ob = Wa[:, :3, 3], Wa[:, :3, 2], Wb[:, :3, 3]
    d = ob - oa
    Ja = (-np.einsum("ni,nij->nj", za, point_jac(oa)) + np.einsum("ni,nij->nj", d, dir_jac(za)))[:, None, :]
    Jb = np.einsum("ni,nij->nj", za, point_jac(ob))[:, None, :]
    return dot(d, za)[:, None], Ja, Jb, np.zeros((Wa.shape[0], 1, 0))


def _shaft_radius(fa: FeatureLike, fb: FeatureLike, offset: float | None) -> tuple[float, ...]:
    return (float(fb.radius or 0.0),)


FACE_SHAFT = Variant(frozenset({F.FACE, F.SHAFT}), F.FACE, 4, (False, True), _line_residual(True),
                     _line_jacobian(True), ordered=True, param_names=("radius",), params=_shaft_radius)
FACE_EDGE = Variant(frozenset({F.FACE, F.EDGE}), F.FACE, 4, (False, True), _line_residual(False),
                    _line_jacobian(False), ordered=True)
FACE_VERTEX = Variant(frozenset({F.FACE, F.VERTEX}), F.FACE, 5, (True,), _vertex_residual, _vertex_jacobian,
                      ordered=True)
