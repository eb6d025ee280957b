"""The numeric back end: what the reduction leaves, solved on SE(3).

Unknowns are the unsettled component roots (6 local coordinates each: the pose
is exp(x) @ seed, x = (v / L, w) with L the task's length scale); every body
instance folded into a root by the reduction follows it rigidly, and settled
roots are fixed values. Residuals are the program's statements as written
(`statement_terms`), with orientation signs kept. scipy's least_squares with a
sparse Jacobian pattern; multistart from the symbolic seeds finds the discrete
branches; deletion filtering names a small conflicting set when no start
reaches zero.
"""
from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
from scipy.optimize import least_squares
from scipy.sparse import lil_matrix

from rapt.algebra import transforms as tf
from rapt.diagnostics import Code, Diagnostics, Severity, Span
from rapt.model import Model
from rapt.network.graph import WORLD, Network
from rapt.reduce import Reduction
from rapt.solve.check import Key, Term, statement_terms
from rapt.solve.freedom import describe_twists
from rapt.solve.result import Method, Placement, SituationResult, Solution

_RESIDUAL_TOL = 1e-9      # relative to the length scale
_RANK_RTOL = 1e-7


@dataclass
class Problem:
    roots: list[int]                       # unknown nodes, in column order
    inst: dict[Key, tuple[int, np.ndarray]]  # instance -> (root, instance2root)
    fixed: dict[Key, np.ndarray]           # instances whose pose is settled
    terms: list[Term]
    scale: float

    def poses(self, x: np.ndarray, seeds: dict[int, np.ndarray]) -> dict[Key, np.ndarray]:
        root_pose = {}
        for i, r in enumerate(self.roots):
            xi = x[6 * i:6 * i + 6].copy()
            xi[:3] *= self.scale
            root_pose[r] = tf.exp(xi) @ seeds[r]
        out = dict(self.fixed)
        for key, (r, n2r) in self.inst.items():
            out[key] = root_pose[r] @ n2r
        return out

    def weights(self, res: np.ndarray) -> np.ndarray:
        return res / self.scale


def _problem(model: Model, net: Network, red: Reduction, solution: Solution, unsettled: set[int],
             component_of: dict[int, int], scale: float) -> Problem:
    roots: list[int] = []
    inst: dict[Key, tuple[int, np.ndarray]] = {}
    fixed: dict[Key, np.ndarray] = {}
    seen: set[int] = set()
    for key, n in net.node_of.items():
        r, n2r = red.root(n)
        if r != WORLD and component_of[r] in unsettled:
            if r not in seen:
                seen.add(r)
                roots.append(r)
            inst[key] = (r, np.eye(4) if n2r is None else n2r)
        else:
            fixed[key] = solution.pose(*key)
    terms = [t for t in statement_terms(model) if any(k in inst for k in t.keys)]
    return Problem(roots, inst, fixed, terms, scale)


def _solve(problem: Problem, seeds: dict[int, np.ndarray], x0: np.ndarray):  # -> (x, max residual)
    col_of = {r: 6 * i for i, r in enumerate(problem.roots)}
    sizes = [t.residual(problem.poses(x0, seeds)).size for t in problem.terms]
    nrows = sum(sizes)
    pattern = lil_matrix((max(nrows, 1), len(x0)), dtype=int)
    row = 0
    for t, sz in zip(problem.terms, sizes):
        for k in t.keys:
            if k in problem.inst:
                c = col_of[problem.inst[k][0]]
                pattern[row:row + sz, c:c + 6] = 1
        row += sz

    def fun(x: np.ndarray) -> np.ndarray:
        poses = problem.poses(x, seeds)
        parts = [t.residual(poses) for t in problem.terms]
        out = np.concatenate(parts) if parts else np.zeros(1)
        return out / problem.scale if out.size else np.zeros(1)

    if nrows == 0:
        return x0, 0.0, fun
    sol = least_squares(fun, x0, jac_sparsity=pattern, method="trf", x_scale="jac",
                        xtol=1e-12, ftol=1e-12, gtol=1e-12, max_nfev=100 + 20 * len(x0))
    x = sol.x
    if float(np.max(np.abs(sol.fun))) < 1e-5:
        # polish: Gauss-Newton with central differences, to the last digits
        sol = least_squares(fun, x, jac_sparsity=pattern, jac="3-point", method="trf",
                            xtol=1e-15, ftol=1e-15, gtol=1e-15, max_nfev=20)
    return sol.x, float(np.max(np.abs(fun(sol.x)))) if nrows else 0.0, fun


def _null_space_dof(fun, x: np.ndarray, problem: Problem) -> dict[int, np.ndarray]:  # root -> twist basis
    n = len(x)
    f0 = fun(x)
    J = np.zeros((f0.size, n))
    h = 1e-7
    for j in range(n):
        e = np.zeros(n)
        e[j] = h
        J[:, j] = (fun(x + e) - fun(x - e)) / (2 * h)
    if J.size:
        _, s, vt = np.linalg.svd(J)
        k = int(np.sum(s > _RANK_RTOL * max(1.0, s[0] if s.size else 1.0)))
        null = vt[k:].T
    else:
        null = np.eye(n)
    out = {}
    for i, r in enumerate(problem.roots):
        sub = null[6 * i:6 * i + 6, :]
        if sub.size == 0:
            out[r] = np.zeros((0, 6))
            continue
        u, s, vt = np.linalg.svd(sub.T, full_matrices=False)
        kk = int(np.sum(s > 1e-6))
        basis = vt[:kk].copy()
        basis[:, :3] *= problem.scale
        out[r] = basis
    return out


