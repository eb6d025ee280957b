"""Total-degree homotopy continuation: every isolated complex root of a square polynomial system.

For F(x) = 0, n equations of degrees d_i in n unknowns, the start system G_i(x) = x_i^d_i - 1
has the prod(d_i) known roots (roots of unity), and H(x, t) = (1 - t) gamma G(x) + t F(x)
joins them to the roots of F as t goes from 0 to 1. With gamma a random complex number
(the "gamma trick"), no path meets a singularity before t = 1 with probability one, and
every isolated root of F is the end of at least one path (Bezout; Sommese and Wampler,
"The Numerical Solution of Systems of Polynomials", 2005): tracking every path is a
complete method. All paths are tracked together (numpy, one step per path and iteration),
each with its own step (Euler predictor, Newton corrector). Paths that grow without bound
go to roots at infinity and are dropped; a root where several paths end, or where the
Jacobian is singular, is singular.

`track(F, degrees, rng)` -> `Endpoints`; F(X) takes X (p, n) complex and returns the values
(p, n) and the Jacobian (p, n, n).
"""
from __future__ import annotations

from collections.abc import Callable
from itertools import product

import numpy as np

from rapt.records import record

__all__ = ["Endpoints", "track", "start_roots"]

Poly = Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]]

DIVERGED = 1e5        # |x| above this (unknowns scaled to ~1): a path going to infinity
LATE_LARGE = 1e3     # |x| above this after t = 0.9: going to infinity
MIN_STEP = 1e-9       # a path whose step falls below this has failed
MAX_STEPS = 2000


@record(frozen=True)
class Endpoints:
    """Where every path ended: the points (k, n) of the paths that reached t = 1 at a
    finite root, and how many paths failed (neither finite nor diverged: then the
    enumeration is not complete)."""

    points: np.ndarray
    paths: int
    failed: int
    diverged: int
    singular: int = 0      # paths that ended at a singular root (kept among the points)


def start_roots(degrees: list[int]) -> np.ndarray:
    """Every root of x_i^d_i = 1 (prod d_i, n), complex."""
    rings = [np.exp(2j * np.pi * np.arange(d) / d) for d in degrees]
    return np.array(list(product(*rings)), dtype=complex).reshape(-1, len(degrees))


def track(F: Poly, degrees: list[int], rng: np.random.Generator) -> Endpoints:
    """Track every path of the total-degree homotopy to F (see the module)."""
    d = np.array(degrees, dtype=float)
    n = len(degrees)
    gamma = np.exp(2j * np.pi * rng.random())
    X = start_roots(degrees)
    p = X.shape[0]

    def H(X: np.ndarray, t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        f, Jf = F(X)
        g = X ** d - 1.0
        Jg = np.zeros((X.shape[0], n, n), dtype=complex)
        idx = np.arange(n)
        Jg[:, idx, idx] = d * X ** (d - 1.0)
        s = t[:, None]
        h = (1.0 - s) * gamma * g + s * f
        Jh = (1.0 - s)[:, :, None] * gamma * Jg + s[:, :, None] * Jf
        return h, Jh, f - gamma * g

    t = np.zeros(p)
    h = np.full(p, 0.05)
    active = np.ones(p, bool)
    done = np.zeros(p, bool)
    failed = np.zeros(p, bool)
    diverged = np.zeros(p, bool)
    for _ in range(MAX_STEPS):
        idx = np.flatnonzero(active)
        if idx.size == 0:
            break
        x, tt, hh = X[idx], t[idx], np.minimum(h[idx], 1.0 - t[idx])
        _, J, Ht = H(x, tt)
        try:
            dx = -np.linalg.solve(J, Ht[..., None])[..., 0]
        except np.linalg.LinAlgError:
            dx = -np.array([np.linalg.lstsq(Ji, hi, rcond=None)[0] for Ji, hi in zip(J, Ht)])
        x1 = x + hh[:, None] * dx
        t1 = tt + hh
        ok = np.ones(idx.size, bool)
        for _k in range(3):
            r, J, _ = H(x1, t1)
            try:
                step = np.linalg.solve(J, r[..., None])[..., 0]
            except np.linalg.LinAlgError:
                step = np.array([np.linalg.lstsq(Ji, ri, rcond=None)[0] for Ji, ri in zip(J, r)])
            x1 = x1 - step
            size = np.max(np.abs(step), axis=1) / (1.0 + np.max(np.abs(x1), axis=1))
            ok = ok & np.isfinite(size)
        ok &= size < 1e-7
        good = idx[ok]
        X[good] = x1[ok]
        t[good] = t1[ok]
        h[good] = np.minimum(hh[ok] * 1.8, 0.2)
        bad = idx[~ok]
        h[bad] = hh[~ok] * 0.5
        size_x = np.max(np.abs(X[idx]), axis=1)
        # unknowns are scaled so that a real solution is of size ~1: a path this large this
        # late goes to infinity (or to a complex root of no interest)
        big = (size_x > DIVERGED) | ((size_x > LATE_LARGE) & (t[idx] > 0.9))
        diverged[idx[big]] = True
        finished = t >= 1.0
        done |= finished & active & ~diverged
        tiny = h < MIN_STEP
        failed |= tiny & active & ~finished & ~diverged
        active &= ~(finished | tiny | diverged)
    failed |= active
    # a path whose steps shrank to nothing just before t = 1 at a finite point ends at a
    # singular root (several paths meet there): its end is kept, to be polished and checked
    near = failed & ~diverged & (t > 1.0 - 1e-4) & (np.max(np.abs(X), axis=1) < LATE_LARGE)
    points = X[(done | near) & ~diverged]
    return Endpoints(points, p, int(np.sum(failed & ~diverged & ~near)), int(np.sum(diverged)),
                     int(np.sum(near)))
