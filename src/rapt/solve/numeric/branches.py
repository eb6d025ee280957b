"""Branches: the discrete solutions of a group, found by multistart, deduplicated, ordered.

A group is first fitted from its seed; failing that, block by block from the ground
(`decomposition`), then from the build-up of the whole group. A group
with freedom left has a continuum of solutions: one member is the answer. A group with
none left (isolated) is restarted from `other_starts` to find its other discrete
solutions; two are one when every instance is within `SAME_BRANCH`. Branches are ordered
by their distance to the reference (the identity in situation 0, the previous situation's
pose later), and the program's branches are the combinations of one branch per group,
nearest first.

This search finds solutions; it never proves it found them all.
"""
from __future__ import annotations

import itertools
import math
from collections.abc import Sequence

import numpy as np

from rapt.algebra import transforms as tf
from rapt.records import record
from rapt.solve.check import Key
from rapt.solve.numeric.biconnected import blocks_of
from rapt.solve.numeric.buildup import build_up
from rapt.solve.numeric.decomposition import decomposed_start
from rapt.solve.numeric.enumerate import Enumeration
from rapt.solve.numeric.grouping import Group
from rapt.solve.numeric.levenberg import Fit, levenberg_marquardt
from rapt.solve.numeric.nullspace import isolated
from rapt.solve.numeric.starts import other_starts
from rapt.solve.numeric.tolerances import SAME_BRANCH
from rapt.solve.options import SolveOptions

LARGE_GROUP = 10          # above this many roots, the first fit is short (`seed_fit_large`)
WIDE_GROUP = 30           # above this many roots, at most WIDE_GROUP_STARTS further starts
WIDE_GROUP_STARTS = 3
MAX_COMBINATIONS = 4096   # combinations of branches enumerated before the nearest are kept
BUILD_UPS = 3             # build-ups tried (each on fresh random starts) before a group is given up


@record
class Branch:
    """One solution of a group: its fit, the poses of its instances, and its distance to
    the reference (set by `order_branches`)."""

    fit: Fit
    poses: dict[Key, np.ndarray]
    distance: float = 0.0
    singular: bool = False     # an isolated solution with first-order motion (a toggle): dof 0


@record(frozen=True, eq=False)
class GroupResult:
    """The branches found (the seed's first), the best fit (for a conflict report),
    whether `branches` are all the group's solutions by a complete method, and whether
    they are the assembly modes of a group that keeps freedom (`modes`)."""

    branches: list[Branch]
    best: Fit
    complete: bool = False
    modes: bool = False        # the branches are assembly modes of a group that still moves


def from_enumeration(group: Group, found: Enumeration) -> GroupResult:
    """The branches of a complete enumeration (none: no real solution, a proof)."""
    sysm = group.system
    branches = [Branch(f, sysm.poses(f.roots, False), singular=sing) for f, sing in zip(found.fits, found.singular)]
    best = found.fits[0] if found.fits else levenberg_marquardt(sysm, list(group.seeds), max_iter=1)
    return GroupResult(branches, best, found.complete)


def solve_group(group: Group, options: SolveOptions, rng: np.random.Generator) -> GroupResult:
    """Fit `group` and search its discrete branches (see the module)."""
    sysm = group.system
    caps = options.iterations
    starts = options.starts
    first_cap = caps.seed_fit if len(group.roots) <= LARGE_GROUP else caps.seed_fit_large
    fit = levenberg_marquardt(sysm, list(group.seeds), max_iter=first_cap)
    blocks = blocks_of(sysm) if not fit.ok and len(group.roots) > 1 else []
    if len(blocks) > 1:
        # block by block from the ground (rapt.solve.numeric.decomposition); a group of
        # one block is built up whole below
        start, _ = decomposed_start(sysm, group.seeds, rng, starts, caps, blocks)
        f = levenberg_marquardt(sysm, start, max_iter=caps.build_up)
        if f.error < fit.error:
            fit = f
    for _ in range(BUILD_UPS):
        if fit.ok:
            break
        # far from the seed: build it up body by body (again, on other random starts)
        f = levenberg_marquardt(sysm, build_up(group, rng, starts, caps), max_iter=caps.build_up)
        if f.error < fit.error:
            fit = f
    best = fit
    branches: list[Branch] = []
    alone = False
    if fit.ok:
        branches.append(Branch(fit, sysm.poses(fit.roots, False)))
        alone = isolated(fit.J, len(group.roots), sysm.L)
    if branches and not alone:
        return GroupResult(branches, best)
    n = starts if branches else 2 * starts
    if len(group.roots) > WIDE_GROUP:
        n = min(n, WIDE_GROUP_STARTS)
    for start in other_starts(group.seeds if not branches else fit.roots, sysm.L, n, rng):
        f = levenberg_marquardt(sysm, start, max_iter=caps.start)
        if f.error < best.error:
            best = f
        if not f.ok:
            continue
        poses = sysm.poses(f.roots, False)
        if not branches:
            alone = isolated(f.J, len(group.roots), sysm.L)
        if all(_distance(poses, b.poses, group.keys, sysm.L) > SAME_BRANCH for b in branches):
            branches.append(Branch(f, poses))
        if not alone:
            break      # a continuum: one member is the answer, no discrete branches to find
    return GroupResult(branches, best)


def _distance(a: dict[Key, np.ndarray], b: dict[Key, np.ndarray], keys: Sequence[Key], L: float) -> float:
    """The largest distance of one instance between two solutions (mm / L or rad)."""
    d = 0.0
    for k in keys:
        lin, ang = tf.distance(a[k], b[k])
        d = max(d, lin / L, ang)
    return d


def reference_distance(poses: dict[Key, np.ndarray], keys: Sequence[Key], others: dict[Key, np.ndarray],
                       L: float) -> float:
    """How far a branch is from its references: the identity in situation 0, the previous
    situation's pose of the same body later (from the branch itself, else `others`)."""
    eye = np.eye(4)
    total = 0.0
    for (b, s) in keys:
        ref = eye if s == 0 else poses.get((b, s - 1), others.get((b, s - 1), eye))
        lin, ang = tf.distance(poses[(b, s)], ref)
        total += lin / L + ang
    return total


def order_branches(branches: list[Branch], keys: Sequence[Key], others: dict[Key, np.ndarray], L: float) -> None:
    """Set each branch's distance to the reference and sort them, nearest first (stable)."""
    for b in branches:
        b.distance = reference_distance(b.poses, keys, others, L)
    branches.sort(key=lambda b: b.distance)


def combinations(lists: list[list[Branch]], max_branches: int) -> list[tuple[int, ...]]:
    """Choices of one branch per list (group), nearest first: at most `max_branches` of
    them, taken from at most `MAX_COMBINATIONS` (the farthest branches of the longest
    lists are dropped first). Empty when there are no lists."""
    if not lists:
        return []
    limited = [list(range(len(bs))) for bs in lists]
    while math.prod(len(x) for x in limited) > MAX_COMBINATIONS:
        i = max(range(len(limited)), key=lambda j: len(limited[j]))
        limited[i] = limited[i][:-1]
    combos = list(itertools.product(*limited))
    combos.sort(key=lambda c: sum(lists[g][j].distance for g, j in enumerate(c)))
    return combos[:max_branches]
