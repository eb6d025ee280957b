"""The incremental build-up: a start for a group whose seed is far from any solution.

The roots are placed one at a time, outward from the settled bodies: each new root first
against the statements that tie it to what is placed (a fit of its own six coordinates,
then its other starts). When a loop closes that the new root alone cannot satisfy, every
placed root is fitted together from where it is (warm: the statements among them held a
moment ago, so only the new loop is off), from the new root's best few poses; failing
that, each placed root of the loop in turn is turned to its other starts (a half turn
about its axes first: the wrong side of a contact is the usual local minimum) before the
joint fit. The poses reached are a start for the whole group, not yet a solution.
"""
from __future__ import annotations

import numpy as np

from rapt.solve.numeric.grouping import Group
from rapt.solve.numeric.levenberg import Fit, levenberg_marquardt
from rapt.solve.numeric.starts import other_starts
from rapt.solve.numeric.system import System
from rapt.solve.options import IterationCaps

CANDIDATES = 4     # the new root's best poses tried in the joint fit
TURNS = 6          # other starts per placed root when the joint fit fails


def build_up(group: Group, rng: np.random.Generator, starts: int, caps: IterationCaps) -> list[np.ndarray]:
    """root2world of every root of `group`, placed one by one (see the module)."""
    sysm = group.system
    n = len(group.roots)
    roots_of: list[frozenset[int]] = []
    touches: dict[int, list[int]] = {i: [] for i in range(n)}
    anchored: set[int] = set()
    for j, lin in enumerate(sysm.lins):
        cs = frozenset(sysm.inst[k][0] for k in lin.keys if k in sysm.inst)
        roots_of.append(cs)
        for c in cs:
            touches[c].append(j)
        if len(cs) < len(set(lin.keys)) or lin.term.relation is not None and len(lin.keys) == 1:
            anchored.update(cs)           # tied to a settled body, or to the world
    placed: set[int] = set()
    current = list(group.seeds)
    neighbours = {c: {d for j in touches[c] for d in roots_of[j] if d != c} for c in range(n)}

    def statements_within(ids: set[int]) -> list[int]:
        return sorted({j for c in ids for j in touches[c] if roots_of[j] <= ids})

    while len(placed) < n:
        frontier = [c for c in range(n) if c not in placed and (c in anchored or neighbours[c] & placed)]
        if not frontier:
            frontier = [max((c for c in range(n) if c not in placed), key=lambda c: len(touches[c]))]
        # the most constrained first: most statements into what is placed
        c = max(frontier, key=lambda c: (sum(1 for j in touches[c] if roots_of[j] <= placed | {c}), -c))
        placed.add(c)
        mine = [sysm.lins[j] for j in touches[c] if roots_of[j] <= placed]
        if not mine:
            continue
        one = sysm.restricted([c], mine, current)
        cands = [levenberg_marquardt(one, [current[c]], max_iter=caps.body)]
        if not cands[0].ok:
            for st in other_starts([current[c]], sysm.L, starts, rng):
                cands.append(levenberg_marquardt(one, st, max_iter=caps.body))
                if cands[-1].ok:
                    break
        cands.sort(key=lambda f: f.error)
        current[c] = cands[0].roots[0]
        if cands[0].ok or len(placed) == 1:
            continue
        _close_loop(sysm, current, placed, c, cands, statements_within(placed), rng, caps)
    return current


def _close_loop(sysm: System, current: list[np.ndarray], placed: set[int], c: int,
                cands: list[Fit], statements: list[int], rng: np.random.Generator, caps: IterationCaps) -> None:
    """Fit every placed root together after root c closed a loop (see the module);
    `current` is updated in place with the best poses found."""
    ids = sorted(placed)
    at = ids.index(c)
    joint = sysm.restricted(ids, [sysm.lins[j] for j in statements], current)
    base = [current[i] for i in ids]
    best: Fit | None = None
    for f in cands[:CANDIDATES]:
        trial = list(base)
        trial[at] = f.roots[0]
        fj = levenberg_marquardt(joint, trial, max_iter=caps.neighbourhood)
        if best is None or fj.error < best.error:
            best = fj
        if best.ok:
            break
    assert best is not None
    if not best.ok:
        # the roots of the violated statements first, then the others
        for i in range(len(ids)):
            for st in other_starts([best.roots[i]], sysm.L, TURNS, rng):
                trial = list(best.roots)
                trial[i] = st[0]
                fj = levenberg_marquardt(joint, trial, max_iter=caps.neighbourhood)
                if fj.error < best.error:
                    best = fj
                if best.ok:
                    break
            if best.ok:
                break
    for i, P in zip(ids, best.roots):
        current[i] = P


def _violated_roots(joint: System, fit: Fit, ids: list[int]) -> set[int]:
    """The roots (of `ids`) that the statements violated at `fit` move."""
    out: set[int] = set()
    r = np.abs(fit.residual)
    for lin, r0 in zip(joint.lins, joint.offsets):
        m = lin.length_rows.size
        if m and float(np.max(r[r0:r0 + m])) > 1e-8:
            out.update(ids[joint.inst[k][0]] for k in lin.keys if k in joint.inst)
    return out
