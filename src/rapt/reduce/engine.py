"""The reduction engine: rewrite rules applied to a fixed point.

Order (after the paper): insert every stated link (pairs meet: solution), fold
FIX links (merge) until none is left, then search short cycles through the
links that changed (chaining); repeat while anything changed.

Termination: every step lowers (links, unresolved nodes, sum of link DOF)
lexicographically: a solution removes a link, a merge removes a node (and
possibly links), an accepted chain lowers one link's DOF keeping the counts.
"""
from __future__ import annotations

from collections import Counter
from dataclasses import dataclass

import numpy as np

from rapt.algebra.tolerance import DEFAULT_TOL, Tolerance
from rapt.diagnostics import Diagnostics
from rapt.network.graph import Cell, Link, Network
from rapt.reduce.chaining import chain_pass
from rapt.reduce.conflicts import emit
from rapt.reduce.merge import merge
from rapt.reduce.solution import insert, insert_private
from rapt.reduce.state import Absorbed, Conflict, State


@dataclass
class Reduction:
    net: Network
    absorbed: dict[int, Absorbed]
    conflicts: list[Conflict]
    counts: Counter[str]
    state: State

    def root(self, node: int) -> tuple[int, np.ndarray | None]:
        return self.state.root(node)

    @property
    def unresolved_nodes(self) -> int:
        return len(self.net.nodes) - 1 - len(self.absorbed)


def _drain_merges(st: State) -> None:
    q = st.merge_queue
    while q and not st.conflicts:
        merge(st, q.pop())


def reduce_network(
    net: Network, diags: Diagnostics, *, max_cycle: int = 4, tol: Tolerance = DEFAULT_TOL, report: bool = True
) -> Reduction:
    """Reduce to a fixed point. A conflict stops it; with `report` it is also put in `diags`
    with every statement behind it (callers that can minimise the set pass False)."""
    st = State(net, diags, tol)
    cells: dict[int, Cell] = {}
    for sl in net.stated:
        if st.conflicts:
            break
        if sl.tie is None:
            insert_private(st, sl.a, sl.b, sl.coset, sl.prov)
            continue
        cell = cells.setdefault(sl.tie, Cell(sl.coset, sl.prov))
        link = Link(sl.a, sl.b, cell)   # new_link, inlined
        cell.links.append(link)
        insert(st, link)
    # merges only after every stated link is in: a merge moves the links it finds
    rounds = 0
    while not st.conflicts:
        _drain_merges(st)
        if max_cycle < 3 or not st.changed:
            break
        rounds += 1
        if not chain_pass(st, max_cycle) and not st.merge_queue:
            break
    st.counts["rounds"] = rounds
    if report:
        for c in st.conflicts:
            emit(c, diags)
    return Reduction(net, st.absorbed, st.conflicts, st.counts, st)
