"""Random geometry and numeric checks shared by the algebra tests (independent of the
closed forms under test: Lie-algebra spans, SVD ranks, finite differences)."""
from __future__ import annotations

import numpy as np
from hypothesis import settings, strategies as st

from rapt.algebra import subgroups as sg
from rapt.algebra import transforms as tf
from rapt.algebra.cosets import Coset
from rapt.algebra.subgroups import Subgroup, SubgroupKind
from rapt.algebra.tolerance import Tolerance

K = SubgroupKind
KINDS = list(K)
# Members built by exp and products carry ~1e-13 rounding; 1e-7 keeps a wide margin while
# any genuine miss (perturbations below are >= 1e-3) stays far outside it.
TOL = Tolerance(1e-7, 1e-7)
SETTINGS = settings(max_examples=40, deadline=None)
FEW = settings(max_examples=6, deadline=None)
seeds = st.integers(0, 2**32 - 1)


def unit(rng: np.random.Generator) -> np.ndarray:
    v = rng.normal(size=3)
    return v / np.linalg.norm(v)


def perp_unit(rng: np.random.Generator, u: np.ndarray) -> np.ndarray:
    v = np.cross(u, unit(rng))
    return v / np.linalg.norm(v)


def point(rng: np.random.Generator, scale: float = 50.0) -> np.ndarray:
    return rng.normal(size=3) * scale


def pose(rng: np.random.Generator, scale: float = 50.0) -> np.ndarray:
    return tf.make(tf.rotation_matrix(unit(rng), rng.uniform(-np.pi, np.pi)), point(rng, scale))


def random_group(kind: SubgroupKind, rng: np.random.Generator) -> Subgroup:
    """Random data; pitch kept away from 0 (and points near the origin) so that numerical
    ranks in the checks stay well conditioned (a tiny pitch is nearly a pitch-0 kind)."""
    pitch = float(rng.uniform(0.5, 3.0) * rng.choice([-1.0, 1.0]))
    return Subgroup(kind, unit(rng), point(rng, 5.0), pitch)


def member(c: Coset | Subgroup, rng: np.random.Generator, scale: float = 2.0) -> np.ndarray:
    return c.element(rng.normal(size=c.dim) * scale)


def member_principal(H: Subgroup, rng: np.random.Generator, scale: float = 2.0) -> np.ndarray:
    """A member whose rotation angle is in (-pi, pi). For screws (H, Y) a coset intersection
    can be a discrete family of cosets of the identity component; the algebra returns the
    one on the principal turn, so tests that look for a given common point build it there."""
    params = rng.normal(size=H.dim) * scale
    if H.kind in (K.H, K.Y):
        params[0] = np.clip(params[0], -3.0, 3.0)
    return H.element(params)


def assert_member(c: Coset | Subgroup, T: np.ndarray, what: str = "") -> None:
    assert c.contains(T, TOL), f"{what}: not a member of {c}"


def assert_not_member(c: Coset | Subgroup, T: np.ndarray, what: str = "") -> None:
    assert not c.contains(T, TOL), f"{what}: unexpectedly a member of {c}"


def span_rank(B: np.ndarray) -> int:
    if B.size == 0:
        return 0
    s = np.linalg.svd(B, compute_uv=False)
    return int((s > 1e-8 * max(1.0, s[0])).sum())


def common_twists(H1: Subgroup, H2: Subgroup) -> np.ndarray:
    """Basis of the intersection of the two Lie algebras, by SVD (k x 6)."""
    B1, B2 = H1.basis(), H2.basis()
    if B1.size == 0 or B2.size == 0:
        return np.zeros((0, 6))
    M = np.vstack([B1, -B2]).T  # 6 x (k1 + k2)
    _, s, Vt = np.linalg.svd(M)
    rank = int((s > 1e-8 * max(1.0, s[0])).sum())
    null = Vt[rank:]
    return null[:, : len(B1)] @ B1


