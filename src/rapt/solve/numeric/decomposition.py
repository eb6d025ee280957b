"""Decomposition: a group's start solved block by block, outward from the ground.

A block of the group's graph (`rapt.solve.numeric.biconnected`) that does not hold the
ground reads only the poses of its roots relative to its anchor, so it can be solved with
the anchor held where it was put. Solving the blocks in order from the ground (each after
its anchor), every statement once in the one block holding both of its ends, gives a
solution of the whole group from solutions of small pieces: a pendant body is fitted alone
against its parent; a loop is solved as a loop, not as a part of every loop beside it (as
geometric constraint solvers decompose, Hoffmann, Lomonosov and Sitharam 2001).

A block that is not solved leaves its best fit; the result is then only a start.
"""
from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from rapt.solve.numeric.biconnected import GROUND, Block, blocks_of
from rapt.solve.numeric.buildup import build_up_system
from rapt.solve.numeric.levenberg import Fit, levenberg_marquardt
from rapt.solve.numeric.starts import other_starts
from rapt.solve.numeric.system import System
from rapt.solve.options import IterationCaps


def decomposed_start(system: System, seeds: Sequence[np.ndarray], rng: np.random.Generator, starts: int,
                     caps: IterationCaps, blocks: Sequence[Block] | None = None) -> tuple[list[np.ndarray], bool]:
    """root2world of every root, solved block by block (see the module; `blocks`: the
    system's `blocks_of`, when the caller has them), and whether every block was solved.
    Each block starts from its seeds carried rigidly with its anchor (the symbolic seeds
    hold the statements among them), then from the build-up and other starts of its own
    roots."""
    current = list(seeds)
    every = True
    for block in blocks_of(system) if blocks is None else blocks:
        if not block.roots:
            continue
        if block.anchor != GROUND:
            carry = current[block.anchor] @ np.linalg.inv(seeds[block.anchor])
            for c in block.roots:
                current[c] = carry @ seeds[c]
        sub = system.restricted(block.roots, [system.lins[j] for j in block.statements], current)
        fit = _solve_block(sub, [current[c] for c in block.roots], rng, starts, caps)
        every = every and fit.ok
        for c, P in zip(block.roots, fit.roots):
            current[c] = P
    return current, every


BLOCK_BUILD_UPS = 3      # build-ups of one block (each on fresh random starts) before its best fit stands


def _solve_block(sub: System, start: list[np.ndarray], rng: np.random.Generator, starts: int,
                 caps: IterationCaps) -> Fit:
    """One block: from its start, then its build-up, then other starts; the first solution
    or the best fit."""
    best = levenberg_marquardt(sub, start, max_iter=caps.seed_fit)
    if best.ok:
        return best
    if sub.nroots > 1:
        for _ in range(BLOCK_BUILD_UPS):
            f = levenberg_marquardt(sub, build_up_system(sub, start, rng, starts, caps), max_iter=caps.build_up)
            if f.error < best.error:
                best = f
            if best.ok:
                return best
    for st in other_starts(start, sub.L, starts, rng):
        f = levenberg_marquardt(sub, st, max_iter=caps.start)
        if f.error < best.error:
            best = f
        if best.ok:
            break
    return best
