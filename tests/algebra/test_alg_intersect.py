"""Coset intersection (the solution rule), by properties over every pair of kinds."""
from __future__ import annotations

import itertools

import numpy as np
import pytest
from hypothesis import example, given, strategies as st

from rapt.algebra import relations as rel
from rapt.algebra import subgroups as sg
from rapt.algebra import transforms as tf
from rapt.algebra.compose import intersect_subgroups
from rapt.algebra.cosets import Coset
from rapt.algebra.intersect import intersect
from rapt.algebra.subgroups import SubgroupKind

from tests.algebra.algebra_helpers import (
    FEW, KINDS, SETTINGS, TOL, assert_member, common_twists, member, member_principal, pose, product_rank,
    random_group, random_kind_pair_data, seeds, span_rank,
)

K = SubgroupKind
PAIRS = list(itertools.product(KINDS, KINDS))


@pytest.mark.parametrize("k1, k2", PAIRS, ids=[f"{a.name}&{b.name}" for a, b in PAIRS])
@FEW
@given(seed=seeds, mode=st.integers(0, 5))
def test_intersection_is_exactly_the_common_members(k1: SubgroupKind, k2: SubgroupKind,
                                                    seed: int, mode: int) -> None:
    rng = np.random.default_rng(seed)
    H1, H2 = random_kind_pair_data(k1, k2, mode, rng)
    x = pose(rng)
    c1 = Coset(H1, member_principal(H1, rng) @ x)
    c2 = Coset(H2, member_principal(H2, rng) @ x)
    r = intersect(c1, c2, TOL)
    assert r.consistent and r.coset is not None and r.violation <= TOL.linear
    # dimension of the identity component of H1 ∩ H2, and the condition count, numerically
    common = common_twists(H1, H2)
    assert r.coset.dim == span_rank(common)
    I4 = np.eye(4)
    assert r.conditions == 6 - product_rank(Coset(H1, I4), Coset(H2, I4), rng)
    assert r.redundant == (r.coset.dim in (H1.dim, H2.dim))
    # members of the result are members of both ...
    for _ in range(3):
        assert_member(c1, y := member(r.coset, rng), "result member in c1")
        assert_member(c2, y, "result member in c2")
    P = r.coset.project(pose(rng))
    assert_member(c1, P, "projection in c1")
    assert_member(c2, P, "projection in c2")
    # ... and every common member (x, and x moved along a common twist) is in the result.
    # Exception: two screw-like groups about parallel axes can meet in a discrete family
    # of cosets (turns of the screws); the algebra returns one of them, maybe not x's.
    screws = {K.H, K.Y} & {k1, k2}
    if not (screws and H1.rot_dim == H2.rot_dim == 1 and np.linalg.norm(
            np.cross(H1.direction, H2.direction)) < 1e-9):
        assert_member(r.coset, x, "the common point")
        for xi in common:
            assert_member(r.coset, tf.exp(xi * rng.normal() * 2.0) @ x, "common motion")


@pytest.mark.parametrize("k1, k2", PAIRS, ids=[f"{a.name}&{b.name}" for a, b in PAIRS])
@FEW
@given(seed=seeds, mode=st.integers(0, 5))
def test_perturbed_pairs_are_inconsistent_exactly_when_conditions_fail(
        k1: SubgroupKind, k2: SubgroupKind, seed: int, mode: int) -> None:
    rng = np.random.default_rng(seed)
    H1, H2 = random_kind_pair_data(k1, k2, mode, rng)
    x = pose(rng)
    c1 = Coset(H1, member(H1, rng) @ x)
    delta = rng.normal(size=6) * 1e-2
    c2 = Coset(H2, member(H2, rng) @ x @ tf.exp(delta))
    r = intersect(c1, c2, TOL)
    if r.conditions == 0:
        assert r.consistent
    if r.consistent:
        assert r.coset is not None and r.violation <= TOL.linear
        assert_member(c1, r.coset.rep, "rep in c1")
        assert_member(c2, r.coset.rep, "rep in c2")
    else:
        assert r.coset is None and not r.redundant
        assert r.violation > TOL.linear
        assert r.violation == max(r.violation_linear, r.violation_angular)
        assert r.violation_angular <= 2.0 * np.linalg.norm(delta[3:]) + 1e-12
        # no member of c1 near the prospective solution is in c2 (a cheap witness)
        assert not c2.contains(c1.project(c2.rep), TOL)


