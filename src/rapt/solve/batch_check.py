"""The final check of a placement, batched: the relations' own batched residuals
(`rapt.relations`), evaluated for all relations of one variant at once (the per-statement
loop, `check.violations`, costs ~100 us each; this is ~100x less). Bodies that stay put are
batched too; actions and grasps, which are few, use the per-statement terms.
"""
from __future__ import annotations

import math
from array import array
from typing import Any

import numpy as np

from rapt.model import Model, RelationKind
from rapt.model.grasps import grasp_periods, moved_together
from rapt.relations import ACTIONS, FIX_BODY_VARIANT, RELATIONS, Variant
from rapt.relations.rigid import frames_residual
from rapt.solve.check import Key, Poses, Violation, statement_terms

RK = RelationKind
_EYE = np.eye(4)
_EYE.flags.writeable = False
_CHUNK = 2048   # relations per batch: about 2 MB of arrays a chunk; smaller chunks cost time


def _stacked(arrays: list[np.ndarray]) -> np.ndarray:
    """np.stack of same-shape arrays (np.array builds the same array, several times faster)."""
    out = np.array(arrays, dtype=float)
    return out if out.ndim == 3 else np.stack(arrays)


class _Group:
    """The relations of one variant: their indices and frame rows, their two poses (as
    references, stacked a chunk at a time) and, where the variant has any, their parameters."""

    __slots__ = ("variant", "rows", "Pa", "Pb", "params")

    def __init__(self, variant: Variant) -> None:
        self.variant = variant
        self.rows = array("q")                  # (relation index, row of Fa, row of Fb) triples
        self.Pa: list[np.ndarray] = []
        self.Pb: list[np.ndarray] = []
        # flat, a row of len(param_names) per relation (np.array over a list of tuples cost
        # more than the statements' own parameter calls)
        self.params: array[float] | None = array("d") if variant.param_names else None


def _relation_sizes(model: Model, poses: Poses) -> np.ndarray:
    """max |residual| of every relation, by the variants' batched residuals."""
    rels = model.relations
    size = np.zeros(len(rels))
    # one pass: per variant the relation indices, the rows of their feature frames in F_all
    # (frames of equal geometry are shared arrays: each distinct one is stacked once), and
    # their two poses, as references: the poses are stacked a chunk at a time, never all at
    # once (a copy of every pose, with an index of the keys, was a third of the check's
    # peak). Not by joining their bytes, though faster: numpy keeps buffer information on
    # every array exported, 72 B a pose for the rest of its life.
    groups: dict[int, _Group] = {}
    # (kind, feature kind a, feature kind b) -> the variant's group (its appenders bound
    # once: this loop runs once per relation), and whether the statement is swapped to it
    chosen: dict[tuple[object, ...], tuple[_Group, bool, Any, Any, Any, Any, Any]] = {}
    features = {name: body.features for name, body in model.bodies.items()}
    frames: list[np.ndarray] = [_EYE]
    frame_row: dict[int, int] = {id(_EYE): 0}
    FIX_BODY = RK.FIX_BODY
    body_fix = _Group(FIX_BODY_VARIANT)
    for i, r in enumerate(rels):
        kind = r.kind
        s = r.situation
        if kind is FIX_BODY:   # the world's frame against the body's: both feature frames the identity
            body_fix.rows.extend((i, 0, 0))
            body_fix.Pa.append(_EYE)
            body_fix.Pb.append(poses[(r.body, s)])  # type: ignore[index]
            continue
        ra, rb = r.a, r.b
        assert ra is not None and rb is not None
        fa = ra.resolved or features[ra.body][ra.feature]
        fb = rb.resolved or features[rb.body][rb.feature]
        vkey = (kind, fa.kind, fb.kind)  # the kinds hash by identity (rapt.vocabulary)
        hit = chosen.get(vkey)
        if hit is None:
            variant = RELATIONS[kind].variant(fa.kind, fb.kind)
            g = groups.get(id(variant))
            if g is None:
                g = groups[id(variant)] = _Group(variant)
            hit = chosen[vkey] = (g, variant.swapped(fa.kind, fb.kind), g.rows.extend, g.Pa.append, g.Pb.append,
                                  None if g.params is None else g.params.extend, variant.params)
        g, swapped, add_rows, add_a, add_b, add_params, params_of = hit
        if swapped:
            fa, fb, ra, rb = fb, fa, rb, ra
        A, B = fa.feature2body, fb.feature2body
        ja = frame_row.get(id(A))
        if ja is None:
            ja = frame_row[id(A)] = len(frames)
            frames.append(A)
        jb = frame_row.get(id(B))
        if jb is None:
            jb = frame_row[id(B)] = len(frames)
            frames.append(B)
        add_rows((i, ja, jb))
        add_a(poses[(ra.body, s)])
        add_b(poses[(rb.body, s)])
        if add_params is not None:
            add_params(params_of(fa, fb, r.offset))
    F_all = _stacked(frames)
    for g in (body_fix, *groups.values()):
        table = np.frombuffer(g.rows, dtype=np.int64).reshape(-1, 3)  # the rows as they are, no copy
        k = len(g.variant.param_names)
        params = np.frombuffer(g.params, dtype=float).reshape(-1, k) if g.params is not None else None
        # in chunks: the gathered poses and frames of a whole group would set the peak
        # memory of the solve; each row is computed on its own, so chunks change nothing
        for start in range(0, table.shape[0], _CHUNK):
            stop = start + _CHUNK
            idx, Fa, Fb = table[start:stop].T
            Wa = np.matmul(_stacked(g.Pa[start:stop]), F_all[Fa])
            Wb = np.matmul(_stacked(g.Pb[start:stop]), F_all[Fb])
            p = params[start:stop] if params is not None else np.zeros((idx.size, 0))
            size[idx] = np.max(np.abs(g.variant.residual(Wa, Wb, p)), axis=1)
    return size


