"""Freedom left at a solution: the null space of the Jacobian and each root's share of it.

This is first-order freedom: the motions that keep every statement to first order. A
body's DOF is the rank of the null space restricted to its six coordinates, and that
restriction is the basis of its motions (world twists).
"""
from __future__ import annotations

import numpy as np

from rapt.algebra.linear import RANK_RTOL, null_space
from rapt.solve.numeric.system import Matrix
from rapt.solve.numeric.tolerances import BLOCK_TOL


def null_basis(J: Matrix) -> np.ndarray:
    """Orthonormal basis (columns, shape (ncols, k)) of the null space of J (scaled
    coordinates); the rank counts singular values above `RANK_RTOL` times the largest
    (and at least `RANK_RTOL`).

    >>> null_basis(np.array([[1.0, 0.0, 0.0]])).shape
    (3, 2)
    """
    Jd = J if isinstance(J, np.ndarray) else J.toarray()
    return null_space(Jd, RANK_RTOL)


def root_freedom(N: np.ndarray, i: int, L: float) -> np.ndarray:
    """World twists (rows (v, w), v in mm) spanning root i's share of the null space N
    (from `null_basis`); shape (dof, 6)."""
    sub = N[6 * i:6 * i + 6, :]
    if sub.size == 0:
        return np.zeros((0, 6))
    u, s, _ = np.linalg.svd(sub, full_matrices=False)
    k = int(np.sum(s > BLOCK_TOL))
    basis = u[:, :k].T.copy()
    basis[:, :3] *= L
    return basis


def isolated(J: Matrix, nroots: int, L: float) -> bool:
    """Whether no root can move at the point where J was taken (first order)."""
    N = null_basis(J)
    return all(root_freedom(N, i, L).shape[0] == 0 for i in range(nroots))


REDUNDANCY_MAX_COLS = 120   # groups of at most 20 roots are checked for redundant statements


def _rank(J: np.ndarray) -> int:
    if J.size == 0:
        return 0
    s = np.linalg.svd(J, compute_uv=False)
    return int(np.sum(s > RANK_RTOL * max(1.0, float(s[0]))))


def redundant_rows(J: Matrix, blocks: list[slice]) -> list[int]:
    """The statements (row blocks of J, in source order) whose rows add no rank at the
    solution: each implied, to first order, by the others kept. Taken from the last to the
    first, each found redundant is set aside before the next is judged, so of two equal
    statements the later is the redundant one, as the symbolic rules say. [] for a group
    too large to check (`REDUNDANCY_MAX_COLS`).

    >>> J = np.array([[1.0, 0.0], [1.0, 0.0], [0.0, 1.0]])
    >>> redundant_rows(J, [slice(0, 1), slice(1, 2), slice(2, 3)])
    [1]
    """
    Jd = J if isinstance(J, np.ndarray) else J.toarray()
    if Jd.shape[1] == 0 or Jd.shape[1] > REDUNDANCY_MAX_COLS:
        return []
    keep = np.ones(Jd.shape[0], dtype=bool)
    full = _rank(Jd)
    out: list[int] = []
    for i in range(len(blocks) - 1, -1, -1):
        trial = keep.copy()
        trial[blocks[i]] = False
        if _rank(Jd[trial]) == full:
            keep = trial
            out.append(i)
    return sorted(out)


COUPLING_MAX_ROOTS = 20      # groups of at most this many roots say which roots move together


def coupled_roots(N: np.ndarray, nroots: int) -> list[set[int]]:
    """Per root, the other roots its motion is tied to: c and d are coupled when their
    motions together span less than each alone (rank [N_c; N_d] < rank N_c + rank N_d: some
    motion of one moves the other). Empty sets for a group too large to check.

    >>> N = np.zeros((18, 2)); N[0, 0] = N[6, 0] = 1.0; N[12, 1] = 1.0   # 0 and 1 together, 2 alone
    >>> coupled_roots(N, 3)
    [{1}, {0}, set()]
    """
    out: list[set[int]] = [set() for _ in range(nroots)]
    if nroots > COUPLING_MAX_ROOTS or N.size == 0:
        return out

    def rank(M: np.ndarray) -> int:
        return int(np.sum(np.linalg.svd(M, compute_uv=False) > BLOCK_TOL)) if M.size else 0

    ranks = [rank(N[6 * c:6 * c + 6]) for c in range(nroots)]
    for c in range(nroots):
        for d in range(c + 1, nroots):
            if ranks[c] and ranks[d] and rank(np.vstack([N[6 * c:6 * c + 6], N[6 * d:6 * d + 6]])) < ranks[c] + ranks[d]:
                out[c].add(d)
                out[d].add(c)
    return out