@SETTINGS
@given(seed=seeds)
@example(seed=38174)  # Y in Y: the turn search once took 8 turns where 0 fitted as well
def test_when_c1_lies_inside_c2_the_result_is_c1_with_its_rep(seed: int) -> None:
    rng = np.random.default_rng(seed)
    H2 = random_group(KINDS[rng.integers(len(KINDS))], rng)
    Hs = intersect_subgroups(H2, random_group(KINDS[rng.integers(len(KINDS))], rng), TOL)
    a = pose(rng)
    c2 = Coset(H2, a)
    c1 = Coset(Hs, member(H2, rng) @ a)
    r = intersect(c1, c2, TOL)
    assert r.consistent and r.redundant and r.coset is not None
    assert r.coset.group.same_as(Hs, TOL)
    assert np.allclose(r.coset.rep, c1.rep, atol=1e-9)


@SETTINGS
@given(seed=seeds, gap=st.floats(1e-3, 50.0))
def test_violation_is_the_gap_between_parallel_faces(seed: int, gap: float) -> None:
    rng = np.random.default_rng(seed)
    Fa, Fb = pose(rng), pose(rng)
    c1 = rel.against_faces(Fa, Fb)
    lifted = Fa @ tf.translation((0.0, 0.0, gap)) @ tf.inverse(Fa)  # move a's face along its normal
    c2 = rel.against_faces(lifted @ Fa, Fb)
    r = intersect(c1, c2, TOL)
    assert r.conditions == 3 and not r.consistent
    assert r.violation_linear == pytest.approx(gap, rel=1e-9, abs=1e-9)
    assert r.violation_angular <= 1e-12


@SETTINGS
@given(seed=seeds, tilt=st.floats(1e-4, 1.0))
def test_violation_of_tilted_faces_is_the_tilt(seed: int, tilt: float) -> None:
    rng = np.random.default_rng(seed)
    Fa, Fb = pose(rng), pose(rng)
    c1 = rel.against_faces(Fa, Fb)
    tilted = Fa @ tf.rotation((1, 0, 0), tilt) @ tf.inverse(Fa)
    r = intersect(c1, rel.against_faces(tilted @ Fa, Fb), TOL)
    assert not r.consistent and r.violation_angular == pytest.approx(tilt, rel=1e-9)


@SETTINGS
@given(seed=seeds, miss=st.floats(1e-3, 20.0))
def test_violation_of_a_peg_missing_its_hole(seed: int, miss: float) -> None:
    """FITS twice with parallel hole axes ``miss`` apart: the remainder is the axis offset."""
    rng = np.random.default_rng(seed)
    Fa, Fb = pose(rng), pose(rng)
    side = Fa @ tf.translation((miss, 0.0, 0.0)) @ tf.inverse(Fa)
    c1 = rel.fits(Fa, Fb)
    r = intersect(c1, rel.fits(side @ Fa, Fb), TOL)
    assert not r.consistent
    assert r.violation_linear == pytest.approx(miss, rel=1e-9)


def test_boundary_examples() -> None:
    z = np.eye(4)
    r = intersect(rel.against_faces(z, z), rel.free(), TOL)
    assert r.redundant and r.conditions == 0 and r.coset is not None and r.coset.dim == 3
    r = intersect(rel.fix(z, z), rel.fix(z, tf.translation((0, 0, 1))), TOL)
    assert r.conditions == 6 and not r.consistent and r.violation == pytest.approx(1.0)
    r = intersect(Coset(sg.whole(), pose(np.random.default_rng(3))), Coset(sg.whole(), z), TOL)
    assert r.consistent and r.redundant and r.coset is not None and r.coset.dim == 6
