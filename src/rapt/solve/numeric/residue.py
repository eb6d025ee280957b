"""The entry point: what the symbolic stage left, solved and written back into the Solution."""
from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from rapt.algebra import transforms as tf
from rapt.diagnostics import Diagnostics, Span
from rapt.diagnostics import codes as msg
from rapt.model import Model
from rapt.network.graph import Network
from rapt.reduce import Reduction
from rapt.records import record
from rapt.solve.blas import single_threaded
from rapt.solve.check import Key, Term, statement_terms
from rapt.solve.motions import freedom_of_twists
from rapt.algebra import Coset
from rapt.network.graph import WORLD
from rapt.solve.numeric.branches import (Branch, GroupResult, _distance, combinations, from_enumeration,
                                         order_branches, solve_group)
from rapt.solve.numeric.enumerate import Enumeration, enumerate_group
from rapt.solve.numeric.grouping import Group, Grouping
from rapt.solve.numeric.levenberg import Fit
from rapt.solve.numeric.modes import MODE_ROOTS, assembly_modes
from rapt.solve.numeric.tolerances import SAME_BRANCH
from rapt.solve.numeric.conflicts import report_conflict
from rapt.solve.numeric.grouping import build_groups
from rapt.solve.numeric.nullspace import coupled_roots, null_basis, redundant_rows, root_freedom
from rapt.solve.numeric.system import Matrix
from rapt.solve.numeric.tolerances import ACCEPT_TOL, FIXED_TOL, accept_tol, accepting
from rapt.solve.task_tolerance import TaskTolerance
from rapt.solve.options import SolveOptions
from rapt.solve.result import Method, Placement, SituationResult, Solution
from rapt.solve.solver import Residue, model_scale


ENUMERATED_ROOTS = 4      # groups of at most this many roots are enumerated completely when they can be


def solve_residue(model: Model, net: Network, red: Reduction, solution: Solution, residue: Residue,
                  diags: Diagnostics, options: SolveOptions, tolerance: TaskTolerance | None = None) -> Solution:
    """Solve what the symbolic stage left (`residue.nodes`) and return the Solution with
    the numeric bodies placed, their freedom and the branch `options.branch`; a conflict
    or a bad branch is an error in `diags` (the symbolic `solution` is then returned)."""
    L = max(1.0, model_scale(model))
    with single_threaded(), accepting(tolerance.accept(L) if tolerance is not None else ACCEPT_TOL):
        return _solve_residue(model, net, red, solution, residue, diags, options)


def _solve_residue(model: Model, net: Network, red: Reduction, solution: Solution, residue: Residue,
                   diags: Diagnostics, options: SolveOptions) -> Solution:
    L = max(1.0, model_scale(model))
    terms = statement_terms(model)
    s = _search(model, net, red, solution, residue, options, terms, L)
    grouping, groups, results, proofs, current, failed, bad = (s.grouping, s.grouping.groups, s.results, s.proofs,
                                                               s.current, s.failed, s.bad)
    proven = all(p for p, res in zip(proofs, results) if not res.branches)
    if failed or bad:
        for g, _ in failed:
            bad.extend(lin.term for lin in g.system.lins)
        # a failed search proves nothing; statements among settled bodies alone were placed
        # by the symbolic rules, whose positions are the only ones
        report_conflict(model, terms, bad, current, solution, diags, L, options.iterations.conflict,
                        proven=proven)
        return solution

    for g, res in zip(groups, results):
        order_branches(res.branches, g.keys, current, L)
    multi = [i for i, res in enumerate(results) if len(res.branches) > 1]
    combos = combinations([results[i].branches for i in multi], options.max_branches)
    # the true count is the product; only the nearest `max_branches` are numbered
    count = math.prod(len(results[i].branches) for i in multi)
    numbered = max(1, len(combos))
    complete = all(res.complete for res in results)
    pick = 0
    if options.branch is not None:
        k = options.branch
        if not 0 <= k < numbered:
            if count == 1:
                diags.error(msg.NO_SUCH_BRANCH, None, branch=k)
            elif numbered < count:
                diags.error(msg.NO_SUCH_NUMBERED_BRANCH, None, branch=k, count=count, numbered=numbered,
                            last=numbered - 1)
            else:
                diags.error(msg.NO_SUCH_BRANCHES, None, branch=k, count=count, last=count - 1)
            return solution
        pick = k
    choice = {i: 0 for i in range(len(groups))}
    if combos:
        for i, j in zip(multi, combos[pick]):
            choice[i] = j

    poses: dict[Key, np.ndarray] = {}
    freedom: dict[Key, np.ndarray] = {}
    shared: dict[Key, tuple[str, ...]] = {}     # the bodies each one's motion is tied to
    settled: set[Key] = set()
    for i, g in enumerate(groups):
        settled |= g.settled
        br = results[i].branches[choice[i]]
        poses.update(br.poses)
        if br.singular:
            bodies = sorted({k[0] for k in g.keys})
            diags.warning(msg.SINGULAR, None, bodies=", ".join(bodies), are="is" if len(bodies) == 1 else "are")
        if g.system.ncols and not br.singular:
            _warn_redundant(g, br.fit.J, diags)
            N = null_basis(br.fit.J)
            per_root = [root_freedom(N, c, L) for c in range(len(g.roots))]
            ties = coupled_roots(N, len(g.roots))
            names = {c: sorted({k[0] for k, (cc, _) in g.system.inst.items() if cc == c}) for c in range(len(g.roots))}
            for key, (c, _) in g.system.inst.items():
                others = sorted({n for d in ties[c] for n in names[d]} - {key[0]})
                if others:
                    shared[key] = tuple(others)
        else:
            per_root = [np.zeros((0, 6))] * len(g.roots)
        for key, (c, _) in g.system.inst.items():
            freedom[key] = per_root[c]
    if options.explain is not None:
        solution = replace(solution, explanations={**solution.explanations,
                                                   **_explained(groups, poses, options.explain)})
    return replace(_rebuild(solution, poses, freedom, settled, count, pick, L, complete, shared),
                   assembly_modes=any(results[i].modes for i in multi))


