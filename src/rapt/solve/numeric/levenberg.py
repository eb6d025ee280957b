"""The solver loop: Levenberg-Marquardt (damped Gauss-Newton) on SE(3)^n.

Each iteration linearises the system at the current poses, solves the damped normal
equations (J^T J + lam I) dx = -J^T r (dense for small systems, sparse LU for large
ones) and moves every root along the exponential (`System.move`). The damping follows
Nielsen's rule (mu scaled by the gain ratio, lam = mu max diag(J^T J)). It runs to
rounding level and stops early when it is stuck away from zero (a local minimum, or a
crawl along a valley), so a failed start costs little.
"""
from __future__ import annotations

from collections.abc import Sequence
from typing import Protocol

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import spsolve

from rapt.records import record
from rapt.solve.numeric.system import Matrix, System
from rapt.solve.numeric.tolerances import ACCEPT_TOL, DENSE_MAX, accept_tol


@record(frozen=True, eq=False)
class Fit:
    """Where a run ended: the roots, the scaled residual (m,) and Jacobian there."""

    roots: list[np.ndarray]
    residual: np.ndarray
    J: Matrix
    iterations: int

    @property
    def error(self) -> float:
        """The largest scaled residual (rad, or mm / L)."""
        return float(np.max(np.abs(self.residual))) if self.residual.size else 0.0

    @property
    def ok(self) -> bool:
        """Whether the fit is a solution (every residual below `ACCEPT_TOL`, or the task's
        tolerance: `tolerances.accepting`)."""
        return self.error <= accept_tol()


def solve_normal(A: Matrix, g: np.ndarray, lam: float) -> np.ndarray:
    """dx with (A + lam I) dx = -g; least squares if the dense matrix is singular."""
    n = A.shape[0]
    if isinstance(A, np.ndarray) or n <= DENSE_MAX:
        M = A.copy() if isinstance(A, np.ndarray) else A.toarray()
        M[np.diag_indices(n)] += lam
        try:
            dense: np.ndarray = np.linalg.solve(M, -g)
        except np.linalg.LinAlgError:
            dense = np.linalg.lstsq(M, -g, rcond=None)[0]
        return dense
    S = (A + lam * sp.identity(n, format="csr")).tocsc()
    return np.asarray(spsolve(S, -g, permc_spec="MMD_AT_PLUS_A"))


def levenberg_marquardt(system: System, roots: Sequence[np.ndarray], max_iter: int = 100,
                        rows: np.ndarray | None = None, cols: np.ndarray | None = None) -> Fit:
    """Damped Gauss-Newton on SE(3)^n from `roots`, at most `max_iter` iterations.

    The system is re-linearised at the current poses every iteration; the returned fit is
    the last accepted point (never worse than the start). With `rows` and `cols` (index
    arrays) only those residual rows are fitted, over only those coordinates (the others
    held): the fit's residual and Jacobian are then of those rows and columns."""
    problem: _Problem = system if rows is None or cols is None else _Subset(system, rows, cols)
    return _fit(problem, list(roots), max_iter)


class _Problem(Protocol):
    """What the loop reads of a System (a `_Subset` is one too)."""

    @property
    def nrows(self) -> int: ...
    @property
    def ncols(self) -> int: ...
    def evaluate(self, roots: Sequence[np.ndarray]) -> tuple[np.ndarray, Matrix]: ...
    def move(self, roots: Sequence[np.ndarray], dx: np.ndarray) -> list[np.ndarray]: ...


def _fit(system: _Problem, roots: list[np.ndarray], max_iter: int) -> Fit:
    """The loop of `levenberg_marquardt`."""
    r, J = system.evaluate(roots)
    cost = float(r @ r)
    if system.ncols == 0 or system.nrows == 0:
        return Fit(roots, r, J, 0)
    mu, nu = 1e-3, 2.0
    it = 0
    stall = 0
    history: list[float] = []
    while it < max_iter:
        if r.size == 0 or float(np.max(np.abs(r))) < 1e-15:
            break
        history.append(cost)
        # stuck away from zero (a local minimum, or crawling along a valley): give up
        if it >= 10 and cost > 0.98 * history[-6] and float(np.max(np.abs(r))) > 1e-6:
            break
        it += 1
        A: Matrix
        if isinstance(J, np.ndarray):
            A = J.T @ J
            g = J.T @ r
            dmax = float(np.max(np.diag(A))) if A.size else 1.0
        else:
            Jt = J.T.tocsr()
            A = Jt @ J
            g = Jt @ r
            dmax = float(A.diagonal().max()) if A.nnz else 1.0
        lam = mu * max(dmax, 1e-12)
        dx = solve_normal(A, g, lam)
        if not np.all(np.isfinite(dx)):
            mu *= nu
            nu *= 2.0
            continue
        new = system.move(roots, dx)
        r2, J2 = system.evaluate(new)
        cost2 = float(r2 @ r2)
        pred = float(-g @ dx + lam * (dx @ dx))
        if cost2 < cost:
            rho = (cost - cost2) / pred if pred > 0 else 1.0
            mu *= max(1.0 / 3.0, 1.0 - (2.0 * rho - 1.0) ** 3)
            mu = max(mu, 1e-15)
            nu = 2.0
            small_step = float(np.max(np.abs(dx))) < 1e-15
            gain = cost2 / cost if cost > 0 else 0.0
            roots, r, J, cost = new, r2, J2, cost2
            if small_step:
                break
            # at rounding level: the last accepted step barely helped
            if gain > 0.25 and float(np.max(np.abs(r))) <= ACCEPT_TOL * 1e-2:
                stall += 1
                if stall >= 2:
                    break
        else:
            mu *= nu
            nu *= 2.0
            if mu > 1e14:
                break
    return Fit(roots, r, J, it)


class _Subset:
    """A System's rows and columns: the residual and Jacobian cut to them, a step spread
    over the columns (zero elsewhere)."""

    def __init__(self, system: System, rows: np.ndarray, cols: np.ndarray) -> None:
        self.system, self.rows, self.cols = system, rows, cols
        self.nrows, self.ncols = rows.size, cols.size

    def evaluate(self, roots: Sequence[np.ndarray]) -> tuple[np.ndarray, Matrix]:
        r, J = self.system.evaluate(roots)
        cut: Matrix = J[np.ix_(self.rows, self.cols)] if isinstance(J, np.ndarray) else J[self.rows][:, self.cols]
        return r[self.rows], cut

    def move(self, roots: Sequence[np.ndarray], dx: np.ndarray) -> list[np.ndarray]:
        step = np.zeros(self.system.ncols)
        step[self.cols] = dx
        return self.system.move(roots, step)
