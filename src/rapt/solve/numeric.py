"""The numeric back end: what the reduction leaves, solved on SE(3).

Unknowns are the unsettled component roots: every body instance the reduction
folded into a root follows it rigidly (instance = root @ instance2root), and
instances of settled components are fixed values. Residuals are the program's
statements as written (`statement_terms`), orientation signs kept, with the
analytic derivatives of `rapt.solve.jacobians`.

The solver is a damped Gauss-Newton (Levenberg-Marquardt) on the manifold: each
iteration linearises at the current poses in spatial exponential coordinates
x = (v / L, w) (P -> exp(x^) P, L the task's length scale; length residuals are
divided by L), solves the damped normal equations (dense for small systems,
sparse LU for large ones) and moves every root along the exponential. It runs
to rounding level; a solution is accepted when every residual of the system is
below 1e-10 (length residuals relative to max(1, L)).

Independent groups of unknowns (connected through statements) are solved
separately. Per group, the remaining freedom is the null space of the Jacobian
at the solution (SVD, relative rank tolerance 1e-8): a body's DOF is the rank of
the null space restricted to its six coordinates, and that restriction is the
basis of its motions (world twists). A group with no freedom left is restarted
from other starts (half turns, random orientations) to find its discrete
branches, deduplicated; branches are ordered by their distance to the reference
(the identity in situation 0, the previous situation's pose later) and the
nearest is the default, `SolveOptions.branch` picks another.

When no start reaches zero, or a statement between settled bodies does not hold,
the conflict is diagnosed on the statements themselves: every body instance of
the group becomes an unknown and deletion filtering (in chunks, far statements
first) keeps a minimal set of statement lines that cannot hold together; the
error names them and the size of the least-squares violation.
"""
from __future__ import annotations

import itertools
import math
from dataclasses import dataclass, field, replace
from typing import Iterable

import numpy as np
import scipy.sparse as sp
from scipy.sparse.linalg import spsolve

from rapt.algebra import transforms as tf
from rapt.diagnostics import Code, Diagnostics, Severity, Span
from rapt.model import Model
from rapt.network.graph import WORLD, Network
from rapt.reduce import Reduction
from rapt.solve.blas import single_threaded
from rapt.solve.check import Key, Term, statement_terms
from rapt.solve.freedom import describe_twists
from rapt.solve.jacobians import Linear, linearize
from rapt.solve.result import Method, SituationResult, Solution

ACCEPT_TOL = 1e-10        # max |residual|: rad, or mm / max(1, L)
FIXED_TOL = 1e-7          # statements among settled bodies: the symbolic stage's own check
RANK_RTOL = 1e-8          # singular values below this (relative) span the null space
BLOCK_TOL = 1e-6          # a body's share of the null space
SAME_BRANCH = 1e-6        # two solutions closer than this (mm / L, rad) are one
MAX_BRANCHES = 64
_DENSE_MAX = 400          # columns up to which the normal equations are solved densely

Matrix = "np.ndarray | sp.csr_matrix"


