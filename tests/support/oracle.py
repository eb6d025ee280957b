"""An independent test oracle for RAPT solutions.

Written from first principles, sharing no code with `rapt.algebra` or `rapt.solve`: it only
reads the checked `rapt.model.Model` and evaluates, for given poses, every scalar condition the
program states (LANGUAGE.md), and counts degrees of freedom from the rank of the Jacobian of
those conditions.

Poses: ``{(body, situation): 4x4 body2world}`` (column-vector convention).

Residual conventions (world frames W = body2world @ feature2body; o = origin, z = z axis):

- AGAINST face/face:  z1 + z2 (normals opposed), (o2 - o1).z1 (planes coincide); with
  `OFFSET, d` ("F1 in F2's plane moved d along F2's normal"): (o1 - o2).z2 - d instead.
- AGAINST face/shaft: a.n (axis parallel to the plane), (o_s - o_f).n - r (the axis at
  distance r on the side the face normal points to).
- AGAINST face/edge:  e.n, (o_e - o_f).n.      AGAINST face/vertex: (o_v - o_f).n.
- FITS shaft/hole:    z1 + z2, the part of o2 - o1 perpendicular to z1.
- COPLANAR:           z1 - z2, (o2 - o1).z1; with `OFFSET, d`: (o1 - o2).z2 - d instead.
- COAXIAL:            z1 - z2, the part of o2 - o1 perpendicular to z1.
- PARLEL:             z1 - z2.
- FIX features:       R1 - R2 (9 entries), o1 - o2.    FIX / B: R - I, p.
- Actions between situation k and k+1, with D = P_k^-1 P_(k+1) of the mover (body coords):
  MOVE: nothing; MOVE PARLEL F [d]: R_D - I, t_D minus its part along z_F [, t_D.z_F - d];
  TWIST F [a]: with G = F^-1 D F: t_G, G e_z - e_z [, G00 - cos a, G10 - sin a].
  Every body the action carries (its grasp component, each part of a GRASP with several):
  (P_m^-1 P_x) constant across the step.
  Every other body (and every body for GRASP / RELEASE): P_k - P_(k+1).

All residuals are polynomials in the pose entries (inverses are written as rigid inverses),
which keeps them smooth, keeps orientation signs, and lets the Jacobian be taken by complex
step exactly.  Length residuals are in mm, angular ones are dimensionless (~rad); for the rank
computation lengths are divided by a length scale L of the model, but reports are raw.
"""
from __future__ import annotations

from collections.abc import Sequence

from dataclasses import dataclass
from typing import Callable, Mapping

import numpy as np

from rapt.model import ActionKind, FeatureKind, Model, RelationKind

Instance = tuple[str, int]
Poses = Mapping[Instance, np.ndarray]

_EZ = np.array([0.0, 0.0, 1.0])
_I3 = np.eye(3)


# ---------------------------------------------------------------- small helpers (own code)
def _rinv(T: np.ndarray) -> np.ndarray:
    """Rigid inverse, written polynomially (transpose, never conjugate)."""
    R = T[:3, :3]
    p = T[:3, 3]
    out = np.zeros((4, 4), dtype=T.dtype)
    out[:3, :3] = R.T
    out[:3, 3] = -(R.T @ p)
    out[3, 3] = 1.0
    return out


def _perp(v: np.ndarray, u: np.ndarray) -> np.ndarray:
    """The part of v perpendicular to the unit vector u."""
    return v - (v @ u) * u


def _hat(w: np.ndarray) -> np.ndarray:
    return np.array([[0.0, -w[2], w[1]], [w[2], 0.0, -w[0]], [-w[1], w[0], 0.0]])


def _generators(L: float) -> list[np.ndarray]:
    """4x4 matrices of the body-frame twists (v, w), v in units of L mm."""
    out = []
    for j in range(6):
        G = np.zeros((4, 4))
        if j < 3:
            G[j, 3] = L
        else:
            w = np.zeros(3)
            w[j - 3] = 1.0
            G[:3, :3] = _hat(w)
        out.append(G)
    return out


