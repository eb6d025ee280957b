"""Analytic linearisations of the statement residuals (`rapt.solve.residuals`).

Every `Term` of `statement_terms` is compiled once into a `Linear` term: given the
world poses of its body instances it returns the residual (the same numbers as
`Term.residual`, in the same order) and, per instance, the m x 6 derivative with
respect to a spatial (left) perturbation of that pose,

    P -> exp(xi^) @ P,     xi = (v, w) a world twist, v in mm, w in rad,

at xi = 0.  Under it a world point p moves by v + w x p, a world direction z by
w x z, a rotation R by [w]x R; everything below is the chain rule on those.
`length_rows` marks the residual entries that are lengths (mm); the others are
dimensionless (direction differences, ~rad), so the caller can scale rows.

A term whose kind is not recognised falls back to central differences of its
own residual function, so a statement added to `statement_terms` later is still
solved (more slowly), never skipped.
"""
from __future__ import annotations

import math
from typing import Callable

import numpy as np

from rapt.model import ActionKind, FeatureKind, Model, RelationKind
from rapt.solve import residuals as R
from rapt.solve.check import Term

FK = FeatureKind
Evaluator = Callable[[list[np.ndarray]], tuple[np.ndarray, list[np.ndarray]]]

_I3 = np.eye(3)
_EZ = np.array([0.0, 0.0, 1.0])


def hat(a: np.ndarray) -> np.ndarray:
    x, y, z = float(a[0]), float(a[1]), float(a[2])
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def _cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    a0, a1, a2 = float(a[0]), float(a[1]), float(a[2])
    b0, b1, b2 = float(b[0]), float(b[1]), float(b[2])
    return np.array([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0])


def _jp(o: np.ndarray) -> np.ndarray:
    """d(world point) / d xi: [I, -[o]x]."""
    x, y, z = float(o[0]), float(o[1]), float(o[2])
    return np.array([[1.0, 0.0, 0.0, 0.0, z, -y],
                     [0.0, 1.0, 0.0, -z, 0.0, x],
                     [0.0, 0.0, 1.0, y, -x, 0.0]])


def _jd(z: np.ndarray) -> np.ndarray:
    """d(world direction) / d xi: [0, -[z]x]."""
    a, b, c = float(z[0]), float(z[1]), float(z[2])
    return np.array([[0.0, 0.0, 0.0, 0.0, c, -b],
                     [0.0, 0.0, 0.0, -c, 0.0, a],
                     [0.0, 0.0, 0.0, b, -a, 0.0]])


