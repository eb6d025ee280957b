"""From the reduced network to the Solution: place, measure freedom, check, hand on the residue."""
from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from rapt.algebra.tolerance import Tolerance
from rapt.diagnostics import Code, Diagnostics, Span
from rapt.model import Model
from rapt.network.graph import WORLD, Network
from rapt.reduce import Reduction
from rapt.solve.batch_check import batched_violations
from rapt.solve.check import Violation
from rapt.network.blocks import biconnected_blocks
from rapt.solve.blocks import residue_nodes
from rapt.solve.freedom import Freedom, compute_freedoms, describe_twists
from rapt.solve.placement import Placed, instance_pose, place_nodes
from rapt.solve.result import Method, Placement, SituationResult, Solution, make_placement


def model_scale(model: Model) -> float:
    """The size of the task in mm: the largest feature coordinate or radius, or move (at least 1)."""
    # features of equal geometry share one frame array: read each distinct one once
    frames: dict[int, np.ndarray] = {}
    rmax = None   # the first largest radius, as max() over all of them would give
    for body in model.bodies.values():
        for f in body.features.values():
            F = f.feature2body
            frames[id(F)] = F
            r = f.radius
            if r is not None and (rmax is None or r > rmax):
                rmax = r
    m = float(np.max(np.abs(np.array([F[:3, 3] for F in frames.values()])))) if frames else 1.0
    radii = [] if rmax is None else [rmax]
    amounts = [abs(a.amount) for a in model.actions if a.amount is not None]
    return max([1.0, m, *radii, *amounts])


@dataclass
class Residue:
    """What the symbolic stage could not finish."""

    nodes: set[int]                 # surviving nodes to solve numerically
    statements: list[Violation]     # statements not satisfied by the symbolic placement
    non_coset: list[int]            # indices of relations that are no coset


SEARCHED_CYCLE = 4      # cycles left with at most this many bodies go to the numeric branch search


def _residue(net: Network, red: Reduction, placed: Placed, free: dict[int, Freedom],
             bad: list[Violation]) -> set[int]:
    adj: dict[int, set[int]] = {n: set(net.adj[n]) for n in placed.pose}
    pairs: set[tuple[int, int]] = set()
    single: set[int] = set()

    def mark(keys: tuple[tuple[str, int], ...]) -> None:
        roots = sorted({red.root(net.node_of[k])[0] for k in keys})
        if len(roots) == 1:
            single.add(roots[0])
        for i, a in enumerate(roots):
            for b in roots[i + 1:]:
                pairs.add((a, b))

    for v in bad:
        mark(v.keys)
    for nc in net.non_coset:
        a, b = red.root(nc.a)[0], red.root(nc.b)[0]
        if a != b:
            adj[a].add(b)
            adj[b].add(a)
        mark(((net.nodes[nc.a].body, net.nodes[nc.a].situation), (net.nodes[nc.b].body, net.nodes[nc.b].situation)))
    # a small cycle the reduction left (a triangle of revolute joints): its closure is no
    # single coset and may have other solutions than the one placed; the numeric back end
    # enumerates them (larger cycles keep their symbolic placement, not proved unique)
    for block in biconnected_blocks(adj):
        if len(block) >= 3 and len(block - {WORLD}) <= SEARCHED_CYCLE:
            single |= block
    single.discard(WORLD)
    nodes = residue_nodes(adj, pairs, single, placed.parent)
    nodes.discard(WORLD)
    return nodes