def bracket(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    v1, w1, v2, w2 = a[:3], a[3:], b[:3], b[3:]
    return np.concatenate([np.cross(w1, v2) - np.cross(w2, v1), np.cross(w1, w2)])


def algebra_sum_closed(H1: Subgroup, H2: Subgroup) -> bool:
    """Is span(h1 + h2) closed under the bracket (so the product set is a subgroup)?"""
    B = np.vstack([b for b in (H1.basis(), H2.basis()) if b.size] or [np.zeros((0, 6))])
    if B.size == 0:
        return True
    _, s, Vt = np.linalg.svd(B)
    Q = Vt[: int((s > 1e-8 * max(1.0, s[0])).sum())]
    for a in Q:
        for b in Q:
            c = bracket(a, b)
            if np.linalg.norm(c - Q.T @ (Q @ c)) > 1e-7 * max(1.0, np.linalg.norm(c)):
                return False
    return True


def product_rank(c1: Coset, c2: Coset, rng: np.random.Generator) -> int:
    """Numerical rank of (p, q) -> c1.element(p) @ c2.element(q) at a random point."""
    p0, q0 = rng.normal(size=c1.dim), rng.normal(size=c2.dim)
    base_inv = tf.inverse(c1.element(p0) @ c2.element(q0))

    def f(p: np.ndarray, q: np.ndarray) -> np.ndarray:
        return tf.log(c1.element(p) @ c2.element(q) @ base_inv)

    h = 1e-6
    cols = []
    for i in range(c1.dim):
        d = np.zeros(c1.dim)
        d[i] = h
        cols.append((f(p0 + d, q0) - f(p0 - d, q0)) / (2 * h))
    for i in range(c2.dim):
        d = np.zeros(c2.dim)
        d[i] = h
        cols.append((f(p0, q0 + d) - f(p0, q0 - d)) / (2 * h))
    if not cols:
        return 0
    s = np.linalg.svd(np.array(cols), compute_uv=False)
    return int((s > 1e-6 * max(1.0, s[0])).sum())


def same_line(p1: np.ndarray, u1: np.ndarray, p2: np.ndarray, u2: np.ndarray) -> bool:
    return bool(np.linalg.norm(np.cross(u1, u2)) < 1e-7 and np.linalg.norm(np.cross(p2 - p1, u1)) < 1e-6)


def parallel(u: np.ndarray, v: np.ndarray) -> bool:
    return bool(np.linalg.norm(np.cross(u, v)) < 1e-7)


def random_kind_pair_data(k1: SubgroupKind, k2: SubgroupKind, mode: int,
                          rng: np.random.Generator) -> tuple[Subgroup, Subgroup]:
    """Two groups with generic (mode 0) or degenerate geometry: shared direction (1, opposite
    sense 2), shared axis or centre (3), perpendicular directions through one point (4),
    parallel distinct axes (5)."""
    H1 = random_group(k1, rng)
    H2 = random_group(k2, rng)
    u, c, p = H1.direction, H1.point, H1.pitch
    if k1 not in sg.HAS_DIRECTION:
        u = unit(rng)
    if mode in (1, 2):
        H2 = Subgroup(k2, u if mode == 1 else -u, H2.point, H2.pitch)
    elif mode == 3:
        H2 = Subgroup(k2, u, c + 7.0 * u, p if rng.uniform() < 0.5 else H2.pitch)
    elif mode == 4:
        H2 = Subgroup(k2, perp_unit(rng, u), c, H2.pitch)
    elif mode == 5:
        H2 = Subgroup(k2, u, c + 10.0 * perp_unit(rng, u), H2.pitch)
    if 0.0 < abs(H2.pitch - H1.pitch) < 0.2:
        # nearly equal pitches are a degenerate case in all but name: the numerical rank
        # of the product would depend on the step of the finite difference
        H2 = Subgroup(k2, H2.direction, H2.point, H1.pitch + 0.5)
    return H1, H2
