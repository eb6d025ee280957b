"""A group's square polynomial system expanded once into monomials, for the homotopy's hot loop.

`enumerate.square_plain` evaluates the randomized closure by rebuilding every pose from the
unknowns at each call (the reference). Here the same system is multiplied out once, exactly
(real polynomial arithmetic on the members' coefficients, no sampling): every pose entry,
every statement row and then each square equation becomes a coefficient vector over the
monomials of degree at most D in the n unknowns. What is kept is the sparse form: the
monomials that occur (an exponent matrix), closed under dropping one factor so that all of
them are computed level by level (each one a lower one times one unknown), and one complex
matrix W giving, from the monomials' values, both the equations and their Jacobian: one
evaluation of all paths is D products and a single matrix product.

`Monomials(n, D)` is the dense basis used while expanding; `expand(form, coef, live, Lam, D)`
-> `Expanded`, homogenized for the projective homotopy (`homogenized`): Z = (z_0, x)
(p, n + 1) -> (values (p, n), Jacobian (p, n, n + 1)), at z_0 = 1 the values and the
Jacobian of `square_plain` at x. `Expanded.degrees` are the equations' true degrees (at
most the bound `enumerate._degree`).
"""
from __future__ import annotations

from itertools import combinations_with_replacement

import numpy as np

from rapt.solve.numeric.polynomial import Formulation

__all__ = ["Monomials", "Expanded", "expand"]

ZERO = 1e-13    # a coefficient below this (relative to its row's largest) is rounding: dropped


class Monomials:
    """Every monomial of degree <= D in n unknowns (exponents (M, n)), and
    products of coefficient arrays over them."""

    def __init__(self, n: int, D: int) -> None:
        exps = [np.zeros(n, dtype=np.int64)]
        for d in range(1, D + 1):
            for vs in combinations_with_replacement(range(n), d):
                e = np.zeros(n, dtype=np.int64)
                for v in vs:
                    e[v] += 1
                exps.append(e)
        self.n, self.D = n, D
        self.exps = np.array(exps).reshape(-1, n)
        self.deg = self.exps.sum(axis=1)
        # each monomial as one integer (its exponents the digits base D + 1): a product's
        # is the sum, found by bisection (the basis is sorted by it)
        keys = self.exps @ (D + 1) ** np.arange(n, dtype=np.int64)
        order = np.argsort(keys)
        self.exps, self.deg, self.keys = self.exps[order], self.deg[order], keys[order]
        self.index = {tuple(int(a) for a in e): i for i, e in enumerate(self.exps)}

    @property
    def size(self) -> int:
        return int(self.exps.shape[0])

    def variable(self, j: int) -> np.ndarray:
        """The coefficients of the unknown x_j."""
        out = np.zeros(self.size)
        e = [0] * self.n
        e[j] = 1
        out[self.index[tuple(e)]] = 1.0
        return out

    def constant(self) -> np.ndarray:
        out = np.zeros(self.size)
        out[self.index[(0,) * self.n]] = 1.0
        return out

    def mul(self, A: np.ndarray, B: np.ndarray) -> np.ndarray:
        """The product of the polynomials A (..., M) and B (..., M), broadcast: each pair
        of occurring monomials once, the pairs with the same product summed."""
        lead_a = tuple(range(A.ndim - 1))
        lead_b = tuple(range(B.ndim - 1))
        sa = np.flatnonzero(np.any(A != 0, axis=lead_a)) if A.ndim > 1 else np.flatnonzero(A)
        sb = np.flatnonzero(np.any(B != 0, axis=lead_b)) if B.ndim > 1 else np.flatnonzero(B)
        shape = np.broadcast_shapes(A.shape[:-1], B.shape[:-1])
        if sa.size == 0 or sb.size == 0:
            return np.zeros(shape + (self.size,))
        # the basis' degree bounds every product made (`expand`)
        assert int(self.deg[sa].max() + self.deg[sb].max()) <= self.D
        tgt = np.searchsorted(self.keys, self.keys[sa][:, None] + self.keys[sb][None, :])
        T = np.broadcast_to(A[..., sa, None] * B[..., None, sb], shape + (sa.size, sb.size))
        T = T.reshape(shape + (sa.size * sb.size,))
        # the pairs grouped by their product, each group summed
        order = np.argsort(tgt.ravel(), kind="stable")
        where = tgt.ravel()[order]
        first = np.flatnonzero(np.r_[True, where[1:] != where[:-1]])
        out = np.zeros(shape + (self.size,), dtype=np.result_type(A, B))
        out[..., where[first]] = np.add.reduceat(T[..., order], first, axis=-1)
        return out

    def matmul(self, A: np.ndarray, B: np.ndarray) -> np.ndarray:
        """Matrices of polynomials (a, k, M) @ (k, b, M) -> (a, b, M)."""
        out: np.ndarray = self.mul(A[:, :, None, :], B[None, :, :, :]).sum(axis=1)
        return out


