"""The freedom walk's memory shortcuts give what the plain walk gives.

`freedoms_streamed` composes each node's world coset from its parent's as it goes and
drops a node's state once its children are walked, and nodes whose world cosets have equal
group data share one Freedom (one read-only twist basis). The reference is
`freedoms_plain`: every world coset composed and kept, a fresh Freedom per node. The final
check stacks poses a chunk at a time from references: it must find what the per-statement
terms find.
"""
from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from rapt.algebra.tolerance import DEFAULT_TOL
from rapt.diagnostics import Diagnostics
from rapt.network.build import build_network
from rapt.pipeline import check_source
from rapt.reduce import reduce_network
from rapt.solve import batch_check
from rapt.solve import freedom as F
from rapt.solve.check import violations
from rapt.solve.placement import place_nodes
from rapt.solve.solver import model_scale
from tests.support.generator import ALL_KINDS, generate

ROOT = Path(__file__).resolve().parents[2]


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
    assert not placed.plain  # so compute_freedoms walks freedoms_streamed
    got = F.compute_freedoms(net, placed, tol, scale)
    want = F.freedoms_plain(net, placed, tol, scale)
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
