"""From the reduced network to the Solution: place, measure freedom, check, hand on the residue."""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rapt.algebra.tolerance import Tolerance
from rapt.diagnostics import Code, Diagnostics, Span
from rapt.model import Model
from rapt.network.graph import WORLD, Network
from rapt.reduce import Reduction
from rapt.solve.batch_check import batched_violations
from rapt.solve.check import Violation
from rapt.solve.freedom import Freedom, compute_freedoms
from rapt.solve.placement import instance_pose, place_nodes
from rapt.solve.result import Method, Placement, SituationResult, Solution


def model_scale(model: Model) -> float:
    """The size of the task in mm: the largest feature coordinate (at least 1)."""
    m = 1.0
    for body in model.bodies.values():
        for f in body.features.values():
            x, y, z = f.feature2body[:3, 3].tolist()
            m = max(m, abs(x), abs(y), abs(z), f.radius or 0.0)
    for a in model.actions:
        if a.amount is not None:
            m = max(m, abs(a.amount))
    return m


@dataclass
class Residue:
    """What the symbolic stage could not finish."""

    nodes: set[int]                 # component roots whose poses are not settled
    statements: list[Violation]     # statements not satisfied by the symbolic placement
    non_coset: list[int]            # indices of relations that are no coset
    component_of: dict[int, int]    # surviving node -> its component's root


def solve_symbolic(
    model: Model, net: Network, red: Reduction, diags: Diagnostics, tol: Tolerance, scale: float, *,
    explain: str | None = None,
) -> tuple[Solution, Residue]:
    placed = place_nodes(net, red, tol)
    free = compute_freedoms(net, placed, tol, scale)
    poses = {key: instance_pose(placed, red, n) for key, n in net.node_of.items()}
    bad = batched_violations(model, poses, scale)
    residue = Residue(set(), bad, [nc.relation for nc in net.non_coset], placed.component)
    unsettled_bodies: set[str] = set()
    for v in bad:
        unsettled_bodies.update(v.bodies)
    for nc in net.non_coset:
        for n in (nc.a, nc.b):
            residue.nodes.add(placed.component[red.root(n)[0]])
    for key, n in net.node_of.items():
        if key[0] in unsettled_bodies:
            residue.nodes.add(placed.component[red.root(n)[0]])

    situations = []
    for sit in model.situations:
        bodies: dict[str, Placement] = {}
        for name in model.bodies:
            n = net.node_of[(name, sit.index)]
            root, _ = red.root(n)
            comp = placed.component[root]
            unsettled = comp in residue.nodes
            fr: Freedom = free[root] if root != WORLD else Freedom(0, "none: fully determined", np.zeros((0, 6)))
            method = Method.UNRESOLVED if unsettled else Method.SYMBOLIC
            bodies[name] = Placement(name, sit.index, poses[(name, sit.index)], fr.dof,
                                     fr.description, method, fr.twists)
        situations.append(SituationResult(sit.index, sit.name, bodies))
    solution = Solution(situations)
    for v in bad:
        solution.residue.append(f"line {v.line}: {v.text} does not hold after the symbolic stage (off by {v.size:.3g})")
    for i in residue.non_coset:
        r = model.relations[i]
        solution.residue.append(f"line {r.span.line}: {r.text} is not a coset relation (needs the numeric back end)")
    if explain is not None:
        from rapt.solve.explain import explanations

        solution.explanations = explanations(model, net, red, placed, explain)
    return solution, residue


def report_residue(solution: Solution, diags: Diagnostics) -> None:
    for line in solution.residue:
        diags.warning(Code.UNRESOLVED, None, message=line)
    _ = Span  # spans for residue warnings come from the statements' lines in the text
