"""Grouping: the residue's unknowns split into independent groups, each with its system.

The unknowns are the unsettled roots of the reduction. A settled body that can still
move and shares a statement with an unknown one moves with it: it is promoted to an
unknown (its symbolic pose kept as the start), and so on outward. Roots connected through
statements form one group; groups are solved separately. Statements that touch no
unknown are left for the final check of the settled placement.
"""
from __future__ import annotations

from dataclasses import field

import numpy as np

from rapt.model import Model
from rapt.network.graph import WORLD, Network
from rapt.records import record
from rapt.reduce import Reduction
from rapt.solve.check import Key, Term
from rapt.solve.jacobians import linearize
from rapt.solve.numeric.system import Follow, System
from rapt.solve.result import Solution


@record
class Group:
    """Unknown roots connected through statements, with their system."""

    roots: list[int]                   # network nodes, in column order
    seeds: list[np.ndarray]            # root2world of each, from the symbolic stage
    system: System
    keys: list[Key]                    # the instances that follow these roots
    settled: set[Key] = field(default_factory=set)   # placed by the symbolic stage, free to move


@record(frozen=True)
class Grouping:
    groups: list[Group]
    fixed_terms: list[Term]            # statements among settled bodies only


def build_groups(model: Model, net: Network, red: Reduction, solution: Solution, unsettled: set[int],
                 terms: list[Term], L: float) -> Grouping:
    """The groups of the unsettled roots (`unsettled`, network nodes) and the promoted
    settled ones, in order of their union-find representative."""
    root_of = {key: red.root(n) for key, n in net.node_of.items()}
    unknown = {r for r, _ in root_of.values() if r != WORLD and r in unsettled}
    promoted = _promote(root_of, unknown, terms, solution)
    inst_root: dict[Key, Follow] = {}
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
    return Grouping(groups, fixed_terms)


def _promote(root_of: dict[Key, Follow], unknown: set[int], terms: list[Term], solution: Solution) -> set[int]:
    """Add to `unknown` the settled roots with freedom left that share a statement with an
    unknown one, transitively; return those added."""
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
    return promoted
