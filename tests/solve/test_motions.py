"""The structured Freedom: its motions span its twists, by subgroup kind and from twists,
and its axes carry one canonical sign."""
from __future__ import annotations

import numpy as np
import pytest

from rapt.algebra import Subgroup, SubgroupKind
from rapt.solve.motions import Motion, MotionKind, canonical_axis, fmt_vec, freedom_of_group, freedom_of_twists

RNG = np.random.default_rng(3)
K = SubgroupKind


def _twist(m: Motion) -> np.ndarray:
    u = np.array(m.axis)
    if m.kind is MotionKind.TRANSLATION:
        return np.r_[u, 0.0, 0.0, 0.0]
    c = np.zeros(3) if m.point is None else np.array(m.point)
    return np.r_[np.cross(c, u) + m.pitch * u, u]


def _rank(rows: np.ndarray) -> int:
    if rows.size == 0:
        return 0
    s = np.linalg.svd(rows, compute_uv=False)
    return int(np.sum(s > 1e-9 * max(1.0, s[0])))


def _random(kind: K) -> Subgroup:
    u = RNG.normal(size=3)
    return Subgroup(kind, u, RNG.uniform(-50, 50, 3), RNG.uniform(0.5, 3.0))


@pytest.mark.parametrize("kind", list(K), ids=lambda k: k.name)
def test_the_motions_of_a_group_span_its_algebra(kind: K) -> None:
    g = _random(kind)
    f = freedom_of_group(g)
    assert f.dof == g.dim == len(f.motions) == f.twists.shape[0]
    assert not f.twists.flags.writeable
    if f.dof:
        m = np.array([_twist(x) for x in f.motions])
        assert _rank(m) == g.dim
        assert _rank(np.vstack([m, g.basis()])) == g.dim
    for x in f.motions:
        assert np.isclose(np.linalg.norm(x.axis), 1.0)
        assert canonical_axis(x.axis) == x.axis


@pytest.mark.parametrize("dim", [1, 2, 3, 4, 5])
def test_the_motions_of_twists_span_them(dim: int) -> None:
    basis = RNG.normal(size=(dim, 6)) * np.r_[50.0, 50, 50, 1, 1, 1]
    f = freedom_of_twists(basis, near=np.zeros(3))
    assert f.dof == dim and f.twists.shape == (dim, 6)
    m = np.array([_twist(x) for x in f.motions])
    assert _rank(np.vstack([m, basis])) == dim and _rank(m) == dim


def test_one_motion_one_sign_and_no_rounding_noise() -> None:
    a = freedom_of_group(Subgroup(K.R, (0.0, 0.0, -1.0), (200.0, 100.0, 0.0)))
    b = freedom_of_group(Subgroup(K.R, (0.0, 0.0, 1.0), (200.0, 100.0, 0.0)))
    assert a.describe() == b.describe() == "rotation about the line through (200, 100, 0) along (0, 0, 1)"
    assert fmt_vec((-1.22465e-16, 1.0, 0.0)) == "(0, 1, 0)"
    t = freedom_of_twists(np.array([[1.22465e-16, -1.0, 0.0, 0.0, 0.0, 0.0]]))
    assert t.describe() == "translation along (0, 1, 0)"
    assert t.motions[0].axis[1] == 1.0


def test_every_placement_of_every_example_has_one_motion_per_dof_within_its_twists() -> None:
    """The walk gives twists and a sentence; the motions are derived from the twists when
    read, and each lies in their span."""
    from pathlib import Path

    from rapt import solve_source

    root = Path(__file__).resolve().parents[2] / "examples"
    seen = 0
    for path in sorted(root.glob("*.rapt")):
        solved = solve_source(path.read_text(), str(path))
        if solved.solution is None:
            continue
        for s in solved.solution.situations:
            for p in s.bodies.values():
                f = p.freedom
                assert len(f.motions) == f.dof == f.twists.shape[0], (path.name, p.body)
                if f.dof in (0, 6):
                    continue
                seen += 1
                for m in f.motions:
                    xi = _twist(m)
                    coef, *_ = np.linalg.lstsq(f.twists.T, xi, rcond=None)
                    assert np.allclose(f.twists.T @ coef, xi, atol=1e-6), (path.name, p.body, m)
    assert seen > 10
