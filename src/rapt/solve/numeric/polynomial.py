"""A group's closure as polynomial equations, for complete enumeration (`homotopy`).

Each unknown root is placed from a neighbour already placed (a settled body, or a root
placed before it) through the coset of their link in the reduced network: its pose is
the neighbour's times a member of that coset, written polynomially in the subgroup's
parameters (a rotation by (c, s) with c^2 + s^2 = 1, a sphere's or a free body's by a
unit quaternion, translations linearly). A root with no such link is a free pose (a unit
quaternion and a translation). The equations are every statement of the group, with
those unit constraints; each statement's residual is a polynomial of degree at most two
in the entries of its two poses (every relation of `rapt.relations` is one), recovered
exactly from its own batched formula at 1 + 24 + 300 points and checked at a random one.

`formulate(group, links)` -> `Formulation` or None (a screw, an action or a carried body
in the group: no polynomial form here).
"""
from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from rapt.algebra import Coset, SubgroupKind
from rapt.records import record
from rapt.solve.jacobians import Linear
from rapt.solve.numeric.grouping import Group

__all__ = ["Formulation", "formulate", "Placing"]

K = SubgroupKind
# the rotation a kind's members have, and their translation directions' count
_ROT = {K.E: 0, K.TU: 0, K.TP: 0, K.T: 0, K.R: 1, K.C: 1, K.G: 1, K.X: 1, K.S: 3, K.D: 3}
_TRANS = {K.E: 0, K.TU: 1, K.TP: 2, K.T: 3, K.R: 0, K.C: 1, K.G: 2, K.X: 3, K.S: 0, K.D: 3}


@record(frozen=True)
class Placing:
    """How root `col` is placed: from `parent` (a column, or -1 with `parent_pose` fixed)
    through the coset `coset` (None: a free pose), its parameters from `start` on."""

    col: int
    parent: int
    parent_pose: np.ndarray | None
    coset: Coset | None
    start: int


