"""The reduction engine: rewrite rules applied to a fixed point.

Order (after the paper): insert every stated link (pairs meet: solution), fold
FIX links (merge) until none is left, then search short cycles through the
links that changed (chaining); repeat while anything changed.

Termination: every step lowers (links, unresolved nodes, sum of link DOF)
lexicographically: a solution removes a link, a merge removes a node (and
possibly links), an accepted chain lowers one link's DOF keeping the counts.

Each rule has a plain implementation, the rule as stated, and a fast one that gives the
same network (tests/reduce/test_plain_rules.py holds them equal on every program of the
corpus and on generated ones): `PLAIN` and `FAST` below. The engine runs `FAST` unless
asked for the plain rules (`reduce_network(..., plain=True)`).
"""
from __future__ import annotations

from collections import Counter
from collections.abc import Callable

import numpy as np

from rapt.algebra.tolerance import DEFAULT_TOL, Tolerance
from rapt.diagnostics import Diagnostics
from rapt.network.graph import Cell, Link, Network, StatedLink
from rapt.records import record
from rapt.reduce.chaining import chain_pass, chain_pass_on_cycles
from rapt.reduce.conflicts import emit
from rapt.reduce.merge import merge, merge_fast
from rapt.reduce.solution import insert, insert_fast, insert_private, new_link
from rapt.reduce.state import Absorbed, Conflict, MemoState, State


def _put_stated_plain(st: State, stated: list[StatedLink]) -> None:
    """The stated links go in, in order: each a link of its own, or a view of its grasp's
    one cell. A conflict stops it."""
    cells: dict[int, Cell] = {}
    for sl in stated:
        if st.conflicts:
            return
        cell = Cell(sl.coset, sl.prov) if sl.tie is None else cells.setdefault(sl.tie, Cell(sl.coset, sl.prov))
        insert(st, new_link(sl.a, sl.b, cell))


def _put_stated_fast(st: State, stated: list[StatedLink]) -> None:
    """_put_stated_plain, a link of its own met as a coset (insert_private)."""
    cells: dict[int, Cell] = {}
    for sl in stated:
        if st.conflicts:
            return
        if sl.tie is None:
            insert_private(st, sl.a, sl.b, sl.coset, sl.prov)
            continue
        cell = cells.setdefault(sl.tie, Cell(sl.coset, sl.prov))
        link = Link(sl.a, sl.b, cell)   # new_link, inlined
        cell.links.append(link)
        insert_fast(st, link)


@record(frozen=True)
class Rules:
    """One implementation of each rule, and the state they work on."""

    name: str
    state: Callable[[Network, Diagnostics, Tolerance], State]
    put_stated: Callable[[State, list[StatedLink]], None]
    merge: Callable[[State, Link], bool]
    chain_pass: Callable[[State, int], bool]


PLAIN = Rules("plain", State, _put_stated_plain, merge, chain_pass)
FAST = Rules("fast", MemoState, _put_stated_fast, merge_fast, chain_pass_on_cycles)


@record
class Reduction:
    net: Network
    absorbed: dict[int, Absorbed]
    conflicts: list[Conflict]
    counts: Counter[str]
    state: State
    plain: bool = False   # reduced by the plain rules (placement and freedom follow suit)

    def root(self, node: int) -> tuple[int, np.ndarray | None]:
        return self.state.root(node)

    @property
    def unresolved_nodes(self) -> int:
        return len(self.net.nodes) - 1 - len(self.absorbed)


def _drain_merges(st: State, merge: Callable[[State, Link], bool]) -> None:
    q = st.merge_queue
    while q and not st.conflicts:
        merge(st, q.pop())


def reduce_network(
    net: Network, diags: Diagnostics, *, max_cycle: int = 4, tol: Tolerance = DEFAULT_TOL, report: bool = True,
    plain: bool = False,
) -> Reduction:
    """Reduce to a fixed point. A conflict stops it; with `report` it is also put in `diags`
    with every statement behind it (callers that can minimise the set pass False). With
    `plain` the rules run as stated (`PLAIN`), not by their shortcuts (`FAST`)."""
    rules = PLAIN if plain else FAST
    st = rules.state(net, diags, tol)
    rules.put_stated(st, net.stated)
    # merges only after every stated link is in: a merge moves the links it finds
    rounds = 0
    while not st.conflicts:
        _drain_merges(st, rules.merge)
        if max_cycle < 3 or not st.changed:
            break
        rounds += 1
        if not rules.chain_pass(st, max_cycle) and not st.merge_queue:
            break
    st.counts["rounds"] = rounds
    if report:
        for c in st.conflicts:
            emit(c, diags)
    return Reduction(net, st.absorbed, st.conflicts, st.counts, st, plain)
