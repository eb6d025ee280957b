"""The merge rule: a FIX link (a coset of dimension 0) folds one node into the other.

The absorbed node's links are re-expressed through the FIX and moved to the
survivor, where they meet the survivor's own links (the solution rule).
The world is never absorbed; otherwise the node with fewer links is, so a long
chain folds in linear time.
"""
from __future__ import annotations

import numpy as np

from rapt.network.graph import NO_LINKS, WORLD, Link
from rapt.network.provenance import Provenance
from rapt.reduce.solution import insert, insert_private, new_link
from rapt.reduce.state import Absorbed, State


def merge(st: State, fix: Link) -> bool:
    """Fold along `fix` if it is still a live FIX link; True when a node was absorbed."""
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
    # a dead link needs no cycle search (chain_pass skips it): dropping it here lets it go
    changed = st.changed
    changed.discard(fix)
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
        changed.discard(moved)
        prov = Provenance("merge", (moved.prov, fix_prov))
        if moved.a != gone and back is None:
            back = st.inverse(gone2survivor)
        if not moved.cell.links:  # a private link: re-express its coset directly
            if moved.a == gone:
                insert_private(st, survivor, c, moved.coset.moved(gone2survivor), prov)
            else:
                insert_private(st, c, survivor, moved.coset.times(back), prov)
            continue
        # a grasp link: keep the shared cell, change how this link sees it
        eye = np.eye(4)
        if moved.a == gone:
            left = gone2survivor @ (moved.left if moved.left is not None else eye)
            link = new_link(survivor, c, moved.cell, left, moved.right)
        else:
            right = (moved.right if moved.right is not None else eye) @ back
            link = new_link(c, survivor, moved.cell, moved.left, right)
        insert(st, link)
    assert not adj[gone]
    adj[gone] = NO_LINKS  # type: ignore[assignment]  # emptied above; an absorbed node gets no links
    return True
