"""The freedom each body instance keeps relative to the world, and its description.

Three cases, by the shape of the node's component in the reduced network:
- a tree hanging from the WORLD: the feasible set is the product of the link
  cosets along the path; when that product is a coset its dimension is the DOF
  and its subgroup says which motion is left; otherwise the DOF is the generic
  rank of the product map, computed at a random point of the product;
- a component with cycles left or a grasp shared across situations: the rank of
  the linearised link constraints (exact for cosets) at the placed poses;
- a component the world does not reach: 6, it moves as a whole.

`freedoms_plain` walks the tree as stated, the reference; `freedoms_streamed`, the default,
gives the same freedoms holding only the walk state still needed, and shares one Freedom
among nodes whose world cosets have equal groups.
"""
from __future__ import annotations

from collections import Counter

import numpy as np

from rapt.algebra import Coset, compose_cosets
from rapt.algebra import relations as rel
from rapt.algebra import transforms as tf
from rapt.algebra.linear import RANK_RTOL, null_space
from rapt.algebra.tolerance import Tolerance
from rapt.network.blocks import biconnected_blocks
from rapt.network.graph import EYE, WORLD, Network
from rapt.records import record
from rapt.solve.motions import nearest_axis
from rapt.solve.placement import Placed


@record(frozen=True, eq=False, slots=True)
class Freedom:
    dof: int
    description: str
    twists: np.ndarray      # (dof x 6) world twists (v, w) of the motions left


_FREE = "any position: nothing ties it to the world"


def _orth(rows: np.ndarray, scale: float) -> np.ndarray:
    """An orthonormal basis (as rows) of the span of twist rows, v measured in units of `scale`."""
    if rows.size == 0:
        return np.zeros((0, 6))
    m = rows.copy()
    m[:, :3] /= scale
    _, s, vt = np.linalg.svd(m, full_matrices=False)
    k = int(np.sum(s > RANK_RTOL * max(1.0, s[0] if s.size else 1.0)))
    out = vt[:k].copy()
    out[:, :3] *= scale
    return out


def _world_has_cycles(net: Network, placed: Placed) -> bool:
    """Whether the world's component keeps a cycle (more links than a tree) or a shared grasp cell."""
    nodes = sum(1 for c in placed.component.values() if c == WORLD)
    links = 0
    for (a, _b), link in net.links.items():
        if placed.component[a] == WORLD:
            links += 1
            if link.cell.tied:
                return True
    return links > nodes - 1


def _linearised_part(net: Network, placed: Placed) -> set[int]:
    """World-component nodes whose freedom needs the linearisation: those on a cycle the
    reduction left (a block of three or more nodes) or on a grasp cell shared by several
    links, and their placement ancestors. Everything else hangs below them as a tree."""
    world_nodes = {n for n, c in placed.component.items() if c == WORLD}
    adj = {n: {m for m in net.adj[n] if m in world_nodes} for n in world_nodes}
    seeds: set[int] = set()
    for block in biconnected_blocks(adj):
        if len(block) >= 3:
            seeds |= block
    for link in net.links.values():
        if link.cell.tied and link.a in world_nodes:
            seeds.update((link.a, link.b))
    part: set[int] = set()
    for n in seeds:
        while n != WORLD and n not in part:
            part.add(n)
            n = placed.parent.get(n, WORLD)
    return part


class _Draws:
    """Uniform draws in [-1, 1) from one generator, made on first use (most programs never draw)."""

    __slots__ = ("_seed", "_rng")

    def __init__(self, seed: int) -> None:
        self._seed = seed
        self._rng: np.random.Generator | None = None

    def uniform(self, n: int) -> np.ndarray:
        if self._rng is None:
            self._rng = np.random.default_rng(self._seed)
        return self._rng.uniform(-1.0, 1.0, n)


