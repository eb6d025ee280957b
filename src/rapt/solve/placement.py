"""Placement: from the reduced network to a pose for every node.

Walks out from the WORLD (then from a root of each free component) in order of
situation, so that a node's reference pose (the same body's pose in the
previous situation, or its declared frame, the identity, in situation 0) is
known when it is placed. A node's feasible set is the intersection of what each
placed neighbour's link allows; its pose is the member of that set nearest the
reference.

One shortcut, tested against the plain way: a link's coset seen from its second node
is taken through `LinkCosets`, which inverts a coset shared by many links once.
"""
from __future__ import annotations

import heapq
from collections.abc import Callable
from dataclasses import field

import numpy as np

from rapt.algebra import Coset, intersect
from rapt.algebra.tolerance import Tolerance
from rapt.network.graph import EYE, WORLD, Link, Network
from rapt.records import record
from rapt.reduce import Reduction


def link_coset_from(link: Link, x: int) -> Coset:
    """The coset of the link's other end relative to `x`, seen from `x`: the plain way."""
    return link.coset_from(x)


class LinkCosets:
    """`link_coset_from`, with the inverse of a shared coset object (a repeated part's
    link) made once. The entries keep their cosets alive, so the ids stay valid."""

    __slots__ = ("_inverses",)

    def __init__(self) -> None:
        self._inverses: dict[int, tuple[Coset, Coset]] = {}

    def __call__(self, link: Link, x: int) -> Coset:
        if link.left is not None or link.right is not None:
            return link.coset_from(x)
        c = link.cell.coset
        if x == link.a:
            return c
        hit = self._inverses.get(id(c))
        if hit is None:
            hit = (c, c.inverse())
            if len(self._inverses) < 4096:
                self._inverses[id(c)] = hit
        return hit[1]


@record
class Placed:
    """Poses of the surviving nodes and how each was reached.

    A node's feasible set in the world (the product of the link cosets on its path) is not
    kept here: the freedom walk composes it along `parent` and drops it as it goes."""

    pose: dict[int, np.ndarray] = field(default_factory=dict)
    parent: dict[int, int] = field(default_factory=dict)               # the tree edge used
    component: dict[int, int] = field(default_factory=dict)            # component root
    failed: list[int] = field(default_factory=list)                    # nodes with an empty feasible set
    # the link cosets seen from a node: link_coset_from, or a LinkCosets memo
    coset_from: Callable[[Link, int], Coset] = field(default_factory=LinkCosets)
    plain: bool = False                                                # placed without the shortcut


def min_situations(net: Network, red: Reduction) -> dict[int, int]:
    out: dict[int, int] = {}
    for n in range(1, len(net.nodes)):
        r, _ = red.root(n)
        s = net.nodes[n].situation
        if s < out.get(r, 1 << 30):
            out[r] = s
    return out


def instance_pose(placed: Placed, red: Reduction, node: int) -> np.ndarray:
    r, n2r = red.root(node)
    P = placed.pose[r]
    return P if n2r is None else P @ n2r


def place_nodes(net: Network, red: Reduction, tol: Tolerance, *, plain: bool | None = None) -> Placed:
    """A pose for every surviving node. With `plain`, link cosets are seen the plain way
    (`link_coset_from`), not through the `LinkCosets` memo; by default, as the reduction
    was run (`red.plain`)."""
    plain = red.plain if plain is None else plain
    placed = Placed(coset_from=link_coset_from if plain else LinkCosets(), plain=plain)
    placed.pose[WORLD] = np.eye(4)
    placed.component[WORLD] = WORLD
    first_sit = min_situations(net, red)
    roots = sorted(first_sit, key=lambda n: (first_sit[n], n))
    counter = 0

    def reference(node: int) -> np.ndarray:
        """The node's body as it was before its latest move, else as declared (identity)."""
        info = net.nodes[node]
        for s in range(info.situation - 1, -1, -1):
            r, n2r = red.root(net.node_of[(info.body, s)])
            if r == node:
                continue
            if r in placed.pose:
                return placed.pose[r] if n2r is None else placed.pose[r] @ n2r
            break
        return EYE  # read-only: a root's pose is a copy of it

    coset_from = placed.coset_from
    pose = placed.pose
    links = net.links
    adj = net.adj

    def grow(start: int) -> None:
        nonlocal counter
        heap: list[tuple[int, int, int]] = []
        for nb in adj[start]:
            counter += 1
            heapq.heappush(heap, (first_sit.get(nb, 0), counter, nb))
        while heap:
            _, _, y = heapq.heappop(heap)
            if y in pose:
                continue
            feasible: Coset | None = None
            for x in adj[y]:
                if x not in pose:
                    continue
                link = links[(x, y) if x < y else (y, x)]
                local = coset_from(link, x)
                cand = local.transport(pose[x], EYE)
                if feasible is None:
                    feasible = cand
                    placed.parent[y] = x
                else:
                    res = intersect(feasible, cand, tol)
                    if res.coset is None:
                        placed.failed.append(y)
                        continue
                    feasible = res.coset
            assert feasible is not None
            pose[y] = feasible.project(reference(y))
            placed.component[y] = placed.component[placed.parent[y]]
            for nb in adj[y]:
                if nb not in pose:
                    counter += 1
                    heapq.heappush(heap, (first_sit.get(nb, 0), counter, nb))

    grow(WORLD)
    for r in roots:
        if r not in placed.pose:
            ref = reference(r)
            placed.pose[r] = np.eye(4) if ref is EYE else ref
            placed.component[r] = r
            grow(r)
    return placed
