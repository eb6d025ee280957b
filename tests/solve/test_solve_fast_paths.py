"""The solve phase's shortcuts give what the plain definitions give.

Sharing by identity (relation cosets of equal geometry, the identity coset, inverses and
intersections remembered by the reducer's MemoState), the chunked final check and the model
scale over distinct frames: each is checked against the straightforward computation.
"""
from __future__ import annotations

import textwrap

import numpy as np
import pytest

from rapt.algebra import subgroups as sg
from rapt.algebra import transforms as tf
from rapt.algebra.tolerance import DEFAULT_TOL
from rapt.diagnostics import Diagnostics
from rapt.network.build import build_network
from rapt.pipeline import check_source, solve_source
from rapt.reduce.state import MemoState, State
from rapt.solve import batch_check
from rapt.solve.check import violations
from rapt.solve.solver import model_scale
from tests.support.generator import ALL_KINDS, generate


def _stack(n: int, locked: bool = True) -> str:
    body = """\
    B{i} = BODY/
      BOT = FACE/ 0, 0, 0, 0, 0, -1
      SHAFT = SHAFT/ 0, 0, 0, 0, 0, -1, 5
      TOP = FACE/ 0, 0, 10, 0, 0, 1
      HOLE = HOLE/ 0, 0, 10, 0, 0, 1, 5
      PIN = SHAFT/ 20, 0, 0, 0, 0, -1, 2
      PHOLE = HOLE/ 20, 0, 10, 0, 0, 1, 2
    TERBOD
    """
    lines = [textwrap.dedent(body).format(i=i) for i in range(n)] + ["FIX / B0\n"]
    for i in range(1, n):
        lines.append(f"AGAINST / BOT OF B{i}, TOP OF B{i - 1}\n")
        lines.append(f"FITS / SHAFT OF B{i}, HOLE OF B{i - 1}\n")
        if locked:
            lines.append(f"FITS / PIN OF B{i}, PHOLE OF B{i - 1}\n")
    return "".join(lines)


def test_inverse_is_bitwise_the_closed_form():
    """(R, t)^-1 = (R^T, -R^T t): the rotation block transposed exactly, the translation
    numpy's own product R^T @ t negated, the last row exact; and it is the inverse."""
    rng = np.random.default_rng(3)
    for k in range(2000):
        T = tf.exp(rng.normal(size=6) * rng.uniform(0.01, 300.0))
        if k % 5 == 0:
            T[:3, 3] = 0.0
        if k % 7 == 0:
            T[1, 3] = -0.0
        Ti = tf.inverse(T)
        assert Ti.shape == (4, 4) and Ti.dtype == np.float64 and Ti.flags.writeable
        assert Ti[:3, :3].tobytes() == T[:3, :3].T.copy().tobytes()
        assert Ti[:3, 3].tobytes() == (-(T[:3, :3].T @ T[:3, 3])).tobytes()
        assert Ti[3].tolist() == [0.0, 0.0, 0.0, 1.0]
        np.testing.assert_allclose(Ti @ T, np.eye(4), rtol=0, atol=1e-12 * max(1.0, float(np.abs(T).max())))


def test_reducer_inverse_memo_is_the_inverse_of_that_array():
    net = build_network(check_source(_stack(2)).model)
    st, plain = MemoState(net, Diagnostics(), DEFAULT_TOL), State(net, Diagnostics(), DEFAULT_TOL)
    T = tf.exp(np.array([1.0, 2.0, 3.0, 0.1, 0.2, 0.3]))
    first = st.inverse(T)
    assert st.inverse(T) is first
    assert first.tobytes() == plain.inverse(T).tobytes() == tf.inverse(T).tobytes()
    U = T.copy()  # equal values, another object: computed again, the same bits
    assert st.inverse(U) is not first and st.inverse(U).tobytes() == first.tobytes()


def test_reducer_intersection_memo_is_the_intersection_of_those_cosets():
    model = check_source(_stack(3)).model
    net = build_network(model)
    st, plain = MemoState(net, Diagnostics(), DEFAULT_TOL), State(net, Diagnostics(), DEFAULT_TOL)
    c1, c2 = net.stated[1].coset, net.stated[2].coset
    first = st.intersect(c1, c2)
    assert st.intersect(c1, c2) is first
    want = plain.intersect(c1, c2)
    assert (first.consistent, first.conditions, first.violation) == (want.consistent, want.conditions, want.violation)
    assert first.coset is not None and want.coset is not None
    assert first.coset.group.kind is want.coset.group.kind and np.array_equal(first.coset.rep, want.coset.rep)


