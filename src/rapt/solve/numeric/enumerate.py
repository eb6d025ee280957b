"""Every discrete solution of a small group, by a complete method.

The group's closure (`polynomial.formulate`) is made square by randomization (random
complex combinations of its rows, one per unknown less the unit constraints: every
isolated solution of the rows is an isolated solution of the combinations, and the
extra ones are dropped by checking the rows), and every root of that square system is
found by the total-degree homotopy (`homotopy.track`, in projective space). The system is
multiplied out once into monomials (`square`, `expansion`; `square_plain`, the poses
rebuilt from the unknowns at every evaluation, is its reference): the homotopy's hot loop
is then a few array products per step, and the start system uses each equation's true
degree (Bezout's bound with the true degrees is still a bound: fewer paths, as complete).
The bound `_degree` (the pose degrees) only decides whether the group is small enough
(`MAX_PATHS`). The real roots, polished by the group's own Levenberg-Marquardt on SE(3),
are the solutions; the enumeration is complete when no path failed. A root where the
group's first-order freedom is not zero but that the homotopy still ends at is an
isolated singular solution (a toggle): its DOF is 0.

`enumerate_group(group, neighbours, node_pose, rng)` -> `Enumeration` or None (no
polynomial form, or more paths than `MAX_PATHS`).
"""
from __future__ import annotations

import math

from collections.abc import Sequence

import numpy as np

from rapt.algebra import Coset
from rapt.records import record
from rapt.solve.numeric.grouping import Group
from rapt.solve.numeric.expansion import Expanded, expand
from rapt.solve.numeric.homotopy import Poly, track
from rapt.solve.numeric.levenberg import Fit, levenberg_marquardt
from rapt.solve.numeric.nullspace import isolated
from rapt.solve.numeric.polynomial import Formulation, formulate

__all__ = ["Enumeration", "enumerate_group", "MAX_PATHS"]

MAX_PATHS = 1024
EXPAND_TO_COUNT = 8        # unknowns up to which a group is multiplied out to count its paths
                           # by the true degrees when the degree bound gives too many
SINGULAR_REAL_TOL = 1e-3   # an endpoint with imaginary parts below this (relative) may be real
SAME_ROOT = 1e-4           # two polished roots closer than this (mm / L, rad) are one (a
#                            double root is polished only to about the square root of rounding)


@record(frozen=True)
class Enumeration:
    """The real solutions found (fits on the group's system, distinct), whether every path
    was tracked to its end (complete), and the paths tracked."""

    fits: list[Fit]
    complete: bool
    paths: int
    singular: list[bool]       # per fit: a singular root (several paths end there, or the
    #                            Jacobian loses rank): isolated, yet with first-order motion


def _member_coefficients(form: Formulation) -> list[tuple[np.ndarray, np.ndarray, np.ndarray, slice]]:
    """Each placing's member as A0 + sum_j A1_j y_j + sum_jk Q_jk y_j y_k in its own
    parameters y (degree two at most): (A0 (4, 4), A1 (k, 4, 4), Q (k, k, 4, 4), slice)."""
    out = []
    for i, pl in enumerate(form.placings):
        stop = form.placings[i + 1].start if i + 1 < len(form.placings) else form.nvars
        k = stop - pl.start
        n = form.nvars
        # the member at 0, +-e_j and e_j + e_m (j < m), all in one call
        E = np.eye(k)
        ju, mu = np.triu_indices(k, 1)
        Y = np.concatenate([np.zeros((1, k)), E, -E, E[ju] + E[mu]], axis=0)
        x = np.zeros((Y.shape[0], n), dtype=complex)
        x[:, pl.start:stop] = Y
        at = form._member(pl, x)
        A0, plus, minus, both = at[0], at[1:k + 1], at[k + 1:2 * k + 1], at[2 * k + 1:]
        A1 = (plus - minus) / 2.0
        Q = np.zeros((k, k, 4, 4), dtype=complex)
        Q[np.arange(k), np.arange(k)] = (plus + minus) / 2.0 - A0
        diag = Q[np.arange(k), np.arange(k)]
        cross = (both - A0 - A1[ju] - A1[mu] - diag[ju] - diag[mu]) / 2.0
        Q[ju, mu] = cross
        Q[mu, ju] = cross
        out.append((A0, A1, Q, slice(pl.start, stop)))
    return out