# ---------------------------------------------------------------- the least-squares system
class System:
    """Statements over unknown poses ("roots"); an instance follows a root rigidly or is fixed."""

    def __init__(self, lins: list[Linear], inst: dict[Key, tuple[int, np.ndarray | None]],
                 fixed: dict[Key, np.ndarray], nroots: int, L: float):
        self.lins = lins
        self.inst = inst
        self.fixed = fixed
        self.nroots = nroots
        self.L = L
        self.ncols = 6 * nroots
        rows: list[np.ndarray] = []
        cols: list[np.ndarray] = []
        scales: list[np.ndarray] = []
        self._slots: list[list[int]] = []
        offsets: list[int] = []
        r0 = 0
        colscale = np.r_[np.full(3, L), np.ones(3)]
        self._colscale = colscale
        for lin in lins:
            m = lin.length_rows.size
            offsets.append(r0)
            scales.append(np.where(lin.length_rows, 1.0 / L, 1.0))
            slots = []
            for k in lin.keys:
                c = inst[k][0] if k in inst else -1
                slots.append(c)
                if c >= 0:
                    rows.append(np.repeat(np.arange(r0, r0 + m), 6))
                    cols.append(np.tile(np.arange(6 * c, 6 * c + 6), m))
            self._slots.append(slots)
            r0 += m
        self.nrows = r0
        self._offsets = offsets
        self.dense = self.ncols <= _DENSE_MAX
        self._rows = np.concatenate(rows) if rows else np.zeros(0, dtype=int)
        self._cols = np.concatenate(cols) if cols else np.zeros(0, dtype=int)
        self.rowscale = np.concatenate(scales) if scales else np.zeros(0)
        self.length_rows = np.concatenate([lin.length_rows for lin in lins]) if lins else np.zeros(0, bool)
        self._colscale_all = np.tile(colscale, nroots)

    def poses(self, roots: list[np.ndarray], with_fixed: bool = True) -> dict[Key, np.ndarray]:
        out = dict(self.fixed) if with_fixed else {}
        for k, (c, n2r) in self.inst.items():
            out[k] = roots[c] if n2r is None else roots[c] @ n2r
        return out

    def evaluate(self, roots: list[np.ndarray], jac: bool = True) -> tuple[np.ndarray, Matrix | None]:
        """Scaled residual and (optionally) the scaled Jacobian w.r.t. x = (v / L, w) per root:
        a dense array for small systems, a CSR matrix for large ones."""
        poses = self.poses(roots)
        res: list[np.ndarray] = []
        vals: list[np.ndarray] = []
        Jd = np.zeros((self.nrows, self.ncols)) if (jac and self.dense) else None
        for lin, slots, r0 in zip(self.lins, self._slots, self._offsets):
            r, blocks = lin.evaluate([poses[k] for k in lin.keys])
            res.append(r)
            if jac:
                for c, B in zip(slots, blocks):
                    if c >= 0:
                        if Jd is not None:
                            Jd[r0:r0 + r.size, 6 * c:6 * c + 6] += B
                        else:
                            vals.append(B.ravel())
        r = np.concatenate(res) * self.rowscale if res else np.zeros(0)
        if not jac:
            return r, None
        if Jd is not None:
            Jd *= self.rowscale[:, None]
            Jd *= self._colscale_all[None, :]
            return r, Jd
        if vals:
            v = np.concatenate(vals)
            # scale rows (lengths / L) and columns (v in units of L)
            v = v * self.rowscale[self._rows] * self._colscale[self._cols % 6]
            J = sp.csr_matrix((v, (self._rows, self._cols)), shape=(self.nrows, self.ncols))
        else:
            J = sp.csr_matrix((self.nrows, self.ncols))
        return r, J

    def move(self, roots: list[np.ndarray], dx: np.ndarray) -> list[np.ndarray]:
        out = []
        for i, P in enumerate(roots):
            xi = dx[6 * i:6 * i + 6] * self._colscale
            out.append(_exp(xi) @ P)
        return out


def _exp(xi: np.ndarray) -> np.ndarray:
    """exp of the twist (v, w) as a 4x4 matrix (Rodrigues, series near zero)."""
    v, w = xi[:3], xi[3:]
    th2 = float(w @ w)
    W = np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])
    W2 = W @ W
    if th2 < 1e-12:
        a, b, c = 1.0 - th2 / 6.0, 0.5 - th2 / 24.0, 1.0 / 6.0 - th2 / 120.0
    else:
        th = math.sqrt(th2)
        a = math.sin(th) / th
        b = (1.0 - math.cos(th)) / th2
        c = (th - math.sin(th)) / (th2 * th)
    T = np.eye(4)
    T[:3, :3] += a * W + b * W2
    T[:3, 3] = v + b * (W @ v) + c * (W2 @ v)
    return T


@dataclass
class Fit:
    roots: list[np.ndarray]
    residual: np.ndarray     # scaled
    J: "np.ndarray | sp.csr_matrix | None"
    iterations: int

    @property
    def error(self) -> float:
        return float(np.max(np.abs(self.residual))) if self.residual.size else 0.0

    @property
    def ok(self) -> bool:
        return self.error <= ACCEPT_TOL


def _solve_normal(A, g: np.ndarray, lam: float) -> np.ndarray:  # type: ignore[no-untyped-def]
    n = A.shape[0]
    if not sp.issparse(A) or n <= _DENSE_MAX:
        M = A.toarray() if sp.issparse(A) else A.copy()
        M[np.diag_indices(n)] += lam
        try:
            return np.linalg.solve(M, -g)
        except np.linalg.LinAlgError:
            return np.linalg.lstsq(M, -g, rcond=None)[0]
    M = (A + lam * sp.identity(n, format="csr")).tocsc()
    return np.asarray(spsolve(M, -g, permc_spec="MMD_AT_PLUS_A"))


