"""Biconnected blocks (2-connected pieces) of an undirected graph of network nodes.

The reducer searches cycles only inside blocks with a cycle; the solver sends only the
blocks holding unsolved statements to the numeric back end.
"""
from __future__ import annotations


def biconnected_blocks(adj: dict[int, set[int]]) -> list[set[int]]:
    """Node sets of the blocks of an undirected graph (Hopcroft-Tarjan, iterative)."""
    index: dict[int, int] = {}
    low: dict[int, int] = {}
    blocks: list[set[int]] = []
    counter = 0
    for start in adj:
        if start in index:
            continue
        index[start] = low[start] = counter
        counter += 1
        stack: list[tuple[int, int | None, list[int]]] = [(start, None, sorted(adj[start]))]
        edges: list[tuple[int, int]] = []
        while stack:
            v, parent, todo = stack[-1]
            if todo:
                w = todo.pop()
                if w == parent:
                    continue
                if w not in index:
                    index[w] = low[w] = counter
                    counter += 1
                    edges.append((v, w))
                    stack.append((w, v, sorted(adj[w])))
                elif index[w] < index[v]:
                    edges.append((v, w))
                    low[v] = min(low[v], index[w])
                continue
            stack.pop()
            if parent is None:
                continue
            low[parent] = min(low[parent], low[v])
            if low[v] >= index[parent]:
                block: set[int] = set()
                while edges:
                    a, b = edges.pop()
                    block.update((a, b))
                    if (a, b) == (parent, v):
                        break
                blocks.append(block)
    return blocks
