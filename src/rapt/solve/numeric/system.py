"""The least-squares system: statements over unknown poses ("roots").

Every body instance either follows a root rigidly (instance2world = root2world @
instance2root) or is fixed at a known pose. The unknowns are, per root, spatial
exponential coordinates x = (v / L, w): a step moves root2world to exp(x^) @ root2world
(L the task's length scale, so the translation is counted in units of L); length
residuals are divided by L. Both scalings make every number of the system
dimensionless, so one tolerance serves lengths and angles.

Shapes: a system of n roots and m residual rows has a residual of shape (m,) and a
Jacobian of shape (m, 6 n), dense up to `DENSE_MAX` columns, CSR above.
"""
from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import TypeAlias

import numpy as np
import scipy.sparse as sp

from rapt.algebra.transforms import exp_fast, exp_fast_batch
from rapt.solve.check import Key
from rapt.solve.jacobians import Linear
from rapt.solve.numeric.batched import Batches
from rapt.solve.numeric.tolerances import DENSE_MAX

MOVE_BATCHED = 6          # roots from which `System.move` exponentiates them all at once
Matrix: TypeAlias = "np.ndarray | sp.csr_matrix"
# how an instance follows its root: (the root's column, instance2root; None if it is the root)
Follow: TypeAlias = "tuple[int, np.ndarray | None]"