def _linearised(net: Network, placed: Placed, scale: float) -> tuple[dict[int, Freedom], set[int],
                                                                       dict[int, np.ndarray], dict[int, np.ndarray]]:
    """The freedoms of the nodes that need the linearisation (none when the world's
    component is a tree), those nodes, and the walk's start: a sample point and the span of
    motions for the world and for each of them (their placed pose and their freedom)."""
    out: dict[int, Freedom] = {}
    linear: set[int] = set()
    if _world_has_cycles(net, placed):
        linear = _linearised_part(net, placed)
        out.update(_by_linearisation(net, placed, linear, scale))
    sample: dict[int, np.ndarray] = {WORLD: np.eye(4)}
    span: dict[int, np.ndarray] = {WORLD: np.zeros((0, 6))}
    for n in linear:
        sample[n] = placed.pose[n]
        span[n] = out[n].twists
    return out, linear, sample, span


def _generic_rank(span: np.ndarray, Sx: np.ndarray, local: Coset, draws: _Draws,
                  scale: float) -> tuple[np.ndarray, np.ndarray]:
    """Where the feasible set is no coset: its motions at a random point, the span of the
    parent's (`span`, at the parent's sample point `Sx`) and the local link's, carried
    there. Returns the basis (k x 6) and the node's sample point."""
    h = local.group.element(draws.uniform(local.dim))
    added = (tf.adjoint(Sx @ h) @ local.group.basis().T).T if local.dim else np.zeros((0, 6))
    return _orth(np.vstack([span, added]), scale), Sx @ h @ local.rep


def _not_one_coset(net: Network, placed: Placed, node: int, basis: np.ndarray, below_linear: bool) -> Freedom:
    k = basis.shape[0]
    if below_linear:
        return Freedom(k, describe_twists(basis, placed.pose[node][:3, 3]), basis)
    parts = _path_parts(net, placed, node)
    return Freedom(k, f"{k} degrees of freedom, not a single motion group: " + "; then ".join(parts), basis)


def compute_freedoms(net: Network, placed: Placed, tol: Tolerance, scale: float, seed: int = 1, *,
                     plain: bool | None = None) -> dict[int, Freedom]:
    """The freedom of every surviving node: `freedoms_plain` with `plain`, else
    `freedoms_streamed` (the same freedoms); by default as the placement was made."""
    plain = placed.plain if plain is None else plain
    return (freedoms_plain if plain else freedoms_streamed)(net, placed, tol, scale, seed)


def freedoms_plain(net: Network, placed: Placed, tol: Tolerance, scale: float, seed: int = 1) -> dict[int, Freedom]:
    """The walk as stated, the reference: down the placement tree from the world (parents
    first), a node's feasible set is its parent's times its link's coset. When that product
    is one coset, its group is the freedom; otherwise the freedom is the generic rank of the
    product map, at a random point of it. Below a linearised node the product is no longer
    the feasible set: the spans are carried on. Every node's state is kept to the end."""
    draws = _Draws(seed)
    out, linear, sample, span = _linearised(net, placed, scale)
    world: dict[int, Coset | None] = {WORLD: rel.identity_link()}
    below: set[int] = set()
    for node in placed.pose:
        if node == WORLD or node in out:
            continue
        if placed.component[node] != WORLD:
            out[node] = Freedom(6, _FREE, np.eye(6))
            continue
        parent = placed.parent[node]
        link = net.link(parent, node)
        assert link is not None
        local = link.coset_from(parent)
        wp = world.get(parent)   # None for a linearised parent, or one whose set is no coset
        if parent in linear or parent in below:
            below.add(node)
            world[node] = None
        else:
            world[node] = None if wp is None else compose_cosets(wp, local, tol).coset
        wc = world[node]
        if wc is not None:
            out[node] = Freedom(wc.dim, wc.describe(), wc.group.basis())
            span[node] = out[node].twists
            continue
        if parent not in sample:  # a parent with a coset: a point of it, drawn when first needed
            assert wp is not None
            sample[parent] = wp.element(draws.uniform(wp.dim))
        basis, sample[node] = _generic_rank(span[parent], sample[parent], local, draws, scale)
        span[node] = basis
        out[node] = _not_one_coset(net, placed, node, basis, node in below)
    return out


