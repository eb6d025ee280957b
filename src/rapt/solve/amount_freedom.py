"""The freedom unknown amounts leave, at the solution, to first order.

Every statement of the program, with the amounts at their values, is one block of rows
of a Jacobian over every body instance's pose (columns x, six per instance) and the
amounts (columns a, one each: the residuals' derivative along the amount, by a central
difference). A motion keeps every statement to first order when J_x dx + J_a da = 0.

- The combinations da of the amounts whose column J_a da lies in the range of J_x are the
  amounts' freedom: an amount is free (dof 1) when some such combination moves it; one
  whose column is not in that range is fixed (dof 0), however many bodies could move.
- For each such combination, dx with J_x dx = -J_a da (least squares, the least norm) is
  the motion the bodies make with the amounts: a body instance gains a DOF where that
  motion is not one of its own (its freedom at fixed amounts), and shares it with the
  others that move with the amount ("W free: JAW1 and JAW2 move together"). A free amount
  whose motion every body already has adds no DOF to any.

That is the count the oracle makes with each amount one more column, whether the bodies
were placed by the symbolic rules or by the numeric back end.
"""
from __future__ import annotations

from dataclasses import replace

import numpy as np
import scipy.sparse as sp

from rapt.algebra import transforms as tf
from rapt.model import Model
from rapt.solve.check import Key, statement_terms
from rapt.solve.jacobians import linearize
from rapt.solve.motions import Freedom
from rapt.solve.numeric.nullspace import null_basis, root_freedom
from rapt.solve.numeric.system import System
from rapt.solve.numeric.tolerances import BLOCK_TOL
from rapt.solve.result import Solution, SolvedAmount

__all__ = ["AmountFreedom", "amount_freedom", "with_amount_freedom", "with_free_motions"]

_DENSE_COLS = 1200      # the instances tied to the amounts are counted up to this many columns
_STEP = 1e-4            # the central difference along an amount (mm or degrees)
_MOVES = 1e-9           # a body's motion per unit amount below this (mm / L, rad) is none


class AmountFreedom:
    """`dof` per amount; `gain[(body, situation)]`: the DOF the instance gains from the
    amounts (its block of the null space with the amounts' columns, less without them);
    `motions[(body, situation)]`: the world twists (rows (v, w), v in mm, per unit of the
    free combinations) the instance makes as the amounts move. A numeric solution is
    accepted within a tolerance, and a fixed amount found from it is as near its root as
    that allows: `correction` is the least-squares step of the linearised statements,
    poses and amounts together, towards the root (`misfit` says how near it is now)."""

    def __init__(self, dof: dict[str, int], gain: dict[Key, int], motions: dict[Key, np.ndarray],
                 correction: dict[str, float], misfit: float) -> None:
        self.dof = dof
        self.gain = gain
        self.motions = motions
        self.correction = correction    # per fixed amount: the Gauss-Newton step to its root
        self.misfit = misfit            # the largest scaled residual of the statements there


def _system(model: Model, keys: list[Key], L: float) -> System:
    inst = {k: (i, None) for i, k in enumerate(keys)}
    return System(linearize(model, statement_terms(model)), inst, {}, len(keys), L)


