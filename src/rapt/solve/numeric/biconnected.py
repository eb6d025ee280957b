"""The blocks of a group's graph: its biconnected components, in order from the ground.

The roots of a group and the ground (every instance the group's statements read that does
not move: settled bodies and the world) are the vertices of a graph whose edges are the
statements. Its biconnected components ("blocks") meet at cut vertices. A block that does
not hold the ground hangs from one cut vertex nearer the ground, its anchor: its
statements read only poses relative to one another, so whatever pose the anchor takes,
the block can follow it rigidly. `rapt.solve.numeric.decomposition` solves a group block
by block; the build-up moves only the block a new loop closed.

Vertices are root columns (0 .. n - 1) and `GROUND` (-1).
"""
from __future__ import annotations

from collections import deque
from collections.abc import Sequence

from rapt.records import record
from rapt.solve.numeric.system import System

GROUND = -1


@record(frozen=True)
class Block:
    """One biconnected component: the cut vertex it hangs from (`GROUND` or a root column,
    solved before it), the roots solved in it (the anchor not among them), and the
    statements (indices into the system's `lins`) among them."""

    anchor: int
    roots: tuple[int, ...]
    statements: tuple[int, ...]


def statement_vertices(system: System) -> list[frozenset[int]]:
    """Per statement, the vertices it ties: the columns of the roots it moves, and
    `GROUND` where it reads an instance that does not move (or the world)."""
    out: list[frozenset[int]] = []
    for lin in system.lins:
        vs = {system.inst[k][0] if k in system.inst else GROUND for k in lin.keys}
        if lin.term.relation is not None and len(lin.keys) == 1:
            vs.add(GROUND)
        out.append(frozenset(vs))
    return out


def biconnected(adj: dict[int, set[int]], order: Sequence[int]) -> list[set[int]]:
    """The biconnected components (vertex sets) of the simple graph `adj`, by Hopcroft and
    Tarjan's depth-first search (iterative), started from the vertices of `order` in turn;
    a vertex without edges is a component of its own.

    >>> sorted(sorted(c) for c in biconnected({0: {1, 2}, 1: {0, 2}, 2: {0, 1, 3}, 3: {2}}, [0]))
    [[0, 1, 2], [2, 3]]
    """
    index: dict[int, int] = {}
    low: dict[int, int] = {}
    comps: list[set[int]] = []
    for start in order:
        if start in index:
            continue
        index[start] = low[start] = len(index)
        if not adj[start]:
            comps.append({start})
            continue
        stack = [start]
        walk = [(start, GROUND - 1, iter(sorted(adj[start])))]
        while walk:
            v, parent, it = walk[-1]
            w = next(it, None)
            if w is None:
                walk.pop()
                if walk:
                    u = walk[-1][0]
                    low[u] = min(low[u], low[v])
                    if low[v] >= index[u]:
                        comp = {u}
                        while True:
                            x = stack.pop()
                            comp.add(x)
                            if x == v:
                                break
                        comps.append(comp)
                continue
            if w == parent:
                continue
            if w in index:
                low[v] = min(low[v], index[w])
            else:
                index[w] = low[w] = len(index)
                stack.append(w)
                walk.append((w, v, iter(sorted(adj[w]))))
    return comps


def blocks_of(system: System) -> list[Block]:
    """The blocks of the system's graph in solving order: from the ground outward (from
    root 0, held where it is, for a group that touches no ground), each after its anchor."""
    ties = statement_vertices(system)
    n = system.nroots
    adj: dict[int, set[int]] = {v: set() for v in [GROUND, *range(n)]}
    for vs in ties:
        for a in vs:
            adj[a] |= vs - {a}
    grounded = bool(adj[GROUND])
    first = GROUND if grounded else 0
    comps = biconnected(adj, [first, *range(n)] if grounded else list(range(n)))
    member: dict[int, list[int]] = {}
    for i, comp in enumerate(comps):
        for v in comp:
            member.setdefault(v, []).append(i)
    # breadth first over the block-cut tree
    anchor_of: dict[int, int] = {}
    solved = {first}
    queue = deque([first])
    order: list[int] = []
    while queue:
        v = queue.popleft()
        for i in member.get(v, ()):
            if i in anchor_of:
                continue
            anchor_of[i] = v
            order.append(i)
            for w in sorted(comps[i] - {v}):
                if w not in solved:
                    solved.add(w)
                    queue.append(w)
    for i in range(len(comps)):        # a piece of a group not reached from the first vertex
        if i not in anchor_of:
            v = min(comps[i])
            anchor_of[i] = v
            order.append(i)
    solved_in: dict[int, int] = {}
    for i in order:
        for w in comps[i] - {anchor_of[i]}:
            solved_in.setdefault(w, i)
    statements: dict[int, list[int]] = {i: [] for i in order}
    for j, vs in enumerate(ties):
        # the one block holding every vertex of the statement (a statement within one root
        # goes where that root is solved)
        v = min(vs)
        if len(vs) == 1 and v in solved_in:
            statements[solved_in[v]].append(j)
        else:
            statements[next(i for i in member[v] if vs <= comps[i])].append(j)
    return [Block(anchor_of[i], tuple(sorted(w for w in comps[i] if solved_in.get(w) == i)), tuple(statements[i]))
            for i in order]
