"""A system's statements evaluated in batches: one call of a variant's batched jacobian for
every statement of that variant, instead of one closure call per statement.

Statements of one kind share their formulas (`rapt.relations`): what differs is the two
feature frames, the parameters and which poses they read. `Batches` gathers those once,
and `evaluate(P)` reads every statement's poses from one stacked array P (K + 1, 4, 4) of
instance poses (the last entry the world's identity), calls each variant's jacobian once,
and returns the residual and the Jacobian's entries in one fixed order (`rows`, `cols`),
so the caller assembles a dense or sparse matrix without a loop over statements. Terms
with no batched form (actions, carried bodies) are evaluated one by one.
"""
from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from rapt.solve.jacobians import Linear

__all__ = ["Batches"]


class _Group:
    """The statements of one batched jacobian: their frames, parameters and slots."""

    def __init__(self, fn: Callable[..., tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]],
                 members: list[tuple[int, Linear]], slot: Callable[[Linear, int], int], ident: int) -> None:
        self.fn = fn
        self.lins = [i for i, _ in members]
        specs = [lin.batch for _, lin in members]
        assert all(s is not None for s in specs)
        self.Fa = np.array([s.Fa for s in specs if s is not None])
        self.Fb = np.array([s.Fb for s in specs if s is not None])
        self.params = np.array([s.params for s in specs if s is not None]).reshape(len(specs), -1)
        self.ia = np.array([ident if s.a < 0 else slot(lin, s.a) for s, (_, lin) in zip(specs, members) if s],
                           dtype=np.intp)
        self.ib = np.array([ident if s.b < 0 else slot(lin, s.b) for s, (_, lin) in zip(specs, members) if s],
                           dtype=np.intp)
        # which key index each side is (for the columns): -1 the world
        self.ka = np.array([s.a for s in specs if s is not None], dtype=np.intp)
        self.kb = np.array([s.b for s in specs if s is not None], dtype=np.intp)
        self.m = int(members[0][1].length_rows.size)


class Batches:
    """The statements `lins`, their instance poses read from slots of a stacked array.

    `slot(lin, j)` is the index in that array of the pose of `lin.keys[j]`; `column(lin, j)`
    the unknown root it follows (-1: fixed). `offsets[i]` is the first residual row of
    statement i. After construction, `rows` and `cols` (int arrays, one per stored
    Jacobian entry) say where each entry of `evaluate`'s values goes."""

    def __init__(self, lins: Sequence[Linear], offsets: Sequence[int], nrows: int,
                 slot: Callable[[Linear, int], int], column: Callable[[Linear, int], int], ident: int) -> None:
        self.nrows = nrows
        by_fn: dict[int, list[tuple[int, Linear]]] = {}
        singles: list[int] = []
        for i, lin in enumerate(lins):
            if lin.batch is None:
                singles.append(i)
            else:
                by_fn.setdefault(id(lin.batch.jacobian), []).append((i, lin))
        self.groups = [_Group(members[0][1].batch.jacobian, members, slot, ident)  # type: ignore[union-attr]
                       for members in by_fn.values()]
        self.singles = singles
        self._lins = list(lins)
        self._slot = slot
        rows: list[np.ndarray] = []
        cols: list[np.ndarray] = []
        # per group: the residual rows (n, m); per side, the statements with a moving key
        self._res_rows: list[np.ndarray] = []
        self._sides: list[tuple[np.ndarray, np.ndarray]] = []   # (mask a, mask b) per group
        six = np.arange(6)
        for g in self.groups:
            r0 = np.array([offsets[i] for i in g.lins], dtype=np.intp)
            R = r0[:, None] + np.arange(g.m)[None, :]
            self._res_rows.append(R)
            ca = np.array([-1 if k < 0 else column(lins[i], k) for i, k in zip(g.lins, g.ka)], dtype=np.intp)
            cb = np.array([-1 if k < 0 else column(lins[i], k) for i, k in zip(g.lins, g.kb)], dtype=np.intp)
            ma, mb = ca >= 0, cb >= 0
            self._sides.append((ma, mb))
            for mask, c in ((ma, ca), (mb, cb)):
                if mask.any():
                    rows.append(np.repeat(R[mask], 6, axis=1).ravel())
                    cols.append((6 * c[mask][:, None, None] + six[None, None, :]
                                 + np.zeros((1, g.m, 1), dtype=np.intp)).ravel())
        self._single_cols: list[list[int]] = []
        for i in singles:
            lin = lins[i]
            nrows_i = int(lin.length_rows.size)
            mine = [column(lin, j) for j in range(len(lin.keys))]
            self._single_cols.append(mine)
            for col in mine:
                if col >= 0:
                    rows.append(np.repeat(np.arange(offsets[i], offsets[i] + nrows_i), 6))
                    cols.append(np.tile(np.arange(6 * col, 6 * col + 6), nrows_i))
        self._single_rows = [offsets[i] for i in singles]
        self.rows = np.concatenate(rows) if rows else np.zeros(0, dtype=np.intp)
        self.cols = np.concatenate(cols) if cols else np.zeros(0, dtype=np.intp)

    def evaluate(self, P: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The residual (nrows,) and the Jacobian's entries in the order of `rows`, `cols`,
        for the instance poses P (slots, 4, 4)."""
        res = np.empty(self.nrows)
        vals: list[np.ndarray] = []
        for g, R, (ma, mb) in zip(self.groups, self._res_rows, self._sides):
            Wa = P[g.ia] @ g.Fa
            Wb = P[g.ib] @ g.Fb
            r, Ja, Jb, _ = g.fn(Wa, Wb, g.params)
            res[R] = r
            if ma.any():
                vals.append(Ja[ma].ravel())
            if mb.any():
                vals.append(Jb[mb].ravel())
        for i, mine, r0 in zip(self.singles, self._single_cols, self._single_rows):
            lin = self._lins[i]
            r, blocks = lin.evaluate([P[self._slot(lin, j)] for j in range(len(lin.keys))])
            res[r0:r0 + r.size] = r
            for c, B in zip(mine, blocks):
                if c >= 0:
                    vals.append(np.asarray(B).ravel())
        return res, (np.concatenate(vals) if vals else np.zeros(0))

    def residual(self, P: np.ndarray) -> np.ndarray:
        """The residual alone (nrows,)."""
        return self.evaluate(P)[0]
