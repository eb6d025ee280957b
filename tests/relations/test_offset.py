"""`AGAINST / F1 OF B1, F2 OF B2, OFFSET, d` and `COPLANAR / ..., OFFSET, d` (two faces):
"F1 in F2's plane moved d along F2's normal".

The coset the planar family gives for an offset d is the plain relation's with b's frame
moved d along its own normal (rapt.relations.planar). Held here against the definition
itself, both ways: every member of the coset puts F1's origin at distance d from F2's plane
on the side F2's normal points to (for d > 0), normals as the relation wants them, and the
variant's residual vanishes there; and every placement built from the definition (F2's
frame, moved d along its normal, then any glide in that plane, then turned over for
AGAINST) is a member of the coset. The network's coset cache keys on the offset.
"""
from __future__ import annotations

import math

import numpy as np
import pytest

from rapt.algebra import relations as rel
from rapt.algebra import transforms as tf
from rapt.relations import RELATIONS
from rapt.relations.planar import AGAINST_FACES, COPLANAR_FACES, moved_along_normal
from rapt.vocabulary import FeatureKind, RelationKind

RNG = np.random.default_rng(11)
F = FeatureKind.FACE
CASES = [(RelationKind.AGAINST, AGAINST_FACES, -1.0), (RelationKind.COPLANAR, COPLANAR_FACES, 1.0)]
IDS = ["AGAINST", "COPLANAR"]


def _pose(spread: float = 60.0) -> np.ndarray:
    return tf.exp(np.r_[RNG.uniform(-spread, spread, 3), RNG.uniform(-2.0, 2.0, 3)])


def test_the_face_pair_variants_are_the_offset_ones() -> None:
    for kind, v, _ in CASES:
        assert RELATIONS[kind].variant(F, F) is v
        assert v.param_names == ("offset",)
        assert v.params(None, None, None) == (0.0,) and v.params(None, None, -2.5) == (-2.5,)  # type: ignore[arg-type]


@pytest.mark.parametrize("kind,v,same", CASES, ids=IDS)
def test_every_member_of_the_coset_is_f1_in_f2s_plane_moved_d_along_f2s_normal(kind, v, same: float) -> None:
    for d in (7.5, -3.0, 0.0, 1e3):
        Fa, Fb = _pose(), _pose()
        c = v.coset(Fa, Fb, (d,))
        assert c.dim == 3
        for _ in range(5):
            Pa = _pose()
            Pb = Pa @ c.element(RNG.uniform(-2.0, 2.0, c.dim))
            W1, W2 = Pa @ Fa, Pb @ Fb
            o1, z1, o2, z2 = W1[:3, 3], W1[:3, 2], W2[:3, 3], W2[:3, 2]
            # F1's origin at distance d along F2's normal: on the side it points to when d > 0
            assert math.isclose((o1 - o2) @ z2, d, abs_tol=1e-9)
            assert np.allclose(z1, same * z2, atol=1e-12)   # AGAINST: opposed; COPLANAR: the same way
            assert np.max(np.abs(v.residual(W1[None], W2[None], np.array([[d]])))) < 1e-9
            # and another offset is not satisfied
            assert abs(v.residual(W1[None], W2[None], np.array([[d + 1.0]]))[0, 3]) > 0.5


@pytest.mark.parametrize("kind,v,same", CASES, ids=IDS)
def test_every_placement_the_definition_allows_is_in_the_coset(kind, v, same: float) -> None:
    turn_over = tf.rotation((1, 0, 0), math.pi) if same < 0 else np.eye(4)
    for _ in range(10):
        d = RNG.uniform(-20.0, 20.0)
        Fa, Fb = _pose(), _pose()
        W2 = _pose()
        glide = tf.translation((RNG.uniform(-50, 50), RNG.uniform(-50, 50), 0.0)) @ tf.rotation(
            (0, 0, 1), RNG.uniform(-math.pi, math.pi))
        W1 = W2 @ tf.translation((0.0, 0.0, d)) @ glide @ turn_over
        Pa, Pb = W1 @ tf.inverse(Fa), W2 @ tf.inverse(Fb)
        assert v.coset(Fa, Fb, (d,)).contains(tf.inverse(Pa) @ Pb)
        assert not v.coset(Fa, Fb, (d + 2.0,)).contains(tf.inverse(Pa) @ Pb)


def test_a_zero_offset_is_the_version_1_relation() -> None:
    Fa, Fb = _pose(), _pose()
    assert moved_along_normal(Fb, 0.0) is Fb
    for v, plain in ((AGAINST_FACES, rel.against_faces), (COPLANAR_FACES, rel.coplanar)):
        c0, c1 = v.coset(Fa, Fb, (0.0,)), plain(Fa, Fb)
        np.testing.assert_array_equal(c0.rep, c1.rep)
        Pb = c1.element(RNG.uniform(-1, 1, 3))
        assert c0.contains(Pb)
    moved = moved_along_normal(Fb, 4.0)
    np.testing.assert_allclose(moved, Fb @ tf.translation((0.0, 0.0, 4.0)), atol=1e-12)


def test_the_coset_cache_keys_on_the_offset() -> None:
    from rapt.network.build import build_network
    from rapt.pipeline import check_source

    src = ("A = BODY/\n T = FACE/ 0,0,0, 0,0,1\nTERBOD\nB = BODY/\n T = FACE/ 0,0,0, 0,0,1\nTERBOD\n"
           "C = COPY/ B\nFIX / A\n"
           "AGAINST / T OF B, T OF A, OFFSET, 2\nAGAINST / T OF C, T OF A, OFFSET, 2\n"
           "AGAINST / T OF B, T OF A, OFFSET, 3\nAGAINST / T OF C, T OF A\nAGAINST / T OF B, T OF A, OFFSET, 0\n")
    model = check_source(src).model
    assert model is not None
    net = build_network(model)
    cosets = [link.coset for link in net.stated if link.a != 0]
    assert len(cosets) == 5
    two_b, two_c, three, none, zero = cosets
    assert two_b is two_c                        # a copy's features share the frames: one coset
    assert three is not two_b and not np.array_equal(three.rep, two_b.rep)
    np.testing.assert_allclose(none.rep, zero.rep, atol=0)   # no OFFSET is OFFSET 0
