"""The final check of a placement, batched: the same residuals as `residuals.py`,
computed for all relations of one kind at once with numpy (the per-statement
loop cost ~100 us each; this is ~100x less). Actions and grasps, which are few,
use the per-statement terms.
"""
from __future__ import annotations

from array import array
from typing import Any

import numpy as np

from rapt.model import ActionKind, FeatureKind, Model, RelationKind
from rapt.network.build import grasp_periods, moved_together
from rapt.solve.check import Poses, Violation, statement_terms

FK = FeatureKind
RK = RelationKind
_CHUNK = 2048   # relations per batch: about 2 MB of arrays a chunk; smaller chunks cost time


def _rot_defect(Ra: np.ndarray, Rb: np.ndarray) -> np.ndarray:
    """Per row: max |skew(Ra^T Rb)| and the trace defect, as in residuals._rot_residual."""
    M = np.einsum("nji,njk->nik", Ra, Rb)
    skew = np.stack([M[:, 2, 1] - M[:, 1, 2], M[:, 0, 2] - M[:, 2, 0], M[:, 1, 0] - M[:, 0, 1]], axis=1) * 0.5
    tr = (3.0 - np.trace(M, axis1=1, axis2=2)) * 0.5
    return np.maximum(np.max(np.abs(skew), axis=1), np.abs(tr))


def _stacked(arrays: list[np.ndarray]) -> np.ndarray:
    """np.stack of same-shape arrays (np.array builds the same array, several times faster)."""
    out = np.array(arrays, dtype=float)
    return out if out.ndim == 3 else np.stack(arrays)


def _relation_sizes(model: Model, poses: Poses) -> np.ndarray:
    rels = model.relations
    n = len(rels)
    size = np.zeros(n)
    # one pass: per (kind, other feature kind) the relation indices, the rows of their
    # feature frames in F_all (frames of equal geometry are shared arrays: each distinct one
    # is stacked once), and their two poses, as references: the poses are stacked a chunk
    # at a time, never all at once (a copy of every pose, with an index of the keys, was a
    # third of the check's peak). Not by joining their bytes, though faster: numpy keeps
    # buffer information on every array exported, 72 B a pose for the rest of its life.
    groups: dict[object, tuple[Any, ...]] = {}
    features = {name: body.features for name, body in model.bodies.items()}
    frames: list[np.ndarray] = []
    frame_row: dict[int, int] = {}
    fix_idx: list[int] = []
    fix_poses: list[np.ndarray] = []
    FIX_BODY, AGAINST, FACE, SHAFT = RK.FIX_BODY, RK.AGAINST, FK.FACE, FK.SHAFT
    for i, r in enumerate(rels):
        kind = r.kind
        if kind is FIX_BODY:
            fix_idx.append(i)
            fix_poses.append(poses[(r.body, r.situation)])  # type: ignore[index]
            continue
        ra, rb = r.a, r.b
        fa = ra.resolved or features[ra.body][ra.feature]  # type: ignore[union-attr]
        fb = rb.resolved or features[rb.body][rb.feature]  # type: ignore[union-attr]
        if kind is AGAINST:
            if fa.kind is not FACE:
                fa, fb, ra, rb = fb, fa, rb, ra
            key: object = (kind, fb.kind)
        else:
            key = kind
        g = groups.get(key)
        if g is None:
            other = fb.kind if kind is AGAINST else None
            # only a face against a shaft reads the radius
            g = groups[key] = (kind, other, array("q"), [], [], [] if other is SHAFT else None)
        A, B = fa.feature2body, fb.feature2body
        ja = frame_row.get(id(A))
        if ja is None:
            ja = frame_row[id(A)] = len(frames)
            frames.append(A)
        jb = frame_row.get(id(B))
        if jb is None:
            jb = frame_row[id(B)] = len(frames)
            frames.append(B)
        s = r.situation
        g[2].extend((i, ja, jb))  # type: ignore[union-attr]
        g[3].append(poses[(ra.body, s)])  # type: ignore[union-attr]
        g[4].append(poses[(rb.body, s)])  # type: ignore[union-attr]
        if g[5] is not None:
            g[5].append(fb.radius or 0.0)
    for start in range(0, len(fix_idx), _CHUNK):
        stop = start + _CHUNK
        P = _stacked(fix_poses[start:stop])
        size[fix_idx[start:stop]] = np.maximum(np.max(np.abs(P[:, :3, 3]), axis=1),
                                               _rot_defect(np.broadcast_to(np.eye(3), (P.shape[0], 3, 3)),
                                                           P[:, :3, :3]))
    F_all = _stacked(frames) if frames else np.zeros((0, 4, 4))
    for kind, other, rows, Pa_list, Pb_list, rad in groups.values():
        table = np.frombuffer(rows, dtype=np.int64).reshape(-1, 3)  # the rows as they are, no copy
        radii = None if rad is None else np.array(rad)
        # in chunks: the gathered poses and frames of a whole group would set the peak
        # memory of the solve; each row is computed on its own, so chunks change nothing
        for start in range(0, table.shape[0], _CHUNK):
            stop = start + _CHUNK
            idx, Fa, Fb = table[start:stop].T
            size[idx] = _group_sizes(kind, other, _stacked(Pa_list[start:stop]), F_all[Fa],
                                     _stacked(Pb_list[start:stop]), F_all[Fb],
                                     None if radii is None else radii[start:stop])
    return size


