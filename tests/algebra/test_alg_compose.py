"""Coset composition (the chaining rule), by properties over every pair of kinds."""
from __future__ import annotations

import itertools

import numpy as np
import pytest
from hypothesis import given, strategies as st

from rapt.algebra import relations as rel
from rapt.algebra import transforms as tf
from rapt.algebra.compose import compose_cosets, product_dim
from rapt.algebra.cosets import Coset
from rapt.algebra.subgroups import SubgroupKind

from tests.algebra.algebra_helpers import (
    FEW, KINDS, TOL, algebra_sum_closed, assert_member, member, pose, product_rank,
    random_kind_pair_data, seeds,
)

K = SubgroupKind
PAIRS = list(itertools.product(KINDS, KINDS))


@pytest.mark.parametrize("k1, k2", PAIRS, ids=[f"{a.name}*{b.name}" for a, b in PAIRS])
@FEW
@given(seed=seeds, mode=st.integers(0, 5))
def test_product_coset_contains_products_and_has_the_jacobian_rank(
        k1: SubgroupKind, k2: SubgroupKind, seed: int, mode: int) -> None:
    rng = np.random.default_rng(seed)
    H1, H2 = random_kind_pair_data(k1, k2, mode, rng)
    a1, a2 = pose(rng, 5.0), pose(rng, 5.0)
    # c2's group is chosen so that, transported by a1, it is H2 with the mode's geometry
    c1, c2 = Coset(H1, a1), Coset(H2.conjugate(tf.inverse(a1)), a2)
    r = compose_cosets(c1, c2, TOL)
    assert r.dim == product_rank(c1, c2, rng) == product_dim(H1, H2, TOL)
    assert (r.coset is not None) == algebra_sum_closed(H1, H2)
    if r.coset is not None:
        assert r.coset.dim == r.dim
        assert np.allclose(r.coset.rep, a1 @ a2)
        for _ in range(3):
            assert_member(r.coset, member(c1, rng) @ member(c2, rng), "product of members")


def test_chaining_two_relations() -> None:
    """Peg FITS hole, then the hole's body AGAINST a table: the peg relative to the table."""
    Fa, Fb = pose(np.random.default_rng(1)), pose(np.random.default_rng(2))
    c = compose_cosets(rel.free(), rel.fits(Fa, Fb), TOL)
    assert c.coset is not None and c.coset.group.kind is K.D and c.dim == 6
    e = compose_cosets(rel.identity_link(), rel.fits(Fa, Fb), TOL)
    assert e.coset is not None and e.coset.group.same_as(rel.fits(Fa, Fb).group, TOL)
    g = compose_cosets(rel.against_faces(np.eye(4), np.eye(4)), rel.against_faces(np.eye(4), np.eye(4)), TOL)
    assert g.coset is not None and g.coset.group.kind is K.G and g.dim == 3