def levenberg_marquardt(system: System, roots: list[np.ndarray], max_iter: int = 100) -> Fit:
    """Damped Gauss-Newton on SE(3)^n, re-linearised at the current poses each iteration."""
    r, J = system.evaluate(roots)
    cost = float(r @ r)
    if system.ncols == 0 or system.nrows == 0:
        return Fit(roots, r, J, 0)
    mu, nu = 1e-3, 2.0
    it = 0
    stall = 0
    history: list[float] = []
    while it < max_iter:
        if r.size == 0 or float(np.max(np.abs(r))) < 1e-15:
            break
        history.append(cost)
        # stuck away from zero (a local minimum, or crawling along a valley): give up
        if it >= 10 and cost > 0.98 * history[-6] and float(np.max(np.abs(r))) > 1e-6:
            break
        it += 1
        assert J is not None
        if sp.issparse(J):
            Jt = J.T.tocsr()
            A = Jt @ J
            g = Jt @ r
            dmax = float(A.diagonal().max()) if A.nnz else 1.0
        else:
            A = J.T @ J
            g = J.T @ r
            dmax = float(np.max(np.diag(A))) if A.size else 1.0
        lam = mu * max(dmax, 1e-12)
        dx = _solve_normal(A, g, lam)
        if not np.all(np.isfinite(dx)):
            mu *= nu
            nu *= 2.0
            continue
        new = system.move(roots, dx)
        r2, J2 = system.evaluate(new)
        cost2 = float(r2 @ r2)
        pred = float(-g @ dx + lam * (dx @ dx))
        if cost2 < cost:
            rho = (cost - cost2) / pred if pred > 0 else 1.0
            mu *= max(1.0 / 3.0, 1.0 - (2.0 * rho - 1.0) ** 3)
            mu = max(mu, 1e-15)
            nu = 2.0
            small_step = float(np.max(np.abs(dx))) < 1e-15
            gain = cost2 / cost if cost > 0 else 0.0
            roots, r, J, cost = new, r2, J2, cost2
            if small_step:
                break
            # at rounding level: the last accepted step barely helped
            if gain > 0.25 and float(np.max(np.abs(r))) <= ACCEPT_TOL * 1e-2:
                stall += 1
                if stall >= 2:
                    break
        else:
            mu *= nu
            nu *= 2.0
            if mu > 1e14:
                break
    return Fit(roots, r, J, it)


# ---------------------------------------------------------------- freedom
def null_basis(J) -> np.ndarray:  # type: ignore[no-untyped-def]
    """Orthonormal basis (columns) of the null space of J (scaled coordinates)."""
    Jd = J.toarray() if sp.issparse(J) else np.asarray(J)
    n = Jd.shape[1]
    if n == 0:
        return np.zeros((0, 0))
    if Jd.shape[0] == 0:
        return np.eye(n)
    if Jd.shape[0] > n:
        Jd = np.linalg.qr(Jd, mode="r")
    _, s, vt = np.linalg.svd(Jd, full_matrices=True)
    rank = int(np.sum(s > RANK_RTOL * max(1.0, float(s[0])))) if s.size else 0
    return vt[rank:].T


def root_freedom(N: np.ndarray, i: int, L: float) -> np.ndarray:
    """World twists (rows, v in mm) spanning root i's share of the null space."""
    sub = N[6 * i:6 * i + 6, :]
    if sub.size == 0:
        return np.zeros((0, 6))
    u, s, _ = np.linalg.svd(sub, full_matrices=False)
    k = int(np.sum(s > BLOCK_TOL))
    basis = u[:, :k].T.copy()
    basis[:, :3] *= L
    return basis


# ---------------------------------------------------------------- problem set-up
@dataclass
class Group:
    """Unknown roots connected through statements, with their system."""

    roots: list[int]               # network nodes
    seeds: list[np.ndarray]
    system: System
    keys: list[Key]                # instances that follow these roots
    settled: set[Key] = field(default_factory=set)   # placed by the symbolic stage, free to move


