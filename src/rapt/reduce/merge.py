"""The merge rule: a FIX link (a coset of dimension 0) folds one node into the other.

The absorbed node's links are re-expressed through the FIX and moved to the
survivor, where they meet the survivor's own links (the solution rule).
The world is never absorbed; otherwise the node with fewer links is, so a long
chain folds in linear time.
"""
from __future__ import annotations

import numpy as np

from rapt.algebra import transforms as tf
from rapt.network.graph import EYE, WORLD, Cell, Link
from rapt.network.provenance import derived
from rapt.reduce.solution import insert, new_link
from rapt.reduce.state import Absorbed, State


def merge(st: State, fix: Link) -> bool:
    """Fold along `fix` if it is still a live FIX link; True when a node was absorbed."""
    net = st.net
    if st.conflicts or net.link(fix.a, fix.b) is not fix or fix.cell.coset.dim != 0:
        return False
    b2a = fix.coset.rep
    a, b = fix.a, fix.b
    if b == WORLD or (a != WORLD and len(net.adj[a]) < len(net.adj[b])):
        survivor, gone, gone2survivor = b, a, tf.inverse(b2a)
    else:
        survivor, gone, gone2survivor = a, b, b2a
    net.remove(fix)
    st.absorbed[gone] = Absorbed(survivor, gone2survivor, fix.prov)
    st.counts["merge"] += 1
    back = tf.inverse(gone2survivor)
    for c in list(net.adj[gone]):
        moved = net.link(gone, c)
        assert moved is not None
        net.remove(moved)
        prov = derived("merge", moved.prov, fix.prov)
        if not moved.cell.links:  # a private link: re-express its coset directly
            if moved.a == gone:
                coset = moved.coset.transport(gone2survivor, EYE)
                link = new_link(survivor, c, Cell(coset, prov))
            else:
                coset = moved.coset.transport(EYE, back)
                link = new_link(c, survivor, Cell(coset, prov))
        else:  # a grasp link: keep the shared cell, change how this link sees it
            eye = np.eye(4)
            if moved.a == gone:
                left = gone2survivor @ (moved.left if moved.left is not None else eye)
                link = new_link(survivor, c, moved.cell, left, moved.right)
            else:
                right = (moved.right if moved.right is not None else eye) @ back
                link = new_link(c, survivor, moved.cell, moved.left, right)
        insert(st, link)
    return True
