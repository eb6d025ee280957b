"""Total-degree homotopy continuation in projective space: every isolated root of a square polynomial system.

For F(x) = 0, n equations of degrees d_i in n unknowns, homogenized by a new unknown z_0
(F^h_i(z) = z_0^d_i F_i(z_1/z_0, ..., z_n/z_0)), the start system G_i(z) = z_i^d_i - z_0^d_i
has the prod(d_i) known roots (z_0 = 1, the z_i roots of unity), and
H(z, t) = (1 - t) gamma G(z) + t F^h(z) joins them to the roots of F^h as t goes from 0
to 1. With gamma a random complex number (the "gamma trick"), no path meets a
singularity before t = 1 with probability one, and every isolated root of F, finite or at
infinity, is the end of at least one path (Bezout; Sommese and Wampler, "The Numerical
Solution of Systems of Polynomials", 2005, ch. 8; the start system may use any d_i at
least the degree of F_i): tracking every path is a complete method. The paths live on a
random affine patch a.z = 1 of projective space (Morgan, "A transformation to avoid
solutions at infinity for polynomial systems", Appl. Math. Comput. 18, 1986; Sommese and
Wampler 3.7): a path going to a root at infinity (z_0 -> 0) stays bounded and is
tracked like any other, not followed out to ever larger x in ever smaller steps. It
ends finite when z_0 is not 0, x = z_{1..n} / z_0.

All paths are tracked together (numpy, one step per path and iteration), each with its
own step: a fourth-order Runge-Kutta predictor along dz/dt = -H_z^-1 H_t (a step's error
O(h^5) where Euler's is O(h^2): far fewer steps for the same corrector tolerance), then
three Newton corrections, the step accepted only when the last one is below `CORRECTED`
(the point is then on its own path to that accuracy), else halved. The next step is
sized from the first correction e (the predictor's error, O(h^5)): h (TARGET / e)^(1/5),
within [h / 2, GROW h] (the usual error-per-step control, Hairer, Norsett and Wanner,
"Solving Ordinary Differential Equations I", II.4). A root where several paths end
(singular) makes the step to t = 1 fail (the Jacobian is singular there): such a path
then approaches t = 1 geometrically (each step at most `APPROACH` of what is left) until
its step is below `MIN_STEP`, and that end is kept, to be polished and checked by the
caller. A path whose x is over `LATE_LARGE` after t = 0.9 (|z_0| that small against z)
goes to infinity or to a root far outside the scaled unknowns' range (of no interest):
it is stopped there. One that reaches t = 1 with |z_0| below `AT_INFINITY` (relative
to z) ends at infinity.

`track(F, degrees, rng)` -> `Endpoints`; F(Z) takes the homogeneous Z (p, n + 1), z_0
first, and returns the values (p, n) and the Jacobian (p, n, n + 1) of F^h.
"""
from __future__ import annotations

from collections.abc import Callable
from itertools import product

import numpy as np

from rapt.records import record

__all__ = ["Endpoints", "track", "start_roots"]

Poly = Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]]

LATE_LARGE = 1e3      # |x| above this after t = 0.9: going to infinity (unknowns scaled to ~1)
AT_INFINITY = 1e-8    # |z_0| below this (relative to |z|) at t = 1: a root at infinity
CORRECTED = 1e-7      # the last Newton correction (relative) of an accepted step
MIN_STEP = 1e-9       # a path whose step falls below this has failed
MAX_STEP = 0.2
TARGET = 3e-3         # the first Newton correction (relative) the next step is sized for
GROW = 1.8            # a step grows at most this much after an accepted one
APPROACH = 0.75       # after a failed step to t = 1, each step covers at most this of 1 - t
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


def _solve(J: np.ndarray, r: np.ndarray) -> np.ndarray:
    """J^-1 r per path (least squares where J is singular)."""
    try:
        out: np.ndarray = np.linalg.solve(J, r[..., None])[..., 0]
    except np.linalg.LinAlgError:
        out = np.array([np.linalg.lstsq(Ji, ri, rcond=None)[0] for Ji, ri in zip(J, r)])
    return out