def poses_and_derivatives_plain(form: Formulation, x: np.ndarray,
                           coef: list[tuple[np.ndarray, np.ndarray, np.ndarray, slice]]
                           ) -> tuple[np.ndarray, np.ndarray]:
    """Poses (p, nroots, 4, 4) and their derivatives (p, nroots, 4, 4, n) at x (p, n), as
    written (einsum): the reference of `_poses_and_derivatives`."""
    p, n = x.shape
    nr = len(form.placings)
    P = np.zeros((p, nr, 4, 4), dtype=complex)
    D = np.zeros((p, nr, 4, 4, n), dtype=complex)
    for pl, (A0, A1, Q, sl) in zip(form.placings, coef):
        y = x[:, sl]
        Qy = np.einsum("jkab,pk->pjab", Q, y)
        M = A0 + np.einsum("jab,pj->pab", A1, y) + np.einsum("pjab,pj->pab", Qy, y)
        dM = np.zeros((p, 4, 4, n), dtype=complex)
        dM[..., sl] = np.moveaxis(A1[None] + 2.0 * Qy, 1, -1)
        if pl.parent >= 0:
            Pp, Dp = P[:, pl.parent], D[:, pl.parent]
            P[:, pl.col] = Pp @ M
            D[:, pl.col] = np.einsum("pikn,pkj->pijn", Dp, M) + np.einsum("pik,pkjn->pijn", Pp, dM)
        elif pl.parent_pose is not None:
            P[:, pl.col] = pl.parent_pose @ M
            D[:, pl.col] = np.einsum("ik,pkjn->pijn", pl.parent_pose, dM)
        else:
            P[:, pl.col] = M
            D[:, pl.col] = dM
    return P, D


def rows_plain(form: Formulation, x: np.ndarray, coef: list[tuple[np.ndarray, np.ndarray, np.ndarray, slice]]
               ) -> tuple[np.ndarray, np.ndarray]:
    """Every statement row (p, m) and its derivative (p, m, n) at x (p, n), as written
    (einsum): the reference of `rows`."""
    P, D = poses_and_derivatives_plain(form, x, coef)
    out: list[np.ndarray] = []
    jac: list[np.ndarray] = []
    for f in form.forms:
        Xs = [(P[:, c] @ T)[:, :3, :].reshape(x.shape[0], 12) for c, T in zip(f.cols, f.n2r)]
        dXs = [np.einsum("pikn,kj->pijn", D[:, c], T)[:, :3, :, :].reshape(x.shape[0], 12, -1)
               for c, T in zip(f.cols, f.n2r)]
        X = np.concatenate(Xs, axis=1)
        dX = np.concatenate(dXs, axis=1)
        HX = np.einsum("mij,pj->pmi", f.H, X)
        out.append(f.c[None, :] + X @ f.g.T + np.einsum("pi,pmi->pm", X, HX))
        jac.append(np.einsum("pmi,pin->pmn", f.g[None, :, :] + 2.0 * HX, dX))
    return np.concatenate(out, axis=1), np.concatenate(jac, axis=1)