@record
class _Searched:
    """Every group solved (or its best fit where none was found), and what is left."""

    grouping: Grouping
    results: list[GroupResult]
    proofs: list[bool]                  # per group: an enumeration proved it has no root
    current: dict[Key, np.ndarray]      # every instance: the first branch, else the best fit
    failed: list[tuple[Group, Fit]]     # the groups with no solution, and their best fits
    bad: list[Term]                     # statements among settled bodies that do not hold


def _search(model: Model, net: Network, red: Reduction, solution: Solution, residue: Residue,
            options: SolveOptions, terms: list[Term], L: float, probe: bool = False) -> _Searched:
    """Each group of the residue enumerated or searched (see `solve_residue`). With `probe`
    (only whether a solution exists matters) a group is searched first, and enumerated
    only when the search finds nothing, for the proof."""
    grouping = build_groups(model, net, red, solution, residue.nodes, terms, L)
    groups = grouping.groups
    rng = np.random.default_rng(options.seed)
    results: list[GroupResult] = []
    proofs: list[bool] = []
    for g in groups:
        if probe:
            searched = solve_group(g, options, rng)
            found = _enumerate(g, net, solution, rng) if not searched.branches and len(
                g.roots) <= ENUMERATED_ROOTS else None
            results.append(searched)
            proofs.append(bool(found is not None and found.complete and not found.fits))
            continue
        found = _enumerate(g, net, solution, rng) if len(g.roots) <= ENUMERATED_ROOTS else None
        if found is not None and found.complete and found.fits:
            results.append(from_enumeration(g, found))
            proofs.append(False)
            continue
        # an enumeration that tracked every path to no real root is checked by the search
        # before it is called a proof: a root lost to rounding must not become a conflict
        searched = solve_group(g, options, rng)
        if found is not None:
            _merge(searched, g, found)
        elif searched.branches and len(g.roots) <= MODE_ROOTS:
            moving = assembly_modes(g, searched.branches[0],
                                    lambda rest, held: _enumerate(rest, net, solution, rng, held))
            if moving is not None:
                searched = moving
        results.append(searched)
        proofs.append(bool(found is not None and found.complete and not searched.branches))

    current = {k: solution.pose(*k) for k in net.node_of}
    for res in results:
        if res.branches:
            current.update(res.branches[0].poses)
    failed = [(g, res.best) for g, res in zip(groups, results) if not res.branches]
    for g, best in failed:
        current.update(g.system.poses(best.roots, False))
    # statements among settled bodies only: the symbolic placement must already satisfy them
    bad = [t for t in grouping.fixed_terms if _term_size(t, current, L) > max(FIXED_TOL, accept_tol())]
    return _Searched(grouping, results, proofs, current, failed, bad)


def residue_violation(model: Model, net: Network, red: Reduction, solution: Solution, residue: Residue,
                      options: SolveOptions, tolerance: TaskTolerance | None = None
                      ) -> tuple[float, tuple[int, ...], bool]:
    """How far the numeric back end is from solving what the symbolic stage left, without
    writing anything: (the largest residual of the best fits, mm and an angle weighed at
    the task's size; 0 when every group is solved; the lines of the statements of the
    groups not solved and of those that do not hold; whether a complete enumeration proved
    those groups have no solution). For an unknown amount's search (rapt.solve.coupled)."""
    L = max(1.0, model_scale(model))
    with single_threaded(), accepting(tolerance.accept(L) if tolerance is not None else ACCEPT_TOL):
        s = _search(model, net, red, solution, residue, options, statement_terms(model), L, probe=True)
    if not s.failed and not s.bad:
        return 0.0, (), True
    size = max([best.error for _, best in s.failed] + [_term_size(t, s.current, L) for t in s.bad])
    lines = {lin.term.line for g, _ in s.failed for lin in g.system.lins} | {t.line for t in s.bad}
    proven = all(p for p, res in zip(s.proofs, s.results) if not res.branches) and not s.bad
    return size * L, tuple(sorted(lines)), proven