def amount_freedom(model: Model, values: dict[str, float], solution: Solution, scale: float) -> AmountFreedom | None:
    """The amounts' freedom at `solution` (see the module); `model` keeps the uses of the
    amounts, `values` their values. None where the statements the amounts touch tie too
    many instances together to count densely (`_DENSE_COLS`)."""
    from rapt.solve.coupled import substituted

    L = max(1.0, scale)
    keys = [(b, s.index) for s in solution.situations for b in s.bodies]
    roots = [solution.pose(*k) for k in keys]
    names = list(values)
    rall, Jall = _system(substituted(model, values), keys, L).evaluate(roots)
    cols = []
    for n in names:
        up = _system(substituted(model, {**values, n: values[n] + _STEP}), keys, L).residual(roots)
        down = _system(substituted(model, {**values, n: values[n] - _STEP}), keys, L).residual(roots)
        cols.append((up - down) / (2 * _STEP))
    Aall = np.array(cols).T.reshape(-1, len(names))
    rows, members = _component(Jall, Aall, len(keys))
    if 6 * len(members) > _DENSE_COLS:
        return None
    pose_cols = np.concatenate([np.arange(6 * i, 6 * i + 6) for i in members]) if members else np.zeros(0, int)
    J = (Jall[rows][:, pose_cols].toarray() if isinstance(Jall, sp.csr_matrix) else Jall[np.ix_(rows, pose_cols)])
    A = Aall[rows]
    norms = np.maximum(np.linalg.norm(A, axis=0), 1e-300)
    N0 = null_basis(J)
    N1 = null_basis(np.hstack([J, A / norms]))
    npose = 6 * len(members)
    dof = {n: int(np.linalg.svd(N1[npose + i:npose + i + 1], compute_uv=False).max(initial=0.0) > BLOCK_TOL)
           for i, n in enumerate(names)}
    gain: dict[Key, int] = {}
    for pos, i in enumerate(members):
        more = root_freedom(N1[:npose], pos, L).shape[0] - root_freedom(N0, pos, L).shape[0]
        if more > 0:
            gain[keys[i]] = more
    motions: dict[Key, np.ndarray] = {}
    amounts_null = N1[npose:]                       # (k, nnull): the amounts' part of each motion
    u, sv, _ = np.linalg.svd(amounts_null, full_matrices=False)
    T = u[:, sv > BLOCK_TOL] / norms[:, None]       # (k, d): the free combinations, unscaled
    if T.size:
        T = T / T[np.argmax(np.abs(T), axis=0), np.arange(T.shape[1])]    # each: a unit of its main amount
    if T.size:
        D = _least_squares(J, -(A @ T))             # (npose, d): the least motion of the bodies
        for pos, i in enumerate(members):
            block = D[6 * pos:6 * pos + 6].T.copy()     # (d, 6) scaled (v / L, w)
            if np.max(np.abs(block)) > _MOVES:
                block[:, :3] *= L
                motions[keys[i]] = block
    step = _least_squares(np.hstack([J, A]), -rall[rows])[npose:]
    correction = {n: float(step[i]) for i, n in enumerate(names) if not dof[n]}
    misfit = float(np.max(np.abs(rall))) if rall.size else 0.0
    return AmountFreedom(dof, gain, motions, correction, misfit)