def track(F: Poly, degrees: list[int], rng: np.random.Generator) -> Endpoints:
    """Track every path of the projective total-degree homotopy to F (see the module)."""
    d = np.array(degrees, dtype=float)
    n = len(degrees)
    gamma = np.exp(2j * np.pi * rng.random())
    a = rng.normal(size=n + 1) + 1j * rng.normal(size=n + 1)
    X0 = start_roots(degrees)
    p = X0.shape[0]
    X = np.concatenate([np.ones((p, 1), dtype=complex), X0], axis=1)
    X /= (X @ a)[:, None]
    on_diag = np.arange(n) * (n + 2) + 1          # entry (i, i + 1) of an (n + 1, n + 1) row-major
    dm1 = d - 1.0

    def H(Z: np.ndarray, t: np.ndarray, values: bool = True
          ) -> tuple[np.ndarray | None, np.ndarray, np.ndarray]:
        """H (p, n + 1) with the patch last (with `values`), its Jacobian in z, and dH/dt."""
        f, Jf = F(Z)
        q = Z.shape[0]
        z0 = Z[:, :1]
        zd1, z0d1 = Z[:, 1:] ** dm1, z0 ** dm1
        g = zd1 * Z[:, 1:] - z0d1 * z0
        s = t[:, None]
        w = (1.0 - s) * gamma
        Jh = np.empty((q, n + 1, n + 1), dtype=complex)
        np.multiply(s[:, :, None], Jf, out=Jh[:, :n])
        wd = w * d
        Jh[:, :n, 0] -= wd * z0d1
        Jh.reshape(q, -1)[:, on_diag] += wd * zd1
        Jh[:, n] = a
        Ht = np.zeros((q, n + 1), dtype=complex)
        np.subtract(f, gamma * g, out=Ht[:, :n])
        if not values:
            return None, Jh, Ht
        h = np.empty((q, n + 1), dtype=complex)
        h[:, :n] = w * g + s * f
        h[:, n] = Z @ a - 1.0
        return h, Jh, Ht

    def velocity(Z: np.ndarray, t: np.ndarray) -> np.ndarray:
        _, J, Ht = H(Z, t, False)
        return -_solve(J, Ht)

    t = np.zeros(p)
    h = np.full(p, 0.05)
    active = np.ones(p, bool)
    done = np.zeros(p, bool)
    ending = np.zeros(p, bool)    # the step to t = 1 failed: t approaches 1 geometrically
    failed = np.zeros(p, bool)
    diverged = np.zeros(p, bool)

    def far(Z: np.ndarray) -> np.ndarray:
        """|x| per path, from z (inf at z_0 = 0)."""
        with np.errstate(divide="ignore"):
            out: np.ndarray = np.max(np.abs(Z[:, 1:]), axis=1) / np.abs(Z[:, 0])
        return out

    for _ in range(MAX_STEPS):
        idx = np.flatnonzero(active)
        if idx.size == 0:
            break
        rest = 1.0 - t[idx]
        x, tt, hh = X[idx], t[idx], np.minimum(h[idx], np.where(ending[idx], APPROACH * rest, rest))
        hc = hh[:, None]
        k1 = velocity(x, tt)
        k2 = velocity(x + 0.5 * hc * k1, tt + 0.5 * hh)
        k3 = velocity(x + 0.5 * hc * k2, tt + 0.5 * hh)
        t1 = tt + hh
        k4 = velocity(x + hc * k3, t1)
        x1 = x + hc / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
        ok = np.ones(idx.size, bool)
        size = first = np.zeros(idx.size)
        for _k in range(3):
            r, J, _ = H(x1, t1)
            assert r is not None
            step = _solve(J, r)
            x1 = x1 - step
            size = np.max(np.abs(step), axis=1) / (1.0 + np.max(np.abs(x1), axis=1))
            if _k == 0:
                first = size
            ok = ok & np.isfinite(size)
        ok &= size < CORRECTED
        good = idx[ok]
        X[good] = x1[ok]
        t[good] = t1[ok]
        with np.errstate(divide="ignore", invalid="ignore"):
            fac = np.clip(0.9 * (TARGET / np.maximum(first, 1e-300)) ** 0.2, 0.5, GROW)
        h[good] = np.minimum(hh[ok] * fac[ok], MAX_STEP)
        bad = idx[~ok]
        h[bad] = hh[~ok] * 0.5
        ending[bad[hh[~ok] >= rest[~ok]]] = True
        # unknowns are scaled so that a real solution is of size ~1: a path this large this
        # late goes to infinity (or to a complex root of no interest)
        big = (far(X[idx]) > LATE_LARGE) & (t[idx] > 0.9)
        diverged[idx[big]] = True
        finished = t >= 1.0
        done |= finished & active & ~diverged
        tiny = h < MIN_STEP
        failed |= tiny & active & ~finished & ~diverged
        active &= ~(finished | tiny | diverged)
    failed |= active
    size_x = far(X)
    at_infinity = done & (np.abs(X[:, 0]) < AT_INFINITY * np.max(np.abs(X), axis=1))
    diverged |= at_infinity
    done &= ~at_infinity
    # a path whose steps shrank to nothing just before t = 1 at a finite point ends at a
    # singular root (several paths meet there): its end is kept, to be polished and checked
    near = failed & ~diverged & (t > 1.0 - 1e-4) & (size_x < LATE_LARGE)
    keep = (done | near) & ~diverged
    points = X[keep, 1:] / X[keep, :1]
    return Endpoints(points, p, int(np.sum(failed & ~diverged & ~near)), int(np.sum(diverged)),
                     int(np.sum(near)))