def _poses_and_derivatives(form: Formulation, x: np.ndarray,
                           coef: list[tuple[np.ndarray, np.ndarray, np.ndarray, slice]]
                           ) -> tuple[np.ndarray, np.ndarray]:
    """poses_and_derivatives_plain by matrix products (the homotopy's hot loop; the same
    values to rounding, tested)."""
    p, n = x.shape
    nr = len(form.placings)
    P = np.zeros((p, nr, 4, 4), dtype=complex)
    D = np.zeros((p, nr, 4, 4, n), dtype=complex)
    for pl, (A0, A1, Q, sl) in zip(form.placings, coef):
        y = x[:, sl]
        k = y.shape[1]
        Qy = np.tensordot(y, Q, axes=([1], [1]))                       # (p, j, 4, 4)
        M = A0 + np.tensordot(y, A1, axes=([1], [0])) + np.matmul(y[:, None, :], Qy.reshape(p, k, 16)).reshape(p, 4, 4)
        dM = np.zeros((p, 4, 4, n), dtype=complex)
        dM[..., sl] = np.moveaxis(A1[None] + 2.0 * Qy, 1, -1)
        if pl.parent >= 0:
            Pp, Dp = P[:, pl.parent], D[:, pl.parent]
            P[:, pl.col] = Pp @ M
            D[:, pl.col] = (np.swapaxes(np.matmul(np.swapaxes(Dp, 2, 3), M[:, None]), 2, 3)
                            + np.matmul(Pp, dM.reshape(p, 4, 4 * n)).reshape(p, 4, 4, n))
        elif pl.parent_pose is not None:
            P[:, pl.col] = pl.parent_pose @ M
            D[:, pl.col] = np.matmul(pl.parent_pose, dM.reshape(p, 4, 4 * n)).reshape(p, 4, 4, n)
        else:
            P[:, pl.col] = M
            D[:, pl.col] = dM
    return P, D


def rows(form: Formulation, x: np.ndarray, coef: list[tuple[np.ndarray, np.ndarray, np.ndarray, slice]]
         ) -> tuple[np.ndarray, np.ndarray]:
    """Every statement row (p, m) and its derivative (p, m, n) at x (p, n): rows_plain by
    matrix products (the same values to rounding, tested)."""
    P, D = _poses_and_derivatives(form, x, coef)
    p, n = x.shape
    out: list[np.ndarray] = []
    jac: list[np.ndarray] = []
    for f in form.forms:
        Xs = [(P[:, c] @ T)[:, :3, :].reshape(p, 12) for c, T in zip(f.cols, f.n2r)]
        dXs = [np.swapaxes(np.matmul(np.swapaxes(D[:, c, :3], 2, 3), T), 2, 3).reshape(p, 12, n)
               for c, T in zip(f.cols, f.n2r)]
        X = np.concatenate(Xs, axis=1)
        dX = np.concatenate(dXs, axis=1)
        HX = np.tensordot(X, f.H, axes=([1], [2]))                     # (p, m, i)
        out.append(f.c[None, :] + X @ f.g.T + np.matmul(HX, X[:, :, None])[..., 0])
        jac.append(np.matmul(f.g[None, :, :] + 2.0 * HX, dX))
    return np.concatenate(out, axis=1), np.concatenate(jac, axis=1)


def _degree(form: Formulation) -> int:
    """A bound on every row's degree in the unknowns."""
    d = 0
    for f in form.forms:
        degs = [form.degrees[c] for c in f.cols]
        d = max(d, 2 * max(degs) if degs else 0, sum(degs))
    return max(d, 1)


