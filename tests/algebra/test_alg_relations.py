"""Relations and actions as cosets of b2a = P_a^-1 P_b: members mean what LANGUAGE.md says."""
from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given

from rapt.algebra import relations as rel
from rapt.algebra import transforms as tf
from rapt.algebra.subgroups import SubgroupKind

from tests.algebra.algebra_helpers import SETTINGS, assert_member, assert_not_member, member, pose, seeds

K = SubgroupKind


def _world(rng: np.random.Generator, c, Fa: np.ndarray, Fb: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """World feature frames for P_a random and b2a a random member of c."""
    Pa = pose(rng)
    Pb = Pa @ member(c, rng, 3.0)
    return Pa @ Fa, Pb @ Fb


def _meaning(kind: str, Wa: np.ndarray, Wb: np.ndarray) -> list[float]:
    za, zb, oa, ob = Wa[:3, 2], Wb[:3, 2], Wa[:3, 3], Wb[:3, 3]
    d = ob - oa
    off_axis = d - (d @ za) * za
    return {
        "against_faces": [*(za + zb), d @ za],
        "coplanar": [*(za - zb), d @ za],
        "fits": [*(za + zb), *off_axis],
        "coaxial": [*(za - zb), *off_axis],
        "parlel": [*(za - zb)],
        "fix": [*(Wa - Wb).ravel()],
    }[kind]


RELATIONS = [("against_faces", K.G, True), ("coplanar", K.G, False), ("fits", K.C, True),
             ("coaxial", K.C, False), ("parlel", K.X, False), ("fix", K.E, False)]


@pytest.mark.parametrize("name, kind, opposed", RELATIONS, ids=[r[0] for r in RELATIONS])
@SETTINGS
@given(seed=seeds)
def test_members_satisfy_the_relation(name: str, kind: SubgroupKind, opposed: bool, seed: int) -> None:
    rng = np.random.default_rng(seed)
    Fa, Fb = pose(rng), pose(rng)
    c = getattr(rel, name)(Fa, Fb)
    assert c.group.kind is kind
    Wa, Wb = _world(rng, c, Fa, Fb)
    assert np.allclose(_meaning(name, Wa, Wb), 0.0, atol=1e-8)


@pytest.mark.parametrize("name, kind, opposed", RELATIONS, ids=[r[0] for r in RELATIONS])
@SETTINGS
@given(seed=seeds)
def test_every_placement_satisfying_the_relation_is_a_member(name: str, kind: SubgroupKind,
                                                              opposed: bool, seed: int) -> None:
    """Build W_b from W_a by the relation's own freedom, independently of the coset code."""
    rng = np.random.default_rng(seed)
    Fa, Fb = pose(rng), pose(rng)
    Pa = pose(rng)
    Wa = Pa @ Fa
    centre = (0.0, 0.0, 0.0) if name in ("fits", "coaxial") else (*rng.normal(size=2) * 9, 0.0)
    spin = tf.rotation((0, 0, 1), rng.uniform(-np.pi, np.pi), point=centre)
    slide = {"against_faces": (*rng.normal(size=2), 0.0), "coplanar": (*rng.normal(size=2), 0.0),
             "fits": (0.0, 0.0, rng.normal()), "coaxial": (0.0, 0.0, rng.normal()),
             "parlel": rng.normal(size=3), "fix": (0.0, 0.0, 0.0)}[name]
    g = tf.translation(slide) @ (spin if name != "fix" else np.eye(4))
    flip = tf.half_turn_x() if opposed else np.eye(4)
    Wb = Wa @ flip @ g
    Pb = Wb @ tf.inverse(Fb)
    c = getattr(rel, name)(Fa, Fb)
    assert_member(c, tf.inverse(Pa) @ Pb, name)
    assert np.allclose(_meaning(name, Wa, Wb), 0.0, atol=1e-8)
    if name != "parlel":  # a small displacement off the relation leaves the coset
        assert_not_member(c, tf.inverse(Pa) @ Pb @ tf.translation((0, 0, 1e-3)) @ tf.rotation(
            (1, 0, 0), 1e-3), name)


@SETTINGS
@given(seed=seeds)
def test_actions(seed: int) -> None:
    rng = np.random.default_rng(seed)
    F = pose(rng)
    u, o = F[:3, 2], F[:3, 3]
    d, a = float(rng.normal() * 20), float(rng.uniform(-3, 3))
    assert rel.prismatic(F).group.kind is K.TU
    assert_member(rel.prismatic(F), tf.translation(d * u), "prismatic")
    assert_not_member(rel.prismatic(F), tf.translation(F[:3, 0]), "sideways")
    exact = rel.prismatic(F, d)
    assert exact.dim == 0 and np.allclose(exact.rep, tf.translation(d * u))
    assert rel.twist(F).group.kind is K.R
    assert_member(rel.twist(F), tf.rotation(u, a, point=o + 3.0 * u), "twist")
    assert_not_member(rel.twist(F), tf.rotation(u, a, point=o + F[:3, 0]), "off-axis twist")
    G = tf.inverse(F) @ rel.twist(F, a).rep @ F  # in F's own frame: rotation about its z
    assert np.allclose(G, tf.rotation((0, 0, 1), a), atol=1e-12)
    assert rel.free().dim == 6 and rel.identity_link().dim == 0
    assert np.allclose(rel.identity_link().rep, np.eye(4))


def test_bad_frames_are_rejected_at_the_boundary() -> None:
    with pytest.raises(ValueError):
        rel.fits(np.eye(4), np.diag([1.0, 1.0, -1.0, 1.0]))
    with pytest.raises(ValueError):
        rel.prismatic(np.eye(3))
    with pytest.raises(ValueError):
        rel.twist(np.eye(4), math.inf)


@pytest.mark.parametrize("name, kind, opposed", RELATIONS, ids=[r[0] for r in RELATIONS])
@SETTINGS
@given(seed=seeds)
def test_representative_is_the_frame_rule(name: str, kind: SubgroupKind, opposed: bool, seed: int) -> None:
    """rep = F_a c F_b^-1 and the group is G0 conjugated by F_a c (c the half turn if opposed)."""
    rng = np.random.default_rng(seed)
    Fa, Fb = pose(rng), pose(rng)
    c = getattr(rel, name)(Fa, Fb)
    A = Fa @ tf.half_turn_x() if opposed else Fa
    assert np.allclose(c.rep, A @ tf.inverse(Fb), rtol=0.0, atol=1e-12)
    if kind is not K.E:
        assert np.allclose(c.group.direction, A[:3, 2], atol=1e-15)
    if kind is K.C:
        assert np.allclose(c.group.point, A[:3, 3], atol=1e-12)
