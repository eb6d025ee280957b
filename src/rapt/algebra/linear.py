"""Dense linear algebra shared by the symbolic and the numeric freedom: a null space.

    null_space(M, rtol=RANK_RTOL) -> (ncols, k) orthonormal columns spanning {x : M x = 0}

The rank counts singular values above `rtol` times the largest (and at least `rtol`). A
tall matrix is first reduced to its triangular factor: the same singular values and right
vectors, and an SVD of (ncols, ncols) in place of one whose left factor is (nrows, nrows).
"""
from __future__ import annotations

from typing import cast

import numpy as np

RANK_RTOL = 1e-8   # singular values below this (relative to the largest, at least 1) span the null space


def null_space(M: np.ndarray, rtol: float = RANK_RTOL) -> np.ndarray:
    """Orthonormal basis (columns, shape (ncols, k)) of the null space of the dense M
    (shape (nrows, ncols)), rank by `rtol` (see the module).

    >>> null_space(np.array([[1.0, 0.0, 0.0]]), 1e-8).shape
    (3, 2)
    >>> null_space(np.vstack([np.eye(2)] * 50), 1e-8).shape
    (2, 0)
    """
    n = M.shape[1]
    if n == 0:
        return np.zeros((0, 0))
    if M.shape[0] == 0:
        return np.eye(n)
    if M.shape[0] > n:
        # (numpy's stubs type mode="r" as the full result; it returns the array alone)
        M = cast(np.ndarray, np.linalg.qr(M, mode="r"))
    _, s, vt = np.linalg.svd(M, full_matrices=True)
    rank = int(np.sum(s > rtol * max(1.0, float(s[0])))) if s.size else 0
    basis: np.ndarray = vt[rank:].T
    return basis