def _clean(C: np.ndarray, whole: bool = False) -> np.ndarray:
    """C with each row's rounding-level coefficients set to zero (relative to the row's
    largest, or with `whole` to the largest of all: a pose's entries, where one that is
    zero may come out of the members' sampling as rounding only)."""
    big = np.max(np.abs(C)) if whole else np.max(np.abs(C), axis=-1, keepdims=True)
    return np.where(np.abs(C) > ZERO * np.maximum(big, 1e-300), C, 0.0)


def _poses(form: Formulation, coef: list[tuple[np.ndarray, np.ndarray, np.ndarray, slice]],
           B: Monomials) -> list[np.ndarray]:
    """Every root's pose as polynomials (4, 4, M), exactly as `Formulation.poses`."""
    P: list[np.ndarray] = [np.zeros((4, 4, B.size)) for _ in form.placings]
    for pl, (A0, A1, Q, sl) in zip(form.placings, coef):
        vs = list(range(sl.start, sl.stop))
        Y = [B.variable(v) for v in vs]
        M = A0.real[..., None] * B.constant()
        for j, yj in enumerate(Y):
            M = M + A1[j].real[..., None] * yj
            for k, yk in enumerate(Y):
                M = M + Q[j, k].real[..., None] * B.mul(yj, yk)
        M = _clean(M, whole=True)
        if pl.parent >= 0:
            P[pl.col] = _clean(B.matmul(P[pl.parent], M), whole=True)
        elif pl.parent_pose is not None:
            P[pl.col] = np.einsum("ik,kjm->ijm", pl.parent_pose, M)
        else:
            P[pl.col] = M
    return P


def statement_rows(form: Formulation, coef: list[tuple[np.ndarray, np.ndarray, np.ndarray, slice]],
                   B: Monomials) -> np.ndarray:
    """Every statement row as polynomial coefficients (m, M), real: `enumerate.rows_plain`
    multiplied out."""
    P = _poses(form, coef, B)
    out: list[np.ndarray] = []
    for f in form.forms:
        X = np.concatenate([np.einsum("ikm,kj->ijm", P[c], T)[:3].reshape(12, B.size)
                            for c, T in zip(f.cols, f.n2r)], axis=0)
        HX = np.einsum("rij,jm->rim", f.H, X)
        quad = B.mul(X[None], HX).sum(axis=1)
        out.append(f.c[:, None] * B.constant() + f.g @ X + quad)
    return _clean(np.concatenate(out, axis=0))