def _component(J: np.ndarray | sp.csr_matrix, A: np.ndarray, n: int) -> tuple[np.ndarray, list[int]]:
    """The rows and instances tied to the amounts: the instances of the rows an amount
    enters, and every instance a statement links to one of them, transitively."""
    Jc = sp.csr_matrix(J)
    Jc.eliminate_zeros()
    nz = sp.csr_matrix((np.ones(Jc.nnz), Jc.indices // 6, Jc.indptr), shape=(Jc.shape[0], n))
    nz.sum_duplicates()
    seed_rows = np.flatnonzero(np.any(A != 0.0, axis=1))
    inst = set(int(c) for c in nz[seed_rows].indices)
    todo = list(inst)
    by_inst = nz.T.tocsr()
    while todo:
        i = todo.pop()
        for r in by_inst.indices[by_inst.indptr[i]:by_inst.indptr[i + 1]]:
            for c in nz.indices[nz.indptr[r]:nz.indptr[r + 1]]:
                if int(c) not in inst:
                    inst.add(int(c))
                    todo.append(int(c))
    members = sorted(inst)
    mask = np.zeros(n, bool)
    mask[members] = True
    rows = np.flatnonzero((np.asarray(nz @ mask.astype(float)).ravel() > 0) | np.any(A != 0.0, axis=1))
    return rows, members


def _least_squares(J: np.ndarray, B: np.ndarray) -> np.ndarray:
    """The least-norm X with J X = B in the least-squares sense (singular values of J below
    1e-8 of the largest counted as none, as the null space is)."""
    X: np.ndarray = np.linalg.lstsq(J, B, rcond=1e-8)[0]
    return X


def with_amount_freedom(solution: Solution, amounts: dict[str, SolvedAmount], found: AmountFreedom,
                        scale: float) -> Solution:
    """`solution` with each amount's dof from `found`, and the motion the free ones give:
    each body instance that moves with them keeps one more DOF where that motion is not one
    of its own, shared with the others that move with it."""
    free = tuple(n for n, a in amounts.items() if found.dof.get(n, a.dof))
    names = tuple(sorted({b for b, _ in found.gain}))
    label = " and ".join(free)
    situations = []
    for s in solution.situations:
        bodies = {}
        for b, p in s.bodies.items():
            xi = found.motions.get((b, s.index))
            if xi is None or not free:
                bodies[b] = p
                continue
            f = p.freedom
            others = tuple(n for n in names if n != b)
            together = (f"{label} free: {' and '.join(names)} move together" if others else
                        f"{label} free: {b} moves with it")
            more = found.gain.get((b, s.index), 0)
            if more == 0:
                # the motion the amount gives is one the body has already
                bodies[b] = replace(p, freedom=replace(f, amounts=(*f.amounts, *free)))
                continue
            basis = np.vstack([f.twists, xi[:more]])
            basis.flags.writeable = False
            text = together if f.dof == 0 else f"{f.describe()}; and {together}"
            bodies[b] = replace(p, freedom=Freedom(f.dof + more, text, basis, None, None, others,
                                                   (*f.amounts, *free), f.instantaneous))
        situations.append(replace(s, bodies=bodies))
    amounts_out = {n: (replace(a, dof=found.dof[n], fixed_by=() if found.dof[n] else a.fixed_by)
                       if n in found.dof else a) for n, a in amounts.items()}
    return replace(solution, situations=situations, amounts=amounts_out)


def with_free_motions(solution: Solution, moved: Solution, amount: SolvedAmount, step: float,
                      scale: float) -> Solution:
    """The fallback where the amounts tie too many instances to count densely
    (`amount_freedom` is None): `solution` (at the amount's value) with the motion a free
    amount gives, read from `moved` (solved again with the amount `step` further): each
    body instance whose pose differs keeps one more DOF where that motion is not one of its
    own twists, shared with the others that move with it. Right where the bodies' twists
    are their first-order freedom and the step moves only what the amount drives (the
    symbolic placement, nearest the reference)."""

    twists: dict[tuple[str, int], np.ndarray] = {}
    for s, t in zip(solution.situations, moved.situations):
        for b, p in s.bodies.items():
            q = t.bodies[b].pose
            if not np.allclose(p.pose, q, atol=1e-9 * max(1.0, step), rtol=0.0):
                twists[(b, s.index)] = tf.log(q @ tf.inverse(p.pose)) / step
    names = tuple(sorted({b for b, _ in twists}))
    situations = []
    for s in solution.situations:
        bodies = {}
        for b, p in s.bodies.items():
            xi = twists.get((b, s.index))
            if xi is None:
                bodies[b] = p
                continue
            f = p.freedom
            others = tuple(n for n in names if n != b)
            together = f"{amount.name} free: {' and '.join(names)} move together" if others else \
                f"{amount.name} free: {b} moves with it"
            basis = np.vstack([f.twists, xi[None, :]])
            scaled = basis / np.r_[np.full(3, max(1.0, scale)), np.ones(3)]   # (v / L, w)
            if np.linalg.matrix_rank(scaled, tol=1e-9) <= f.dof:
                # the motion the amount gives is one the body has already (another amount's)
                bodies[b] = replace(p, freedom=replace(f, amounts=(*f.amounts, amount.name)))
                continue
            basis.flags.writeable = False
            text = together if f.dof == 0 else f"{f.describe()}; and {together}"
            bodies[b] = replace(p, freedom=Freedom(f.dof + 1, text, basis, None, None, others,
                                                   (*f.amounts, amount.name), f.instantaneous))
        situations.append(replace(s, bodies=bodies))
    return replace(solution, situations=situations)
