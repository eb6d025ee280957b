"""Residuals of the statements on world poses: zero exactly when a statement holds.

Used to check the placed poses and by the numeric back end. Each keeps the
orientation sign of its relation (AGAINST opposes normals, COPLANAR does not),
so a mirror placement is never mistaken for a solution. Lengths in mm, angles
as direction differences (dimensionless, ~rad for small errors).
"""
from __future__ import annotations

import math

import numpy as np

from rapt.model import ActionKind, FeatureKind, Model, Relation, RelationKind
from rapt.model.model import Action

FK = FeatureKind


def _frame(P: np.ndarray, F: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    W = P @ F
    return W[:3, 3], W[:3, 2]


def _rot_residual(Ra: np.ndarray, Rb: np.ndarray) -> np.ndarray:
    """Three numbers that vanish iff Ra == Rb (the skew part of Ra^T Rb, plus a sign check)."""
    M = Ra.T @ Rb
    r = np.array([M[2, 1] - M[1, 2], M[0, 2] - M[2, 0], M[1, 0] - M[0, 1]]) * 0.5
    # the skew part also vanishes at half turns: add the trace defect to exclude them
    return np.r_[r, (3.0 - np.trace(M)) * 0.5]


def relation_residual(model: Model, r: Relation, Pa: np.ndarray, Pb: np.ndarray | None = None) -> np.ndarray:
    if r.kind is RelationKind.FIX_BODY:
        return np.r_[Pa[:3, 3], _rot_residual(np.eye(3), Pa[:3, :3])]
    assert r.a is not None and r.b is not None and Pb is not None
    fa, fb = model.feature(r.a), model.feature(r.b)
    if r.kind is RelationKind.AGAINST and fa.kind is not FK.FACE:
        fa, fb, Pa, Pb = fb, fa, Pb, Pa   # the face first
    oa, za = _frame(Pa, fa.feature2body)
    ob, zb = _frame(Pb, fb.feature2body)
    k = r.kind
    if k is RelationKind.AGAINST:
        if fb.kind is FK.FACE:
            return np.r_[za + zb, np.dot(ob - oa, za)]
        if fb.kind is FK.SHAFT:
            assert fb.radius is not None
            return np.r_[np.dot(zb, za), np.dot(ob - oa, za) - fb.radius]
        if fb.kind is FK.EDGE:
            return np.r_[np.dot(zb, za), np.dot(ob - oa, za)]
        return np.r_[np.dot(ob - oa, za)]  # VERTEX
    if k is RelationKind.FITS:
        return np.r_[za + zb, np.cross(ob - oa, za)]
    if k is RelationKind.COAXIAL:
        return np.r_[za - zb, np.cross(ob - oa, za)]
    if k is RelationKind.COPLANAR:
        return np.r_[za - zb, np.dot(ob - oa, za)]
    if k is RelationKind.PARLEL:
        return za - zb
    if k is RelationKind.FIX:
        Wa, Wb = Pa @ fa.feature2body, Pb @ fb.feature2body
        return np.r_[Wb[:3, 3] - Wa[:3, 3], _rot_residual(Wa[:3, :3], Wb[:3, :3])]
    raise AssertionError(k)


def action_residual(model: Model, act: Action, P0: np.ndarray, P1: np.ndarray) -> np.ndarray:
    """The mover's poses before (P0) and after (P1) the action."""
    if act.kind is ActionKind.MOVE:
        return np.zeros(0)
    assert act.feature is not None
    F = model.feature(act.feature).feature2body
    X = np.linalg.solve(P0, P1)           # after2before, body coordinates
    Y = np.linalg.solve(F, X @ F)          # the motion seen in the feature frame
    if act.kind is ActionKind.MOVE_PARLEL:
        t = Y[:3, 3]
        res = [_rot_residual(np.eye(3), Y[:3, :3]), t[:2]]
        if act.amount is not None:
            res.append(np.array([t[2] - act.amount]))
        return np.concatenate(res)
    if act.kind is ActionKind.TWIST:
        res = [Y[:3, 3], Y[:3, 2] - np.array([0.0, 0.0, 1.0])]
        if act.amount is not None:
            a = math.radians(act.amount)
            res.append(np.array([Y[0, 0] - math.cos(a), Y[1, 0] - math.sin(a)]))
        return np.concatenate(res)
    raise AssertionError(act.kind)


def identity_residual(P0: np.ndarray, P1: np.ndarray) -> np.ndarray:
    return np.r_[P1[:3, 3] - P0[:3, 3], _rot_residual(P0[:3, :3], P1[:3, :3])]


def grip_residual(H0: np.ndarray, C0: np.ndarray, H1: np.ndarray, C1: np.ndarray) -> np.ndarray:
    """A carried body keeps its pose relative to its holder across an action."""
    A = np.linalg.solve(H0, C0)
    B = np.linalg.solve(H1, C1)
    return np.r_[B[:3, 3] - A[:3, 3], _rot_residual(A[:3, :3], B[:3, :3])]