def square_plain(form: Formulation, coef: list[tuple[np.ndarray, np.ndarray, np.ndarray, slice]],
                 live: np.ndarray, Lam: np.ndarray) -> Poly:
    """The square system, as written: the live rows combined by Lam, then the unit
    constraints, the poses rebuilt from the unknowns at every call (`rows`). The
    reference of `square`."""
    n = form.nvars
    need = Lam.shape[0]
    units = form.units

    def F(x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        r, J = rows(form, x, coef)
        r, J = r[:, live], J[:, live]
        f = np.empty((x.shape[0], n), dtype=complex)
        Jf = np.zeros((x.shape[0], n, n), dtype=complex)
        f[:, :need] = r @ Lam.T
        Jf[:, :need] = np.einsum("em,pmn->pen", Lam, J)
        for i, u in enumerate(units):
            f[:, need + i] = np.sum(x[:, u] ** 2, axis=1) - 1.0
            Jf[:, need + i, u] = 2.0 * x[:, u]
        return f, Jf

    return F


def square(form: Formulation, coef: list[tuple[np.ndarray, np.ndarray, np.ndarray, slice]],
           live: np.ndarray, Lam: np.ndarray, D: int) -> Expanded:
    """`square_plain` multiplied out once into monomials (`expansion`) and homogenized
    for the projective homotopy: at z = (1, x) the same values and Jacobians as
    `square_plain` at x to rounding (tested), and each equation's true degree for the
    start system."""
    return expand(form, coef, live, Lam, D)


def enumerate_group(group: Group, neighbours: dict[int, list[tuple[int, Coset]]],
                    node_pose: dict[int, np.ndarray], rng: np.random.Generator) -> Enumeration | None:
    """Every real isolated solution of `group` (see the module), or None when this method
    does not apply."""
    form = formulate(group, neighbours, node_pose)
    if form is None or not form.forms:
        return None
    n = form.nvars
    k = len(form.units)
    need = n - k
    if need <= 0:
        return None
    # rows that vanish on the unit variety (the tree's own links) add nothing: drop them
    probe = _unit_points(form, rng, 2)
    coef = _member_coefficients(form)
    r0, _ = rows(form, probe, coef)
    live = np.flatnonzero(np.max(np.abs(r0), axis=0) > 1e-9)
    if live.size < need:
        return None                         # freedom left: no isolated solutions to count
    D = _degree(form)
    if D ** need * 2 ** k > MAX_PATHS and n > EXPAND_TO_COUNT:
        return None
    Lam = rng.normal(size=(need, live.size)) + 1j * rng.normal(size=(need, live.size))
    F = square(form, coef, live, Lam, D)
    # the start system has one path per product of the true degrees (a single body's
    # quaternion and translation: degree 2 each where the bound says 4)
    if math.prod(F.degrees) > MAX_PATHS:
        return None
    ends = track(F, F.degrees, rng)
    fits: list[Fit] = []
    hits: list[int] = []
    sysm = group.system
    for x in ends.points:
        # a singular root is found only to the square root of the precision: looser
        if np.max(np.abs(x.imag)) > SINGULAR_REAL_TOL * (1.0 + np.max(np.abs(x.real))):
            continue
        P, _ = _poses_and_derivatives(form, x.real[None, :].astype(complex), coef)
        roots = [_orthonormal(P[0, c].real) for c in range(len(group.roots))]
        f = levenberg_marquardt(sysm, roots, max_iter=60)
        if not f.ok:
            continue
        same = [i for i, g in enumerate(fits) if not _far(f, g, sysm.L, SAME_ROOT)]
        if same:
            # the paths meeting at a double root come from either side of it: their mean
            # is nearer than either (each is off by about the square root of the tolerance)
            i = same[0]
            w = hits[i]
            mean = [_orthonormal((w * a + b) / (w + 1)) for a, b in zip(fits[i].roots, f.roots)]
            g = levenberg_marquardt(sysm, mean, max_iter=60)
            if g.ok:
                fits[i] = g
            hits[i] += 1
        else:
            fits.append(f)
            hits.append(1)
    singular = [h > 1 or not isolated(f.J, len(group.roots), sysm.L) for f, h in zip(fits, hits)]
    return Enumeration(fits, ends.failed == 0, ends.paths, singular)


def _orthonormal(P: np.ndarray) -> np.ndarray:
    """The nearest rigid motion to P (its rotation part made orthonormal)."""
    u, _, vt = np.linalg.svd(P[:3, :3])
    R = u @ vt
    if np.linalg.det(R) < 0:
        u[:, -1] *= -1
        R = u @ vt
    out = np.eye(4)
    out[:3, :3] = R
    out[:3, 3] = P[:3, 3]
    return out


def _far(a: Fit, b: Fit, L: float, tol: float = 1e-6) -> bool:
    for Pa, Pb in zip(a.roots, b.roots):
        if np.max(np.abs(Pa[:3, 3] - Pb[:3, 3])) / L > tol or np.max(np.abs(Pa[:3, :3] - Pb[:3, :3])) > tol:
            return True
    return False


def _unit_points(form: Formulation, rng: np.random.Generator, count: int) -> np.ndarray:
    """Random real points of the unit variety (count, n), as complex."""
    x = rng.normal(size=(count, form.nvars))
    for u in form.units:
        x[:, u] /= np.linalg.norm(x[:, u], axis=1, keepdims=True)
    return x.astype(complex)


def roots_sequence(fits: Sequence[Fit]) -> list[list[np.ndarray]]:
    return [f.roots for f in fits]
