"""The freedom walk's memory shortcuts give what the plain definitions give.

The walk composes each node's world coset from its parent's as it goes and drops a
node's state once its children are walked, and nodes whose world cosets have equal group
data share one Freedom (one read-only twist basis). The reference here is the plain walk:
every world coset composed and kept, a fresh Freedom per node. The final check stacks
poses a chunk at a time from references: it must find what the
per-statement terms find.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from rapt.algebra import compose_cosets
from rapt.algebra import relations as rel
from rapt.algebra import transforms as tf
from rapt.algebra.tolerance import DEFAULT_TOL
from rapt.diagnostics import Diagnostics
from rapt.network.build import build_network
from rapt.network.graph import WORLD
from rapt.pipeline import check_source
from rapt.reduce import reduce_network
from rapt.solve import batch_check
from rapt.solve import freedom as F
from rapt.solve.check import violations
from rapt.solve.placement import place_nodes
from rapt.solve.solver import model_scale
from tests.support.generator import ALL_KINDS, generate

ROOT = Path(__file__).resolve().parents[2]


def _plain_freedoms(net, placed, tol, scale, seed=1):
    """compute_freedoms as first written: world cosets for every node, kept to the end."""
    rng = np.random.default_rng(seed)
    out = {}
    linear: set[int] = set()
    if F._world_has_cycles(net, placed):
        linear = F._linearised_part(net, placed)
        out.update(F._by_linearisation(net, placed, linear, scale))
    world = {WORLD: rel.identity_link()}
    for node in placed.pose:  # placement order: parents first
        if node != WORLD and placed.component[node] == WORLD:
            p = placed.parent[node]
            wp = world.get(p)
            link = net.link(p, node)
            world[node] = None if wp is None else compose_cosets(wp, link.coset_from(p), tol).coset
    sample = {WORLD: np.eye(4)}
    span = {WORLD: np.zeros((0, 6))}
    for n in linear:
        sample[n] = placed.pose[n]
        span[n] = out[n].twists
    below = set()
    for node in placed.pose:
        if node == WORLD or node in out:
            continue
        if placed.component[node] != WORLD:
            out[node] = F.Freedom(6, F._FREE, np.eye(6))
            continue
        parent = placed.parent[node]
        if parent in linear or parent in below:
            below.add(node)
        wc = None if node in below else world[node]
        if wc is not None:
            basis = wc.group.basis()
            span[node] = basis
            out[node] = F.Freedom(wc.dim, wc.describe(), basis)
            continue
        local = net.link(parent, node).coset_from(parent)
        if parent not in sample:
            w = world[parent]
            sample[parent] = w.element(rng.uniform(-1.0, 1.0, w.dim))
        Sx = sample[parent]
        h = local.group.element(rng.uniform(-1.0, 1.0, local.dim))
        added = (tf.adjoint(Sx @ h) @ local.group.basis().T).T if local.dim else np.zeros((0, 6))
        basis = F._orth(np.vstack([span[parent], added]), scale)
        sample[node] = Sx @ h @ local.rep
        span[node] = basis
        k = basis.shape[0]
        if node in below:
            out[node] = F.Freedom(k, F.describe_twists(basis, placed.pose[node][:3, 3]), basis)
        else:
            parts = F._path_parts(net, placed, node)
            out[node] = F.Freedom(k, f"{k} degrees of freedom, not a single motion group: " + "; then ".join(parts),
                                  basis)
    return out


def _stack(n: int) -> str:
    parts = []
    for i in range(n):
        parts.append(f"B{i} = BODY/\n  BOT = FACE/ 0, 0, 0, 0, 0, -1\n  SHAFT = SHAFT/ 0, 0, 0, 0, 0, -1, 5\n"
                     f"  TOP = FACE/ 0, 0, 10, 0, 0, 1\n  HOLE = HOLE/ 0, 0, 10, 0, 0, 1, 5\nTERBOD\n")
    parts.append("FIX / B0\n")
    for i in range(1, n):
        parts.append(f"AGAINST / BOT OF B{i}, TOP OF B{i - 1}\nFITS / SHAFT OF B{i}, HOLE OF B{i - 1}\n")
    return "".join(parts)


def _programs():
    for path in sorted((ROOT / "examples").glob("*.rapt")) + sorted((ROOT / "tests/data/tasks").glob("*.rapt")):
        yield path.name, path.read_text()
    yield "stack-free-40", _stack(40)
    for seed in range(12):
        family = ("tree", "stack", "loop", "mix")[seed % 4]
        yield f"gen-{family}-{seed}", generate(seed, 10, kinds=ALL_KINDS, family=family,
                                               situations=1 + seed % 2, with_actions=seed % 2 == 1).source


PROGRAMS = list(_programs())


@pytest.mark.parametrize("name,source", PROGRAMS, ids=[p[0] for p in PROGRAMS])
def test_freedom_walk_matches_the_plain_walk(name, source):
    model = check_source(source).model
    if model is None:
        pytest.skip("does not check")
    scale = model_scale(model)
    tol = DEFAULT_TOL.scaled(scale)
    net = build_network(model)
    red = reduce_network(net, Diagnostics(), tol=tol, report=False)
    if red.conflicts:
        pytest.skip("conflicting")
    placed = place_nodes(net, red, tol)
    got = F.compute_freedoms(net, placed, tol, scale)
    want = _plain_freedoms(net, placed, tol, scale)
    assert got.keys() == want.keys()
    for n, w in want.items():
        g = got[n]
        assert (g.dof, g.description) == (w.dof, w.description), (name, n)
        assert g.twists.shape == w.twists.shape and np.array_equal(g.twists, w.twists), (name, n)


def test_equal_world_groups_share_one_read_only_freedom():
    model = check_source(_stack(30)).model
    scale = model_scale(model)
    tol = DEFAULT_TOL.scaled(scale)
    net = build_network(model)
    red = reduce_network(net, Diagnostics(), tol=tol, report=False)
    placed = place_nodes(net, red, tol)
    free = F.compute_freedoms(net, placed, tol, scale)
    spun = [fr for fr in free.values() if fr.dof == 1]
    assert len(spun) == 29 and len({id(fr) for fr in spun}) == 1
    assert not spun[0].twists.flags.writeable


@pytest.mark.parametrize("chunk", [1, 3, 2048])
def test_final_check_from_pose_references_finds_what_the_terms_find(chunk, monkeypatch):
    monkeypatch.setattr(batch_check, "_CHUNK", chunk)
    task = generate(7, 9, kinds=ALL_KINDS, family="mix", situations=3, with_actions=True)
    model = check_source(task.source).model
    assert model is not None
    rng = np.random.default_rng(chunk)
    poses = dict(task.true_poses)
    assert batch_check.batched_violations(model, poses, 100.0) == []
    for key in list(poses)[::3]:
        T = poses[key].copy()
        T[:3, 3] += rng.normal(0, 1.0, 3)
        poses[key] = T
    got = batch_check.batched_violations(model, poses, 100.0)
    want = violations(model, poses, 100.0)
    assert got and sorted((v.line, v.text) for v in got) == sorted((v.line, v.text) for v in want)
    sizes = {(v.line, v.text): v.size for v in want}
    for v in got:
        assert v.size == pytest.approx(sizes[(v.line, v.text)], rel=1e-12, abs=1e-12)
