"""The reducer's, the placement's and the freedom walk's shortcuts against the plain rules.

Every program of tests/data/tasks and examples/, generated tasks (tests/support/generator.py)
and bench workloads at small N are reduced, placed and given their freedoms twice: by the
plain rules (`reduce_network(..., plain=True)`, which placement and freedom follow) and by
the default fast ones. Both must give the same links (cosets equal as sets, from the same
statements), the same absorbed nodes, conflicts, redundancy warnings and diagnostics, and
the same final placements: every body instance's pose and its freedom.
"""
from __future__ import annotations

import importlib.util
import pathlib
import sys
from dataclasses import dataclass
from typing import Any

import numpy as np
import pytest

from rapt.algebra import Coset
from rapt.algebra.tolerance import DEFAULT_TOL, Tolerance
from rapt.diagnostics import Diagnostics
from rapt.model import Model
from rapt.network.build import build_network
from rapt.network.graph import Network
from rapt.pipeline import check_source
from rapt.reduce import Reduction, reduce_network
from rapt.reduce import chaining, engine, merge as merge_mod, solution, state
from rapt.solve import freedom, placement
from rapt.solve.freedom import Freedom, compute_freedoms
from rapt.solve.placement import Placed, instance_pose, place_nodes
from rapt.solve.solver import model_scale
from tests.support.generator import ALL_KINDS, COSET_KINDS, generate

ROOT = pathlib.Path(__file__).resolve().parents[2]
FILES = sorted((ROOT / "tests" / "data" / "tasks").glob("*.rapt")) + sorted((ROOT / "examples").glob("*.rapt"))


def _bench_workloads() -> Any:
    path = ROOT / "bench" / "workloads.py"
    spec = importlib.util.spec_from_file_location("_rapt_bench_workloads", path)
    assert spec is not None and spec.loader is not None
    mod = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = mod  # dataclasses look their module up there
    spec.loader.exec_module(mod)
    return mod


# two slides in a row (two AGAINSTs each: a translation along x), closed by a third
# statement between the ends: the chaining rule meets the chain with it
_SLIDES = """\
A = BODY/
  TOP = FACE/ 0,0,0, 0,0,1
  WALL = FACE/ 0,0,0, 0,1,0
TERBOD
B = BODY/
  BOT = FACE/ 0,0,0, 0,0,-1
  SIDE = FACE/ 0,0,0, 0,-1,0
  TOP = FACE/ 0,0,10, 0,0,1
  WALL = FACE/ 0,0,0, 0,1,0
TERBOD
C = BODY/
  BOT = FACE/ 0,0,0, 0,0,-1
  SIDE = FACE/ 0,0,0, 0,-1,0
TERBOD
FIX / A
AGAINST / BOT OF B, TOP OF A
AGAINST / SIDE OF B, WALL OF A
AGAINST / BOT OF C, TOP OF B
AGAINST / SIDE OF C, WALL OF B
"""
HAND = [
    ("chain-closes", _SLIDES + "AGAINST / SIDE OF C, WALL OF A\n"),
    ("chain-conflict", _SLIDES + "AGAINST / BOT OF C, TOP OF A\n"),   # C cannot be at z = 0 and 10
]
# generated tasks in which the chaining rule replaces links (found by a scan of seeds)
CHAINING_SEEDS = (20, 45, 47, 103)


def _cases() -> list[tuple[str, str]]:
    out = [(p.name, p.read_text()) for p in FILES] + HAND
    for seed in range(16):
        family = ("tree", "stack", "loop", "mix")[seed % 4]
        kinds = ALL_KINDS if seed % 3 else COSET_KINDS
        task = generate(seed, 8 + seed % 5, kinds=kinds, family=family, situations=1 + seed % 3,
                        with_actions=seed % 2 == 1, inconsistent=seed % 7 == 3)
        out.append((f"gen-{family}-{seed}", task.source))
    for seed in CHAINING_SEEDS:
        family = ("tree", "stack", "loop", "mix")[seed % 4]
        task = generate(seed, 10, kinds=COSET_KINDS, family=family, situations=1 + seed % 3,
                        with_actions=seed % 2 == 1)
        out.append((f"gen-{family}-{seed}", task.source))
    W = _bench_workloads()
    for name in W.WORKLOADS:
        for n in (12, 40):
            out.append((f"{name}-{n}", W.make(name, n).source()))
    return out


CASES = _cases()