def batched_violations(model: Model, poses: Poses, scale: float, tol: float = 1e-7) -> list[Violation]:
    """What `check.violations` finds, faster; same limit: `tol` times the scale."""
    lim = tol * max(1.0, scale)
    out: list[Violation] = []
    sizes = _relation_sizes(model, poses) if model.relations else np.zeros(0)
    for i in np.nonzero(sizes > lim)[0]:
        r = model.relations[int(i)]
        out.append(Violation(r.span.line, r.text, float(sizes[i]), tuple(sorted(set(r.bodies))),
                             tuple((b, r.situation) for b in r.bodies)))
    # bodies that stay put, batched; actions and grasps one by one
    periods = grasp_periods(model)
    still0: list[np.ndarray] = []
    still1: list[np.ndarray] = []
    still_meta = []
    for act in model.actions:
        k = act.situation
        moving = moved_together(act.body, k, periods) if ACTIONS[act.kind].moves else set()
        for b in model.bodies:
            if b not in moving:
                still0.append(poses[(b, k)])
                still1.append(poses[(b, k + 1)])
                still_meta.append((act, b))
    for start in range(0, len(still0), _CHUNK):
        stop = start + _CHUNK
        P0, P1 = _stacked(still0[start:stop]), _stacked(still1[start:stop])
        s = np.max(np.abs(frames_residual(P0, P1, np.zeros((P0.shape[0], 0)))), axis=1)
        for j in np.nonzero(s > lim)[0]:
            act, b = still_meta[start + int(j)]
            out.append(Violation(act.span.line, f"{b} stays put during: {act.text}", float(s[j]), (b,),
                             ((b, act.situation), (b, act.situation + 1))))
    for t in statement_terms(model, relations=False, still=False):
        res = t.residual(poses)
        if res.size and float(np.max(np.abs(res))) > lim:
            out.append(Violation(t.line, t.text, float(np.max(np.abs(res))), tuple(sorted({k[0] for k in t.keys})), t.keys))
    return out


def relation_misfit(model: Model, index: int, poses: dict[Key, np.ndarray]) -> tuple[float, float]:
    """(mm, rad) by which relation `index` misses at `poses` (angular rows: the sine)."""
    r = model.relations[index]
    if r.a is None or r.b is None:
        return 0.0, 0.0
    fa = r.a.resolved or model.bodies[r.a.body].features[r.a.feature]
    fb = r.b.resolved or model.bodies[r.b.body].features[r.b.feature]
    variant = RELATIONS[r.kind].variant(fa.kind, fb.kind)
    if variant.swapped(fa.kind, fb.kind):
        fa, fb = fb, fa
    Wa = (poses[(fa.body, r.situation)] @ fa.feature2body)[None]
    Wb = (poses[(fb.body, r.situation)] @ fb.feature2body)[None]
    p = np.array([variant.params(fa, fb, r.offset)], dtype=float).reshape(1, -1)
    res = np.abs(variant.residual(Wa, Wb, p)[0])
    rows = np.array(variant.length_rows, dtype=bool)
    lin = float(np.max(res[rows])) if rows.any() else 0.0
    ang = float(np.max(res[~rows])) if (~rows).any() else 0.0
    return lin, math.asin(min(1.0, ang))