def _group_sizes(kind: RelationKind, other: FeatureKind | None, Pa: np.ndarray, Fa: np.ndarray, Pb: np.ndarray,
                 Fb: np.ndarray, rad: np.ndarray | None) -> np.ndarray:
    """The residual size of each relation of one kind (and other feature kind, for AGAINST)."""
    Wa = np.matmul(Pa, Fa)
    Wb = np.matmul(Pb, Fb)
    oa, za, ob, zb = Wa[:, :3, 3], Wa[:, :3, 2], Wb[:, :3, 3], Wb[:, :3, 2]
    d = ob - oa
    dist = np.einsum("ni,ni->n", d, za)
    amax = lambda a: np.max(np.abs(a), axis=1)  # noqa: E731
    if kind is RK.AGAINST:
        if other is FK.FACE:
            s = np.maximum(amax(za + zb), np.abs(dist))
        elif other is FK.SHAFT:
            s = np.maximum(np.abs(np.einsum("ni,ni->n", za, zb)), np.abs(dist - rad))
        elif other is FK.EDGE:
            s = np.maximum(np.abs(np.einsum("ni,ni->n", za, zb)), np.abs(dist))
        else:
            s = np.abs(dist)
    elif kind is RK.FITS:
        s = np.maximum(amax(za + zb), amax(np.cross(d, za)))
    elif kind is RK.COAXIAL:
        s = np.maximum(amax(za - zb), amax(np.cross(d, za)))
    elif kind is RK.COPLANAR:
        s = np.maximum(amax(za - zb), np.abs(dist))
    elif kind is RK.PARLEL:
        s = amax(za - zb)
    else:  # FIX of two features
        s = np.maximum(amax(ob - oa), _rot_defect(Wa[:, :3, :3], Wb[:, :3, :3]))
    return s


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
        moving = set() if act.kind in (ActionKind.GRASP, ActionKind.RELEASE) else moved_together(act.body, k, periods)
        for b in model.bodies:
            if b not in moving:
                still0.append(poses[(b, k)])
                still1.append(poses[(b, k + 1)])
                still_meta.append((act, b))
    for start in range(0, len(still0), _CHUNK):
        stop = start + _CHUNK
        P0, P1 = _stacked(still0[start:stop]), _stacked(still1[start:stop])
        s = np.maximum(np.max(np.abs(P1[:, :3, 3] - P0[:, :3, 3]), axis=1), _rot_defect(P0[:, :3, :3], P1[:, :3, :3]))
        for j in np.nonzero(s > lim)[0]:
            act, b = still_meta[start + int(j)]
            out.append(Violation(act.span.line, f"{b} stays put during: {act.text}", float(s[j]), (b,),
                             ((b, act.situation), (b, act.situation + 1))))
    for t in statement_terms(model, relations=False, still=False):
        res = t.residual(poses)
        if res.size and float(np.max(np.abs(res))) > lim:
            out.append(Violation(t.line, t.text, float(np.max(np.abs(res))), tuple(sorted({k[0] for k in t.keys})), t.keys))
    return out
