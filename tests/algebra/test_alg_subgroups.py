"""The twelve subgroups: parameterisation, membership, projection, conjugation."""
from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given

from rapt.algebra import subgroups as sg
from rapt.algebra import transforms as tf
from rapt.algebra.subgroups import DIM, Subgroup, SubgroupKind

from tests.algebra.algebra_helpers import (
    KINDS, SETTINGS, assert_member, assert_not_member, member, pose, random_group, seeds, span_rank,
)

K = SubgroupKind
EXPECTED_DIM = {K.E: 0, K.TU: 1, K.R: 1, K.H: 1, K.TP: 2, K.C: 2, K.T: 3, K.G: 3, K.S: 3,
                K.Y: 3, K.X: 4, K.D: 6}


@pytest.mark.parametrize("kind", KINDS, ids=lambda k: k.name)
def test_dimension_and_basis_rank(kind: SubgroupKind) -> None:
    H = random_group(kind, np.random.default_rng(0))
    assert H.dim == DIM[kind] == EXPECTED_DIM[kind]
    assert H.basis().shape == (H.dim, 6)
    assert span_rank(H.basis()) == H.dim


@pytest.mark.parametrize("kind", KINDS, ids=lambda k: k.name)
@SETTINGS
@given(seed=seeds)
def test_products_and_inverses_of_members_are_members(kind: SubgroupKind, seed: int) -> None:
    rng = np.random.default_rng(seed)
    H = random_group(kind, rng)
    a, b = member(H, rng), member(H, rng)
    assert_member(H, a, "element")
    assert_member(H, a @ b, "product")
    assert_member(H, tf.inverse(a), "inverse")


@pytest.mark.parametrize("kind", KINDS, ids=lambda k: k.name)
@SETTINGS
@given(seed=seeds)
def test_projection_is_a_member_idempotent_and_fixes_members(kind: SubgroupKind, seed: int) -> None:
    rng = np.random.default_rng(seed)
    H = random_group(kind, rng)
    T = pose(rng)
    P = H.project(T)
    assert_member(H, P, "projection")
    assert np.allclose(H.project(P), P, atol=1e-9)
    h = member(H, rng)
    assert np.allclose(H.project(h), h, atol=1e-9)
    if kind is not K.D:
        assert_not_member(H, T, "generic pose")  # a random pose is almost surely outside


@pytest.mark.parametrize("kind", KINDS, ids=lambda k: k.name)
@SETTINGS
@given(seed=seeds)
def test_conjugation_moves_members_and_round_trips(kind: SubgroupKind, seed: int) -> None:
    rng = np.random.default_rng(seed)
    H = random_group(kind, rng)
    g = pose(rng)
    Hg = H.conjugate(g)
    h = member(H, rng)
    assert_member(Hg, g @ h @ tf.inverse(g), "g h g^-1")
    back = Hg.conjugate(tf.inverse(g))
    assert back.kind is kind and back.same_as(H)
    assert np.allclose(back.direction, H.direction, atol=1e-12) or np.allclose(back.direction, -H.direction)


def test_element_is_exp_of_the_parameterisation() -> None:
    H = sg.cylinder((1.0, 2.0, 0.0), (0.0, 0.0, 2.0))
    T = H.element([0.5, 3.0])
    expected = tf.translation((0, 0, 3.0)) @ tf.rotation((0, 0, 1), 0.5, point=(1.0, 2.0, 0.0))
    assert np.allclose(T, expected)
    with pytest.raises(ValueError):
        H.element([1.0])


def test_screw_membership_uses_its_pitch() -> None:
    H = sg.screw((0, 0, 0), (0, 0, 1), 2.0)
    assert H.contains(tf.translation((0, 0, 2.0)) @ tf.rotation((0, 0, 1), 1.0))
    assert not H.contains(tf.translation((0, 0, 2.5)) @ tf.rotation((0, 0, 1), 1.0))
    # several turns: the axial travel selects the turn
    assert H.contains(tf.translation((0, 0, 2.0 * (1.0 + 4 * np.pi))) @ tf.rotation((0, 0, 1), 1.0))


def test_membership_examples() -> None:
    R = sg.rotation((50, 50, 0), (0, 0, 1))
    assert R.contains(tf.rotation((0, 0, 1), 1.2, point=(50, 50, 7)))
    assert not R.contains(tf.rotation((0, 0, 1), 1.2))
    G = sg.planar((0, 0, 1))
    assert G.contains(tf.translation((3, -4, 0)) @ tf.rotation((0, 0, 1), 2.0, point=(9, 9, 9)))
    assert not G.contains(tf.translation((0, 0, 1e-3)))
    S = sg.sphere((1, 2, 3))
    assert S.contains(tf.rotation((1, -1, 0.3), 2.0, point=(1, 2, 3)))


def test_describe_names_the_geometry() -> None:
    assert sg.rotation((50, 50, 0), (0, 0, 1)).describe() == (
        "rotation about the line through (50, 50, 0) along (0, 0, 1)")
    for kind in KINDS:
        assert random_group(kind, np.random.default_rng(1)).describe()


@pytest.mark.parametrize("kind", [k for k in KINDS if k in sg.HAS_DIRECTION], ids=lambda k: k.name)
def test_a_zero_direction_is_rejected(kind: SubgroupKind) -> None:
    with pytest.raises(ValueError):
        Subgroup(kind, np.zeros(3), np.zeros(3), 1.0)


def test_values_are_frozen_and_read_only() -> None:
    H = sg.cylinder((0, 0, 0), (0, 0, 1))
    with pytest.raises(AttributeError):
        H.pitch = 3.0  # type: ignore[misc]
    with pytest.raises(ValueError):
        H.direction[0] = 1.0