def _enumerate(group: Group, net: Network, solution: Solution, rng: np.random.Generator,
               held: dict[int, np.ndarray] | None = None) -> Enumeration | None:
    """The complete enumeration of a small group, from its links in the reduced network
    (the nodes in `held` are settled at the poses given there, not the solution's)."""
    inside = set(group.roots)
    neighbours: dict[int, list[tuple[int, Coset]]] = {}
    node_pose: dict[int, np.ndarray] = {}
    held = held or {}
    for r in group.roots:
        for m in net.adj[r]:
            link = net.links[(r, m) if r < m else (m, r)]
            neighbours.setdefault(r, []).append((m, link.coset_from(m)))
            if m in held:
                node_pose[m] = held[m]
            elif m not in inside:
                node_pose[m] = np.eye(4) if m == WORLD else solution.pose(net.nodes[m].body, net.nodes[m].situation)
    return enumerate_group(group, neighbours, node_pose, rng)


def _merge(result: GroupResult, group: Group, found: Enumeration) -> None:
    """Add the solutions an incomplete enumeration found that the search did not."""
    L = group.system.L
    for f in found.fits:
        poses = group.system.poses(f.roots, False)
        if all(_distance(poses, b.poses, group.keys, L) > SAME_BRANCH for b in result.branches):
            result.branches.append(Branch(f, poses))


def _explained(groups: list[Group], poses: dict[Key, np.ndarray], explain: str) -> dict[Key, list[str]]:
    """For `--explain`: each numerically placed body instance (all, or `explain`'s), with the
    statements of its group, the system that placed it."""
    out: dict[Key, list[str]] = {}
    for g in groups:
        statements = sorted({(lin.term.line, lin.term.text) for lin in g.system.lins})
        for key in g.keys:
            if key in poses and (explain == "*" or key[0] == explain.upper()):
                out[key] = [f"{key[0]} in situation {key[1]} is placed by the numeric back end, solving these "
                            f"statements of its group together (least squares on the poses):",
                            *(f"  line {line}: {text}" for line, text in statements)]
    return out


def _warn_redundant(g: Group, J: Matrix, diags: Diagnostics) -> None:
    """`redundant` for the group's statements whose rows add no rank at its solution (once
    per statement: the symbolic rules may have said it already)."""
    lins = g.system.lins
    blocks = [slice(r0, r0 + lin.length_rows.size) for r0, lin in zip(g.system.offsets, lins)]
    said = {(d.span.line, d.span.column) for d in diags.warnings if d.code is msg.REDUNDANT.code and d.span}
    for i in redundant_rows(J, blocks):
        t = lins[i].term
        if t.what == "relation" and (t.line, t.column) not in said:
            said.add((t.line, t.column))
            diags.warning(msg.REDUNDANT, Span.at(t.line, t.column), statement=t.text)


def _term_size(t: Term, poses: dict[Key, np.ndarray], L: float) -> float:
    r = t.residual(poses)
    return float(np.max(np.abs(r))) / L if r.size else 0.0


def _rebuild(solution: Solution, poses: dict[Key, np.ndarray], freedom: dict[Key, np.ndarray],
             settled: set[Key], nbranches: int, branch: int, L: float, complete: bool,
             shared: dict[Key, tuple[str, ...]]) -> Solution:
    """The Solution with the numeric poses and freedom written in. A promoted body whose
    symbolic pose stands keeps its placement (and method), with the freedom updated."""
    situations = []
    for s in solution.situations:
        bodies: dict[str, Placement] = {}
        for name, p in s.bodies.items():
            key = (name, s.index)
            if key in poses:
                basis = freedom[key]
                dof = int(basis.shape[0])
                tied = shared.get(key, ())
                made = freedom_of_twists(basis, instantaneous=bool(tied), shared_with=tied)
                if key in settled:
                    lin, ang = tf.distance(p.pose, poses[key])
                    if lin <= 1e-10 * L and ang <= 1e-10:
                        bodies[name] = p if dof == p.dof and not tied else replace(p, freedom=made)
                        continue
                bodies[name] = replace(p, pose=poses[key], method=Method.NUMERIC, freedom=made)
            elif p.method is Method.UNRESOLVED:
                bodies[name] = replace(p, method=Method.SYMBOLIC)
            else:
                bodies[name] = p
        situations.append(SituationResult(s.index, s.name, bodies))
    return Solution(situations, [], solution.explanations, nbranches, branch, complete)
