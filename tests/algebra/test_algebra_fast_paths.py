"""The algebra's fast paths against the general code they stand for.

Each fast path is a true special case of a general routine (the same mathematics, fewer
dispatches and temporaries); these properties compare the two on random data: the same
decisions (consistent, redundant, conditions, kind) and the same numbers within 1e-12.
"""
from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings, strategies as st

from rapt.algebra import subgroups as sg
from rapt.algebra import transforms as tf
from rapt.algebra.cosets import Coset
from rapt.algebra.intersect import Intersection, intersect, intersect_general
from rapt.algebra.subgroups import Subgroup
from rapt.algebra.tolerance import DEFAULT_TOL, Tolerance

from tests.algebra.algebra_helpers import point, pose, seeds, unit

MANY = settings(max_examples=200, deadline=None)
CLOSE = 1e-12


def _close(a: float, b: float, scale: float = 1.0) -> bool:
    return abs(a - b) <= CLOSE * max(1.0, scale, abs(a), abs(b))


def assert_same_group(G1: Subgroup, G2: Subgroup) -> None:
    assert G1.kind is G2.kind
    assert _close(G1.pitch, G2.pitch)
    scale = max(1.0, float(np.abs(G1.point).max()), float(np.abs(G2.point).max()))
    np.testing.assert_allclose(G1.direction, G2.direction, rtol=0, atol=CLOSE)
    np.testing.assert_allclose(G1.point, G2.point, rtol=0, atol=CLOSE * scale)


def assert_same_intersection(fast: Intersection, slow: Intersection) -> None:
    assert fast.consistent == slow.consistent
    assert fast.redundant == slow.redundant
    assert fast.conditions == slow.conditions
    for f in ("violation", "violation_linear", "violation_angular"):
        assert _close(getattr(fast, f), getattr(slow, f)), f
    assert (fast.coset is None) == (slow.coset is None)
    if fast.coset is not None and slow.coset is not None:
        assert_same_group(fast.coset.group, slow.coset.group)
        scale = max(1.0, float(np.abs(slow.coset.rep).max()))
        np.testing.assert_allclose(fast.coset.rep, slow.coset.rep, rtol=0, atol=CLOSE * scale)


def _revolute_pair(rng: np.random.Generator, mode: int) -> tuple[Coset, Coset]:
    """Two revolute cosets about parallel axes (mode picks how they relate).

    0: a common member (the axes distinct: one point); 1: no common member; 2: the same
    axis, a common member; 3: the same axis, opposite senses; 4: parallel within a
    hair (below the angular tolerance); 5: not parallel (the general path)."""
    u = unit(rng)
    s = 1.0 if rng.uniform() < 0.5 else -1.0
    p1 = point(rng, 30.0)
    p2 = point(rng, 30.0)
    if mode in (2, 3):
        p2 = p1 + u * rng.normal() * 20.0
    u2 = s * u
    if mode == 3:
        u2 = -u
    if mode == 4:
        u2 = s * (u + np.cross(u, unit(rng)) * 1e-11)
    if mode == 5:
        u2 = unit(rng)
    H1, H2 = sg.rotation(p1, u), sg.rotation(p2, u2)
    x = pose(rng, 100.0)
    if mode == 1:
        a1 = H1.element([rng.uniform(-3, 3)]) @ x
        a2 = H2.element([rng.uniform(-3, 3)]) @ pose(rng, 5.0) @ x
    else:
        a1 = H1.element([rng.uniform(-3, 3)]) @ x
        a2 = H2.element([rng.uniform(-3, 3)]) @ x
    return Coset(H1, a1), Coset(H2, a2)


@MANY
@given(seed=seeds, mode=st.integers(0, 5), loose=st.booleans())
def test_revolutes_fast_path_is_the_general_path(seed: int, mode: int, loose: bool) -> None:
    rng = np.random.default_rng(seed)
    c1, c2 = _revolute_pair(rng, mode)
    tol = Tolerance(1e-6, 1e-6) if loose else DEFAULT_TOL
    assert_same_intersection(intersect(c1, c2, tol), intersect_general(c1, c2, tol))
    assert_same_intersection(intersect(c2, c1, tol), intersect_general(c2, c1, tol))


@MANY
@given(seed=seeds)
def test_revolutes_meeting_in_a_point(seed: int) -> None:
    """Parallel distinct axes with a common member: one point, which is in both cosets."""
    rng = np.random.default_rng(seed)
    c1, c2 = _revolute_pair(rng, 0)
    r = intersect(c1, c2, Tolerance(1e-7, 1e-7))
    assert r.consistent and r.coset is not None and r.coset.dim == 0
    assert c1.contains(r.coset.rep, Tolerance(1e-7, 1e-7)) and c2.contains(r.coset.rep, Tolerance(1e-7, 1e-7))


def test_revolutes_grid_brick() -> None:
    """The grid workload's case: a brick on two pins 20 mm apart, axes along z."""
    H1 = sg.rotation((10.0, 0.0, 8.0), (0.0, 0.0, 1.0))
    H2 = sg.rotation((50.0, 0.0, 8.0), (0.0, 0.0, -1.0))
    x = tf.translation((30.0, 0.0, 8.0))
    c1 = Coset(H1, tf.rotation((0, 0, 1), 0.4, (10.0, 0.0, 8.0)) @ x)
    c2 = Coset(H2, tf.rotation((0, 0, 1), -1.1, (50.0, 0.0, 8.0)) @ x)
    fast, slow = intersect(c1, c2), intersect_general(c1, c2)
    assert_same_intersection(fast, slow)
    assert fast.coset is not None and math.isclose(fast.coset.rep[0, 3], 30.0, abs_tol=1e-9)


@MANY
@given(seed=seeds, mode=st.integers(0, 4))
def test_revolutes_fast_path_is_the_general_path_to_the_bit(seed: int, mode: int) -> None:
    """Written in the general path's floating-point order: not just close, the same bits."""
    rng = np.random.default_rng(seed)
    c1, c2 = _revolute_pair(rng, mode)
    fast, slow = intersect(c1, c2), intersect_general(c1, c2)
    assert fast.violation_linear == slow.violation_linear
    assert fast.violation_angular == slow.violation_angular
    assert (fast.coset is None) == (slow.coset is None)
    if fast.coset is not None and slow.coset is not None:
        assert np.array_equal(fast.coset.rep, slow.coset.rep)


def test_subgroup_kinds_hash_as_keys_by_identity() -> None:
    # SubgroupKind hashes by identity (in C): every way of reaching a member finds its entry
    import copy
    import pickle

    from rapt.algebra.subgroups import SubgroupKind

    table = {k: k.value for k in SubgroupKind}
    for k in SubgroupKind:
        for same in (SubgroupKind(k.value), SubgroupKind[k.name], pickle.loads(pickle.dumps(k)), copy.deepcopy(k)):
            assert same is k and table[same] == k.value and hash(same) == hash(k)