def _plane(u: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Two unit vectors completing the unit `u` to a right-handed frame (any pair for a
    `u` that is not a direction: a subgroup whose direction is not defined)."""
    e = np.array([1.0, 0.0, 0.0]) if abs(u[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    a = np.cross(u, e)
    n = float(np.linalg.norm(a))
    if not n > 1e-12:
        return np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0])
    a /= n
    return a, np.cross(u, a)


def _rot_axis(u: np.ndarray, c: np.ndarray, s: np.ndarray) -> np.ndarray:
    """(p, 3, 3): c I + s [u]x + (1 - c) u u^T, for arrays c, s (p,)."""
    Ux = np.array([[0, -u[2], u[1]], [u[2], 0, -u[0]], [-u[1], u[0], 0]])
    uu = np.outer(u, u)
    R: np.ndarray = c[:, None, None] * np.eye(3) + s[:, None, None] * Ux + (1.0 - c)[:, None, None] * uu
    return R


def _rot_quat(q: np.ndarray) -> np.ndarray:
    """(p, 3, 3) from quaternions (p, 4) (w, x, y, z), homogeneous of degree 2."""
    w, x, y, z = q[:, 0], q[:, 1], q[:, 2], q[:, 3]
    R = np.empty((q.shape[0], 3, 3), dtype=q.dtype)
    R[:, 0, 0] = w * w + x * x - y * y - z * z
    R[:, 0, 1] = 2 * (x * y - w * z)
    R[:, 0, 2] = 2 * (x * z + w * y)
    R[:, 1, 0] = 2 * (x * y + w * z)
    R[:, 1, 1] = w * w - x * x + y * y - z * z
    R[:, 1, 2] = 2 * (y * z - w * x)
    R[:, 2, 0] = 2 * (x * z - w * y)
    R[:, 2, 1] = 2 * (y * z + w * x)
    R[:, 2, 2] = w * w - x * x - y * y + z * z
    return R


@record
class Formulation:
    """The unknowns (n) of a group's closure: how each root is placed, which unknowns are
    unit pairs or quaternions, the statements as quadratic forms in pose entries."""

    placings: list[Placing]
    nvars: int
    units: list[list[int]]              # index lists whose squares sum to 1
    degrees: list[int]                  # per root: the degree of its pose in the unknowns
    forms: list["Form"]
    scale: float                        # L: translation unknowns are counted in units of it

    def poses(self, x: np.ndarray) -> np.ndarray:
        """(p, nroots, 4, 4) complex poses at the unknowns x (p, n)."""
        p = x.shape[0]
        out = np.zeros((p, len(self.placings), 4, 4), dtype=complex)
        out[:, :, 3, 3] = 1.0
        for pl in self.placings:
            M = self._member(pl, x)
            if pl.parent >= 0:
                out[:, pl.col] = out[:, pl.parent] @ M
            elif pl.parent_pose is not None:
                out[:, pl.col] = pl.parent_pose @ M
            else:
                out[:, pl.col] = M
        return out

    def _member(self, pl: Placing, x: np.ndarray) -> np.ndarray:
        p = x.shape[0]
        M = np.zeros((p, 4, 4), dtype=complex)
        M[:, 3, 3] = 1.0
        i = pl.start
        if pl.coset is None:
            M[:, :3, :3] = _rot_quat(x[:, i:i + 4])
            M[:, :3, 3] = self.scale * x[:, i + 4:i + 7]
            return M
        g = pl.coset.group
        u = np.asarray(g.direction, dtype=float)
        c = np.asarray(g.point, dtype=float)
        rot, tr = _ROT[g.kind], _TRANS[g.kind]
        R = np.broadcast_to(np.eye(3, dtype=complex), (p, 3, 3)).copy()
        if rot == 1:
            R = _rot_axis(u, x[:, i], x[:, i + 1])
            i += 2
        elif rot == 3:
            R = _rot_quat(x[:, i:i + 4])
            i += 4
        t = np.zeros((p, 3), dtype=complex)
        if g.kind in (K.R, K.C, K.S):
            t += c - np.einsum("pij,j->pi", R, c)
        dirs = {1: [u], 2: list(_plane(u)), 3: [np.eye(3)[k] for k in range(3)]}.get(tr, [])
        for e in dirs:
            t += self.scale * x[:, i:i + 1] * e
            i += 1
        M[:, :3, :3] = R
        M[:, :3, 3] = t
        out: np.ndarray = M @ pl.coset.rep
        return out


def nparams(coset: Coset | None) -> tuple[int, list[list[int]], int] | None:
    """(count, unit groups relative to the start, degree) of a coset's parameters; None
    when its kind has no polynomial form here (screws)."""
    if coset is None:
        return 7, [[0, 1, 2, 3]], 2
    k = coset.group.kind
    if k not in _ROT:
        return None
    rot, tr = _ROT[k], _TRANS[k]
    units = [[0, 1]] if rot == 1 else [[0, 1, 2, 3]] if rot == 3 else []
    n = (2 if rot == 1 else 4 if rot == 3 else 0) + tr
    return n, units, (2 if rot == 3 else 1 if n else 0)


def quadratic_form(lin: Linear, ids: Sequence[int], fixed: Sequence[np.ndarray | None]
                   ) -> tuple[np.ndarray, np.ndarray, np.ndarray] | None:
    """The residual of `lin` as c + g.X + X^T H X in X, the 12 upper entries of each of its
    moving poses (24 for two), every other pose held at `fixed`; None when it is not a
    polynomial of degree two (checked at a random point) or has no batched form."""
    b = lin.batch
    if b is None:
        return None
    nm = len(ids)
    nx = 12 * nm
    # the points 0, e_i, 2 e_i, e_i + e_j (i < j), then a random probe
    iu, ju = np.triu_indices(nx, 1)
    npair = iu.size
    X = np.zeros((2 * nx + npair + 2, nx))
    X[1 + np.arange(nx), np.arange(nx)] = 1.0
    X[1 + nx + np.arange(nx), np.arange(nx)] = 2.0
    X[1 + 2 * nx + np.arange(npair), iu] = 1.0
    X[1 + 2 * nx + np.arange(npair), ju] = 1.0
    rng = np.random.default_rng(7)
    probe = rng.normal(size=nx)
    X[-1] = probe

    def poses(X: np.ndarray) -> list[np.ndarray]:
        out: list[np.ndarray] = []
        m = 0
        for f in fixed:
            if f is None:
                P = np.zeros((X.shape[0], 4, 4))
                P[:, :3, :] = X[:, 12 * m:12 * m + 12].reshape(-1, 3, 4)
                P[:, 3, 3] = 1.0
                out.append(P)
                m += 1
            else:
                out.append(np.broadcast_to(f, (X.shape[0], 4, 4)))
        return out

    P = poses(X)
    n = X.shape[0]
    eye = np.broadcast_to(np.eye(4), (n, 4, 4))
    Pa = eye if b.a < 0 else P[b.a]
    Pb = eye if b.b < 0 else P[b.b]
    r = b.jacobian(Pa @ b.Fa, Pb @ b.Fb, np.broadcast_to(b.params, (n, b.params.size)))[0]
    c = r[0]
    lin1 = r[1:nx + 1] - c                       # g_i + H_ii
    dbl = r[nx + 1:2 * nx + 1] - c               # 2 g_i + 4 H_ii
    diag = (dbl - 2.0 * lin1) / 2.0
    g = (lin1 - diag).T
    H = np.zeros((r.shape[1], nx, nx))
    idx = np.arange(nx)
    H[:, idx, idx] = diag.T
    hij = (r[2 * nx + 1:2 * nx + 1 + npair] - c - lin1[iu] - lin1[ju]) / 2.0   # H_ij = H_ji (pairs, m)
    H[:, iu, ju] = hij.T
    H[:, ju, iu] = hij.T
    want = r[-1]
    got = c + g @ probe + np.einsum("mij,i,j->m", H, probe, probe)
    if not np.allclose(got, want, rtol=1e-8, atol=1e-8 * (1.0 + float(np.max(np.abs(want))))):
        return None
    return c, g, H


@record(frozen=True)
class Form:
    """A statement as a quadratic form: the root columns and instance2root of its moving
    keys, and the form's c (m,), g (m, 12 k), H (m, 12 k, 12 k), rows scaled to the system's."""

    cols: tuple[int, ...]
    n2r: tuple[np.ndarray, ...]
    c: np.ndarray
    g: np.ndarray
    H: np.ndarray


def formulate(group: Group, neighbours: dict[int, list[tuple[int, Coset]]], node_pose: dict[int, np.ndarray]
              ) -> Formulation | None:
    """The group's closure (see the module). `neighbours[r]` lists, for a root r of the
    group, (other node, the link's coset of r's pose in the other node's frame);
    `node_pose` gives the pose of every node outside the group that a link reaches."""
    sysm = group.system
    col = {r: i for i, r in enumerate(group.roots)}
    placings: list[Placing] = []
    units: list[list[int]] = []
    degree: dict[int, int] = {}
    nvars = 0
    todo = set(range(len(group.roots)))
    while todo:
        best: tuple[int, int, int, Coset, int] | None = None   # (cost, col, parent column, coset, node)
        for c in sorted(todo):
            for other, coset in neighbours.get(group.roots[c], []):
                oc = col.get(other, -1)
                if oc >= 0 and oc in todo or oc < 0 and other not in node_pose:
                    continue
                info = nparams(coset)
                if info is None:
                    continue
                cost = info[0] + (degree[oc] if oc >= 0 else 0)
                if best is None or cost < best[0]:
                    best = (cost, c, oc, coset, other)
        pose: np.ndarray | None = None
        coset_used: Coset | None = None
        if best is None:
            c, parent = min(todo), -1
        else:
            _, c, parent, coset_used, other = best
            if parent < 0:
                pose = node_pose[other]
        info = nparams(coset_used)   # None: the root is placed free (a pose of its own)
        assert info is not None
        n, us, d = info
        placings.append(Placing(c, parent, pose, coset_used, nvars))
        units.extend([[nvars + u for u in grp] for grp in us])
        degree[c] = d + (degree[parent] if parent >= 0 else 0)
        nvars += n
        todo.discard(c)
    forms: list[Form] = []
    for lin in sysm.lins:
        cols: list[int] = []
        n2rs: list[np.ndarray] = []
        fixed: list[np.ndarray | None] = []
        for k in lin.keys:
            if k in sysm.inst:
                cc, n2r = sysm.inst[k]
                cols.append(cc)
                n2rs.append(np.eye(4) if n2r is None else n2r)
                fixed.append(None)
            else:
                fixed.append(sysm.fixed[k])
        if not cols:
            continue
        q = quadratic_form(lin, cols, fixed)
        if q is None:
            return None
        c0, g, H = q
        scale = np.where(lin.length_rows, 1.0 / sysm.L, 1.0)
        forms.append(Form(tuple(cols), tuple(n2rs), c0 * scale, g * scale[:, None], H * scale[:, None, None]))
    return Formulation(placings, nvars, units, [degree[i] for i in range(len(group.roots))], forms, sysm.L)