@dataclass
class Run:
    model: Model
    net: Network
    red: Reduction
    diags: Diagnostics
    tol: Tolerance
    placed: Placed | None
    free: dict[int, Freedom] | None


def _run(model: Model, plain: bool) -> Run:
    scale = model_scale(model)
    tol = DEFAULT_TOL.scaled(scale)
    net = build_network(model)
    diags = Diagnostics()
    red = reduce_network(net, diags, tol=tol, plain=plain)
    placed = free = None
    if not red.conflicts:
        placed = place_nodes(net, red, tol)
        free = compute_freedoms(net, placed, tol, scale)
    return Run(model, net, red, diags, tol, placed, free)


def assert_same_set(c1: Coset, c2: Coset, tol: Tolerance, what: str) -> None:
    """Two cosets are one set: the same group, and each representative in the other."""
    loose = Tolerance(tol.linear * 1e3, tol.angular * 1e3)
    assert c1.group.kind is c2.group.kind and c1.dim == c2.dim, what
    assert c1.group.same_as(c2.group, loose), what
    assert c1.contains(c2.rep, loose) and c2.contains(c1.rep, loose), what


def _sources(prov: Any) -> list[tuple[int, int, str]]:
    return [(s.line, s.column, s.text) for s in prov.sources()]


def assert_same_reduction(p: Run, f: Run) -> None:
    atol = 1e3 * p.tol.linear
    assert p.red.plain and not f.red.plain
    assert type(p.red.state) is state.State and type(f.red.state) is state.MemoState
    # absorbed nodes: the same survivor, the same relative pose, from the same statements
    assert p.red.absorbed.keys() == f.red.absorbed.keys()
    for n, ab in p.red.absorbed.items():
        fab = f.red.absorbed[n]
        assert ab.into == fab.into and p.red.root(n)[0] == f.red.root(n)[0], n
        np.testing.assert_allclose(ab.node2into, fab.node2into, rtol=0.0, atol=atol)
        assert _sources(ab.prov) == _sources(fab.prov), n
    # surviving links: the same pairs, ends, grasp ties, sets and statements
    assert p.net.links.keys() == f.net.links.keys()
    for key, lk in p.net.links.items():
        flk = f.net.links[key]
        assert (lk.a, lk.b, lk.cell.tied) == (flk.a, flk.b, flk.cell.tied), key
        assert_same_set(lk.coset, flk.coset, p.tol, f"link {key}")
        assert _sources(lk.prov) == _sources(flk.prov), key
    # conflicts, redundancy, every diagnostic
    assert [(c.message, c.sources) for c in p.red.conflicts] == [(c.message, c.sources) for c in f.red.conflicts]
    for c, d in zip(p.red.conflicts, f.red.conflicts):
        assert c.violation == pytest.approx(d.violation, rel=1e-9, abs=atol)
    assert list(p.red.state.redundant) == list(f.red.state.redundant)
    assert [(d.code, d.message) for d in p.diags.items] == [(d.code, d.message) for d in f.diags.items]
    for rule in ("solution", "merge", "chain"):
        assert p.red.counts[rule] == f.red.counts[rule], rule


def assert_same_placements(p: Run, f: Run) -> None:
    if p.placed is None or f.placed is None or p.free is None or f.free is None:
        assert p.placed is None and f.placed is None and p.free is None and f.free is None
        return
    assert p.placed.plain and not f.placed.plain
    assert p.placed.parent == f.placed.parent and p.placed.component == f.placed.component
    assert p.placed.failed == f.placed.failed
    for key, n in p.net.node_of.items():
        np.testing.assert_allclose(instance_pose(p.placed, p.red, n), instance_pose(f.placed, f.red, n),
                                   rtol=0.0, atol=1e3 * p.tol.linear, err_msg=str(key))
    assert p.free.keys() == f.free.keys()
    for n, fr in p.free.items():
        ffr = f.free[n]
        assert (fr.dof, fr.description) == (ffr.dof, ffr.description), n
        assert fr.twists.shape == ffr.twists.shape, n
        np.testing.assert_allclose(fr.twists, ffr.twists, rtol=0.0, atol=1e-9)


def _both(src: str) -> tuple[Run, Run] | None:
    model = check_source(src).model
    if model is None:
        return None
    plain = _run(model, True)
    fast = _run(model, False)
    return plain, fast