def exp_twist(xi: np.ndarray) -> np.ndarray:
    """exp of the twist xi = (v, w) as a 4x4 matrix (Rodrigues; for tests' perturbations)."""
    xi = np.asarray(xi, dtype=float)
    v, w = xi[:3], xi[3:]
    th = float(np.sqrt(w @ w))
    W = _hat(w)
    if th < 1e-12:
        R = _I3 + W
        V = _I3 + 0.5 * W
    else:
        a = np.sin(th) / th
        b = (1 - np.cos(th)) / th**2
        c = (th - np.sin(th)) / th**3
        R = _I3 + a * W + b * (W @ W)
        V = _I3 + b * W + c * (W @ W)
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = V @ v
    return T


# ---------------------------------------------------------------- residual blocks
@dataclass(frozen=True)
class _Block:
    label: str
    instances: tuple[Instance, ...]
    # fn(list of 4x4 poses, same order as instances) -> list of ("L"|"A", array)
    fn: Callable[[list[np.ndarray]], list[tuple[str, np.ndarray]]]
    stay: bool = False          # an identity link P_k = P_(k+1)


def _label(line: int | None, situation: int, text: str) -> str:
    where = f"line {line}" if line is not None else "line ?"
    return f"{where} [S{situation}] {text.strip()}"