def freedoms_streamed(net: Network, placed: Placed, tol: Tolerance, scale: float,
                      seed: int = 1) -> dict[int, Freedom]:
    """freedoms_plain with two shortcuts. A node's walk state (world coset, span, sample)
    is kept only while a child of it is still to be walked, so a chain holds one or two at a
    time rather than one per node (about 1 KB each). Nodes whose world cosets have equal
    group data, as repeated parts give, share one Freedom (its twist basis read-only): the
    freedom of a coset depends on its group's data alone."""
    draws = _Draws(seed)
    out, linear, sample, span = _linearised(net, placed, scale)
    below_linear: set[int] = set()
    world: dict[int, Coset | None] = {WORLD: rel.identity_link()}
    children = Counter(placed.parent.values())
    coset_from = placed.coset_from
    parent_of = placed.parent

    def walked(node: int) -> None:
        p = parent_of.get(node)
        if p is None:
            return
        left = children[p] - 1
        children[p] = left
        if left == 0:
            del children[p]
            world.pop(p, None)
            span.pop(p, None)
            sample.pop(p, None)

    shared: dict[tuple[object, ...], Freedom] = {}

    def coset_freedom(wc: Coset) -> Freedom:
        g = wc.group
        key = (g.kind, g.direction_tuple, g.point_tuple, g.pitch)
        fr = shared.get(key)
        if fr is None:
            basis = g.basis()
            basis.flags.writeable = False
            fr = Freedom(wc.dim, wc.describe(), basis)
            if len(shared) < 4096:
                shared[key] = fr
        return fr

    for node in placed.pose:
        if node == WORLD or node in out:
            walked(node)
            continue
        comp = placed.component[node]
        if comp != WORLD:
            out[node] = Freedom(6, _FREE, np.eye(6))
            walked(node)
            continue
        parent = parent_of[node]
        link = net.link(parent, node)
        assert link is not None
        local = coset_from(link, parent)
        if parent in linear or parent in below_linear:
            below_linear.add(node)
            wc = None
        else:
            wp = world[parent]
            wc = None if wp is None else compose_cosets(wp, local, tol).coset
        if node in children:  # its children read it
            world[node] = wc
        if wc is not None:
            fr = out[node] = coset_freedom(wc)
            if node in children:
                span[node] = fr.twists
            walked(node)
            continue
        if parent not in sample:
            w = world.get(parent)
            assert w is not None  # nodes without a coset get their sample when walked
            sample[parent] = w.element(draws.uniform(w.dim))
        basis, x = _generic_rank(span[parent], sample[parent], local, draws, scale)
        if node in children:
            sample[node] = x
            span[node] = basis
        out[node] = _not_one_coset(net, placed, node, basis, node in below_linear)
        walked(node)
    return out


def _path_parts(net: Network, placed: Placed, node: int, limit: int = 4) -> list[str]:
    parts: list[str] = []
    n = node
    while n != WORLD and len(parts) < limit:
        p = placed.parent[n]
        link = net.link(p, n)
        assert link is not None
        world = link.coset_from(p).transport(placed.pose[p], EYE)
        parts.append(world.describe())
        n = p
    parts.reverse()
    return parts


def _by_linearisation(net: Network, placed: Placed, part: set[int], scale: float) -> dict[int, Freedom]:
    """DOF from the null space of the linearised link constraints among `part` and the world."""
    nodes = sorted(part)
    col = {n: 6 * i for i, n in enumerate(nodes)}
    cells: dict[int, int] = {}
    ncols = 6 * len(nodes)
    blocks: list[tuple[int, int, np.ndarray, np.ndarray, np.ndarray | None, int]] = []
    for link in net.links.values():
        if not ((link.a in col or link.a == WORLD) and (link.b in col or link.b == WORLD)):
            continue
        Pa = placed.pose[link.a]
        if link.cell.tied:
            cid = id(link.cell)
            if cid not in cells:
                cells[cid] = ncols
                ncols += link.cell.coset.dim
            L = link.left if link.left is not None else np.eye(4)
            B = (tf.adjoint(Pa @ L) @ link.cell.coset.group.basis().T)
            blocks.append((link.a, link.b, np.eye(6), np.zeros(0), B, cells[cid]))
        else:
            H = link.coset.group.basis()
            Hw = (tf.adjoint(Pa) @ H.T).T if H.size else np.zeros((0, 6))
            basis = _orth(Hw, scale)
            Q = np.eye(6) - _projector(basis, scale)
            blocks.append((link.a, link.b, Q, np.zeros(0), None, -1))
    rows = []
    for a, b, Q, _, B, c0 in blocks:
        r = np.zeros((6, ncols))
        S = np.diag([1 / scale] * 3 + [1.0] * 3)
        if b in col:
            r[:, col[b]:col[b] + 6] += S @ Q
        if a in col:
            r[:, col[a]:col[a] + 6] -= S @ Q
        if B is not None and B.size:
            r[:, c0:c0 + B.shape[1]] -= S @ B
        rows.append(r)
    J = np.vstack(rows) if rows else np.zeros((0, ncols))
    null = null_space(J, RANK_RTOL)
    out: dict[int, Freedom] = {}
    for n in nodes:
        sub = null[col[n]:col[n] + 6, :].T
        basis = _orth(sub, scale)
        d = basis.shape[0]
        out[n] = Freedom(d, describe_twists(basis, placed.pose[n][:3, 3]) if d else "none: fully determined", basis)
    return out


