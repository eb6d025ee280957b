"""Nodes, links and their index by node pair.

A node is a body instance (body x situation); node 0 is the WORLD, whose pose
is the identity. A link between nodes a and b holds the coset of relative
positions `b2a = P_a^-1 @ P_b` that the statements allow.

Links that a GRASP ties together (the holder-to-part pose is the same unknown in
every situation of the grasp) share one `Cell`; each such link sees it through
a fixed `left`/`right` frame change that merges update, so refining any of them
refines all.
"""
from __future__ import annotations

from dataclasses import field

import numpy as np

from rapt.algebra import Coset
from rapt.algebra import transforms as tf
from rapt.network.provenance import Provenance, Source
from rapt.records import record

WORLD = 0
EYE = np.eye(4)
EYE.setflags(write=False)
# the adjacency of a node without links (a set, even empty, is 216 bytes): a node's own set
# is made by its first link (Network.connect), and an absorbed node, which gets none again,
# goes back to this. Typed as a set, which it stands in for: nothing adds to it or removes
# from it, since connect() replaces it before a first add.
NO_LINKS: set[int] = frozenset()  # type: ignore[assignment]  # an empty set that is never changed


@record(eq=False, slots=True)
class Cell:
    """The value a link (or all links of one grasp) holds: a coset and its provenance."""

    coset: Coset
    prov: Provenance
    links: list["Link"] = field(default_factory=list)

    @property
    def tied(self) -> bool:
        return len(self.links) > 1


@record(eq=False, slots=True)
class Link:
    a: int
    b: int
    cell: Cell
    left: np.ndarray | None = None     # b2a = left @ cell @ right
    right: np.ndarray | None = None

    @property
    def coset(self) -> Coset:
        c = self.cell.coset
        if self.left is None and self.right is None:
            return c
        return c.transport(EYE if self.left is None else self.left, EYE if self.right is None else self.right)

    @property
    def prov(self) -> Provenance:
        return self.cell.prov

    @property
    def dim(self) -> int:
        return self.cell.coset.dim

    def other(self, node: int) -> int:
        return self.b if node == self.a else self.a

    def coset_from(self, node: int) -> Coset:
        """The coset of `other2node`, seen from `node`."""
        c = self.coset
        return c if node == self.a else c.inverse()

    def to_cell(self, coset_b2a: Coset) -> Coset:
        """Express a coset of this link's b2a in the frame of its cell."""
        if self.left is None and self.right is None:
            return coset_b2a
        li = tf.inverse(self.left) if self.left is not None else EYE
        ri = tf.inverse(self.right) if self.right is not None else EYE
        return coset_b2a.transport(li, ri)


@record(eq=False, slots=True)
class NonCoset:
    """A relation that is no coset (a face against a shaft, edge or vertex).

    It goes to the numeric back end; `relation` indexes Model.relations.
    """

    relation: int
    a: int
    b: int
    source: Source


@record(eq=False, slots=True)
class StatedLink:
    """A link as the program states it; `tie` groups the links of one grasp. A value, never
    changed once made (not `frozen=True`: one is made per statement, and frozen is dearer)."""

    a: int
    b: int
    coset: Coset
    prov: Provenance
    tie: int | None = None


@record(slots=True)
class NodeInfo:
    body: str
    situation: int


@record
class Network:
    nodes: list[NodeInfo] = field(default_factory=list)        # index = node id; 0 is WORLD
    node_of: dict[tuple[str, int], int] = field(default_factory=dict)
    links: dict[tuple[int, int], Link] = field(default_factory=dict)
    adj: list[set[int]] = field(default_factory=list)          # NO_LINKS until a node has a link
    non_coset: list[NonCoset] = field(default_factory=list)
    stated: list["StatedLink"] = field(default_factory=list)   # as built, before reduction

    def __post_init__(self) -> None:
        if not self.nodes:
            self.nodes.append(NodeInfo("$WORLD", -1))
            self.adj.append(NO_LINKS)

    def add_node(self, body: str, situation: int) -> int:
        n = len(self.nodes)
        self.nodes.append(NodeInfo(body, situation))
        self.adj.append(NO_LINKS)
        self.node_of[(body, situation)] = n
        return n

    def connect(self, a: int, b: int) -> None:
        """Enter b in a's adjacency and a in b's (making their sets on a first link)."""
        adj = self.adj
        s = adj[a]
        if s is NO_LINKS:
            s = adj[a] = set()
        s.add(b)
        s = adj[b]
        if s is NO_LINKS:
            s = adj[b] = set()
        s.add(a)

    @staticmethod
    def key(a: int, b: int) -> tuple[int, int]:
        return (a, b) if a < b else (b, a)

    def link(self, a: int, b: int) -> Link | None:
        return self.links.get(self.key(a, b))

    def put(self, link: Link) -> None:
        k = self.key(link.a, link.b)
        assert k not in self.links, "put() on an occupied pair; use the solution rule"
        self.links[k] = link
        self.connect(link.a, link.b)

    def remove(self, link: Link) -> None:
        del self.links[self.key(link.a, link.b)]
        self.adj[link.a].discard(link.b)
        self.adj[link.b].discard(link.a)
        if link in link.cell.links:
            link.cell.links.remove(link)

    def name(self, node: int) -> str:
        info = self.nodes[node]
        return "the world" if node == WORLD else f"{info.body} in S{info.situation}"
