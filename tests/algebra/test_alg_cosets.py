"""Cosets H a: membership, projection, inverse, transport."""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given

from rapt.algebra import transforms as tf
from rapt.algebra.cosets import Coset

from tests.algebra.algebra_helpers import (
    KINDS, SETTINGS, assert_member, member, pose, random_group, seeds,
)


@pytest.mark.parametrize("kind", KINDS, ids=lambda k: k.name)
@SETTINGS
@given(seed=seeds)
def test_coset_membership_projection_inverse_transport(kind, seed: int) -> None:
    rng = np.random.default_rng(seed)
    c = Coset(random_group(kind, rng), pose(rng))
    assert_member(c, c.rep, "rep")
    x = member(c, rng)
    assert_member(c, x, "element")
    P = c.project(pose(rng))
    assert_member(c, P, "projection")
    assert np.allclose(c.project(P), P, atol=1e-8)
    assert_member(c.inverse(), tf.inverse(x), "inverse")
    L, R = pose(rng), pose(rng)
    assert_member(c.transport(L, R), L @ x @ R, "transport")
    assert c.describe()


def test_rep_shape_is_checked() -> None:
    with pytest.raises(ValueError):
        Coset(random_group(KINDS[0], np.random.default_rng(0)), np.eye(3))