def _distance(a: dict[Key, np.ndarray], b: dict[Key, np.ndarray], keys: list[Key], scale: float) -> float:
    d = 0.0
    for k in keys:
        lin, ang = tf.distance(a[k], b[k])
        d = max(d, lin / scale, ang)
    return d


def solve_residue(model: Model, net: Network, red: Reduction, solution: Solution, residue, diags: Diagnostics,
                  options) -> Solution:  # type: ignore[no-untyped-def]
    from rapt.solve.placement import Placed  # noqa: F401  (kept for type readers)
    from rapt.solve.solver import model_scale

    scale = model_scale(model)
    component_of = residue.component_of
    problem = _problem(model, net, red, solution, residue.nodes, component_of, scale)
    seeds = {r: solution.pose(net.nodes[r].body, net.nodes[r].situation) for r in problem.roots}
    n = 6 * len(problem.roots)
    rng = np.random.default_rng(12345)
    keys = list(problem.inst)
    found: list[tuple[np.ndarray, dict[Key, np.ndarray]]] = []
    best = np.inf

    def attempt(x0: np.ndarray):  # type: ignore[no-untyped-def]
        nonlocal best
        x, err, f = _solve(problem, seeds, x0)
        best = min(best, err)
        if err <= _RESIDUAL_TOL * 10:
            poses = problem.poses(x, seeds)
            if all(_distance(poses, p, keys, scale) > 1e-6 for _, p in found):
                found.append((x, poses))
        return f

    fun = attempt(np.zeros(n))
    starts = options_starts(options)
    # more starts when the first failed (to find any solution) or when the solution is
    # isolated (to find the other discrete branches); a continuum needs no more
    isolated = False
    if found:
        isolated = all(b.shape[0] == 0 for b in _null_space_dof(fun, found[0][0], problem).values())
    if not found or isolated:
        for _ in range(starts - 1):
            attempt(rng.normal(0.0, 0.8, n))
    if not found:
        _report_conflict(model, problem, seeds, diags, best)
        return solution
    assert fun is not None
    x, _ = found[0]
    dof_basis = _null_space_dof(fun, x, problem)
    branches = found if isolated else found[:1]
    reference = {k: (solution.pose(*k)) for k in keys}
    order = sorted(range(len(branches)), key=lambda i: _distance(branches[i][1], _reference(model, reference), keys, scale))
    pick = order[0]
    if options.branch is not None:
        if not 0 <= options.branch < len(branches):
            diags.error(Code.BAD_BRANCH, None, message=f"--branch {options.branch}: there are {len(branches)} branches (0..{len(branches) - 1})")
            return solution
        pick = order[options.branch]
    x, poses = branches[pick]
    if pick != 0:
        dof_basis = _null_space_dof(fun, x, problem)
    return _rebuild(model, net, red, solution, problem, poses, dof_basis, len(branches), order.index(pick))


def options_starts(options) -> int:  # type: ignore[no-untyped-def]
    return getattr(options, "starts", 8)


def _reference(model: Model, seeds: dict[Key, np.ndarray]) -> dict[Key, np.ndarray]:
    return seeds


def _rebuild(model, net, red, solution: Solution, problem: Problem, poses, dof_basis, nbranches: int, branch: int) -> Solution:  # type: ignore[no-untyped-def]
    situations = []
    for s in solution.situations:
        bodies = {}
        for name, p in s.bodies.items():
            key = (name, s.index)
            if key in problem.inst:
                r = problem.inst[key][0]
                basis = dof_basis[r]
                d = basis.shape[0]
                bodies[name] = replace(p, pose=poses[key], dof=d, method=Method.NUMERIC,
                                       freedom=describe_twists(basis), twists=basis)
            elif p.method is Method.UNRESOLVED:
                bodies[name] = replace(p, method=Method.SYMBOLIC)
            else:
                bodies[name] = p
        situations.append(SituationResult(s.index, s.name, bodies))
    return Solution(situations, [], solution.explanations, nbranches, branch)


def _report_conflict(model: Model, problem: Problem, seeds, diags: Diagnostics, err: float) -> None:  # type: ignore[no-untyped-def]
    """Deletion filtering: drop each statement in turn; keep it only if the rest then solves."""
    relation_terms = [t for t in problem.terms if t.relation is not None]
    needed = list(relation_terms)
    others = [t for t in problem.terms if t.relation is None]
    n = 6 * len(problem.roots)
    for t in list(needed):
        trial = [u for u in needed if u is not t]
        sub = replace(problem, terms=trial + others)
        _, e, _ = _solve(sub, seeds, np.zeros(n))
        if e > _RESIDUAL_TOL * 10:
            needed = trial     # still inconsistent without t: t is not needed for the conflict
    lines = ", ".join(str(t.line) for t in sorted(needed, key=lambda t: t.line))
    first = min(needed, key=lambda t: t.line) if needed else None
    span = Span.at(first.line, first.column) if first else None
    notes = tuple((f"involved: {t.text}", Span.at(t.line, t.column)) for t in sorted(needed, key=lambda t: t.line)[1:])
    diags.report(Severity.ERROR, Code.INCONSISTENT, span, notes,
                 message=f"no position satisfies them all (least violation {err * problem.scale:.3g}); "
                         f"statements on lines {lines}")
