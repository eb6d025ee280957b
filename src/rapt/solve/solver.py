"""From the reduced network to the Solution: place, measure freedom, check, hand on the residue."""
from __future__ import annotations

from dataclasses import replace

import numpy as np

from rapt.algebra.tolerance import Tolerance
from rapt.diagnostics import Diagnostics, Span
from rapt.diagnostics import codes as msg
from rapt.model import Model
from rapt.network.graph import WORLD, Network
from rapt.records import record
from rapt.reduce import Reduction
from rapt.solve.batch_check import batched_violations, relation_misfit
from rapt.diagnostics.figures import violation_text
from rapt.solve.check import Violation
from rapt.network.blocks import biconnected_blocks
from rapt.solve.blocks import residue_nodes
from rapt.solve.freedom import Freedom as WalkFreedom
from rapt.solve.freedom import compute_freedoms
from rapt.solve.motions import FIXED, Freedom, freedom_of_twists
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


@record
class Residue:
    """What the symbolic stage could not finish."""

    nodes: set[int]                 # surviving nodes to solve numerically
    statements: list[Violation]     # statements not satisfied by the symbolic placement
    non_coset: list[int]            # indices of relations that are no coset


SEARCHED_CYCLE = 4      # cycles left with at most this many bodies go to the numeric branch search


def _residue(net: Network, red: Reduction, placed: Placed, free: dict[int, WalkFreedom],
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
    # single coset and may have other solutions than the one placed (the mirror assembly),
    # or be a toggle whose first-order freedom no finite motion follows; the numeric back end
    # enumerates them. Larger cycles keep their symbolic placement, not proved unique.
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
    cycles = _cycles_left(net)   # a walk over the whole network: once
    numeric_nodes = _residue(net, red, placed, free, bad) if bad or net.non_coset or cycles else set()
    residue = Residue(numeric_nodes, bad, [nc.relation for nc in net.non_coset])

    situations = []
    root_of = red.state.root
    node_of = net.node_of
    # the walk's freedoms, as the result's (equal ones are one object: keep them shared)
    structured: dict[int, tuple[WalkFreedom, Freedom]] = {}

    def result_freedom(fr: WalkFreedom) -> Freedom:
        hit = structured.get(id(fr))
        if hit is None:
            hit = structured[id(fr)] = (fr, Freedom(fr.dof, fr.description, fr.twists))
        return hit[1]

    for sit in model.situations:
        bodies: dict[str, Placement] = {}
        k = sit.index
        for name in model.bodies:
            key = (name, k)
            root, _ = root_of(node_of[key])
            if root == WORLD:
                bodies[name] = make_placement(name, k, poses[key], FIXED, Method.SYMBOLIC)
                continue
            fr = free[root]
            if root in numeric_nodes:  # the symbolic count is only an upper bound here
                unsolved = Freedom(fr.dof, f"not solved: at most {fr.dof} degrees of freedom (see the residue)",
                                   fr.twists)
                bodies[name] = make_placement(name, k, poses[key], unsolved, Method.UNRESOLVED)
            else:
                bodies[name] = make_placement(name, k, poses[key], result_freedom(fr), Method.SYMBOLIC)
        situations.append(SituationResult(sit.index, sit.name, bodies))
    solution = Solution(situations, branches_complete=not numeric_nodes and not cycles)
    non_coset_lines = {model.relations[i].span.line for i in residue.non_coset}
    relation_at = {r.span.line: i for i, r in enumerate(model.relations)} if bad else {}
    for v in bad:
        if v.line in non_coset_lines:
            continue  # said below, once
        i = relation_at.get(v.line)
        size = violation_text(*relation_misfit(model, i, poses)) if i is not None else f"{v.size:.3g}"
        solution.residue.append(msg.RESIDUE_AFTER_SYMBOLIC.format(line=v.line, statement=v.text, size=size))
    bad_lines = {v.line for v in bad}
    for i in residue.non_coset:
        r = model.relations[i]
        if not numeric_nodes and r.span.line not in bad_lines:
            # between bodies the coset relations place with no freedom left, and holding
            # there: the others imply it, nothing is left for the numeric back end
            diags.warning(msg.REDUNDANT, r.span, statement=r.text)
            continue
        solution.residue.append(msg.RESIDUE_NOT_A_COSET.format(line=r.span.line, statement=r.text))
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
                f = p.freedom
                g = freedom_of_twists(p.twists, p.pose[:3, 3], instantaneous=f.instantaneous,
                                      shared_with=f.shared_with)
                if f.shared_with and g.dof:
                    # a closed loop: the motion is one with the others', its axes those of now
                    others = ", ".join(f.shared_with[:-1]) + " and " + f.shared_with[-1] \
                        if len(f.shared_with) > 1 else f.shared_with[0]
                    g = replace(g, description=f"{g.dof} dof, coupled with {others}; at this position, "
                                               f"instantaneously: {g.description}")
                p = replace(p, freedom=g)
            bodies[name] = p
        situations.append(SituationResult(s.index, s.name, bodies))
    return replace(solution, situations=situations)


def report_residue(solution: Solution, residue: Residue, model: Model, diags: Diagnostics) -> None:
    """Whatever is still unsolved is said, at its statement, never shown as solved."""
    if not solution.residue:
        return
    non_coset_lines = {model.relations[i].span.line for i in residue.non_coset}
    for v in residue.statements:
        if v.line in non_coset_lines:
            continue
        diags.warning(msg.UNRESOLVED_AFTER_SYMBOLIC, Span.at(v.line, 1), statement=v.text, size=f"{v.size:.3g}")
    for i in residue.non_coset:
        r = model.relations[i]
        diags.warning(msg.UNRESOLVED_NOT_A_COSET, r.span, statement=r.text)
