"""The reducer's working state: the network, the absorbed nodes, the work queues."""
from __future__ import annotations

from collections import Counter
from dataclasses import field

import numpy as np

from rapt.algebra import Coset, Intersection, intersect
from rapt.algebra import transforms as tf
from rapt.algebra.tolerance import Tolerance
from rapt.diagnostics import Diagnostics
from rapt.network.graph import Link, Network
from rapt.network.provenance import Provenance, Source
from rapt.records import record


@record(slots=True)
class Absorbed:
    """Node `node` was folded into `into`: P_node = P_into @ node2into. A value, never
    changed once made (not `frozen=True`, which makes one per merge dearer)."""

    into: int
    node2into: np.ndarray
    prov: Provenance


@record(frozen=True, slots=True)
class Conflict:
    """What cannot hold (`message`, a registry Text formatted), how far from holding it is
    (`violation`, the larger of `linear` in mm and `angular` in rad) and the statements."""

    message: str
    violation: float
    sources: tuple[Source, ...]
    linear: float = 0.0
    angular: float = 0.0


@record
class State:
    """The reduction as it stands. Its `intersect`, `inverse` and `root` are the plain
    definitions; `MemoState` gives the same answers from memos."""

    net: Network
    diags: Diagnostics
    tol: Tolerance
    absorbed: dict[int, Absorbed] = field(default_factory=dict)
    merge_queue: list[Link] = field(default_factory=list)
    # links to search cycles through, in the order they changed (a dict: a set's order
    # would follow the links' addresses, and the order the chaining rule takes them in
    # decides which of several equal results, or which of two conflicts, comes out)
    changed: dict[Link, None] = field(default_factory=dict)
    conflicts: list[Conflict] = field(default_factory=list)
    # the statements found redundant, in the order found (a dict as an ordered set: a
    # list searched at every warning made programs full of repeats quadratic)
    redundant: dict[Source, None] = field(default_factory=dict)
    counts: Counter[str] = field(default_factory=Counter)

    def intersect(self, c1: Coset, c2: Coset) -> Intersection:
        """c1 ∩ c2 at the reduction's tolerance."""
        return intersect(c1, c2, self.tol)

    def inverse(self, T: np.ndarray) -> np.ndarray:
        """The inverse of a rigid transform."""
        return tf.inverse(T)

    def root(self, node: int) -> tuple[int, np.ndarray | None]:
        """The surviving node that `node` was folded into, and node2root (None = identity)."""
        T: np.ndarray | None = None
        absorbed = self.absorbed
        ab = absorbed.get(node)
        while ab is not None:
            node = ab.into
            T = ab.node2into if T is None else ab.node2into @ T
            ab = absorbed.get(node)
        return node, T

    def touch(self, link: Link) -> None:
        """Mark a link changed: cycles through it are searched again; FIX links merge."""
        links = link.cell.links
        if not links:
            links = [link]
        changed = self.changed
        for lk in links:
            changed[lk] = None
            if lk.cell.coset.group.dim == 0:
                self.merge_queue.append(lk)


@record
class MemoState(State):
    """State with memos: intersections and inverses of the very same objects (repeated
    parts state identical links, one shared coset each) and the roots already followed
    (path compression) are remembered. The entries keep their operands alive, so the ids
    they are keyed by stay valid; the tables are capped."""

    _meets: dict[tuple[int, int], tuple[Coset, Coset, Intersection]] = field(default_factory=dict)
    _inverses: dict[int, tuple[np.ndarray, np.ndarray]] = field(default_factory=dict)
    # node -> (an ancestor, node2ancestor); never stale, since an ancestor absorbed later
    # is followed further
    _shortcut: dict[int, tuple[int, np.ndarray]] = field(default_factory=dict)

    def intersect(self, c1: Coset, c2: Coset) -> Intersection:
        key = (id(c1), id(c2))
        hit = self._meets.get(key)
        if hit is None:
            hit = (c1, c2, intersect(c1, c2, self.tol))
            if len(self._meets) < 4096:
                self._meets[key] = hit
        return hit[2]

    def inverse(self, T: np.ndarray) -> np.ndarray:
        hit = self._inverses.get(id(T))
        if hit is None:
            hit = (T, tf.inverse(T))
            if len(self._inverses) < 1024:
                self._inverses[id(T)] = hit
        return hit[1]

    def root(self, node: int) -> tuple[int, np.ndarray | None]:
        start = node
        T: np.ndarray | None = None
        hops = 0
        shortcut, absorbed = self._shortcut, self.absorbed
        while True:
            hop = shortcut.get(node)
            if hop is None:
                ab = absorbed.get(node)
                if ab is None:
                    break
                hop = (ab.into, ab.node2into)
            node = hop[0]
            T = hop[1] if T is None else hop[1] @ T
            hops += 1
        if hops > 1 and T is not None:  # one hop is already a shortcut or an absorption
            shortcut[start] = (node, T)
        return node, T
