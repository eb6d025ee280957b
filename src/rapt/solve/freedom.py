"""The freedom each body instance keeps relative to the world, and its description.

Three cases, by the shape of the node's component in the reduced network:
- a tree hanging from the WORLD: the feasible set is the product of the link
  cosets along the path; when that product is a coset its dimension is the DOF
  and its subgroup says which motion is left; otherwise the DOF is the generic
  rank of the product map, computed at a random point of the product;
- a component with cycles left or a grasp shared across situations: the rank of
  the linearised link constraints (exact for cosets) at the placed poses;
- a component the world does not reach: 6, it moves as a whole.
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rapt.algebra import transforms as tf
from rapt.algebra.tolerance import Tolerance
from rapt.network.graph import EYE, WORLD, Network
from rapt.solve.placement import Placed

_RANK_RTOL = 1e-8


@dataclass(frozen=True, eq=False)
class Freedom:
    dof: int
    description: str
    twists: np.ndarray      # (dof x 6) world twists (v, w) of the motions left


_FREE = "free: nothing ties it to the world"


def _orth(rows: np.ndarray, scale: float) -> np.ndarray:
    """An orthonormal basis (as rows) of the span of twist rows, v measured in units of `scale`."""
    if rows.size == 0:
        return np.zeros((0, 6))
    m = rows.copy()
    m[:, :3] /= scale
    _, s, vt = np.linalg.svd(m, full_matrices=False)
    k = int(np.sum(s > _RANK_RTOL * max(1.0, s[0] if s.size else 1.0)))
    out = vt[:k].copy()
    out[:, :3] *= scale
    return out


def _components(net: Network, placed: Placed) -> dict[int, tuple[int, int, bool]]:
    """component root -> (nodes, links, has a shared grasp cell)."""
    nodes: dict[int, int] = {}
    links: dict[int, int] = {}
    tied: dict[int, bool] = {}
    for n, c in placed.component.items():
        nodes[c] = nodes.get(c, 0) + 1
    for (a, _b), link in net.links.items():
        c = placed.component[a]
        links[c] = links.get(c, 0) + 1
        if link.cell.tied:
            tied[c] = True
    return {c: (nodes[c], links.get(c, 0), tied.get(c, False)) for c in nodes}


def compute_freedoms(net: Network, placed: Placed, tol: Tolerance, scale: float, seed: int = 1) -> dict[int, Freedom]:
    rng = np.random.default_rng(seed)
    comps = _components(net, placed)
    out: dict[int, Freedom] = {}
    cyclic = {c for c, (n, m, tied) in comps.items() if m > n - 1 or tied}
    for c in cyclic:
        if c == WORLD:
            out.update(_by_linearisation(net, placed, c, scale))
    # trees from the world, in placement order (parents first)
    sample: dict[int, np.ndarray] = {WORLD: np.eye(4)}
    span: dict[int, np.ndarray] = {WORLD: np.zeros((0, 6))}
    for node in placed.pose:
        if node == WORLD or node in out:
            continue
        comp = placed.component[node]
        if comp != WORLD:
            out[node] = Freedom(6, _FREE, np.eye(6))
            continue
        wc = placed.world_coset.get(node)
        parent = placed.parent[node]
        link = net.link(parent, node)
        assert link is not None
        local = link.coset_from(parent)
        if wc is not None:
            basis = wc.group.basis()
            sample[node] = wc.element(rng.uniform(-1.0, 1.0, wc.dim))
            span[node] = basis
            out[node] = Freedom(wc.dim, wc.describe(), basis)
            continue
        # not one coset: generic rank of the product at a random point
        Sx = sample[parent]
        h = local.group.element(rng.uniform(-1.0, 1.0, local.dim))
        added = (tf.adjoint(Sx @ h) @ local.group.basis().T).T if local.dim else np.zeros((0, 6))
        basis = _orth(np.vstack([span[parent], added]), scale)
        sample[node] = Sx @ h @ local.rep
        span[node] = basis
        k = basis.shape[0]
        parts = _path_parts(net, placed, node)
        out[node] = Freedom(k, f"{k} degrees of freedom, not a single motion group: " + "; then ".join(parts), basis)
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


def _by_linearisation(net: Network, placed: Placed, comp: int, scale: float) -> dict[int, Freedom]:
    """DOF from the null space of the linearised link constraints of one component."""
    nodes = [n for n, c in placed.component.items() if c == comp and n != WORLD]
    col = {n: 6 * i for i, n in enumerate(nodes)}
    cells: dict[int, int] = {}
    ncols = 6 * len(nodes)
    blocks: list[tuple[int, int, np.ndarray, np.ndarray, np.ndarray | None, int]] = []
    for link in net.links.values():
        if placed.component.get(link.a) != comp:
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
    if J.shape[0]:
        _, s, vt = np.linalg.svd(J)
        k = int(np.sum(s > _RANK_RTOL * max(1.0, s[0])))
        null = vt[k:].T
    else:
        null = np.eye(ncols)
    out: dict[int, Freedom] = {}
    for n in nodes:
        sub = null[col[n]:col[n] + 6, :].T
        basis = _orth(sub, scale)
        d = basis.shape[0]
        out[n] = Freedom(d, describe_twists(basis) if d else "none: fully determined", basis)
    return out


def _projector(basis: np.ndarray, scale: float) -> np.ndarray:
    """Projector onto span(basis) in the scaled metric, acting on unscaled twists."""
    if basis.shape[0] == 0:
        return np.zeros((6, 6))
    S = np.diag([1 / scale] * 3 + [1.0] * 3)
    Bs = (S @ basis.T)
    q, _ = np.linalg.qr(Bs)
    return np.linalg.inv(S) @ q @ q.T @ S


def describe_twists(basis: np.ndarray) -> str:
    """Words for a span of world twists (v, w), rows."""
    k = basis.shape[0]
    if k == 0:
        return "none: fully determined"
    if k == 6:
        return "free: any position"
    w = basis[:, 3:]
    rot = int(np.linalg.matrix_rank(w, tol=1e-8)) if w.size else 0
    words = []
    if rot == 0:
        words.append(f"translation in {k} direction{'s' if k > 1 else ''}")
    else:
        words.append(f"{k} degrees of freedom ({rot} rotational)")
    return ", ".join(words)