def _groups(model: Model, net: Network, red: Reduction, solution: Solution, unsettled: set[int],
            terms: list[Term], L: float
            ) -> tuple[list[Group], dict[Key, np.ndarray], list[Term]]:
    root_of = {key: red.root(n) for key, n in net.node_of.items()}
    unknown = {r for r, _ in root_of.values() if r != WORLD and r in unsettled}
    # a settled body that can still move and shares a statement with an unknown one moves with
    # it: it joins the unknowns (keeping its symbolic pose as the start), and so on outward
    members: dict[int, list[Key]] = {}
    for key, (r, _) in root_of.items():
        members.setdefault(r, []).append(key)
    terms_of_key: dict[Key, list[Term]] = {}
    for t in terms:
        for k in t.keys:
            terms_of_key.setdefault(k, []).append(t)
    todo = list(unknown)
    promoted: set[int] = set()
    while todo:
        r = todo.pop()
        for key in members.get(r, ()):
            for t in terms_of_key.get(key, ()):
                for k in t.keys:
                    r2 = root_of[k][0]
                    if r2 != WORLD and r2 not in unknown and solution.dof(*k) > 0:
                        unknown.add(r2)
                        promoted.add(r2)
                        todo.append(r2)
    inst_root: dict[Key, tuple[int, np.ndarray | None]] = {}
    fixed: dict[Key, np.ndarray] = {}
    for key, (r, n2r) in root_of.items():
        if r in unknown:
            inst_root[key] = (r, n2r)
        else:
            fixed[key] = solution.pose(*key)
    # union the roots that share a statement
    parent: dict[int, int] = {r: r for r, _ in inst_root.values()}

    def find(x: int) -> int:
        while parent[x] != x:
            parent[x] = parent[parent[x]]
            x = parent[x]
        return x

    active: list[Term] = []
    fixed_terms: list[Term] = []
    for t in terms:
        rs = [inst_root[k][0] for k in t.keys if k in inst_root]
        if not rs:
            fixed_terms.append(t)
            continue
        active.append(t)
        for x in rs[1:]:
            a, b = find(rs[0]), find(x)
            if a != b:
                parent[a] = b
    by_group: dict[int, list[int]] = {}
    for r in sorted(parent):
        by_group.setdefault(find(r), []).append(r)
    terms_of: dict[int, list[Term]] = {}
    for t in active:
        g = find(next(inst_root[k][0] for k in t.keys if k in inst_root))
        terms_of.setdefault(g, []).append(t)
    poses_now = {k: solution.pose(*k) for k in net.node_of}
    groups: list[Group] = []
    for g, roots in sorted(by_group.items()):
        col = {r: i for i, r in enumerate(roots)}
        inst = {k: (col[r], n2r) for k, (r, n2r) in inst_root.items() if r in col}
        gterms = terms_of.get(g, [])
        lins = linearize(model, gterms, poses_now)
        need = {k for t in gterms for k in t.keys if k not in inst}
        system = System(lins, inst, {k: fixed[k] for k in need}, len(roots), L)
        seeds = [solution.pose(net.nodes[r].body, net.nodes[r].situation) for r in roots]
        groups.append(Group(roots, seeds, system, list(inst), {k for k in inst if root_of[k][0] in promoted}))
    return groups, fixed, fixed_terms


