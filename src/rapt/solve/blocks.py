"""Biconnected blocks of the reduced network, to keep the numeric residue small.

What the reduction left unsolved lies in some blocks (2-connected pieces) of the
network of surviving nodes, with non-coset relations counted as edges. Only
those blocks, and what hangs below them as seen from the WORLD, need the
numeric back end; nodes on the world side stay at their symbolic poses.
"""
from __future__ import annotations

from rapt.network.blocks import biconnected_blocks


def residue_nodes(adj: dict[int, set[int]], bad_pairs: set[tuple[int, int]], bad_nodes: set[int],
                  parent: dict[int, int]) -> set[int]:
    """Nodes to solve numerically: the blocks holding a bad edge or node, and every
    node whose placement path to the world passes through one of them."""
    hit: set[int] = set(bad_nodes)
    for block in biconnected_blocks(adj):
        if any(a in block and b in block for a, b in bad_pairs) or (bad_nodes & block and len(block) == 1):
            hit |= block
    for a, b in bad_pairs:
        hit.update((a, b))
    out = set(hit)
    memo: dict[int, bool] = {}

    def below(n: int) -> bool:
        path = []
        while n not in memo:
            if n in hit:
                memo[n] = True
                break
            p = parent.get(n)
            if p is None:
                memo[n] = False
                break
            path.append(n)
            n = p
        result = memo[n]
        for m in path:
            memo[m] = result
        return result

    for n in parent:
        if below(n):
            out.add(n)
    return out