@pytest.mark.parametrize("name, src", CASES, ids=[c[0] for c in CASES])
def test_fast_rules_reduce_and_place_like_the_plain_rules(name: str, src: str) -> None:
    both = _both(src)
    if both is None:
        return  # does not check: nothing to reduce (the same either way)
    assert_same_reduction(*both)
    assert_same_placements(*both)


def test_the_cases_exercise_every_rule_and_outcome() -> None:
    """Else the comparison above proves little: merges, solutions, chains, grasp cells,
    conflicts, redundancy, generic-rank freedoms and linearised cycles all occur."""
    seen: dict[str, int] = {}
    for _, src in CASES:
        both = _both(src)
        if both is None:
            continue
        _, f = both
        for rule in ("solution", "merge", "chain"):
            seen[rule] = seen.get(rule, 0) + f.red.counts[rule]
        seen["conflict"] = seen.get("conflict", 0) + len(f.red.conflicts)
        seen["cycle-conflict"] = seen.get("cycle-conflict", 0) + sum("cycle" in c.message for c in f.red.conflicts)
        seen["redundant"] = seen.get("redundant", 0) + len(f.red.state.redundant)
        seen["grasp"] = seen.get("grasp", 0) + sum(lk.cell.tied for lk in f.net.links.values())
        if f.free is not None:
            seen["generic"] = seen.get("generic", 0) + sum("not a single motion group" in fr.description
                                                           for fr in f.free.values())
            seen["free"] = seen.get("free", 0) + sum(fr.dof for fr in f.free.values())
    assert all(seen.get(k, 0) > 0 for k in ("solution", "merge", "chain", "conflict", "cycle-conflict", "redundant",
                                            "grasp", "generic", "free")), seen
    assert seen["chain"] >= 10, seen


def _refuse(name: str) -> Any:
    def refuse(*args: object, **kwargs: object) -> None:
        raise AssertionError(f"the plain rules took the shortcut {name}")
    return refuse


SHORTCUTS = [
    (solution, "insert_fast"), (solution, "insert_private"), (solution, "meet_private"),
    (merge_mod, "insert_fast"), (merge_mod, "insert_private"), (merge_mod, "merge_fast"),
    (chaining, "chain_pass_on_cycles"), (chaining, "_on_cycles"),
    (freedom, "freedoms_streamed"),
]


@pytest.mark.parametrize("name", ["grasp_chain.rapt", "gripper_pick_place.rapt", "redundant_loop.rapt",
                                  "inconsistent_pin_spacing.rapt", "grid-40", "gen-loop-2", "gen-mix-15",
                                  "gen-mix-47", "chain-conflict", "washers_on_bolt.rapt"])
def test_plain_rules_take_no_shortcut(name: str, monkeypatch: pytest.MonkeyPatch) -> None:
    src = dict(CASES)[name]
    model = check_source(src).model
    assert model is not None
    for module, attr in SHORTCUTS:
        monkeypatch.setattr(module, attr, _refuse(f"{module.__name__}.{attr}"))
    monkeypatch.setattr(state.MemoState, "intersect", _refuse("MemoState.intersect"))
    monkeypatch.setattr(state.MemoState, "inverse", _refuse("MemoState.inverse"))
    monkeypatch.setattr(state.MemoState, "root", _refuse("MemoState.root"))
    monkeypatch.setattr(placement.LinkCosets, "__call__", _refuse("LinkCosets"))
    run = _run(model, True)
    assert run.red.counts["solution"] + run.red.counts["merge"] > 0


def test_fast_rules_take_their_shortcuts(monkeypatch: pytest.MonkeyPatch) -> None:
    """The default run goes through the shortcuts (else the comparison compares the plain
    rules with themselves)."""
    calls: dict[str, int] = {}

    def spy(module: Any, attr: str) -> None:
        real = getattr(module, attr)

        def counted(*args: Any, **kwargs: Any) -> Any:
            calls[attr] = calls.get(attr, 0) + 1
            return real(*args, **kwargs)
        monkeypatch.setattr(module, attr, counted)

    for module, attr in [(solution, "meet_private"), (engine, "insert_fast"), (engine, "insert_private"),
                         (chaining, "_on_cycles"), (freedom, "freedoms_streamed")]:
        spy(module, attr)
    for name in ("grid-40", "gripper_pick_place.rapt", "gen-mix-47"):
        model = check_source(dict(CASES)[name]).model
        assert model is not None
        _run(model, False)
    assert all(calls.get(k, 0) > 0 for k in ("meet_private", "insert_fast", "insert_private", "_on_cycles",
                                             "freedoms_streamed")), calls