# ---------------------------------------------------------------- starts and branches
def _starts(seeds: list[np.ndarray], L: float, count: int, rng: np.random.Generator
            ) -> Iterable[list[np.ndarray]]:
    """Other starting poses: each body turned half a turn about one of its axes (the flips that
    lead to wrong-side local minima), then every body at a random orientation."""
    flips = [(i, a) for i in range(len(seeds)) for a in range(3)]
    if len(flips) > count // 2 and len(seeds) > 1:
        flips = [flips[int(j)] for j in sorted(rng.choice(len(flips), size=max(1, count // 2), replace=False))]
    for i, axis in flips:
        if count <= 0:
            return
        count -= 1
        out = list(seeds)
        P = seeds[i]
        out[i] = tf.rotation(P[:3, axis], math.pi, P[:3, 3]) @ P
        yield out
    while count > 0:
        count -= 1
        out = []
        for P in seeds:
            q = rng.normal(size=4)
            q /= np.linalg.norm(q)
            w = 2.0 * math.acos(min(1.0, abs(q[0]))) * (q[1:] / max(float(np.linalg.norm(q[1:])), 1e-300))
            T = tf.exp(np.r_[np.zeros(3), w])
            c = P[:3, 3]
            shift = tf.translation(c + rng.normal(0.0, 0.3 * L, 3))
            out.append(shift @ T @ tf.translation(-c) @ P)
        yield out


def _multistart(system: System, seeds: list[np.ndarray], count: int, rng: np.random.Generator,
                max_iter: int = 80) -> Fit:
    best = levenberg_marquardt(system, list(seeds), max_iter=max_iter)
    if best.ok:
        return best
    for st in _starts(seeds, system.L, count, rng):
        f = levenberg_marquardt(system, st, max_iter=max_iter)
        if f.error < best.error:
            best = f
        if best.ok:
            break
    return best


def _subsystem(group: Group, unknown: list[int], lins: list[Linear], roots: list[np.ndarray]) -> System:
    """The group's statements `lins` over the roots `unknown` (indices), the others held at `roots`."""
    col = {c: i for i, c in enumerate(unknown)}
    inst: dict[Key, tuple[int, np.ndarray | None]] = {}
    fixed: dict[Key, np.ndarray] = {}
    need = {k for lin in lins for k in lin.keys}
    for k in need:
        if k in group.system.inst:
            c, n2r = group.system.inst[k]
            if c in col:
                inst[k] = (col[c], n2r)
            else:
                fixed[k] = roots[c] if n2r is None else roots[c] @ n2r
        else:
            fixed[k] = group.system.fixed[k]
    return System(lins, inst, fixed, len(unknown), group.system.L)


def _near(c: int, within: set[int], neighbours, depth: int) -> set[int]:  # type: ignore[no-untyped-def]
    """Roots of `within` at most `depth` statements away from c."""
    seen = {c}
    frontier = [c]
    for _ in range(depth):
        nxt = []
        for x in frontier:
            for y in neighbours(x):
                if y in within and y not in seen:
                    seen.add(y)
                    nxt.append(y)
        frontier = nxt
    return seen


def _incremental(group: Group, rng: np.random.Generator, starts: int) -> list[np.ndarray]:
    """Place the roots one at a time, outward from the settled bodies: each new root against the
    statements that tie it to what is placed (multistart on its own six coordinates), and the
    whole placed set together when a loop closes and the new root alone cannot satisfy it."""
    sysm = group.system
    n = len(group.roots)
    roots_of: list[list[int]] = []
    touches: dict[int, list[int]] = {i: [] for i in range(n)}
    anchored: set[int] = set()
    for j, lin in enumerate(sysm.lins):
        cs = sorted({sysm.inst[k][0] for k in lin.keys if k in sysm.inst})
        roots_of.append(cs)
        for c in cs:
            touches[c].append(j)
        if len(cs) < len(set(lin.keys)) or lin.term.relation is not None and len(lin.keys) == 1:
            anchored.update(cs)           # tied to a settled body, or to the world
    placed: set[int] = set()
    order: list[int] = []
    current = list(group.seeds)

    def neighbours(c: int) -> set[int]:
        return {d for j in touches[c] for d in roots_of[j] if d != c}

    while len(order) < n:
        frontier = [c for c in range(n) if c not in placed and (c in anchored or neighbours(c) & placed)]
        if not frontier:
            frontier = [max((c for c in range(n) if c not in placed), key=lambda c: len(touches[c]))]
        # the most constrained first: most statements into what is placed
        c = max(frontier, key=lambda c: (sum(1 for j in touches[c] if set(roots_of[j]) <= placed | {c}), -c))
        placed.add(c)
        order.append(c)
        lins = [sysm.lins[j] for j in touches[c] if set(roots_of[j]) <= placed]
        if not lins:
            continue
        one = _subsystem(group, [c], lins, current)
        best = _multistart(one, [current[c]], starts, rng, max_iter=60)
        current[c] = best.roots[0]
        # a loop closes that the new root alone cannot: move the placed roots near it too,
        # widening the neighbourhood until the statements among the placed ones hold
        depth = 1
        while not best.ok and len(placed) > 1:
            ids = _near(c, placed, neighbours, depth)
            order_ids = sorted(ids)
            lins = [sysm.lins[j] for j in range(len(sysm.lins))
                    if set(roots_of[j]) <= placed and set(roots_of[j]) & ids]
            joint = _subsystem(group, order_ids, lins, current)
            seeds_j = [current[i] for i in order_ids]
            best = levenberg_marquardt(joint, seeds_j, max_iter=100)
            if not best.ok:
                # the new root turned about (the others where they are), then everything shaken
                at = order_ids.index(c)
                for st in _starts([current[c]], sysm.L, starts, rng):
                    trial = list(seeds_j)
                    trial[at] = st[0]
                    f = levenberg_marquardt(joint, trial, max_iter=60)
                    if f.error < best.error:
                        best = f
                    if best.ok:
                        break
            if not best.ok:
                f = _multistart(joint, seeds_j, starts, rng, max_iter=60)
                if f.error < best.error:
                    best = f
            if best.ok or len(ids) == len(placed):
                for i, P in zip(order_ids, best.roots):
                    current[i] = P
                break
            depth *= 2
    return current


def _distance(a: dict[Key, np.ndarray], b: dict[Key, np.ndarray], keys: list[Key], L: float) -> float:
    d = 0.0
    for k in keys:
        lin, ang = tf.distance(a[k], b[k])
        d = max(d, lin / L, ang)
    return d


def _reference_distance(poses: dict[Key, np.ndarray], keys: list[Key], others: dict[Key, np.ndarray],
                        L: float) -> float:
    """How far a branch is from its references: the identity in situation 0, the previous
    situation's pose of the same body later."""
    eye = np.eye(4)
    total = 0.0
    for (b, s) in keys:
        ref = eye if s == 0 else poses.get((b, s - 1), others.get((b, s - 1), eye))
        lin, ang = tf.distance(poses[(b, s)], ref)
        total += lin / L + ang
    return total


@dataclass
class Branch:
    fit: Fit
    poses: dict[Key, np.ndarray]
    distance: float = 0.0


def _solve_group(group: Group, starts: int, rng: np.random.Generator) -> tuple[list[Branch], Fit]:
    """Branches found (first the seed's), and the best fit (for a conflict report)."""
    sysm = group.system
    fit = levenberg_marquardt(sysm, list(group.seeds), max_iter=200 if len(group.roots) <= 10 else 40)
    if not fit.ok:
        # far from the seed: build it up body by body
        f = levenberg_marquardt(sysm, _incremental(group, rng, starts), max_iter=200)
        if f.error < fit.error:
            fit = f
    best = fit
    branches: list[Branch] = []
    isolated = False
    if fit.ok:
        branches.append(Branch(fit, sysm.poses(fit.roots, False)))
        isolated = _isolated(fit, sysm, len(group.roots))
    if branches and not isolated:
        return branches, best
    n = starts if branches else 2 * starts
    if len(group.roots) > 30:
        n = min(n, 3)
    for start in _starts(group.seeds if not branches else fit.roots, sysm.L, n, rng):
        f = levenberg_marquardt(sysm, start, max_iter=80)
        if f.error < best.error:
            best = f
        if not f.ok:
            continue
        poses = sysm.poses(f.roots, False)
        if not branches:
            isolated = _isolated(f, sysm, len(group.roots))
        if all(_distance(poses, b.poses, group.keys, sysm.L) > SAME_BRANCH for b in branches):
            branches.append(Branch(f, poses))
        if not isolated:
            break      # a continuum: one member is the answer, no discrete branches to find
    return branches, best


def _isolated(fit: Fit, sysm: System, nroots: int) -> bool:
    if fit.J is None:
        return False
    N = null_basis(fit.J)
    return all(root_freedom(N, i, sysm.L).shape[0] == 0 for i in range(nroots))


# ---------------------------------------------------------------- entry point
def solve_residue(model: Model, net: Network, red: Reduction, solution: Solution, residue, diags: Diagnostics,
                  options) -> Solution:  # type: ignore[no-untyped-def]
    """Solve what the symbolic stage left (`residue`); errors go to `diags`."""
    with single_threaded():
        return _solve_residue(model, net, red, solution, residue, diags, options)


def _solve_residue(model: Model, net: Network, red: Reduction, solution: Solution, residue, diags: Diagnostics,
                   options) -> Solution:  # type: ignore[no-untyped-def]
    from rapt.solve.solver import model_scale

    L = max(1.0, model_scale(model))
    terms = statement_terms(model)
    groups, fixed, fixed_terms = _groups(model, net, red, solution, residue.nodes, terms, L)
    rng = np.random.default_rng(12345)
    starts = int(getattr(options, "starts", 8) or 8)
    results: list[list[Branch]] = []
    failed: list[tuple[Group, Fit]] = []
    for g in groups:
        branches, best = _solve_group(g, starts, rng)
        if not branches:
            failed.append((g, best))
        results.append(branches)

    current = {k: solution.pose(*k) for k in net.node_of}
    for g, branches in zip(groups, results):
        if branches:
            current.update(branches[0].poses)
    for (g, best) in failed:
        current.update(g.system.poses(best.roots, False))

    # statements among settled bodies only: the symbolic placement must already satisfy them
    bad_fixed = [t for t in fixed_terms if _term_size(t, current, L) > FIXED_TOL]
    if failed or bad_fixed:
        bad = [t for t in bad_fixed]
        for g, best in failed:
            bad.extend(lin.term for lin in g.system.lins)
        _report_conflict(model, terms, bad, current, solution, diags, L)
        return solution

    # order each group's branches by distance to the reference
    for g, branches in zip(groups, results):
        for b in branches:
            b.distance = _reference_distance(b.poses, g.keys, current, L)
        branches.sort(key=lambda b: b.distance)
    multi = [i for i, bs in enumerate(results) if len(bs) > 1]
    combos = _combinations([results[i] for i in multi])
    nb = max(1, len(combos))
    pick = 0
    if options is not None and getattr(options, "branch", None) is not None:
        k = options.branch
        if not 0 <= k < nb:
            diags.error(Code.BAD_BRANCH, None,
                        message=f"--branch {k}: there {'is' if nb == 1 else 'are'} {nb} "
                                f"branch{'' if nb == 1 else 'es'} (0..{nb - 1})")
            return solution
        pick = k
    choice = {i: 0 for i in range(len(groups))}
    if combos:
        for i, j in zip(multi, combos[pick]):
            choice[i] = j

    poses: dict[Key, np.ndarray] = {}
    freedom: dict[Key, np.ndarray] = {}
    settled: set[Key] = set()
    for i, g in enumerate(groups):
        settled |= g.settled
        br = results[i][choice[i]]
        poses.update(br.poses)
        if br.fit.J is not None and g.system.ncols:
            N = null_basis(br.fit.J)
            per_root = [root_freedom(N, c, L) for c in range(len(g.roots))]
        else:
            per_root = [np.zeros((0, 6))] * len(g.roots)
        for k, (c, _) in g.system.inst.items():
            freedom[k] = per_root[c]
    return _rebuild(solution, poses, freedom, settled, nb, pick, L)


def _term_size(t: Term, poses: dict[Key, np.ndarray], L: float) -> float:
    r = t.residual(poses)
    return float(np.max(np.abs(r))) / L if r.size else 0.0


def _combinations(lists: list[list[Branch]]) -> list[tuple[int, ...]]:
    """Choices of one branch per group, nearest first (at most MAX_BRANCHES)."""
    if not lists:
        return []
    limited = [list(range(len(bs))) for bs in lists]
    while math.prod(len(x) for x in limited) > 4096:
        i = max(range(len(limited)), key=lambda j: len(limited[j]))
        limited[i] = limited[i][:-1]
    combos = list(itertools.product(*limited))
    combos.sort(key=lambda c: sum(lists[g][j].distance for g, j in enumerate(c)))
    return combos[:MAX_BRANCHES]


def _rebuild(solution: Solution, poses: dict[Key, np.ndarray], freedom: dict[Key, np.ndarray],
             settled: set[Key], nbranches: int, branch: int, L: float) -> Solution:
    situations = []
    for s in solution.situations:
        bodies = {}
        for name, p in s.bodies.items():
            key = (name, s.index)
            if key in poses:
                basis = freedom[key]
                dof = int(basis.shape[0])
                if key in settled:
                    lin, ang = tf.distance(p.pose, poses[key])
                    if lin <= 1e-10 * L and ang <= 1e-10:
                        # the symbolic placement stands; only its freedom may have changed
                        bodies[name] = p if dof == p.dof else replace(
                            p, dof=dof, freedom=describe_twists(basis), twists=basis)
                        continue
                bodies[name] = replace(p, pose=poses[key], dof=dof, method=Method.NUMERIC,
                                       freedom=describe_twists(basis), twists=basis)
            elif p.method is Method.UNRESOLVED:
                bodies[name] = replace(p, method=Method.SYMBOLIC)
            else:
                bodies[name] = p
        situations.append(SituationResult(s.index, s.name, bodies))
    return Solution(situations, [], solution.explanations, nbranches, branch)


# ---------------------------------------------------------------- conflicts
def _report_conflict(model: Model, terms: list[Term], bad: list[Term], poses: dict[Key, np.ndarray],
                     solution: Solution, diags: Diagnostics, L: float) -> None:
    """Deletion filtering over the statements of the instances the bad terms reach."""
    # the instances connected to the bad statements through statements
    adj: dict[Key, set[int]] = {}
    for i, t in enumerate(terms):
        for k in t.keys:
            adj.setdefault(k, set()).add(i)
    dist: dict[Key, int] = {}
    frontier = [k for t in bad for k in t.keys]
    for k in frontier:
        dist[k] = 0
    while frontier:
        nxt = []
        for k in frontier:
            for i in adj.get(k, ()):
                for k2 in terms[i].keys:
                    if k2 not in dist:
                        dist[k2] = dist[k] + 1
                        nxt.append(k2)
        frontier = nxt
    keys = sorted(dist, key=lambda k: (k[1], k[0]))
    col = {k: i for i, k in enumerate(keys)}
    inst = {k: (col[k], None) for k in keys}
    involved = [t for t in terms if any(k in dist for k in t.keys)]
    lins_all = linearize(model, involved, poses)
    # statements (by line), far from the bad ones first
    by_line: dict[int, list[int]] = {}
    for i, t in enumerate(involved):
        by_line.setdefault(t.line, []).append(i)
    far = {line: min(min(dist.get(k, 0) for k in involved[i].keys) for i in idx) for line, idx in by_line.items()}
    order = sorted(by_line, key=lambda line: (-far[line], line))
    start = [poses[k] for k in keys]
    seeds = [solution.pose(*k) for k in keys]
    state = {"warm": start}

    def fit_of(lines: list[int]) -> Fit:
        lins = [lins_all[i] for line in lines for i in by_line[line]]
        system = System(lins, inst, {}, len(keys), L)
        f = levenberg_marquardt(system, list(state["warm"]), max_iter=100)
        if not f.ok:
            f2 = levenberg_marquardt(system, list(seeds), max_iter=100)
            if f2.error < f.error:
                f = f2
        return f

    def consistent(lines: list[int]) -> bool:
        return fit_of(lines).ok

    needed: list[int] = []
    work = list(order)
    size = max(1, len(work) // 2)
    while work:
        chunk, rest = work[:size], work[size:]
        if not consistent(needed + rest):
            work = rest                      # the chunk is not needed for the conflict
        elif size == 1:
            needed.append(chunk[0])
            work = rest
        else:
            size = max(1, size // 2)
    needed.sort()
    final = fit_of(needed) if needed else fit_of(order)
    # the largest violation at the least-squares compromise, in raw units
    lins = [lins_all[i] for line in (needed or order) for i in by_line[line]]
    system = System(lins, inst, {}, len(keys), L)
    raw = final.residual / np.where(system.length_rows, 1.0 / L, 1.0) if final.residual.size else final.residual
    size_txt = "?"
    if raw.size:
        j = int(np.argmax(np.abs(raw)))
        unit = "mm" if system.length_rows[j] else "rad"
        row = 0
        where = None
        for lin in lins:
            m = lin.length_rows.size
            if row <= j < row + m:
                where = lin.term
                break
            row += m
        size_txt = f"{abs(raw[j]):.3g} {unit}" + (f" at line {where.line}" if where is not None else "")
    first_terms = {line: involved[by_line[line][0]] for line in (needed or order)}
    lines = needed or order
    spans = [(first_terms[line].text, Span.at(line, first_terms[line].column)) for line in lines]
    notes = tuple((f"involved: {text}", span) for text, span in spans[1:])
    diags.report(Severity.ERROR, Code.INCONSISTENT, spans[0][1] if spans else None, notes=notes,
                 message=f"no position satisfies them all (least violation {size_txt}); "
                         f"statements on lines {', '.join(str(x) for x in lines)}")
