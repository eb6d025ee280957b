"""The final check of a placement, batched: the same residuals as `residuals.py`,
computed for all relations of one kind at once with numpy (the per-statement
loop cost ~100 us each; this is ~100x less). Actions and grasps, which are few,
use the per-statement terms.
"""
from __future__ import annotations

from typing import Any

import numpy as np

from rapt.model import ActionKind, FeatureKind, Model, RelationKind
from rapt.network.build import grasp_periods, moved_together
from rapt.solve.check import Poses, Violation, statement_terms

FK = FeatureKind
RK = RelationKind


def _rot_defect(Ra: np.ndarray, Rb: np.ndarray) -> np.ndarray:
    """Per row: max |skew(Ra^T Rb)| and the trace defect, as in residuals._rot_residual."""
    M = np.einsum("nji,njk->nik", Ra, Rb)
    skew = np.stack([M[:, 2, 1] - M[:, 1, 2], M[:, 0, 2] - M[:, 2, 0], M[:, 1, 0] - M[:, 0, 1]], axis=1) * 0.5
    tr = (3.0 - np.trace(M, axis1=1, axis2=2)) * 0.5
    return np.maximum(np.max(np.abs(skew), axis=1), np.abs(tr))


def _relation_sizes(model: Model, poses: Poses) -> np.ndarray:
    rels = model.relations
    n = len(rels)
    size = np.zeros(n)
    # one pass: per (kind, other feature kind) the indices and the arrays to stack
    groups: dict[tuple[RelationKind, FeatureKind | None], tuple[list[Any], ...]] = {}
    features = {name: body.features for name, body in model.bodies.items()}
    for i, r in enumerate(rels):
        if r.kind is RK.FIX_BODY:
            g = groups.setdefault((RK.FIX_BODY, None), ([], []))
            g[0].append(i)
            g[1].append(poses[(r.body, r.situation)])  # type: ignore[index]
            continue
        fa = features[r.a.body][r.a.feature]  # type: ignore[union-attr]
        fb = features[r.b.body][r.b.feature]  # type: ignore[union-attr]
        pa, pb = poses[(r.a.body, r.situation)], poses[(r.b.body, r.situation)]  # type: ignore[union-attr]
        if r.kind is RK.AGAINST and fa.kind is not FK.FACE:
            fa, fb, pa, pb = fb, fa, pb, pa
        g = groups.setdefault((r.kind, fb.kind if r.kind is RK.AGAINST else None), ([], [], [], [], [], []))
        g[0].append(i)
        g[1].append(pa)
        g[2].append(pb)
        g[3].append(fa.feature2body)
        g[4].append(fb.feature2body)
        g[5].append(fb.radius or 0.0)
    for (kind, other), data in groups.items():
        idx = data[0]
        if kind is RK.FIX_BODY:
            P = np.stack(data[1])
            size[idx] = np.maximum(np.max(np.abs(P[:, :3, 3]), axis=1),
                                   _rot_defect(np.broadcast_to(np.eye(3), (len(idx), 3, 3)), P[:, :3, :3]))
            continue
        _, Pa, Pb, Fa, Fb, rad = data
        Wa = np.matmul(np.stack(Pa), np.stack(Fa))
        Wb = np.matmul(np.stack(Pb), np.stack(Fb))
        oa, za, ob, zb = Wa[:, :3, 3], Wa[:, :3, 2], Wb[:, :3, 3], Wb[:, :3, 2]
        d = ob - oa
        dist = np.einsum("ni,ni->n", d, za)
        amax = lambda a: np.max(np.abs(a), axis=1)  # noqa: E731
        if kind is RK.AGAINST:
            if other is FK.FACE:
                s = np.maximum(amax(za + zb), np.abs(dist))
            elif other is FK.SHAFT:
                s = np.maximum(np.abs(np.einsum("ni,ni->n", za, zb)), np.abs(dist - np.array(rad)))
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
        size[idx] = s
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
    still0, still1, still_meta = [], [], []
    for act in model.actions:
        k = act.situation
        moving = set() if act.kind in (ActionKind.GRASP, ActionKind.RELEASE) else moved_together(act.body, k, periods)
        for b in model.bodies:
            if b not in moving:
                still0.append(poses[(b, k)])
                still1.append(poses[(b, k + 1)])
                still_meta.append((act, b))
    if still0:
        P0, P1 = np.stack(still0), np.stack(still1)
        s = np.maximum(np.max(np.abs(P1[:, :3, 3] - P0[:, :3, 3]), axis=1), _rot_defect(P0[:, :3, :3], P1[:, :3, :3]))
        for j in np.nonzero(s > lim)[0]:
            act, b = still_meta[int(j)]
            out.append(Violation(act.span.line, f"{b} stays put during: {act.text}", float(s[j]), (b,),
                             ((b, act.situation), (b, act.situation + 1))))
    for t in statement_terms(model, relations=False, still=False):
        res = t.residual(poses)
        if res.size and float(np.max(np.abs(res))) > lim:
            out.append(Violation(t.line, t.text, float(np.max(np.abs(res))), tuple(sorted({k[0] for k in t.keys})), t.keys))
    return out
