"""The numeric back end's decomposition: biconnected blocks, their order, and a start
solved block by block.

The blocks are checked by their defining properties on random graphs (each edge in one
block, no block with a cut vertex of its own, the block-cut graph a forest), not against
a second implementation; the start is checked by the oracle on generated tasks.
"""
from __future__ import annotations

import itertools

import numpy as np
import pytest

import rapt.solve.numeric.residue as residue
from rapt.pipeline import SolveOptions, solve_source
from rapt.solve.numeric.biconnected import GROUND, biconnected, blocks_of, statement_vertices
from rapt.solve.numeric.decomposition import decomposed_start
from rapt.solve.numeric.tolerances import ACCEPT_TOL
from tests.support.generator import ALL_KINDS, NONCOSET_KINDS, generate
from tests.support.solved import assert_task_solved


def _connected(vertices: set[int], edges: set[tuple[int, int]]) -> bool:
    if not vertices:
        return True
    seen, todo = set(), [min(vertices)]
    while todo:
        v = todo.pop()
        if v in seen:
            continue
        seen.add(v)
        todo.extend(w for a, b in edges for w in ((b,) if a == v else (a,) if b == v else ()) if w in vertices)
    return seen == vertices


def _random_graph(rng: np.random.Generator, n: int, p: float) -> dict[int, set[int]]:
    adj: dict[int, set[int]] = {v: set() for v in range(n)}
    for a, b in itertools.combinations(range(n), 2):
        if rng.random() < p:
            adj[a].add(b)
            adj[b].add(a)
    return adj


@pytest.mark.parametrize("seed", range(40))
def test_the_blocks_are_the_biconnected_components(seed: int) -> None:
    rng = np.random.default_rng(seed)
    n = int(rng.integers(1, 12))
    adj = _random_graph(rng, n, float(rng.uniform(0.1, 0.5)))
    comps = biconnected(adj, list(range(n)))
    edges = {(a, b) for a in adj for b in adj[a] if a < b}
    # every edge in exactly one block; every vertex in one at least
    for a, b in edges:
        assert sum(1 for c in comps if a in c and b in c) == 1
    assert set().union(*comps) == set(range(n))
    for c in comps:
        inner = {(a, b) for a, b in edges if a in c and b in c}
        assert _connected(c, inner)
        if len(c) >= 3:      # no cut vertex of its own
            for v in c:
                assert _connected(c - {v}, {e for e in inner if v not in e})
    # the block-cut graph is a forest: (blocks + cut vertices) - edges = its components
    cut = {v for v in range(n) if sum(1 for c in comps if v in c) > 1}
    bc_edges = sum(1 for c in comps for v in c if v in cut)
    pieces = sum(1 for _ in _components(adj))
    assert len(comps) + len(cut) - bc_edges == pieces


def _components(adj: dict[int, set[int]]):
    seen: set[int] = set()
    for v in adj:
        if v in seen:
            continue
        todo, comp = [v], set()
        while todo:
            x = todo.pop()
            if x not in comp:
                comp.add(x)
                todo.extend(adj[x])
        seen |= comp
        yield comp


def test_a_triangle_with_a_tail_is_two_blocks() -> None:
    assert sorted(sorted(c) for c in biconnected({0: {1, 2}, 1: {0, 2}, 2: {0, 1, 3}, 3: {2}}, [0])) == [
        [0, 1, 2], [2, 3]]
    assert biconnected({0: set()}, [0]) == [{0}]


def _groups(monkeypatch: pytest.MonkeyPatch, source: str) -> list:
    seen: list = []
    inner = residue.solve_group

    def spy(group, options, rng):  # type: ignore[no-untyped-def]
        seen.append(group)
        return inner(group, options, rng)

    monkeypatch.setattr(residue, "solve_group", spy)
    solved = solve_source(source, "x.rapt", SolveOptions())
    assert not solved.diagnostics.errors
    return seen


CASES = [(1, 16, "loop", ALL_KINDS), (3, 30, "tree", NONCOSET_KINDS), (7, 16, "loop", NONCOSET_KINDS)]


@pytest.mark.parametrize("seed,n,family,kinds", CASES)
def test_blocks_come_after_their_anchors_and_hold_every_statement_once(
        monkeypatch: pytest.MonkeyPatch, seed: int, n: int, family: str, kinds: tuple) -> None:
    task = generate(seed, n, kinds=kinds, family=family)
    for g in _groups(monkeypatch, task.source):
        system = g.system
        blocks = blocks_of(system)
        solved = {GROUND}
        ties = statement_vertices(system)
        owner: dict[int, int] = {}
        for i, b in enumerate(blocks):
            assert b.anchor in solved or (GROUND not in solved and b.anchor == 0)
            assert not set(b.roots) & solved
            solved |= set(b.roots)
            for j in b.statements:
                assert j not in owner
                owner[j] = i
                assert ties[j] <= set(b.roots) | {b.anchor}
        assert solved >= set(range(system.nroots))
        assert set(owner) == set(range(len(system.lins)))


@pytest.mark.parametrize("seed,n,family,kinds", CASES)
def test_a_start_solved_block_by_block_solves_the_group(
        monkeypatch: pytest.MonkeyPatch, seed: int, n: int, family: str, kinds: tuple) -> None:
    task = generate(seed, n, kinds=kinds, family=family)
    options = SolveOptions()
    solved = 0
    for g in _groups(monkeypatch, task.source):
        start, every = decomposed_start(g.system, g.seeds, np.random.default_rng(1), options.starts,
                                        options.iterations)
        if every:
            # every block solved: the start is a solution of the whole group as it is
            worst = float(np.max(np.abs(g.system.residual(start)), initial=0.0))
            assert worst <= ACCEPT_TOL, worst
            solved += 1
    assert solved


# programs of the corpus (bench/bench_corpus.py) the numeric back end failed before the
# blocks: the first was `no-solution-found` (a false rejection), the others ran past 300 s
# (the build-up refitted every placed body at each loop it closed)
FORMERLY_FAILED = [(4304, 30, "loop", NONCOSET_KINDS), (4500, 50, "loop", NONCOSET_KINDS),
                   (4503, 50, "loop", NONCOSET_KINDS)]


@pytest.mark.parametrize("seed,n,family,kinds", FORMERLY_FAILED)
def test_loop_tasks_that_failed_before_the_blocks_are_solved(seed: int, n: int, family: str, kinds: tuple) -> None:
    assert_task_solved(generate(seed, n, kinds=kinds, family=family), complete=True)
