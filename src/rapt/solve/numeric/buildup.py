"""The incremental build-up: a start for a group whose seed is far from any solution.

The roots are placed one at a time, outward from the settled bodies: each new root first
against the statements that tie it to what is placed (a fit of its own six coordinates,
then its other starts). When a loop closes that the new root alone cannot satisfy, the
roots of the loop are fitted together from where they are (warm: the statements among
them held a moment ago, so only the new loop is off), from the new root's best few poses,
each also with the directions put right first (the orientations alone fitted to the
statements' direction rows, then the whole; where the plain fit crawls, near a position
where the loop barely moves, this reaches the closure in one fit where random turns took
dozens).
The loop is the new root's block in the graph of what is placed
(`rapt.solve.numeric.biconnected`): its anchor is held, and what hangs from its roots is
carried rigidly, so no other statement breaks. Failing that, each root of the block in
turn, those of the violated statements first, is turned to its other starts (a half turn
about its axes first: the wrong side of a contact is the usual local minimum) before the
joint fit. The poses reached are a start for the whole group, not yet a solution.
"""
from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from rapt.solve.numeric.biconnected import blocks_of
from rapt.solve.numeric.grouping import Group
from rapt.solve.numeric.levenberg import Fit, levenberg_marquardt
from rapt.solve.numeric.starts import other_starts
from rapt.solve.numeric.system import System
from rapt.solve.options import IterationCaps

CANDIDATES = 4     # the new root's best poses tried in the joint fit
TURNS = 6          # other starts per placed root when the joint fit fails (at least)
MAX_TURNS = 30     # (at most)
DIRECTIONS_SOLVED = 1e-9   # the direction rows' largest residual (rad) for the whole fit to follow


def build_up(group: Group, rng: np.random.Generator, starts: int, caps: IterationCaps) -> list[np.ndarray]:
    """root2world of every root of `group`, placed one by one (see the module)."""
    return build_up_system(group.system, group.seeds, rng, starts, caps)


def build_up_system(sysm: System, seeds: Sequence[np.ndarray], rng: np.random.Generator, starts: int,
                    caps: IterationCaps) -> list[np.ndarray]:
    """root2world of every root of `sysm`, placed one by one from `seeds` (see the module)."""
    n = sysm.nroots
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
    current = list(seeds)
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
    """Fit the placed roots of the loop root c closed together (see the module): the roots
    of c's block in the graph of what is placed, its anchor held; what hangs from them
    follows rigidly. `current` is updated in place with the best poses found."""
    order = sorted(placed)
    col = {r: i for i, r in enumerate(order)}     # a placed root's column in `within`
    within = sysm.restricted(order, [sysm.lins[j] for j in statements], current)
    blocks = blocks_of(within)
    k = next((i for i, b in enumerate(blocks) if col[c] in b.roots), None)
    if k is None:
        # c is the vertex the blocks of an ungrounded graph hang from: every placed root moves
        ids, lins = order, within.lins
        blocks, k = [], -1
    else:
        ids, lins = [order[i] for i in blocks[k].roots], [within.lins[j] for j in blocks[k].statements]
    at = ids.index(c)
    joint = sysm.restricted(ids, lins, current)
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
        fr = _directions_first(joint, trial, caps)
        if fr is not None and fr.error < best.error:
            best = fr
        if best.ok:
            break
    assert best is not None
    if not best.ok:
        # the roots of the violated statements first, then the others
        violated = _violated_roots(joint, best, ids)
        # as many tries as the whole of what is placed would have had, over fewer roots
        turns = min(MAX_TURNS, max(TURNS, TURNS * len(placed) // len(ids)))
        for i in sorted(range(len(ids)), key=lambda i: (ids[i] not in violated, i)):
            for st in other_starts([best.roots[i]], sysm.L, turns, rng):
                trial = list(best.roots)
                trial[i] = st[0]
                fj = levenberg_marquardt(joint, trial, max_iter=caps.neighbourhood)
                if fj.error < best.error:
                    best = fj
                if best.ok:
                    break
            if best.ok:
                break
    # the block's roots moved; the blocks hanging from them follow (in order: anchors first)
    motion = {col[i]: P @ np.linalg.inv(current[i]) for i, P in zip(ids, best.roots) if i != c}
    for i, P in zip(ids, best.roots):
        current[i] = P
    for b in blocks[k + 1:]:
        carry = motion.get(b.anchor)
        if carry is None:
            continue
        for j in b.roots:
            motion[j] = carry
            current[order[j]] = carry @ current[order[j]]


def _directions_first(joint: System, trial: list[np.ndarray], caps: IterationCaps) -> Fit | None:
    """The joint fit from `trial` with every direction put right first, or None where
    they cannot be from there. A statement's direction rows (those not lengths) read the
    orientations alone, so they are fitted first over the roots' rotation columns only (a
    smaller problem, whose minima are the orientations'); the whole is fitted from there,
    with twice the iterations, as the loop may have far to move."""
    rows = np.flatnonzero(~joint.length_rows)
    if not rows.size:
        return None
    cols = (6 * np.arange(joint.nroots)[:, None] + np.arange(3, 6)).ravel()
    turned = levenberg_marquardt(joint, trial, max_iter=caps.body, rows=rows, cols=cols)
    if turned.error > DIRECTIONS_SOLVED:
        return None
    return levenberg_marquardt(joint, turned.roots, max_iter=2 * caps.neighbourhood)


def _violated_roots(joint: System, fit: Fit, ids: list[int]) -> set[int]:
    """The roots (of `ids`) that the statements violated at `fit` move."""
    out: set[int] = set()
    r = np.abs(fit.residual)
    for lin, r0 in zip(joint.lins, joint.offsets):
        m = lin.length_rows.size
        if m and float(np.max(r[r0:r0 + m])) > 1e-8:
            out.update(ids[joint.inst[k][0]] for k in lin.keys if k in joint.inst)
    return out