def test_equal_geometry_gives_one_coset_object_and_identities_share_one():
    src = _stack(6) + textwrap.dedent("""\
        SITU / LATER
        MOVE / B5
        """)
    checked = check_source(src)
    assert checked.model is not None, [d.message for d in checked.diagnostics]
    net = build_network(checked.model)
    by_text: dict[str, set[int]] = {}
    for sl, r in zip(net.stated, checked.model.relations):
        head = r.text.split("/")[0].strip() + r.text.split(",")[0].split(" OF ")[0]
        by_text.setdefault(head, set()).add(id(sl.coset))
    # AGAINST, FITS shaft, FITS pin between any two neighbours: one object each
    assert all(len(ids) == 1 for ids in by_text.values()), by_text
    idents = {id(sl.coset) for sl in net.stated if sl.coset.group.kind is sg.SubgroupKind.E
              and np.array_equal(sl.coset.rep, np.eye(4))}
    assert len(idents) == 1
    shared = next(sl.coset for sl in net.stated if id(sl.coset) in idents)
    assert not shared.rep.flags.writeable


def test_relation_cosets_shared_by_value_when_frames_are_not_shared():
    checked = check_source(_stack(4))
    model = checked.model
    assert model is not None
    # give every feature its own (equal) frame array: the value level still shares
    for body in model.bodies.values():
        for f in body.features.values():
            f.feature2body = np.array(f.feature2body)
    net = build_network(model)
    fits = [sl.coset for sl, r in zip(net.stated, model.relations) if "SHAFT OF" in r.text]
    assert len(fits) == 3 and len({id(c) for c in fits}) == 1


@pytest.mark.parametrize("seed", range(6))
def test_model_scale_is_the_largest_coordinate_radius_or_move(seed):
    task = generate(seed, 6, kinds=ALL_KINDS, family="mix", situations=2, with_actions=True)
    model = check_source(task.source).model
    assert model is not None
    feats = [f for b in model.bodies.values() for f in b.features.values()]
    m = float(np.max(np.abs(np.stack([f.feature2body[:3, 3] for f in feats])))) if feats else 1.0
    radii = [f.radius for f in feats if f.radius is not None]
    amounts = [abs(a.amount) for a in model.actions if a.amount is not None]
    assert model_scale(model) == max([1.0, m, *radii, *amounts])


@pytest.mark.parametrize("seed", range(4))
def test_final_check_in_small_chunks_finds_what_the_terms_find(seed, monkeypatch):
    monkeypatch.setattr(batch_check, "_CHUNK", 2)
    task = generate(seed, 9, kinds=ALL_KINDS, family="mix", situations=2, with_actions=True)
    model = check_source(task.source).model
    assert model is not None
    rng = np.random.default_rng(seed)
    poses = dict(task.true_poses)
    assert batch_check.batched_violations(model, poses, 100.0) == []
    for key in list(poses)[1::2]:
        T = poses[key].copy()
        T[:3, 3] += rng.normal(0, 1.0, 3)
        poses[key] = T
    a = sorted((v.line, v.text, v.size) for v in batch_check.batched_violations(model, poses, 100.0))
    b = sorted((v.line, v.text) for v in violations(model, poses, 100.0))
    assert [x[:2] for x in a] == b and a
    monkeypatch.setattr(batch_check, "_CHUNK", 4096)
    c = sorted((v.line, v.text, v.size) for v in batch_check.batched_violations(model, poses, 100.0))
    assert a == c  # chunking changes no number


def test_long_stacks_solve_to_their_known_poses():
    n = 40
    for locked in (True, False):
        solved = solve_source(_stack(n, locked))
        assert solved.solution is not None
        for i in range(n):
            P = solved.solution.pose(f"B{i}", 0)
            assert np.allclose(P[:3, 3], (0.0, 0.0, 10.0 * i), atol=1e-9)
            assert solved.solution.dof(f"B{i}", 0) == (0 if locked or i == 0 else 1)
