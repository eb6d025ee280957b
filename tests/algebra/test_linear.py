"""rapt.algebra.linear.null_space against the plain SVD of the whole matrix (the reference)."""
from __future__ import annotations

import numpy as np
import pytest

from rapt.algebra.linear import null_space


def _plain(M: np.ndarray, rtol: float) -> np.ndarray:
    """The reference: the full SVD of M itself, whatever its shape."""
    _, s, vt = np.linalg.svd(M)
    k = int(np.sum(s > rtol * max(1.0, float(s[0])))) if s.size else 0
    out: np.ndarray = vt[k:].T
    return out


@pytest.mark.parametrize("shape,rank", [((40, 12), 7), ((12, 12), 12), ((5, 12), 5), ((300, 18), 0),
                                        ((60, 6), 6), ((3, 9), 1)])
def test_null_space_spans_what_the_full_svd_spans(shape: tuple[int, int], rank: int) -> None:
    rng = np.random.default_rng(sum(shape) + rank)
    m, n = shape
    M = rng.normal(size=(m, rank)) @ rng.normal(size=(rank, n)) if rank else np.zeros(shape)
    N, ref = null_space(M, 1e-8), _plain(M, 1e-8)
    assert N.shape == ref.shape == (n, n - min(rank, n))
    assert np.allclose(N.T @ N, np.eye(N.shape[1]))                 # orthonormal
    assert np.allclose(M @ N, 0.0, atol=1e-9 * max(1.0, np.abs(M).max()))
    # the same subspace: each basis projects onto the other without loss
    assert np.allclose(ref @ (ref.T @ N), N, atol=1e-9)


def test_null_space_of_empty_shapes() -> None:
    assert null_space(np.zeros((0, 4)), 1e-8).shape == (4, 4)
    assert null_space(np.zeros((3, 0)), 1e-8).shape == (0, 0)
