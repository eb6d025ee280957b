"""Assembly modes: the configurations a moving linkage can take at one value of its input.

A closed loop that keeps freedom (a four-bar: 1 DOF) has a continuum of solutions, and
the search reports one member. Its assembly modes are the configurations it takes with
its input where that member has it: a four-bar's crank held, the coupler and rocker
close the loop in two ways (folded either side of the line joining their outer pins).
For a Grashof crank-rocker these lie on two separate circuits, so that no motion of the
linkage takes one to the other; each is a branch of its own (`--branch K`).

Method (complete where the enumeration is): hold the group's roots at the solution found,
in column order, until the roots left keep no freedom there (their columns of the
Jacobian have no null space); what is left is then a rigid group with the held bodies as
settled neighbours, and `enumerate.enumerate_group` finds every real isolated solution of
it. Each, with the held bodies, is refitted on the whole group (its freedom comes from the
whole group's Jacobian, as for any branch). The modes are complete when that enumeration
is; the count is of the configurations at this input: a linkage whose modes join through
a limit position (a non-Grashof four-bar) still has two of them at a given input.

`assembly_modes(group, found, enumerate_held)` -> `GroupResult` (complete) or None.
"""
from __future__ import annotations

from collections.abc import Callable

import numpy as np

from rapt.solve.numeric.branches import Branch, GroupResult, _distance
from rapt.solve.numeric.enumerate import Enumeration
from rapt.solve.numeric.grouping import Group
from rapt.solve.numeric.levenberg import levenberg_marquardt
from rapt.solve.numeric.nullspace import isolated
from rapt.solve.numeric.system import System
from rapt.solve.numeric.tolerances import SAME_BRANCH

__all__ = ["assembly_modes", "held_group", "MODE_ROOTS"]

MODE_ROOTS = 6      # groups of at most this many roots are searched for their modes

# the complete enumeration of a group whose held roots (network node -> root2world) are
# settled neighbours: None where that method does not apply
EnumerateHeld = Callable[[Group, dict[int, np.ndarray]], "Enumeration | None"]


def held_group(group: Group, roots: list[np.ndarray], held: list[int]) -> Group:
    """`group` with its columns `held` fixed at `roots` (their instances settled there)."""
    keep = [c for c in range(len(group.roots)) if c not in held]
    col = {c: i for i, c in enumerate(keep)}
    sysm = group.system
    inst = {k: (col[c], n2r) for k, (c, n2r) in sysm.inst.items() if c in col}
    fixed = dict(sysm.fixed)
    for k, (c, n2r) in sysm.inst.items():
        if c not in col:
            fixed[k] = roots[c] if n2r is None else roots[c] @ n2r
    system = System(sysm.lins, inst, fixed, len(keep), sysm.L)
    return Group([group.roots[c] for c in keep], [roots[c] for c in keep], system, list(inst),
                 {k for k in group.settled if k in inst})


def _columns(J: np.ndarray, cols: list[int]) -> np.ndarray:
    return J[:, [6 * c + i for c in cols for i in range(6)]]


def assembly_modes(group: Group, found: Branch, enumerate_held: EnumerateHeld) -> GroupResult | None:
    """Every assembly mode of `group` at the input of `found` (see the module), `found`'s
    own first; None when the group keeps no freedom, no hold leaves a rigid rest, or the
    rest cannot be enumerated completely."""
    sysm = group.system
    n = len(group.roots)
    J = found.fit.J if isinstance(found.fit.J, np.ndarray) else found.fit.J.toarray()
    if n > MODE_ROOTS or isolated(J, n, sysm.L):
        return None
    held: list[int] = []
    for c in range(n - 1):
        held.append(c)
        left = [d for d in range(n) if d not in held]
        if isolated(_columns(J, left), len(left), sysm.L):
            break
    else:
        return None
    rest = held_group(group, found.fit.roots, held)
    done = enumerate_held(rest, {group.roots[c]: found.fit.roots[c] for c in held})
    if done is None or not done.complete or not done.fits:
        return None
    branches = [found]
    order = [d for d in range(n) if d not in held]
    for f in done.fits:
        roots = list(found.fit.roots)
        for i, d in enumerate(order):
            roots[d] = f.roots[i]
        fit = levenberg_marquardt(sysm, roots, max_iter=20)
        if not fit.ok:
            continue
        poses = sysm.poses(fit.roots, False)
        if all(_distance(poses, b.poses, group.keys, sysm.L) > SAME_BRANCH for b in branches):
            branches.append(Branch(fit, poses))
    return GroupResult(branches, found.fit, True, modes=True)
