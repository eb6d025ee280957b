"""The chaining rule: around a cycle of at most `max_cycle` links, chain all but one
link into a relation between the ends of the last, and intersect it with that
link. The result replaces the link only when it has fewer degrees of freedom
(the paper's acceptance test), so the DOF sum falls at every accepted step.

Chains are composed left to right from the closing link's first node; a prefix
that is not a coset, or is already everything (dim 6), ends that path.

`chain_pass` is the rule as stated, the reference: every link changed since the last
pass closes the cycles it can. `chain_pass_on_cycles`, which the reducer runs by default,
takes only the links still in the network that lie on a block with a cycle (a link between
two blocks, or a bridge, closes no cycle): the same replacements, far fewer walks.
"""
from __future__ import annotations

from collections.abc import Iterator

from rapt.algebra import Coset, compose_cosets, intersect
from rapt.diagnostics import codes as msg
from rapt.network.blocks import biconnected_blocks
from rapt.network.graph import Link
from rapt.network.provenance import Provenance, derived
from rapt.reduce.solution import refine, report_conflict
from rapt.reduce.state import State


def _paths(st: State, closing: Link, max_cycle: int) -> Iterator[tuple[Coset, list[Provenance]]]:
    """Each path of at most max_cycle - 1 links from the closing link's first node to its
    second, not through the closing link: the chained coset of b2a along it, while a coset,
    and the provenance of its links."""
    net = st.net
    a, b = closing.a, closing.b
    max_links = max_cycle - 1

    def walk(node: int, prefix: Coset, provs: list[Provenance],
             seen: set[int]) -> Iterator[tuple[Coset, list[Provenance]]]:
        for nxt in net.adj[node]:
            if nxt in seen or (node == a and nxt == b):
                continue
            link = net.link(node, nxt)
            assert link is not None
            comp = compose_cosets(prefix, link.coset_from(node), st.tol)
            st.counts["compose"] += 1
            if comp.coset is None or comp.dim >= 6:
                continue
            if nxt == b:
                yield comp.coset, provs + [link.prov]
            elif len(provs) + 1 < max_links:
                seen.add(nxt)
                yield from walk(nxt, comp.coset, provs + [link.prov], seen)
                seen.discard(nxt)

    for n1 in list(net.adj[a]):
        if n1 == b:
            continue
        first = net.link(a, n1)
        assert first is not None
        yield from walk(n1, first.coset_from(a), [first.prov], {a, n1})


def _on_cycles(st: State) -> set[int]:
    """Nodes of the blocks with a cycle: a link between nodes of different blocks, or in a
    block of two nodes (a bridge), closes no cycle and need not be searched."""
    live = {n for n in range(len(st.net.adj)) if st.net.adj[n]}
    out: set[int] = set()
    for block in biconnected_blocks({n: st.net.adj[n] for n in live}):
        if len(block) >= 3:
            out |= block
    return out


def chain_pass(st: State, max_cycle: int) -> bool:
    """Search cycles through the changed links; True when any link was replaced."""
    todo = list(st.changed)
    st.changed.clear()
    return _close_cycles(st, todo, max_cycle)


def chain_pass_on_cycles(st: State, max_cycle: int) -> bool:
    """chain_pass over only the changed links still in the network that lie on a block
    with a cycle."""
    links = st.net.links
    todo = [lk for lk in st.changed if links.get((lk.a, lk.b) if lk.a < lk.b else (lk.b, lk.a)) is lk]
    st.changed.clear()
    if not todo:
        return False
    cyclic = _on_cycles(st)
    return _close_cycles(st, [lk for lk in todo if lk.a in cyclic and lk.b in cyclic], max_cycle)


def _close_cycles(st: State, todo: list[Link], max_cycle: int) -> bool:
    """The rule for each link of `todo` still in the network, in order: each cycle it closes
    replaces it by the intersection with the chain of the others, when that has fewer
    degrees of freedom; True when any link was replaced."""
    progress = False
    for closing in todo:
        if st.conflicts:
            return progress
        if st.net.link(closing.a, closing.b) is not closing or closing.dim == 0:
            continue
        for chained, provs in _paths(st, closing, max_cycle):
            res = intersect(closing.coset, chained, st.tol)
            st.counts["chain-try"] += 1
            if not res.consistent:
                report_conflict(
                    st, msg.CYCLE_CANNOT_CLOSE.format(a=st.net.name(closing.a), b=st.net.name(closing.b)),
                    res, closing.prov, *provs,
                )
                return progress
            assert res.coset is not None
            if res.coset.dim < closing.dim:
                st.counts["chain"] += 1
                refine(st, closing, res.coset, derived("chain", closing.prov, *provs))
                progress = True
                if closing.dim == 0:
                    break
    return progress
