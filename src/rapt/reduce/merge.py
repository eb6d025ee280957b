"""The merge rule: a FIX link (a coset of dimension 0) folds one node into the other.

The absorbed node's links are re-expressed through the FIX and moved to the
survivor, where they meet the survivor's own links (the solution rule).
The world is never absorbed; otherwise the node with fewer links is, so a long
chain folds in linear time.

`merge` is the rule as stated, the reference; `merge_fast`, which the reducer runs by
default, gives the same network with the network's bookkeeping inlined, each moved link
of its own met as a coset (`insert_private`) and its inverse FIX made only when needed.
"""
from __future__ import annotations

import numpy as np

from rapt.network.graph import EYE, NO_LINKS, WORLD, Cell, Link, Network
from rapt.network.provenance import Provenance
from rapt.reduce.solution import insert, insert_fast, insert_private, new_link
from rapt.reduce.state import Absorbed, State


def _first_survives(net: Network, fix: Link) -> bool:
    """Whether the FIX's first node survives (and its second is absorbed)."""
    return not (fix.b == WORLD or (fix.a != WORLD and len(net.adj[fix.a]) < len(net.adj[fix.b])))


def _is_live_fix(st: State, fix: Link) -> bool:
    a, b = fix.a, fix.b
    return not st.conflicts and st.net.links.get((a, b) if a < b else (b, a)) is fix and fix.cell.coset.group.dim == 0


def moved_link(moved: Link, gone: int, survivor: int, gone2survivor: np.ndarray, survivor2gone: np.ndarray,
               prov: Provenance) -> Link:
    """The link `moved` (between `gone` and another node, already out of the network),
    re-expressed between `survivor` and that node: P_gone = P_survivor @ gone2survivor."""
    other = moved.other(gone)
    if not moved.cell.links:  # a link of its own: the constant goes into its coset
        if moved.a == gone:   # other2gone -> other2survivor = gone2survivor @ other2gone
            return new_link(survivor, other, Cell(moved.coset.moved(gone2survivor), prov, []))
        # gone2other -> survivor2other = gone2other @ survivor2gone
        return new_link(other, survivor, Cell(moved.coset.times(survivor2gone), prov, []))
    # a view of a grasp cell shared with other links: keep the cell, change the view
    if moved.a == gone:
        left = gone2survivor @ (moved.left if moved.left is not None else EYE)
        return new_link(survivor, other, moved.cell, left, moved.right)
    right = (moved.right if moved.right is not None else EYE) @ survivor2gone
    return new_link(other, survivor, moved.cell, moved.left, right)


def merge(st: State, fix: Link) -> bool:
    """Fold along `fix` if it is still a live FIX link; True when a node was absorbed."""
    if not _is_live_fix(st, fix):
        return False
    net = st.net
    b2a = fix.coset.rep
    if _first_survives(net, fix):
        survivor, gone, gone2survivor, survivor2gone = fix.a, fix.b, b2a, st.inverse(b2a)
    else:
        survivor, gone, gone2survivor, survivor2gone = fix.b, fix.a, st.inverse(b2a), b2a
    net.remove(fix)
    st.absorbed[gone] = Absorbed(survivor, gone2survivor, fix.prov)
    st.counts["merge"] += 1
    for c in list(net.adj[gone]):
        moved = net.link(gone, c)
        assert moved is not None
        net.remove(moved)
        prov = Provenance("merge", (moved.prov, fix.prov))
        insert(st, moved_link(moved, gone, survivor, gone2survivor, survivor2gone, prov))
    net.adj[gone] = NO_LINKS  # emptied above; an absorbed node gets no links
    return True


def merge_fast(st: State, fix: Link) -> bool:
    """merge, with the network's removals inlined, moved links of their own met as cosets
    (never made where their new pair holds a link), dead links dropped from the cycle
    search, and the inverse FIX made only when a moved link needs it."""
    net = st.net
    a, b = fix.a, fix.b
    if st.conflicts or net.links.get((a, b) if a < b else (b, a)) is not fix or fix.cell.coset.group.dim != 0:
        return False
    b2a = fix.coset.rep
    adj = net.adj
    back: np.ndarray | None   # survivor2gone, made when a link needs it
    if b == WORLD or (a != WORLD and len(adj[a]) < len(adj[b])):
        survivor, gone, gone2survivor, back = b, a, st.inverse(b2a), b2a
    else:
        survivor, gone, gone2survivor, back = a, b, b2a, None
    net.remove(fix)
    # a dead link needs no cycle search (the chaining pass skips it): dropping it here lets it go
    changed = st.changed
    changed.pop(fix, None)
    fix_prov = fix.prov
    st.absorbed[gone] = Absorbed(survivor, gone2survivor, fix_prov)
    st.counts["merge"] += 1
    links = net.links
    gone_adj = adj[gone]
    for c in list(gone_adj):
        moved = links.pop((gone, c) if gone < c else (c, gone))  # net.remove, inlined
        gone_adj.discard(c)
        adj[c].discard(gone)
        cell_links = moved.cell.links
        if moved in cell_links:
            cell_links.remove(moved)
        changed.pop(moved, None)
        prov = Provenance("merge", (moved.prov, fix_prov))
        if moved.a != gone and back is None:
            back = st.inverse(gone2survivor)
        if not moved.cell.links:  # a private link: re-express its coset directly
            if moved.a == gone:
                insert_private(st, survivor, c, moved.coset.moved(gone2survivor), prov)
            else:
                assert back is not None
                insert_private(st, c, survivor, moved.coset.times(back), prov)
            continue
        # a grasp link: keep the shared cell, change how this link sees it
        if moved.a == gone:
            left = gone2survivor @ (moved.left if moved.left is not None else EYE)
            link = new_link(survivor, c, moved.cell, left, moved.right)
        else:
            assert back is not None
            right = (moved.right if moved.right is not None else EYE) @ back
            link = new_link(c, survivor, moved.cell, moved.left, right)
        insert_fast(st, link)
    assert not adj[gone]
    adj[gone] = NO_LINKS  # emptied above; an absorbed node gets no links
    return True