def _relation_block(model: Model, rel) -> _Block:
    k = rel.situation
    label = _label(rel.span.line if rel.span else None, k, rel.text)
    if rel.kind is RelationKind.FIX_BODY:
        def fix_body(P: list[np.ndarray]) -> list[tuple[str, np.ndarray]]:
            T = P[0]
            return [("A", (T[:3, :3] - _I3).reshape(-1)), ("L", T[:3, 3])]
        return _Block(label, ((rel.body, k),), fix_body)

    fa = model.feature(rel.a)
    fb = model.feature(rel.b)
    Fa, Fb = fa.feature2body, fb.feature2body
    ka, kb = fa.kind, fb.kind
    same = rel.a.body == rel.b.body
    insts = ((rel.a.body, k),) if same else ((rel.a.body, k), (rel.b.body, k))

    def frames(P: list[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
        Pa = P[0]
        Pb = P[0] if same else P[1]
        return Pa @ Fa, Pb @ Fb

    kind = rel.kind
    F = FeatureKind
    offset = rel.offset
    if offset is not None:   # AGAINST or COPLANAR of two faces, the model checked
        sign = 1.0 if kind is RelationKind.AGAINST else -1.0

        def fn(P, d=float(offset), sign=sign):
            W1, W2 = frames(P)
            z1, z2 = W1[:3, 2], W2[:3, 2]
            return [("A", z1 + sign * z2), ("L", np.atleast_1d((W1[:3, 3] - W2[:3, 3]) @ z2 - d))]
    elif kind is RelationKind.AGAINST:
        if ka is F.FACE and kb is F.FACE:
            def fn(P):
                W1, W2 = frames(P)
                z1, z2 = W1[:3, 2], W2[:3, 2]
                return [("A", z1 + z2), ("L", np.atleast_1d((W2[:3, 3] - W1[:3, 3]) @ z1))]
        else:
            face_first = ka is F.FACE
            other = kb if face_first else ka
            other_feature = fb if face_first else fa
            r = float(other_feature.radius or 0.0)

            def split(P):
                W1, W2 = frames(P)
                return (W1, W2) if face_first else (W2, W1)

            if other is F.SHAFT:
                def fn(P):
                    Wf, Ws = split(P)
                    n = Wf[:3, 2]
                    return [("A", np.atleast_1d(Ws[:3, 2] @ n)),
                            ("L", np.atleast_1d((Ws[:3, 3] - Wf[:3, 3]) @ n - r))]
            elif other is F.EDGE:
                def fn(P):
                    Wf, We = split(P)
                    n = Wf[:3, 2]
                    return [("A", np.atleast_1d(We[:3, 2] @ n)),
                            ("L", np.atleast_1d((We[:3, 3] - Wf[:3, 3]) @ n))]
            elif other is F.VERTEX:
                def fn(P):
                    Wf, Wv = split(P)
                    n = Wf[:3, 2]
                    return [("L", np.atleast_1d((Wv[:3, 3] - Wf[:3, 3]) @ n))]
            else:  # pragma: no cover - the checker rejects these
                raise ValueError(f"AGAINST {ka.value}/{kb.value} not supported: {rel.text}")
    elif kind in (RelationKind.FITS, RelationKind.COAXIAL):
        sign = 1.0 if kind is RelationKind.FITS else -1.0   # opposed vs same direction

        def fn(P, sign=sign):
            W1, W2 = frames(P)
            z1, z2 = W1[:3, 2], W2[:3, 2]
            return [("A", z1 + sign * z2), ("L", _perp(W2[:3, 3] - W1[:3, 3], z1))]
    elif kind is RelationKind.COPLANAR:
        def fn(P):
            W1, W2 = frames(P)
            z1, z2 = W1[:3, 2], W2[:3, 2]
            return [("A", z1 - z2), ("L", np.atleast_1d((W2[:3, 3] - W1[:3, 3]) @ z1))]
    elif kind is RelationKind.PARLEL:
        def fn(P):
            W1, W2 = frames(P)
            return [("A", W1[:3, 2] - W2[:3, 2])]
    elif kind is RelationKind.FIX:
        def fn(P):
            W1, W2 = frames(P)
            return [("A", (W1[:3, :3] - W2[:3, :3]).reshape(-1)), ("L", W1[:3, 3] - W2[:3, 3])]
    else:  # pragma: no cover
        raise ValueError(f"unknown relation kind {kind}")
    return _Block(label, insts, fn)


def n_situations(model: Model) -> int:
    return max(len(model.situations), len(model.actions) + 1, 1)


def _grasp_components(model: Model) -> list[dict[str, frozenset[str]]]:
    """For each action index k: body -> the set of bodies moving with it (its grasp component)."""
    pairs: list[frozenset[str]] = []
    out = []
    for act in model.actions:
        adj: dict[str, set[str]] = {b: set() for b in model.bodies}
        for p in pairs:
            a, b = tuple(p) if len(p) == 2 else (next(iter(p)),) * 2
            adj[a].add(b)
            adj[b].add(a)
        comp: dict[str, frozenset[str]] = {}
        for b in model.bodies:
            if b in comp:
                continue
            seen = {b}
            stack = [b]
            while stack:
                x = stack.pop()
                for y in adj[x]:
                    if y not in seen:
                        seen.add(y)
                        stack.append(y)
            fs = frozenset(seen)
            for x in seen:
                comp[x] = fs
        out.append(comp)
        parts = act.parts or ((act.other,) if act.other is not None else ())
        for part in parts:
            if act.kind is ActionKind.GRASP:
                pairs.append(frozenset({act.body, part}))
            elif act.kind is ActionKind.RELEASE:
                key = frozenset({act.body, part})
                if key in pairs:
                    pairs.remove(key)
    return out


def _action_blocks(model: Model) -> list[_Block]:
    blocks: list[_Block] = []
    comps = _grasp_components(model)
    for k, act in enumerate(model.actions):
        label = _label(act.span.line if act.span else None, k, act.text)
        moving: frozenset[str] = frozenset()
        if act.kind in (ActionKind.MOVE, ActionKind.MOVE_PARLEL, ActionKind.TWIST):
            moving = comps[k][act.body]
        m = act.body
        # the mover's own motion
        if act.kind is ActionKind.MOVE_PARLEL:
            F = model.feature(act.feature).feature2body
            z = F[:3, 2].copy()
            d = act.amount

            def fn(P, z=z, d=d):
                D = _rinv(P[0]) @ P[1]
                t = D[:3, 3]
                out = [("A", (D[:3, :3] - _I3).reshape(-1)), ("L", _perp(t, z))]
                if d is not None:
                    out.append(("L", np.atleast_1d(t @ z - d)))
                return out
            blocks.append(_Block(label + " :: motion", ((m, k), (m, k + 1)), fn))
        elif act.kind is ActionKind.TWIST:
            F = model.feature(act.feature).feature2body
            Finv = _rinv(F)
            a = None if act.amount is None else np.radians(act.amount)

            def fn(P, F=F, Finv=Finv, a=a):
                G = Finv @ _rinv(P[0]) @ P[1] @ F
                out = [("L", G[:3, 3]), ("A", G[:3, 2] - _EZ)]
                if a is not None:
                    out.append(("A", np.array([G[0, 0] - np.cos(a), G[1, 0] - np.sin(a)])))
                return out
            blocks.append(_Block(label + " :: motion", ((m, k), (m, k + 1)), fn))
        # carried bodies: constant pose relative to the mover
        for x in sorted(moving - {m}):
            def carried(P):
                A = _rinv(P[0]) @ P[1]
                B = _rinv(P[2]) @ P[3]
                return [("A", (A[:3, :3] - B[:3, :3]).reshape(-1)), ("L", A[:3, 3] - B[:3, 3])]
            blocks.append(_Block(f"{label} :: {x} carried by {m}",
                                 ((m, k), (x, k), (m, k + 1), (x, k + 1)), carried))
        # everything else stays put
        for x in model.bodies:
            if x in moving:
                continue

            def stay(P):
                return [("A", (P[0][:3, :3] - P[1][:3, :3]).reshape(-1)),
                        ("L", P[0][:3, 3] - P[1][:3, 3])]
            blocks.append(_Block(f"{label} :: {x} stays put", ((x, k), (x, k + 1)), stay, True))
    return blocks


def _blocks(model: Model) -> list[_Block]:
    return [_relation_block(model, r) for r in model.relations] + _action_blocks(model)


def length_scale(model: Model) -> float:
    """A typical feature size (mm): the largest feature origin offset in its body, at least 1."""
    L = 1.0
    for body in model.bodies.values():
        for f in body.features.values():
            L = max(L, float(np.max(np.abs(f.feature2body[:3, 3]))))
    return L


def _get(poses: Poses, inst: Instance) -> np.ndarray:
    try:
        return np.asarray(poses[inst], dtype=float)
    except KeyError:
        raise KeyError(f"oracle: no pose given for body {inst[0]} in situation {inst[1]}") from None


def _check_poses(model: Model, poses: Poses) -> None:
    """Every body instance needs a finite 4x4 pose (readable KeyError / ValueError)."""
    for s in range(n_situations(model)):
        for b in model.bodies:
            P = np.asarray(_get(poses, (b, s)))
            if P.shape != (4, 4) or not np.all(np.isfinite(P)):
                raise ValueError(f"oracle: pose of {b} in situation {s} is not a finite 4x4 matrix")


# ---------------------------------------------------------------- public API
def residuals(model: Model, poses: Poses) -> list[tuple[str, np.ndarray]]:
    """Every scalar condition of the program at `poses`, raw (mm / rad), grouped and labelled.

    Each entry is (label, values); a label names the source line, situation and statement,
    and for actions which body the entry concerns. Every body instance must have a pose.
    """
    _check_poses(model, poses)
    out: list[tuple[str, np.ndarray]] = []
    for blk in _blocks(model):
        P = [_get(poses, i) for i in blk.instances]
        vals = [np.asarray(v, dtype=float).reshape(-1) for _, v in blk.fn(P)]
        out.append((blk.label, np.concatenate(vals) if vals else np.zeros(0)))
    return out


def max_residual(model: Model, poses: Poses) -> tuple[float, str]:
    """The largest absolute raw residual and its label ((0.0, "") when there are none)."""
    best, where = 0.0, ""
    for label, vals in residuals(model, poses):
        if vals.size:
            m = float(np.max(np.abs(vals)))
            if m > best or not where:
                best, where = m, label
    return best, where


def assert_all_hold(model: Model, poses: Poses, tol: float = 1e-9) -> None:
    """Assert every raw residual is within tol (mm or rad), naming the worst offenders."""
    bad = []
    for label, vals in residuals(model, poses):
        if vals.size and not np.all(np.isfinite(vals)):
            bad.append((float("inf"), label, vals))
        elif vals.size and float(np.max(np.abs(vals))) > tol:
            bad.append((float(np.max(np.abs(vals))), label, vals))
    if bad:
        bad.sort(key=lambda t: -t[0])
        lines = [f"{len(bad)} relation/action condition(s) violated beyond tol={tol:g}:"]
        for m, label, vals in bad[:10]:
            lines.append(f"  {m:.3e}  {label}  values={np.array2string(vals, precision=3)}")
        if len(bad) > 10:
            lines.append(f"  ... and {len(bad) - 10} more")
        raise AssertionError("\n".join(lines))


def _jac(model: Model, poses: Poses, merge_stays: bool, raw: bool = False,
         shifted: Sequence[tuple[Model, float]] = ()):
    """The Jacobian of every block's residuals w.r.t. the instances' twists (see `jacobian`);
    `shifted`: per unknown amount, the model with it moved by delta, and delta: one more
    column each (the residuals' derivative along the amount, by a forward difference)."""
    _check_poses(model, poses)
    nsit = n_situations(model)
    insts = [(b, s) for s in range(nsit) for b in model.bodies]
    blocks = _blocks(model)
    moved_blocks = [_blocks(m) for m, _ in shifted]
    # variable groups: an identity link at a point where P_k == P_(k+1) just says xi_k == xi_(k+1)
    group = {inst: i for i, inst in enumerate(insts)}
    if merge_stays:
        parent = list(range(len(insts)))

        def find(i: int) -> int:
            while parent[i] != i:
                parent[i] = parent[parent[i]]
                i = parent[i]
            return i
        for blk in blocks:
            if blk.stay:
                P0, P1 = _get(poses, blk.instances[0]), _get(poses, blk.instances[1])
                if np.array_equal(P0, P1):
                    a, b = find(group[blk.instances[0]]), find(group[blk.instances[1]])
                    parent[a] = b
        roots = sorted({find(i) for i in range(len(insts))})
        ridx = {r: j for j, r in enumerate(roots)}
        group = {inst: ridx[find(i)] for i, inst in enumerate(insts)}
        keep = [i for i, b in enumerate(blocks) if not (b.stay and group[b.instances[0]] == group[b.instances[1]])]
        blocks = [blocks[i] for i in keep]
        moved_blocks = [[mb[i] for i in keep] for mb in moved_blocks]
    ngroups = max(group.values()) + 1 if group else 0
    L = length_scale(model)
    gens = _generators(L)
    h = 1e-30
    rows: list[np.ndarray] = []
    labels: list[str] = []
    namount = len(shifted)
    for bi, blk in enumerate(blocks):
        P0 = [_get(poses, i).astype(complex) for i in blk.instances]
        pieces = blk.fn(P0)
        if not pieces:
            continue
        scale = np.concatenate([np.full(np.size(v), 1.0 / L if (u == "L" and not raw) else 1.0)
                                for u, v in pieces])
        Jb = np.zeros((scale.size, 6 * ngroups + namount))
        base = np.concatenate([np.asarray(v).reshape(-1) for _, v in pieces]).real
        for a, ((_, delta), mb) in enumerate(zip(shifted, moved_blocks)):
            there = np.concatenate([np.asarray(v).reshape(-1) for _, v in mb[bi].fn(P0)]).real
            Jb[:, 6 * ngroups + a] = (there - base) / delta * scale
        for slot, inst in enumerate(blk.instances):
            c0 = 6 * group[inst]
            for j, G in enumerate(gens):
                P = list(P0)
                P[slot] = P0[slot] + 1j * h * (P0[slot] @ G)
                vals = np.concatenate([np.asarray(v).reshape(-1) for _, v in blk.fn(P)])
                Jb[:, c0 + j] += vals.imag / h * scale
        rows.append(Jb)
        labels.extend([blk.label] * scale.size)
    J = np.vstack(rows) if rows else np.zeros((0, 6 * ngroups + namount))
    return J, insts, group, ngroups, labels


def jacobian(model: Model, poses: Poses, raw: bool = False
             ) -> tuple[np.ndarray, list[Instance], list[str]]:
    """Jacobian of all residuals (lengths / L, or in mm when raw) w.r.t. body-frame twists
    xi = (v / L, w) of every instance, perturbing P -> P @ exp(xi); rows in the order of
    `residuals`.

    Exact to rounding: complex step along the tangent P + i h P G (the residuals are
    polynomials in the pose entries). Returns (J, column instances (6 columns each, in order),
    row labels).
    """
    J, insts, _, _, labels = _jac(model, poses, merge_stays=False, raw=raw)
    return J, insts, labels


def dof_by_jacobian(model: Model, poses: Poses, rank_rtol: float = 1e-7,
                    block_tol: float = 1e-6, shifted: Sequence[tuple[Model, float]] = ()) -> dict[Instance, int]:
    """Degrees of freedom of each body instance relative to the world, the others free.

    The null space of the Jacobian of all residuals (SVD, relative rank tolerance rank_rtol),
    then per instance the rank of its 6 rows of the orthonormal null-space basis (singular
    values above block_tol). Identity links between equal poses are eliminated exactly
    (xi_k = xi_(k+1)) and the rest is split into connected components, for speed.
    Meaningful at a regular point (the generator avoids singular configurations); redundant
    conditions are harmless. With `shifted` (unknown amounts: `amount_shifts`), each amount
    is one more unknown column, and the whole system is one component.
    """
    J, insts, group, n, _ = _jac(model, poses, merge_stays=True, shifted=shifted)
    extra = np.arange(6 * n, J.shape[1])     # the amounts' columns: they tie every instance
    nz = (np.abs(J[:, :6 * n]) > 0).reshape(J.shape[0], n, 6).any(axis=2)
    if extra.size:
        comps: dict[int, list[int]] = {0: list(range(n))}
    else:
        parent = list(range(n))

        def find(i: int) -> int:
            while parent[i] != i:
                parent[i] = parent[parent[i]]
                i = parent[i]
            return i

        for r in range(J.shape[0]):
            idx = np.flatnonzero(nz[r])
            for i in idx[1:]:
                a, b = find(int(idx[0])), find(int(i))
                if a != b:
                    parent[a] = b
        comps = {}
        for i in range(n):
            comps.setdefault(find(i), []).append(i)
    gdof: dict[int, int] = {}
    for members in comps.values():
        cols = np.concatenate([np.arange(6 * i, 6 * i + 6) for i in members] + [extra])
        rows = np.flatnonzero(nz[:, members].any(axis=1) | (np.abs(J[:, extra]) > 0).any(axis=1))
        if rows.size == 0:
            for i in members:
                gdof[i] = 6
            continue
        Jc = J[np.ix_(rows, cols)]
        if Jc.shape[0] > Jc.shape[1]:
            Jc = np.linalg.qr(Jc, mode="r")         # same row space, square
        if Jc.shape[0] < Jc.shape[1]:
            Jc = np.vstack([Jc, np.zeros((Jc.shape[1] - Jc.shape[0], Jc.shape[1]))])
        _, s, Vt = np.linalg.svd(Jc)
        rank = int(np.sum(s > rank_rtol * s[0])) if s[0] > 0 else 0
        N = Vt[rank:].T                      # orthonormal null-space basis (amount rows last)
        for pos, i in enumerate(members):
            blockN = N[6 * pos:6 * pos + 6, :]
            if blockN.size == 0:
                gdof[i] = 0
                continue
            sb = np.linalg.svd(blockN, compute_uv=False)
            gdof[i] = int(np.sum(sb > block_tol))
    return {inst: gdof[group[inst]] for inst in insts}


def amount_shifts(model: Model, values: dict[str, float], delta: float = 1e-3) -> list[tuple[Model, float]]:
    """For `dof_by_jacobian(..., shifted=)`: per unknown amount, the model with every use
    evaluated at its value + delta (the others at theirs), and delta."""
    from rapt.solve.coupled import substituted

    return [(substituted(model, {**values, name: values[name] + delta}), delta) for name in values]