def solve_symbolic(
    model: Model, net: Network, red: Reduction, diags: Diagnostics, tol: Tolerance, scale: float, *,
    explain: str | None = None,
) -> tuple[Solution, Residue]:
    placed = place_nodes(net, red, tol)
    free = compute_freedoms(net, placed, tol, scale)
    poses = {key: instance_pose(placed, red, n) for key, n in net.node_of.items()}
    bad = batched_violations(model, poses, scale)
    numeric_nodes = _residue(net, red, placed, free, bad) if bad or net.non_coset or _cycles_left(net) else set()
    residue = Residue(numeric_nodes, bad, [nc.relation for nc in net.non_coset])

    situations = []
    fixed = Freedom(0, "none: fully determined", np.zeros((0, 6)))  # shared: a value, never changed
    root_of = red.state.root
    node_of = net.node_of
    for sit in model.situations:
        bodies: dict[str, Placement] = {}
        k = sit.index
        for name in model.bodies:
            key = (name, k)
            root, _ = root_of(node_of[key])
            fr: Freedom = free[root] if root != WORLD else fixed
            if root in numeric_nodes:  # the symbolic count is only an upper bound here
                bodies[name] = make_placement(name, k, poses[key], fr.dof,
                                              f"not solved: at most {fr.dof} degrees of freedom (see the residue)",
                                              Method.UNRESOLVED, fr.twists)
            else:
                bodies[name] = make_placement(name, k, poses[key], fr.dof, fr.description, Method.SYMBOLIC,
                                              fr.twists)
        situations.append(SituationResult(sit.index, sit.name, bodies))
    solution = Solution(situations, branches_complete=not numeric_nodes and not _cycles_left(net))
    non_coset_lines = {model.relations[i].span.line for i in residue.non_coset}
    for v in bad:
        if v.line in non_coset_lines:
            continue  # said below, once
        solution.residue.append(f"line {v.line}: {v.text} does not hold after the symbolic stage (off by {v.size:.3g})")
    for i in residue.non_coset:
        r = model.relations[i]
        solution.residue.append(f"line {r.span.line}: {r.text} is not a coset relation (needs the numeric back end)")
    if explain is not None:
        from rapt.solve.explain import explanations

        solution.explanations = explanations(model, net, red, placed, explain)
    return solution, residue


def _cycles_left(net: Network) -> bool:
    """Whether the reduced network still has a cycle (a block of three or more nodes): its
    closure may have other solutions than the one the placement found, which no rule proved
    absent (a triangle of revolute joints has two)."""
    # a forest has one link fewer than nodes per component: count the components
    adj = net.adj
    seen: set[int] = set()
    nodes = components = 0
    for start in range(len(adj)):
        if start in seen or not adj[start]:
            continue
        components += 1
        seen.add(start)
        stack = [start]
        while stack:
            n = stack.pop()
            nodes += 1
            for m in adj[n]:
                if m not in seen:
                    seen.add(m)
                    stack.append(m)
    return len(net.links) > nodes - components


def describe_numeric_freedom(solution: Solution) -> Solution:
    """Words for each numeric body's freedom, its axes placed near the body."""
    situations = []
    for s in solution.situations:
        bodies = {}
        for name, p in s.bodies.items():
            if p.method is Method.NUMERIC:
                basis = p.twists if p.twists is not None else np.zeros((0, 6))
                p = replace(p, freedom=describe_twists(basis, p.pose[:3, 3]))
            bodies[name] = p
        situations.append(SituationResult(s.index, s.name, bodies))
    return Solution(situations, solution.residue, solution.explanations, solution.branches, solution.branch,
                    solution.branches_complete)


def report_residue(solution: Solution, residue: Residue, model: Model, diags: Diagnostics) -> None:
    """Whatever is still unsolved is said, at its statement, never shown as solved."""
    if not solution.residue:
        return
    non_coset_lines = {model.relations[i].span.line for i in residue.non_coset}
    for v in residue.statements:
        if v.line in non_coset_lines:
            continue
        diags.warning(Code.UNRESOLVED, Span.at(v.line, 1),
                      message=f"{v.text} does not hold after the symbolic stage (off by {v.size:.3g}); not solved")
    for i in residue.non_coset:
        r = model.relations[i]
        diags.warning(Code.UNRESOLVED, r.span, message=f"{r.text} is not a coset relation; left to the numeric back end, not solved")