def _rot_res_and_k(M: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """`residuals._rot_residual` as a function of M = Ra^T Rb, and its derivative (4 x 3) with
    respect to u where dM = [u]x M (u = Ra^T (wb - wa))."""
    s = 0.5 * np.array([M[2, 1] - M[1, 2], M[0, 2] - M[2, 0], M[1, 0] - M[0, 1]])
    tr = M[0, 0] + M[1, 1] + M[2, 2]
    K = np.empty((4, 3))
    K[:3] = 0.5 * (tr * _I3 - M)
    K[3] = s
    return np.array([s[0], s[1], s[2], (3.0 - tr) * 0.5]), K


def _ad_inv(T: np.ndarray) -> np.ndarray:
    """Adjoint of T^-1 acting on world twists (v, w): the same twist seen in T's frame."""
    Rt = T[:3, :3].T
    A = np.zeros((6, 6))
    A[:3, :3] = Rt
    A[3:, 3:] = Rt
    A[:3, 3:] = -Rt @ hat(T[:3, 3])
    return A


def _rinv(T: np.ndarray) -> np.ndarray:
    out = np.eye(4)
    Rt = T[:3, :3].T
    out[:3, :3] = Rt
    out[:3, 3] = -Rt @ T[:3, 3]
    return out


class Linear:
    """One statement term, compiled: `evaluate(poses)` -> (residual, [m x 6 per key])."""

    __slots__ = ("term", "keys", "length_rows", "evaluate", "analytic")

    def __init__(self, term: Term, length_rows: np.ndarray, evaluate: Evaluator, analytic: bool = True):
        self.term = term
        self.keys = term.keys
        self.length_rows = length_rows
        self.evaluate = evaluate
        self.analytic = analytic


def _units(*parts: tuple[str, int]) -> np.ndarray:
    return np.concatenate([np.full(n, u == "L") for u, n in parts])


# ---------------------------------------------------------------- relations
def _relation(model: Model, term: Term) -> Linear:
    assert term.relation is not None
    r = model.relations[term.relation]
    k = r.kind
    if k is RelationKind.FIX_BODY:
        def fix_body(P: list[np.ndarray]) -> tuple[np.ndarray, list[np.ndarray]]:
            T = P[0]
            rr, K = _rot_res_and_k(T[:3, :3])
            J = np.zeros((7, 6))
            J[:3] = _jp(T[:3, 3])
            J[3:, 3:] = K
            return np.concatenate((T[:3, 3], rr)), [J]
        return Linear(term, _units(("L", 3), ("A", 4)), fix_body)

    assert r.a is not None and r.b is not None
    fa, fb = model.feature(r.a), model.feature(r.b)
    Fa, Fb = fa.feature2body, fb.feature2body
    swap = False
    if k is RelationKind.AGAINST and fa.kind is not FK.FACE:
        Fa, Fb, fa, fb = Fb, Fa, fb, fa   # the face first (as relation_residual does)
        swap = True

    def frames(P: list[np.ndarray]):  # -> oa, za, ob, zb
        Pa, Pb = (P[1], P[0]) if swap else (P[0], P[1])
        Wa = Pa @ Fa
        Wb = Pb @ Fb
        return Wa, Wb

    def out(res: np.ndarray, Ja: np.ndarray, Jb: np.ndarray) -> tuple[np.ndarray, list[np.ndarray]]:
        return res, ([Jb, Ja] if swap else [Ja, Jb])

    if k is RelationKind.AGAINST:
        if fb.kind is FK.FACE:
            def ff(P):
                Wa, Wb = frames(P)
                oa, za, ob, zb = Wa[:3, 3], Wa[:3, 2], Wb[:3, 3], Wb[:3, 2]
                d = ob - oa
                Ja = np.zeros((4, 6))
                Jb = np.zeros((4, 6))
                Ja[:3] = _jd(za)
                Jb[:3] = _jd(zb)
                Ja[3] = -za @ _jp(oa) + d @ _jd(za)
                Jb[3] = za @ _jp(ob)
                return out(np.concatenate((za + zb, (d @ za,))), Ja, Jb)
            return Linear(term, _units(("A", 3), ("L", 1)), ff)
        if fb.kind in (FK.SHAFT, FK.EDGE):
            rad = float(fb.radius or 0.0) if fb.kind is FK.SHAFT else 0.0

            def fl(P, rad=rad):
                Wa, Wb = frames(P)
                oa, za, ob, zb = Wa[:3, 3], Wa[:3, 2], Wb[:3, 3], Wb[:3, 2]
                d = ob - oa
                Ja = np.zeros((2, 6))
                Jb = np.zeros((2, 6))
                Ja[0] = zb @ _jd(za)
                Jb[0] = za @ _jd(zb)
                Ja[1] = -za @ _jp(oa) + d @ _jd(za)
                Jb[1] = za @ _jp(ob)
                return out(np.array([zb @ za, d @ za - rad]), Ja, Jb)
            return Linear(term, _units(("A", 1), ("L", 1)), fl)

        def fv(P):  # VERTEX
            Wa, Wb = frames(P)
            oa, za, ob = Wa[:3, 3], Wa[:3, 2], Wb[:3, 3]
            d = ob - oa
            Ja = (-za @ _jp(oa) + d @ _jd(za))[None, :]
            Jb = (za @ _jp(ob))[None, :]
            return out(np.array([d @ za]), Ja, Jb)
        return Linear(term, _units(("L", 1)), fv)

    if k in (RelationKind.FITS, RelationKind.COAXIAL):
        sgn = 1.0 if k is RelationKind.FITS else -1.0

        def fc(P, sgn=sgn):
            Wa, Wb = frames(P)
            oa, za, ob, zb = Wa[:3, 3], Wa[:3, 2], Wb[:3, 3], Wb[:3, 2]
            d = ob - oa
            Za = hat(za)
            Ja = np.zeros((6, 6))
            Jb = np.zeros((6, 6))
            Ja[:3] = _jd(za)
            Jb[:3] = sgn * _jd(zb)
            # d(d x za) = -[za]x dd + [d]x dza
            Ja[3:] = Za @ _jp(oa) + hat(d) @ _jd(za)
            Jb[3:] = -Za @ _jp(ob)
            return out(np.concatenate((za + sgn * zb, _cross(d, za))), Ja, Jb)
        return Linear(term, _units(("A", 3), ("L", 3)), fc)

    if k is RelationKind.COPLANAR:
        def fp(P):
            Wa, Wb = frames(P)
            oa, za, ob, zb = Wa[:3, 3], Wa[:3, 2], Wb[:3, 3], Wb[:3, 2]
            d = ob - oa
            Ja = np.zeros((4, 6))
            Jb = np.zeros((4, 6))
            Ja[:3] = _jd(za)
            Jb[:3] = -_jd(zb)
            Ja[3] = -za @ _jp(oa) + d @ _jd(za)
            Jb[3] = za @ _jp(ob)
            return out(np.concatenate((za - zb, (d @ za,))), Ja, Jb)
        return Linear(term, _units(("A", 3), ("L", 1)), fp)

    if k is RelationKind.PARLEL:
        def fpar(P):
            Wa, Wb = frames(P)
            za, zb = Wa[:3, 2], Wb[:3, 2]
            return out(za - zb, _jd(za), -_jd(zb))
        return Linear(term, _units(("A", 3)), fpar)

    if k is RelationKind.FIX:
        def ffix(P):
            Wa, Wb = frames(P)
            Ra = Wa[:3, :3]
            rr, K = _rot_res_and_k(Ra.T @ Wb[:3, :3])
            KR = K @ Ra.T
            Ja = np.zeros((7, 6))
            Jb = np.zeros((7, 6))
            Ja[:3] = -_jp(Wa[:3, 3])
            Jb[:3] = _jp(Wb[:3, 3])
            Ja[3:, 3:] = -KR
            Jb[3:, 3:] = KR
            return out(np.concatenate((Wb[:3, 3] - Wa[:3, 3], rr)), Ja, Jb)
        return Linear(term, _units(("L", 3), ("A", 4)), ffix)
    raise AssertionError(k)


# ---------------------------------------------------------------- actions
def _action(model: Model, term: Term, act) -> Linear:  # type: ignore[no-untyped-def]
    F = model.feature(act.feature).feature2body
    if act.kind is ActionKind.MOVE_PARLEL:
        amount = act.amount

        def mp(P):
            G = P[0] @ F
            Y = _rinv(F) @ np.linalg.solve(P[0], P[1]) @ F
            A = _ad_inv(G)
            rr, K = _rot_res_and_k(Y[:3, :3])
            t = Y[:3, 3]
            nt = 3 if amount is not None else 2
            D = np.zeros((4 + nt, 6))           # d r / d zeta
            D[:4, 3:] = K
            D[4:, :] = _jp(t)[:nt]
            res = np.concatenate((rr, t[:2])) if amount is None else np.concatenate((rr, t[:2], (t[2] - amount,)))
            J1 = D @ A
            return res, [-J1, J1]
        n = 6 if act.amount is None else 7
        return Linear(term, _units(("A", 4), ("L", n - 4)), mp)
    if act.kind is ActionKind.TWIST:
        a = None if act.amount is None else math.radians(act.amount)

        def tw(P):
            G = P[0] @ F
            Y = _rinv(F) @ np.linalg.solve(P[0], P[1]) @ F
            A = _ad_inv(G)
            t = Y[:3, 3]
            D = np.zeros((6 if a is None else 8, 6))
            D[:3] = _jp(t)
            D[3:6] = _jd(Y[:3, 2])
            if a is None:
                res = np.concatenate((t, Y[:3, 2] - _EZ))
            else:
                D[6:8] = _jd(Y[:3, 0])[:2]
                res = np.concatenate((t, Y[:3, 2] - _EZ, (Y[0, 0] - math.cos(a), Y[1, 0] - math.sin(a))))
            J1 = D @ A
            return res, [-J1, J1]
        return Linear(term, _units(("L", 3), ("A", 3 if act.amount is None else 5)), tw)
    raise AssertionError(act.kind)


def _identity(term: Term) -> Linear:
    def ident(P):
        R0 = P[0][:3, :3]
        rr, K = _rot_res_and_k(R0.T @ P[1][:3, :3])
        KR = K @ R0.T
        J0 = np.zeros((7, 6))
        J1 = np.zeros((7, 6))
        J0[:3] = -_jp(P[0][:3, 3])
        J1[:3] = _jp(P[1][:3, 3])
        J0[3:, 3:] = -KR
        J1[3:, 3:] = KR
        return np.concatenate((P[1][:3, 3] - P[0][:3, 3], rr)), [J0, J1]
    return Linear(term, _units(("L", 3), ("A", 4)), ident)


def _grip(term: Term) -> Linear:
    def grip(P):
        H0, C0, H1, C1 = P
        A = np.linalg.solve(H0, C0)
        B = np.linalg.solve(H1, C1)
        Ar = A[:3, :3]
        rr, K = _rot_res_and_k(Ar.T @ B[:3, :3])
        KR = K @ Ar.T
        da = np.zeros((7, 6))     # d r / d alpha, alpha = Ad(H0^-1) (xi_C0 - xi_H0)
        db = np.zeros((7, 6))
        da[:3, :3] = -_I3
        da[:3, 3:] = hat(A[:3, 3])
        da[3:, 3:] = -KR
        db[:3, :3] = _I3
        db[:3, 3:] = -hat(B[:3, 3])
        db[3:, 3:] = KR
        Ja = da @ _ad_inv(H0)
        Jb = db @ _ad_inv(H1)
        return np.concatenate((B[:3, 3] - A[:3, 3], rr)), [-Ja, Ja, -Jb, Jb]
    return Linear(term, _units(("L", 3), ("A", 4)), grip)


def _fallback(term: Term, n: int) -> Linear:
    """Central differences of the term's own residual (for kinds not known here)."""
    from rapt.algebra import transforms as tf

    h = 1e-6

    def fd(P):
        r0 = term.fn(*P)
        blocks = []
        for slot in range(len(P)):
            J = np.zeros((r0.size, 6))
            for j in range(6):
                e = np.zeros(6)
                e[j] = h
                Pp, Pm = list(P), list(P)
                Pp[slot] = tf.exp(e) @ P[slot]
                Pm[slot] = tf.exp(-e) @ P[slot]
                J[:, j] = (term.fn(*Pp) - term.fn(*Pm)) / (2 * h)
            blocks.append(J)
        return r0, blocks
    return Linear(term, np.zeros(n, dtype=bool), fd, analytic=False)


def linearize(model: Model, terms: list[Term], poses: dict | None = None) -> list[Linear]:  # type: ignore[type-arg]
    """Compile every term; `poses` (any poses of the keys) sizes fallback terms."""
    acts = {(a.span.line, a.span.column, a.situation): a for a in model.actions}
    out: list[Linear] = []
    for t in terms:
        if t.relation is not None:
            out.append(_relation(model, t))
        elif t.fn is R.identity_residual:
            out.append(_identity(t))
        elif t.fn is R.grip_residual:
            out.append(_grip(t))
        else:
            act = acts.get((t.line, t.column, t.keys[0][1]))
            if act is not None and act.kind in (ActionKind.MOVE_PARLEL, ActionKind.TWIST) \
                    and len(t.keys) == 2 and t.keys[0][0] == act.body == t.keys[1][0]:
                out.append(_action(model, t, act))
            else:
                n = 0
                if poses is not None:
                    n = t.residual(poses).size
                out.append(_fallback(t, n))
    return out
