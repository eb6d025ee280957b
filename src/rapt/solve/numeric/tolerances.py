"""The numeric back end's thresholds, in its scaled units.

Residual rows and Jacobian columns are scaled by the task's length scale L (at least 1):
a length residual is divided by L, a translation unknown is counted in units of L, so
every threshold below is dimensionless (rad, or mm / L).
"""
from __future__ import annotations

from collections.abc import Iterator
from contextlib import contextmanager
from contextvars import ContextVar

ACCEPT_TOL = 1e-10        # a fit is a solution when every scaled residual is below this
FIXED_TOL = 1e-7          # statements among settled bodies: the symbolic stage's own check
BLOCK_TOL = 1e-6          # a root's share of the null space: singular values above this count
# (the null space's rank threshold is rapt.algebra.linear.RANK_RTOL, shared with the symbolic freedom)
SAME_BRANCH = 1e-6        # two solutions closer than this (mm / L, rad) on every instance are one
DENSE_MAX = 400           # columns up to which the system is dense and its normal equations
#                           are solved densely; above it, a sparse Jacobian and sparse LU


# the acceptance of the solve under way: ACCEPT_TOL, or wider within the task's tolerance
# (TOLER/, --tolerance: a best fit whose residuals are within it is a solution)
_ACCEPT: ContextVar[float] = ContextVar("accept", default=ACCEPT_TOL)


def accept_tol() -> float:
    """The scaled residual below which a fit is a solution in the solve under way."""
    return _ACCEPT.get()


@contextmanager
def accepting(tol: float) -> Iterator[None]:
    """Accept fits up to `tol` (scaled units; never tighter than ACCEPT_TOL) inside."""
    token = _ACCEPT.set(max(ACCEPT_TOL, tol))
    try:
        yield
    finally:
        _ACCEPT.reset(token)