def _projector(basis: np.ndarray, scale: float) -> np.ndarray:
    """Projector onto span(basis) in the scaled metric, acting on unscaled twists."""
    if basis.shape[0] == 0:
        return np.zeros((6, 6))
    S = np.diag([1 / scale] * 3 + [1.0] * 3)
    Bs = (S @ basis.T)
    q, _ = np.linalg.qr(Bs)
    P: np.ndarray = np.linalg.inv(S) @ q @ q.T @ S
    return P


def _fmt(v: np.ndarray) -> str:
    return "(" + ", ".join(f"{0.0 if abs(x) < 5e-10 else x:.6g}" for x in v) + ")"


def _one_twist(xi: np.ndarray) -> str:
    v, w = xi[:3], xi[3:]
    nw = float(np.linalg.norm(w))
    if nw < 1e-9:
        return f"translation along {_fmt(v / np.linalg.norm(v))}"
    u = w / nw
    point = np.cross(w, v) / nw**2
    pitch = float(np.dot(w, v)) / nw**2
    if abs(pitch) < 1e-9:
        return f"rotation about the line through {_fmt(point)} along {_fmt(u)}"
    return f"screw motion about the line through {_fmt(point)} along {_fmt(u)}, pitch {pitch:.6g} mm/rad"


def describe_twists(basis: np.ndarray, near: np.ndarray | None = None) -> str:
    """Words for a span of world twists (v, w), given as rows; axes are placed, where the
    span's translations allow, as near the point `near` (say, the body's origin) as they can be."""
    k = basis.shape[0]
    if k == 0:
        return "none: fully determined"
    if k == 6:
        return "any position"
    W = basis[:, 3:]
    _, s, vt = np.linalg.svd(W.T, full_matrices=True)
    r = int(np.sum(s > 1e-8))
    # combinations of the basis with no rotation: the pure translations in the span
    trans = (vt[r:] @ basis)[:, :3]
    t = trans.shape[0]
    if r == 0:
        if t == 1:
            return _one_twist(basis[0])
        if t == 2:
            n = np.cross(trans[0], trans[1])
            return f"translation in the plane perpendicular to {_fmt(n / np.linalg.norm(n))}"
        return "translation in any direction"
    rots = vt[:r] @ basis
    if t:  # remove the translational part that the span already has
        q, _ = np.linalg.qr(trans.T)
        rots = rots.copy()
        rots[:, :3] -= (q @ (q.T @ rots[:, :3].T)).T
    if near is not None:
        rots = np.array([nearest_axis(x, trans, near) for x in rots])
    words = "; ".join(_one_twist(x) for x in rots)
    if t == 1:
        return f"{words}; and translation along {_fmt(trans[0] / np.linalg.norm(trans[0]))}"
    if t == 2:
        n = np.cross(trans[0], trans[1])
        return f"{words}; and translation in the plane perpendicular to {_fmt(n / np.linalg.norm(n))}"
    if t == 3:
        return f"{words}; and translation in any direction"
    return words