class Expanded:
    """Polynomials sum_s C[i, s] V_s(x), i < m, in the monomials V_s of `exps` (S, nv): the
    values (p, m) and the Jacobian (p, m, nv) from one product V @ W (see the module)."""

    def __init__(self, C: np.ndarray, exps: np.ndarray) -> None:
        m, nv = C.shape[0], exps.shape[1]
        self.m, self.nv = m, nv
        nz = np.any(C != 0, axis=0)
        self.degrees = [int(np.max(exps[C[i] != 0].sum(axis=1), initial=0)) for i in range(m)]
        # the occurring monomials, their derivatives' and every one's chain down to 1
        need: set[tuple[int, ...]] = set()
        stack = [tuple(int(a) for a in e) for e in exps[nz]]
        for e in list(stack):
            for j in range(nv):
                if e[j]:
                    stack.append(e[:j] + (e[j] - 1,) + e[j + 1:])
        while stack:
            e = stack.pop()
            if e in need:
                continue
            need.add(e)
            if sum(e) > 0:
                stack.append(self._lower(e))
        order = sorted(need, key=lambda e: (sum(e), e))
        at = {e: i for i, e in enumerate(order)}
        self.exps = np.array(order, dtype=np.int64).reshape(-1, nv)
        deg = self.exps.sum(axis=1)
        # level d: the monomials of degree d, each its lower one times one unknown
        self.levels: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []
        for d in range(1, int(deg.max(initial=0)) + 1):
            idx = np.flatnonzero(deg == d)
            low = np.array([at[self._lower(order[i])] for i in idx], dtype=np.int64)
            var = np.array([self._var(order[i]) for i in idx], dtype=np.int64)
            self.levels.append((idx, low, var))
        W = np.zeros((len(order), m + m * nv), dtype=complex)
        for s, e in enumerate(exps):
            if not nz[s]:
                continue
            t = tuple(int(a) for a in e)
            W[at[t], :m] += C[:, s]
            for j in range(nv):
                if t[j]:
                    lower = t[:j] + (t[j] - 1,) + t[j + 1:]
                    W[at[lower], m + j::nv] += t[j] * C[:, s]   # column m + i nv + j: d f_i / d x_j
        self.W = W

    @staticmethod
    def _var(e: tuple[int, ...]) -> int:
        return max(j for j, a in enumerate(e) if a)

    @classmethod
    def _lower(cls, e: tuple[int, ...]) -> tuple[int, ...]:
        j = cls._var(e)
        return e[:j] + (e[j] - 1,) + e[j + 1:]

    def monomials(self, X: np.ndarray) -> np.ndarray:
        """The values (p, S) of every kept monomial at X (p, n)."""
        V = np.empty((X.shape[0], self.exps.shape[0]), dtype=complex)
        V[:, 0] = 1.0
        for idx, low, var in self.levels:
            V[:, idx] = V[:, low] * X[:, var]
        return V

    def __call__(self, X: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        out = self.monomials(X) @ self.W
        return out[:, :self.m], out[:, self.m:].reshape(X.shape[0], self.m, self.nv)


def homogenized(C: np.ndarray, exps: np.ndarray) -> Expanded:
    """The polynomials C (m, M) over `exps` (M, n) made homogeneous by a new unknown z_0
    (column 0): z_0^d_i f_i(z_1/z_0, ..., z_n/z_0), d_i the degree of f_i."""
    degrees = [int(np.max(exps[C[i] != 0].sum(axis=1), initial=0)) for i in range(C.shape[0])]
    cols: dict[tuple[int, ...], np.ndarray] = {}
    for i, d in enumerate(degrees):
        for s in np.flatnonzero(C[i]):
            e = (d - int(exps[s].sum()),) + tuple(int(a) for a in exps[s])
            cols.setdefault(e, np.zeros(C.shape[0], dtype=complex))[i] += C[i, s]
    keys = sorted(cols)
    return Expanded(np.array([cols[e] for e in keys]).T.reshape(C.shape[0], -1),
                    np.array(keys, dtype=np.int64).reshape(-1, exps.shape[1] + 1))


def expand(form: Formulation, coef: list[tuple[np.ndarray, np.ndarray, np.ndarray, slice]],
           live: np.ndarray, Lam: np.ndarray, D: int) -> Expanded:
    """The square system of `enumerate.square_plain` (the live rows combined by Lam, then
    the unit constraints) multiplied out over the monomials of degree <= D, homogenized
    (`homogenized`: unknowns (z_0, x), the Jacobian (n, n + 1)) for the projective homotopy."""
    B = Monomials(form.nvars, max(D, 2, *form.degrees))   # every row, unit and pose
    R = statement_rows(form, coef, B)[live]
    C = np.zeros((form.nvars, B.size), dtype=complex)
    need = Lam.shape[0]
    C[:need] = _clean(Lam @ R)
    for i, u in enumerate(form.units):
        C[need + i] = sum((B.mul(B.variable(v), B.variable(v)) for v in u), -B.constant())
    return homogenized(C, B.exps)