class System:
    """Statements `lins` over `nroots` unknown roots; `inst` says which root each moving
    instance follows, `fixed` holds the poses of the instances that do not move."""

    def __init__(self, lins: Sequence[Linear], inst: Mapping[Key, Follow],
                 fixed: Mapping[Key, np.ndarray], nroots: int, L: float) -> None:
        self.lins = list(lins)
        self.inst = dict(inst)
        self.fixed = dict(fixed)
        self.nroots = nroots
        self.L = L
        self.ncols = 6 * nroots
        self.dense = self.ncols <= DENSE_MAX
        colscale = np.r_[np.full(3, L), np.ones(3)]
        self._colscale = colscale
        offsets: list[int] = []
        r0 = 0
        for lin in self.lins:
            offsets.append(r0)
            r0 += lin.length_rows.size
        self.nrows = r0
        self._offsets = offsets
        self.offsets = tuple(offsets)    # the first residual row of each statement
        self.length_rows = (np.concatenate([lin.length_rows for lin in self.lins]) if self.lins
                            else np.zeros(0, bool))
        self.rowscale = np.where(self.length_rows, 1.0 / L, 1.0)
        # every instance a statement reads, in one stacked array of poses: the moving ones
        # first (rebuilt from the roots each evaluation), then the fixed ones, then the
        # world's identity
        keys = list(dict.fromkeys(k for lin in self.lins for k in lin.keys))
        moving = [k for k in keys if k in self.inst]
        still = [k for k in keys if k not in self.inst]
        self._slot_of = {k: i for i, k in enumerate(moving + still)}
        self._nmoving = len(moving)
        eye = np.eye(4)
        self._mov_cols = np.array([self.inst[k][0] for k in moving], dtype=np.intp)
        self._mov_n2r = np.array([eye if self.inst[k][1] is None else self.inst[k][1] for k in moving]).reshape(-1, 4, 4)
        base = np.empty((len(keys) + 1, 4, 4))
        for i, k in enumerate(still):
            base[len(moving) + i] = self.fixed[k]
        base[len(keys)] = eye
        self._base = base
        slot_of = self._slot_of
        inst = self.inst
        self._batches = Batches(self.lins, offsets, self.nrows, lambda lin, j: slot_of[lin.keys[j]],
                                lambda lin, j: inst[lin.keys[j]][0] if lin.keys[j] in inst else -1, len(keys))
        rows, cols = self._batches.rows, self._batches.cols
        self._rows, self._cols = rows, cols
        self._colscale_all = np.tile(colscale, nroots)
        self._val_scale = self.rowscale[rows] * colscale[cols % 6]
        flat = rows * self.ncols + cols
        # dense and no two blocks on one entry (two instances of one root in a statement):
        # the entries are written at once, not summed
        self._flat = flat if self.dense else None
        self._summed = bool(self.dense and np.unique(flat).size != flat.size)

    def stacked(self, roots: Sequence[np.ndarray]) -> np.ndarray:
        """The pose of every instance the statements read (slots, 4, 4), from the roots."""
        P = self._base.copy()
        if self._nmoving:
            R = np.array(roots).reshape(-1, 4, 4)
            P[:self._nmoving] = R[self._mov_cols] @ self._mov_n2r
        return P

    def poses(self, roots: Sequence[np.ndarray], with_fixed: bool = True) -> dict[Key, np.ndarray]:
        """instance2world of every instance (only the moving ones without `with_fixed`)."""
        out = dict(self.fixed) if with_fixed else {}
        for k, (c, n2r) in self.inst.items():
            out[k] = roots[c] if n2r is None else roots[c] @ n2r
        return out

    def evaluate(self, roots: Sequence[np.ndarray]) -> tuple[np.ndarray, Matrix]:
        """The scaled residual (nrows,) and the scaled Jacobian (nrows, ncols) with respect
        to x = (v / L, w) per root: a dense array for small systems, CSR for large ones."""
        res, vals = self._batches.evaluate(self.stacked(roots))
        r = res * self.rowscale
        v = vals * self._val_scale
        if self._flat is not None:
            if self._summed:
                dense: np.ndarray = np.bincount(self._flat, weights=v, minlength=self.nrows * self.ncols)
            else:
                dense = np.zeros(self.nrows * self.ncols)
                dense[self._flat] = v
            return r, dense.reshape(self.nrows, self.ncols)
        return r, sp.csr_matrix((v, (self._rows, self._cols)), shape=(self.nrows, self.ncols))

    def residual(self, roots: Sequence[np.ndarray]) -> np.ndarray:
        """The scaled residual alone (nrows,)."""
        return self._batches.residual(self.stacked(roots)) * self.rowscale

    def move(self, roots: Sequence[np.ndarray], dx: np.ndarray) -> list[np.ndarray]:
        """The roots after the step dx (shape (ncols,), scaled coordinates): every root's
        exponential and product at once, equal bit for bit to `move_plain` (tested);
        below `MOVE_BATCHED` roots, where numpy's overhead outweighs the loop, by it."""
        if len(roots) < MOVE_BATCHED:
            return self.move_plain(roots, dx)
        X = dx.reshape(-1, 6) * self._colscale
        moved = exp_fast_batch(X) @ np.array(roots).reshape(-1, 4, 4)
        return list(moved)

    def move_plain(self, roots: Sequence[np.ndarray], dx: np.ndarray) -> list[np.ndarray]:
        """The reference of `move`: one exponential and product per root."""
        colscale = self._colscale
        return [exp_fast(dx[6 * i:6 * i + 6] * colscale) @ P for i, P in enumerate(roots)]

    def restricted(self, unknown: Sequence[int], lins: Sequence[Linear],
                   roots: Sequence[np.ndarray]) -> System:
        """The statements `lins` over the roots `unknown` (columns of this system) alone,
        every other instance held where `roots` (this system's roots) puts it."""
        col = {c: i for i, c in enumerate(unknown)}
        inst: dict[Key, Follow] = {}
        fixed: dict[Key, np.ndarray] = {}
        for k in {k for lin in lins for k in lin.keys}:
            if k in self.inst:
                c, n2r = self.inst[k]
                if c in col:
                    inst[k] = (col[c], n2r)
                else:
                    fixed[k] = roots[c] if n2r is None else roots[c] @ n2r
            else:
                fixed[k] = self.fixed[k]
        return System(lins, inst, fixed, len(unknown), self.L)
