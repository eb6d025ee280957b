"""Random RAPT assemblies built from known poses, so that every relation holds by construction.

The true poses are chosen first (the ground body B0 is `FIX`ed to the world, so its pose is the
identity); every relation is then made true by picking a contact in world coordinates (a plane,
an axis, a frame, a point) and expressing it in each body's coordinates. Numbers are printed
with repr precision, so the relations hold to ~1e-13 after parsing.

    generate(seed, n_bodies, kinds=COSET_KINDS, situations=1, with_actions=False,
             inconsistent=False, family="tree") -> GeneratedTask
    chain_task(n, spin_locked=True) -> GeneratedTask        chain_source(n, spin_locked) -> str

Families: "stack" (coaxial stack, AGAINST + FITS on the one below, spin optionally locked),
"tree" (each body joined to a random earlier body by a joint of `kinds`), "loop" (a tree plus
plates on two pins of two different lower bodies), "mix" (a tree plus extra COPLANAR, COAXIAL,
PARLEL, AGAINST relations between random pairs), "random" (one of these, by seed).
With situations > 1 (or with_actions), actions follow situation 0: MOVE (free, sometimes
re-placed by a joint in the next situation), MOVE PARLEL and TWIST (amount given or not),
GRASP and RELEASE (carried bodies move rigidly with their holder).

Joint kinds (what joins a new body to the body or bodies it rests on), with the DOF each leaves
relative to a fixed parent:
  coset:     rigid_stack 0 (AGAINST + FITS + a second pin), rigid_side 0 (AGAINST + FITS + a side
             AGAINST), corner 0 (three AGAINSTs), fix 0 (FIX features), revolute 1 (AGAINST +
             FITS), slot 1 (two AGAINSTs), cylindric 2 (FITS), coaxial 2, planar 3 (AGAINST),
             coplanar 3, parlel 4
  non-coset: vgroove 2 (a shaft against two faces), tripod 3 (three vertices against a face),
             face_shaft 4, face_edge 4, face_vertex 5
"""
from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from rapt.diagnostics import Span
from rapt.model import (
    Action, ActionKind, Body, Feature, FeatureKind, FeatureRef, Model, Relation, RelationKind,
    Situation,
)

Instance = tuple[str, int]
FK = FeatureKind
RK = RelationKind

JOINT_DOF = {
    "rigid_stack": 0, "rigid_side": 0, "corner": 0, "fix": 0, "revolute": 1, "slot": 1,
    "cylindric": 2, "coaxial": 2, "planar": 3, "coplanar": 3, "parlel": 4,
    "vgroove": 2, "tripod": 3, "face_shaft": 4, "face_edge": 4, "face_vertex": 5,
}
COSET_KINDS = ("rigid_stack", "rigid_side", "corner", "fix", "revolute", "slot", "cylindric",
               "coaxial", "planar", "coplanar", "parlel")
NONCOSET_KINDS = ("vgroove", "tripod", "face_shaft", "face_edge", "face_vertex")
ALL_KINDS = COSET_KINDS + NONCOSET_KINDS
RIGID_KINDS = ("rigid_stack", "rigid_side", "corner", "fix")
FAMILIES = ("stack", "tree", "loop", "mix")
# closing relations used to make a task inconsistent
CLOSING_KINDS = ("against", "fits", "coplanar", "coaxial", "parlel", "fix",
                 "face_shaft", "face_edge", "face_vertex")


@dataclass
class GeneratedTask:
    """A generated program and what is known about it by construction.

    true_poses: every (body, situation) -> 4x4 body2world at which every statement holds.
    expected_dof: DOF where known by construction (rigid instances 0, untouched bodies 6,
      single joints on rigid parents their table DOF, coaxial stacks 0/1); else absent.
    unique: instances whose true pose is the only one satisfying the program (rigid through
      coset relations and determinate motions), so a solver must return exactly it.
    conflict_lines (inconsistent tasks): the perturbed relation plus the joints on the tree
      path between its two bodies; these lines conflict on their own, and in a single-situation
      task every minimal conflicting set contains perturbed_line and lies inside them.
    model: the same program as a Model built without the parser (spans = source lines).
    """

    source: str
    true_poses: dict[Instance, np.ndarray]
    expected_dof: dict[Instance, int]          # only where known by construction
    conflict_lines: list[int] = field(default_factory=list)   # sorted; empty when consistent
    perturbed_line: int | None = None          # the relation whose geometry was perturbed
    model: Model | None = None                 # the same program, built without the parser
    unique: set[Instance] = field(default_factory=set)  # instances whose true pose is the only one
    family: str = ""
    seed: int | None = None
    n_situations: int = 1
    bodies: list[str] = field(default_factory=list)


# ---------------------------------------------------------------- numbers and geometry
def fmt(x: float) -> str:
    """repr-precision number in the language's syntax (no '+' in exponents, no '-0')."""
    x = float(x)
    if x == 0.0:
        return "0.0"
    s = repr(x)
    return s.replace("e+", "e")


def _unit(v: np.ndarray) -> np.ndarray:
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v)


def _rand_unit(rng: np.random.Generator) -> np.ndarray:
    return _unit(rng.normal(size=3))


def _rand_perp(rng: np.random.Generator, n: np.ndarray) -> np.ndarray:
    v = rng.normal(size=3)
    v = v - (v @ n) * n
    return _unit(v)


def _rand_rot(rng: np.random.Generator) -> np.ndarray:
    q = _unit(rng.normal(size=4))
    w, x, y, z = q
    return np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)],
    ])


def _rot_axis(u: np.ndarray, angle: float) -> np.ndarray:
    u = _unit(u)
    K = np.array([[0, -u[2], u[1]], [u[2], 0, -u[0]], [-u[1], u[0], 0]])
    return np.eye(3) + np.sin(angle) * K + (1 - np.cos(angle)) * (K @ K)


def _T(R: np.ndarray | None = None, p=None) -> np.ndarray:
    T = np.eye(4)
    if R is not None:
        T[:3, :3] = R
    if p is not None:
        T[:3, 3] = p
    return T


def _inv(T: np.ndarray) -> np.ndarray:
    R, p = T[:3, :3], T[:3, 3]
    return _T(R.T, -R.T @ p)


def feature_frame(kind: FeatureKind, point, vec=None, refdir=None) -> np.ndarray:
    """feature2body by LANGUAGE.md: origin at point, z along vec, x along REFDIR made
    perpendicular to z, else (1,0,0) (or (0,1,0) when |z.x| >= 0.9); VERTEX: body axes."""
    T = np.eye(4)
    T[:3, 3] = np.asarray(point, dtype=float)
    if kind is FK.VERTEX:
        return T
    z = _unit(vec)
    if refdir is not None:
        r = np.asarray(refdir, dtype=float)
    else:
        r = np.array([1.0, 0.0, 0.0]) if abs(z[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    x = _unit(r - (r @ z) * z)
    y = np.cross(z, x)
    T[:3, 0], T[:3, 1], T[:3, 2] = x, y, z
    return T


# ---------------------------------------------------------------- the builder
@dataclass
class _Feat:
    name: str
    kind: FeatureKind
    point: np.ndarray
    vec: np.ndarray | None = None
    radius: float | None = None
    refdir: np.ndarray | None = None


@dataclass
class _Stmt:
    kind: str                   # "rel" | "fixbody" | "action"
    situation: int
    rkind: RelationKind | None = None
    a: tuple[str, str] | None = None
    b: tuple[str, str] | None = None
    body: str | None = None
    akind: ActionKind | None = None
    feature: tuple[str, str] | None = None
    amount: float | None = None
    other: str | None = None
    line: int = 0


@dataclass
class _Joint:
    kind: str
    situation: int
    child: str
    parents: tuple[str, ...]
    stmts: list[int]
    dof: int | None


_PREFIX = {FK.FACE: "FC", FK.SHAFT: "SH", FK.HOLE: "HL", FK.EDGE: "ED", FK.VERTEX: "VX"}
_KW = {RK.AGAINST: "AGAINST", RK.FITS: "FITS", RK.COPLANAR: "COPLANAR", RK.COAXIAL: "COAXIAL",
       RK.PARLEL: "PARLEL", RK.FIX: "FIX"}


class _Builder:
    def __init__(self, rng: np.random.Generator):
        self.rng = rng
        self.bodies: dict[str, list[_Feat]] = {}
        self.poses: dict[Instance, np.ndarray] = {}
        self.stmts: list[_Stmt] = []
        self.joints: list[_Joint] = []
        self.situ_names: dict[int, str] = {}
        self.nsit = 1
        self.ground: str | None = None
        self.counters: dict[tuple[str, FeatureKind], int] = {}
        self.stack_expected: dict[Instance, int] = {}

    # -- bodies and features
    def body(self, name: str, pose0: np.ndarray) -> str:
        self.bodies[name] = []
        self.poses[(name, 0)] = pose0
        return name

    def _fname(self, body: str, kind: FeatureKind) -> str:
        n = self.counters.get((body, kind), 0) + 1
        self.counters[(body, kind)] = n
        return f"{_PREFIX[kind]}{n}"

    def feat(self, body: str, k: int, kind: FeatureKind, wpoint, wvec=None, radius=None,
             wref=None) -> tuple[str, str]:
        """A feature of `body` whose world placement in situation k is given."""
        P = self.poses[(body, k)]
        R, p = P[:3, :3], P[:3, 3]
        point = R.T @ (np.asarray(wpoint, float) - p)
        vec = None if wvec is None else _unit(R.T @ np.asarray(wvec, float))
        ref = None if wref is None else _unit(R.T @ np.asarray(wref, float))
        f = _Feat(self._fname(body, kind), kind, point, vec, radius, ref)
        self.bodies[body].append(f)
        return (body, f.name)

    def get_feat(self, ref: tuple[str, str]) -> _Feat:
        return next(f for f in self.bodies[ref[0]] if f.name == ref[1])

    # -- statements
    def rel(self, rkind: RelationKind, k: int, a, b) -> int:
        if self.rng.random() < 0.5:
            a, b = b, a
        self.stmts.append(_Stmt("rel", k, rkind=rkind, a=a, b=b))
        return len(self.stmts) - 1

    def fix_body(self, body: str, k: int) -> int:
        self.stmts.append(_Stmt("fixbody", k, body=body))
        return len(self.stmts) - 1

    def action(self, akind: ActionKind, k: int, body: str, feature=None, amount=None,
               other=None) -> int:
        self.stmts.append(_Stmt("action", k, akind=akind, body=body, feature=feature,
                                amount=amount, other=other))
        return len(self.stmts) - 1

    # -- emission
    def _stmt_text(self, s: _Stmt) -> str:
        if s.kind == "fixbody":
            return f"FIX / {s.body}"
        if s.kind == "rel":
            return f"{_KW[s.rkind]} / {s.a[1]} OF {s.a[0]}, {s.b[1]} OF {s.b[0]}"
        ak = s.akind
        if ak is ActionKind.MOVE:
            return f"MOVE / {s.body}"
        if ak is ActionKind.MOVE_PARLEL:
            t = f"MOVE / {s.body}, PARLEL, {s.feature[1]} OF {s.feature[0]}"
            return t + (f", {fmt(s.amount)}" if s.amount is not None else "")
        if ak is ActionKind.TWIST:
            t = f"TWIST / {s.body}, {s.feature[1]} OF {s.feature[0]}"
            return t + (f", {fmt(s.amount)}" if s.amount is not None else "")
        if ak is ActionKind.GRASP:
            return f"GRASP / {s.body}, {s.other}"
        return f"RELEASE / {s.body}, {s.other}"

    @staticmethod
    def _feat_text(f: _Feat) -> str:
        nums = [fmt(x) for x in f.point]
        kw = f.kind.value
        if f.kind is not FK.VERTEX:
            nums += [fmt(x) for x in f.vec]
        if f.kind in (FK.SHAFT, FK.HOLE):
            nums.append(fmt(f.radius))
        text = f"  {f.name} = {kw}/ " + ", ".join(nums)
        if f.refdir is not None:
            text += ", REFDIR, " + ", ".join(fmt(x) for x in f.refdir)
        return text

    def emit(self, header: str, order: list[int]) -> tuple[str, Model]:
        """Source text and the equivalent Model; `order` lists statement indices by situation
        (actions included), in the order they are printed."""
        lines: list[str] = [f"$$ {header}"]
        model = Model()
        for bname, feats in self.bodies.items():
            bline = len(lines) + 1
            lines.append(f"{bname} = BODY/")
            fdict: dict[str, Feature] = {}
            for f in feats:
                text = self._feat_text(f)
                lines.append(text)
                ln = len(lines)
                # the frame from the printed numbers, exactly as a parser would read them
                pt = np.array([float(fmt(x)) for x in f.point])
                vec = None if f.vec is None else np.array([float(fmt(x)) for x in f.vec])
                ref = None if f.refdir is None else np.array([float(fmt(x)) for x in f.refdir])
                rad = None if f.radius is None else float(fmt(f.radius))
                fdict[f.name] = Feature(f.name, f.kind, bname, feature_frame(f.kind, pt, vec, ref),
                                        rad, Span.at(ln, 3, len(f.name)))
            lines.append("TERBOD")
            model.bodies[bname] = Body(bname, fdict, Span.at(bline, 1, len(bname)))
        situ_spans: dict[int, Span] = {}
        for idx in order:
            s = self.stmts[idx]
            text = self._stmt_text(s)
            lines.append(text)
            s.line = len(lines)
            span = Span.at(s.line, 1, len(text))
            if s.kind == "fixbody":
                model.relations.append(Relation(RK.FIX_BODY, s.situation, None, None, s.body, span, text))
            elif s.kind == "rel":
                model.relations.append(Relation(s.rkind, s.situation, FeatureRef(*s.a),
                                                FeatureRef(*s.b), None, span, text))
            else:
                model.actions.append(Action(
                    s.akind, s.situation, s.body,
                    None if s.feature is None else FeatureRef(*s.feature),
                    None if s.amount is None else float(fmt(s.amount)), s.other, span, text))
                nxt = s.situation + 1
                if nxt in self.situ_names:
                    t = f"SITU/ {self.situ_names[nxt]}"
                    lines.append(t)
                    situ_spans[nxt] = Span.at(len(lines), 1, len(t))
        lines.append("FINI")
        for k in range(self.nsit):
            model.situations.append(Situation(k, self.situ_names.get(k, f"S{k}"), situ_spans.get(k)))
        return "\n".join(lines) + "\n", model


# ---------------------------------------------------------------- joints
def _radius(rng) -> float:
    return float(rng.uniform(2.0, 12.0))


def _mid(bld: _Builder, a: str, b: str, k: int) -> np.ndarray:
    pa, pb = bld.poses[(a, k)][:3, 3], bld.poses[(b, k)][:3, 3]
    return 0.5 * (pa + pb) + bld.rng.uniform(-10, 10, size=3)


def _against_ff(bld: _Builder, k: int, A: str, B: str, c, n) -> int:
    """Face of B with normal n at c, face of A with normal -n on the same plane."""
    rng = bld.rng
    fb = bld.feat(B, k, FK.FACE, c + 5 * rng.normal(size=3) @ _perp_basis(n), n,
                  wref=_rand_perp(rng, n) if rng.random() < 0.3 else None)
    fa = bld.feat(A, k, FK.FACE, c + 5 * rng.normal(size=3) @ _perp_basis(n), -n)
    return bld.rel(RK.AGAINST, k, fa, fb)


def _perp_basis(n: np.ndarray) -> np.ndarray:
    """3x3 whose rows span the plane perpendicular to n (the last row is zero)."""
    a = np.array([1.0, 0, 0]) if abs(n[0]) < 0.9 else np.array([0, 1.0, 0])
    x = _unit(a - (a @ n) * n)
    y = np.cross(n, x)
    return np.array([x, y, np.zeros(3)])


def _fits(bld: _Builder, k: int, A: str, B: str, c, u, r=None) -> int:
    """A shaft and a hole on the line (c, u): one on A, one on B, pointing opposite ways."""
    rng = bld.rng
    r = _radius(rng) if r is None else r
    s = 1.0 if rng.random() < 0.5 else -1.0
    shaft_on, hole_on = (A, B) if rng.random() < 0.5 else (B, A)
    fs = bld.feat(shaft_on, k, FK.SHAFT, c + rng.uniform(-20, 20) * u, s * u, radius=r)
    fh = bld.feat(hole_on, k, FK.HOLE, c + rng.uniform(-20, 20) * u, -s * u, radius=r)
    return bld.rel(RK.FITS, k, fs, fh)


def _axial_kind(rng) -> FeatureKind:
    return [FK.SHAFT, FK.HOLE, FK.EDGE][int(rng.integers(3))]


def _oriented_kind(rng) -> FeatureKind:
    return [FK.FACE, FK.SHAFT, FK.HOLE, FK.EDGE][int(rng.integers(4))]


def _oriented_feat(bld, body, k, kind, point, vec):
    r = _radius(bld.rng) if kind in (FK.SHAFT, FK.HOLE) else None
    return bld.feat(body, k, kind, point, vec, radius=r)


def make_joint(bld: _Builder, kind: str, k: int, child: str, parents: tuple[str, ...]) -> _Joint:
    """Create the statements of a joint holding at the situation-k true poses."""
    rng = bld.rng
    A, B = child, parents[0]
    c = _mid(bld, A, B, k)
    n = _rand_unit(rng)
    st: list[int] = []
    if kind in ("rigid_stack", "rigid_side", "revolute"):
        st.append(_against_ff(bld, k, A, B, c, n))
        st.append(_fits(bld, k, A, B, c, n))
        if kind == "rigid_stack":
            off = rng.uniform(15, 40) * _rand_perp(rng, n)
            st.append(_fits(bld, k, A, B, c + off, n))
        elif kind == "rigid_side":
            m = _rand_perp(rng, n)
            st.append(_against_ff(bld, k, A, B, c + rng.uniform(10, 30) * m, m))
    elif kind == "planar":
        st.append(_against_ff(bld, k, A, B, c, n))
    elif kind == "slot":
        m = _unit(np.cross(n, _rand_unit(rng)))
        st.append(_against_ff(bld, k, A, B, c, n))
        st.append(_against_ff(bld, k, A, B, c + rng.uniform(5, 20) * m, m))
    elif kind == "corner":
        while True:
            N = np.array([_rand_unit(rng) for _ in range(3)])
            if abs(np.linalg.det(N)) > 0.4:
                break
        for i in range(3):
            st.append(_against_ff(bld, k, A, B, c + rng.uniform(-15, 15, 3), N[i]))
    elif kind == "coplanar":
        fb = bld.feat(B, k, FK.FACE, c, n)
        fa = bld.feat(A, k, FK.FACE, c + 8 * rng.normal(size=3) @ _perp_basis(n), n)
        st.append(bld.rel(RK.COPLANAR, k, fa, fb))
    elif kind == "cylindric":
        st.append(_fits(bld, k, A, B, c, n))
    elif kind == "coaxial":
        fa = _oriented_feat(bld, A, k, _axial_kind(rng), c + rng.uniform(-20, 20) * n, n)
        fb = _oriented_feat(bld, B, k, _axial_kind(rng), c + rng.uniform(-20, 20) * n, n)
        st.append(bld.rel(RK.COAXIAL, k, fa, fb))
    elif kind == "parlel":
        fa = _oriented_feat(bld, A, k, _oriented_kind(rng), c + rng.uniform(-20, 20, 3), n)
        fb = _oriented_feat(bld, B, k, _oriented_kind(rng), c + rng.uniform(-20, 20, 3), n)
        st.append(bld.rel(RK.PARLEL, k, fa, fb))
    elif kind == "fix":
        R = _rand_rot(rng)
        ka, kb = _oriented_kind(rng), _oriented_kind(rng)
        fa = bld.feat(A, k, ka, c, R[:, 2], radius=_radius(rng) if ka in (FK.SHAFT, FK.HOLE) else None,
                      wref=R[:, 0])
        fb = bld.feat(B, k, kb, c, R[:, 2], radius=_radius(rng) if kb in (FK.SHAFT, FK.HOLE) else None,
                      wref=R[:, 0])
        st.append(bld.rel(RK.FIX, k, fa, fb))
    elif kind in ("face_shaft", "face_edge", "face_vertex"):
        face_on, other_on = (B, A) if rng.random() < 0.7 else (A, B)
        ff = bld.feat(face_on, k, FK.FACE, c, n)
        q = c + 10 * rng.normal(size=3) @ _perp_basis(n)
        if kind == "face_shaft":
            r = _radius(rng)
            fo = bld.feat(other_on, k, FK.SHAFT, q + r * n, _rand_perp(rng, n), radius=r)
        elif kind == "face_edge":
            fo = bld.feat(other_on, k, FK.EDGE, q, _rand_perp(rng, n))
        else:
            fo = bld.feat(other_on, k, FK.VERTEX, q)
        st.append(bld.rel(RK.AGAINST, k, ff, fo))
    elif kind == "vgroove":
        u = _rand_unit(rng)
        n1 = _rand_perp(rng, u)
        ang = rng.uniform(0.6, 2.4)
        n2 = _rot_axis(u, ang) @ n1
        r = _radius(rng)
        fs = bld.feat(A, k, FK.SHAFT, c, u, radius=r)
        for ni in (n1, n2):
            ff = bld.feat(B, k, FK.FACE, c - r * ni + rng.uniform(-10, 10) * u, ni)
            st.append(bld.rel(RK.AGAINST, k, ff, fs))
    elif kind == "tripod":
        ff = bld.feat(B, k, FK.FACE, c, n)
        basis = _perp_basis(n)
        ang0 = rng.uniform(0, 2 * np.pi)
        for i in range(3):
            a = ang0 + 2 * np.pi * i / 3 + rng.uniform(-0.3, 0.3)
            q = c + rng.uniform(10, 25) * (np.cos(a) * basis[0] + np.sin(a) * basis[1])
            fv = bld.feat(A, k, FK.VERTEX, q)
            st.append(bld.rel(RK.AGAINST, k, ff, fv))
    elif kind == "loop2":
        # a plate on a face of parents[0] and on two pins, of parents[0] and parents[1]
        X, Y = parents
        c1 = _mid(bld, A, X, k)
        st.append(_against_ff(bld, k, A, X, c1, n))
        r = _radius(rng)
        pin = bld.feat(X, k, FK.SHAFT, c1 + rng.uniform(0, 10) * n, n, radius=r)
        hole = bld.feat(A, k, FK.HOLE, c1 + rng.uniform(-10, 0) * n, -n, radius=r)
        st.append(bld.rel(RK.FITS, k, pin, hole))
        c2 = c1 + rng.uniform(25, 60) * _rand_perp(rng, n)
        r2 = _radius(rng)
        pin2 = bld.feat(Y, k, FK.SHAFT, c2 + rng.uniform(0, 10) * n, n, radius=r2)
        hole2 = bld.feat(A, k, FK.HOLE, c2 + rng.uniform(-10, 0) * n, -n, radius=r2)
        st.append(bld.rel(RK.FITS, k, pin2, hole2))
    else:
        raise ValueError(f"unknown joint kind {kind!r}")
    j = _Joint(kind, k, child, tuple(parents), st, 0 if kind == "loop2" else JOINT_DOF[kind])
    bld.joints.append(j)
    return j


def _near_pose(rng, parent: np.ndarray, dist=(30.0, 80.0)) -> np.ndarray:
    off = rng.uniform(*dist) * _rand_unit(rng)
    return parent @ _T(_rand_rot(rng), off)


# ---------------------------------------------------------------- closing / perturbing
def _closing(bld: _Builder, kind: str, k: int, A: str, B: str) -> int:
    """A single relation between A and B true at situation k; returns the statement index."""
    rng = bld.rng
    c = _mid(bld, A, B, k)
    n = _rand_unit(rng)
    if kind == "against":
        return _against_ff(bld, k, A, B, c, n)
    if kind == "fits":
        return _fits(bld, k, A, B, c, n)
    if kind == "coplanar":
        fa, fb = bld.feat(A, k, FK.FACE, c, n), bld.feat(B, k, FK.FACE, c + _rand_perp(rng, n), n)
        return bld.rel(RK.COPLANAR, k, fa, fb)
    if kind == "coaxial":
        fa = _oriented_feat(bld, A, k, _axial_kind(rng), c, n)
        fb = _oriented_feat(bld, B, k, _axial_kind(rng), c + 7 * n, n)
        return bld.rel(RK.COAXIAL, k, fa, fb)
    if kind == "parlel":
        fa = _oriented_feat(bld, A, k, _oriented_kind(rng), c, n)
        fb = _oriented_feat(bld, B, k, _oriented_kind(rng), c + rng.uniform(-9, 9, 3), n)
        return bld.rel(RK.PARLEL, k, fa, fb)
    if kind == "fix":
        R = _rand_rot(rng)
        fa = bld.feat(A, k, FK.FACE, c, R[:, 2], wref=R[:, 0])
        fb = bld.feat(B, k, FK.EDGE, c, R[:, 2], wref=R[:, 0])
        return bld.rel(RK.FIX, k, fa, fb)
    ff = bld.feat(B, k, FK.FACE, c, n)
    q = c + 10 * rng.normal(size=3) @ _perp_basis(n)
    if kind == "face_shaft":
        r = _radius(rng)
        fo = bld.feat(A, k, FK.SHAFT, q + r * n, _rand_perp(rng, n), radius=r)
    elif kind == "face_edge":
        fo = bld.feat(A, k, FK.EDGE, q, _rand_perp(rng, n))
    else:
        fo = bld.feat(A, k, FK.VERTEX, q)
    return bld.rel(RK.AGAINST, k, ff, fo)


def _perturb(bld: _Builder, idx: int) -> None:
    """Move or tilt one feature of statement idx so that, with both bodies rigid, it fails."""
    rng = bld.rng
    s = bld.stmts[idx]
    fa, fb = bld.get_feat(s.a), bld.get_feat(s.b)
    delta = rng.uniform(1.0, 8.0)
    tilt = np.radians(rng.uniform(3.0, 25.0))
    oriented = [f for f in (fa, fb) if f.kind is not FK.VERTEX]
    tilt_ok = len(oriented) == 2 and s.rkind is not RK.AGAINST or (
        s.rkind is RK.AGAINST and fa.kind is FK.FACE and fb.kind is FK.FACE)
    if s.rkind is RK.PARLEL or (tilt_ok and rng.random() < 0.4):
        f = oriented[int(rng.integers(len(oriented)))]
        f.vec = _unit(_rot_axis(_rand_perp(rng, f.vec), tilt) @ f.vec)
        if f.refdir is not None:
            f.refdir = _unit(f.refdir - (f.refdir @ f.vec) * f.vec)
        return
    if s.rkind is RK.AGAINST:
        face = fa if fa.kind is FK.FACE else fb
        face.point = face.point + delta * face.vec      # off the plane along its normal
        return
    if s.rkind in (RK.FITS, RK.COAXIAL):
        f = fb
        f.point = f.point + delta * _rand_perp(rng, f.vec)
        return
    if s.rkind is RK.COPLANAR:
        fb.point = fb.point + delta * fb.vec
        return
    if s.rkind is RK.FIX:
        fb.point = fb.point + delta * _rand_unit(rng)
        return
    raise AssertionError(s.rkind)


# ---------------------------------------------------------------- expected DOF
def _expected(bld: _Builder, loops_closed_nonrigid: bool) -> tuple[dict[Instance, int], set[Instance]]:
    nsit = bld.nsit
    rigid: set[Instance] = set()
    if bld.ground is not None:
        rigid.add((bld.ground, 0))
    actions = sorted((s for s in bld.stmts if s.kind == "action"), key=lambda s: s.situation)
    # grasp components per action
    pairs: list[frozenset] = []
    comps: list[dict[str, frozenset]] = []
    for a in actions:
        comp: dict[str, frozenset] = {}
        for b in bld.bodies:
            seen, stack = {b}, [b]
            while stack:
                x = stack.pop()
                for p in pairs:
                    if x in p:
                        for y in p:
                            if y not in seen:
                                seen.add(y)
                                stack.append(y)
            comp[b] = frozenset(seen)
        comps.append(comp)
        if a.akind is ActionKind.GRASP:
            pairs.append(frozenset({a.body, a.other}))
        elif a.akind is ActionKind.RELEASE:
            pairs.remove(frozenset({a.body, a.other}))
    changed = True
    while changed:
        changed = False

        def add(i: Instance) -> None:
            nonlocal changed
            if i not in rigid:
                rigid.add(i)
                changed = True
        for j in bld.joints:
            k = j.situation
            if j.dof != 0:
                continue
            if all((p, k) in rigid for p in j.parents):
                add((j.child, k))
            if len(j.parents) == 1 and (j.child, k) in rigid:
                add((j.parents[0], k))
        for a, comp in zip(actions, comps):
            k = a.situation
            moving = comp[a.body] if a.akind in (ActionKind.MOVE, ActionKind.MOVE_PARLEL,
                                                  ActionKind.TWIST) else frozenset()
            det = a.akind in (ActionKind.MOVE_PARLEL, ActionKind.TWIST) and a.amount is not None
            m = a.body
            for x in bld.bodies:
                if x not in moving or (det and x == m):
                    if (x, k) in rigid:
                        add((x, k + 1))
                    if (x, k + 1) in rigid:
                        add((x, k))
                elif x != m:
                    four = [(m, k), (x, k), (m, k + 1), (x, k + 1)]
                    if sum(i in rigid for i in four) == 3:
                        for i in four:
                            add(i)
    expected: dict[Instance, int] = {i: 0 for i in rigid}
    touched = set()
    for s in bld.stmts:
        if s.kind == "rel":
            touched.update({s.a[0], s.b[0]})
        elif s.kind == "fixbody":
            touched.add(s.body)
        elif s.akind in (ActionKind.GRASP, ActionKind.RELEASE):
            touched.update({s.body, s.other})
    for b in bld.bodies:
        if b not in touched:
            for k in range(nsit):
                expected[(b, k)] = 6
    if nsit == 1 and not loops_closed_nonrigid:
        # a body joined by one joint to rigid parents: the joint's own DOF (a tree below it
        # follows it rigidly, so children do not change it)
        for j in bld.joints:
            if j.dof is not None and all((p, 0) in rigid for p in j.parents):
                expected.setdefault((j.child, 0), j.dof)
    return expected, set(rigid)


# ---------------------------------------------------------------- families
def _pick(rng, seq):
    return seq[int(rng.integers(len(seq)))]


def _build_stack(bld: _Builder, n_bodies: int, kinds) -> None:
    """A coaxial stack on one world axis; each body AGAINST and FITS the one below, its spin
    optionally locked by a second pin or a side face."""
    rng = bld.rng
    allowed = [k for k in ("rigid_stack", "rigid_side", "revolute") if k in kinds] or \
        ["rigid_stack", "rigid_side", "revolute"]
    u = _rand_unit(rng)
    c0 = rng.uniform(-30, 30, 3)
    h = 0.0
    unlocked_below = False
    prev = bld.ground
    for i in range(1, n_bodies):
        h += rng.uniform(5, 25)
        R = _rot_axis(u, rng.uniform(0, 2 * np.pi)) @ _rand_rot(rng)
        pose = _T(R, c0 + h * u + rng.uniform(-3, 3, 3))
        name = bld.body(f"B{i}", pose)
        kind = _pick(rng, allowed)
        c = c0 + h * u
        st = [_against_ff(bld, 0, name, prev, c, u), _fits(bld, 0, name, prev, c0 + h * u, u)]
        if kind == "rigid_stack":
            st.append(_fits(bld, 0, name, prev, c + rng.uniform(15, 40) * _rand_perp(rng, u), u))
        elif kind == "rigid_side":
            m = _rand_perp(rng, u)
            st.append(_against_ff(bld, 0, name, prev, c + rng.uniform(10, 30) * m, m))
        unlocked_below = unlocked_below or kind == "revolute"
        bld.stack_expected[(name, 0)] = 1 if unlocked_below else 0   # all on one axis
        bld.joints.append(_Joint(kind, 0, name, (prev,), st, 1 if unlocked_below else 0))
        prev = name


def _build_tree(bld: _Builder, n_bodies: int, kinds, loops: bool = False) -> list[str]:
    rng = bld.rng
    names = [bld.ground]
    for i in range(1, n_bodies):
        if loops and i >= 3 and rng.random() < 0.3:
            X, Y = rng.choice(len(names), size=2, replace=False)
            X, Y = names[int(X)], names[int(Y)]
            name = bld.body(f"B{i}", _near_pose(rng, bld.poses[(X, 0)]))
            make_joint(bld, "loop2", 0, name, (X, Y))
        else:
            parent = names[int(rng.integers(len(names)))]
            name = bld.body(f"B{i}", _near_pose(rng, bld.poses[(parent, 0)]))
            make_joint(bld, _pick(rng, list(kinds)), 0, name, (parent,))
        names.append(name)
    return names


def _rigid_now(bld: _Builder) -> set[Instance]:
    return _expected(bld, True)[1]


_EXTRA = ("against", "coplanar", "coaxial", "parlel", "fits", "face_vertex", "face_edge",
          "face_shaft")


def _add_actions(bld: _Builder, kinds, nsit: int) -> bool:
    """Actions after situation 0; returns True when a joint closed a loop through non-rigid
    instances (so only rigid expected DOFs stay known)."""
    rng = bld.rng
    movers = [b for b in bld.bodies if b != bld.ground]
    pairs: list[tuple[str, str]] = []
    for k in range(nsit - 1):
        for b in bld.bodies:
            bld.poses[(b, k + 1)] = bld.poses[(b, k)].copy()
        if rng.random() < 0.4:
            bld.situ_names[k + 1] = f"STEP{k + 1}"
        choices = ["MOVE_PARLEL", "TWIST", "MOVE"]
        if len(movers) >= 2:
            choices.append("GRASP")
        if pairs:
            choices += ["RELEASE", "RELEASE"]
        what = _pick(rng, choices)
        if not movers:
            what = "NONE"
        if what == "GRASP":
            H, P = rng.choice(len(movers), size=2, replace=False)
            H, P = movers[int(H)], movers[int(P)]
            pairs.append((H, P))
            bld.action(ActionKind.GRASP, k, H, other=P)
            continue
        if what == "RELEASE":
            H, P = pairs.pop(int(rng.integers(len(pairs))))
            bld.action(ActionKind.RELEASE, k, H, other=P)
            continue
        if what == "NONE":
            raise ValueError("actions need at least one body besides the ground")
        m = _pick(rng, movers)
        # grasp component of m
        comp, stack = {m}, [m]
        while stack:
            x = stack.pop()
            for p in pairs:
                if x in p:
                    for y in p:
                        if y not in comp:
                            comp.add(y)
                            stack.append(y)
        Pm = bld.poses[(m, k)]
        if what == "MOVE":
            newPm = _T(_rand_rot(rng), Pm[:3, 3] + rng.uniform(-60, 60, 3))
            bld.action(ActionKind.MOVE, k, m)
        elif what == "MOVE_PARLEL":
            existing = [f for f in bld.bodies[m] if f.kind is not FK.VERTEX]
            if existing and rng.random() < 0.5:
                f = _pick(rng, existing)
                fref = (m, f.name)
            else:
                w = _rand_unit(rng)
                fref = bld.feat(m, k, FK.FACE, Pm[:3, 3] + rng.uniform(-10, 10, 3), w)
                f = bld.get_feat(fref)
            d = float(rng.uniform(-50, 50))
            # the frame exactly as printed (z normalised from the printed numbers)
            z = feature_frame(f.kind, f.point, np.array([float(fmt(x)) for x in f.vec]))[:3, 2]
            newPm = Pm @ _T(None, d * z)
            bld.action(ActionKind.MOVE_PARLEL, k, m, feature=fref,
                       amount=d if rng.random() < 0.6 else None)
        else:
            existing = [f for f in bld.bodies[m] if f.kind in (FK.SHAFT, FK.HOLE, FK.EDGE, FK.FACE)]
            if existing and rng.random() < 0.5:
                f = _pick(rng, existing)
                fref = (m, f.name)
            else:
                w = _rand_unit(rng)
                fref = bld.feat(m, k, FK.SHAFT, Pm[:3, 3] + rng.uniform(-15, 15, 3), w,
                                radius=_radius(rng))
                f = bld.get_feat(fref)
            a = float(rng.uniform(-170, 170))
            F = feature_frame(f.kind, np.array([float(fmt(x)) for x in f.point]),
                              np.array([float(fmt(x)) for x in f.vec]),
                              None if f.refdir is None else np.array([float(fmt(x)) for x in f.refdir]))
            newPm = Pm @ F @ _T(_rot_axis(np.array([0, 0, 1.0]), np.radians(a))) @ _inv(F)
            bld.action(ActionKind.TWIST, k, m, feature=fref,
                       amount=a if rng.random() < 0.6 else None)
        Wm = newPm @ _inv(Pm)
        for x in comp:
            bld.poses[(x, k + 1)] = Wm @ bld.poses[(x, k)]
        # sometimes place the moved body (or one it carries) against a body that stayed put
        stay = [b for b in bld.bodies if b not in comp]
        if stay and rng.random() < 0.7:
            child = _pick(rng, sorted(comp))
            parent = _pick(rng, stay)
            kind = _pick(rng, list(RIGID_KINDS) if (what == "MOVE" and rng.random() < 0.7)
                         else list(kinds))
            make_joint(bld, kind, k + 1, child, (parent,))
    # every joint in a later situation may close a loop: be conservative
    return any(j.situation > 0 for j in bld.joints) or bool(pairs) or nsit > 1


def generate(seed: int, n_bodies: int, kinds=COSET_KINDS, situations: int = 1,
             with_actions: bool = False, inconsistent: bool = False,
             family: str = "tree") -> GeneratedTask:
    """A random task whose relations all hold at `true_poses` (or, with inconsistent=True, one
    relation perturbed so that the set cannot hold; `conflict_lines` then names it and the
    statements it fights: the joints on the tree path between its two bodies).

    kinds: joint kinds to draw from (COSET_KINDS, NONCOSET_KINDS, ALL_KINDS or any subset);
    family: "stack", "tree", "loop", "mix" or "random". with_actions=True means at least 3
    situations; situations > 1 always brings actions. Bodies are B0 (the ground, FIX / B0)
    to B{n_bodies-1}.
    """
    rng = np.random.default_rng(seed)
    if family == "random":
        family = FAMILIES[int(rng.integers(len(FAMILIES)))]
    if family not in FAMILIES:
        raise ValueError(f"unknown family {family!r}")
    kinds = tuple(kinds)
    for k in kinds:
        if k not in JOINT_DOF:
            raise ValueError(f"unknown joint kind {k!r}")
    nsit = max(situations, 3 if with_actions else 1)
    n_bodies = max(int(n_bodies), 2 if nsit > 1 else 1)   # actions need a body to move
    bld = _Builder(rng)
    bld.nsit = nsit
    bld.ground = bld.body("B0", np.eye(4))
    fixst = bld.fix_body("B0", 0)
    tree_kinds = kinds
    if inconsistent:
        tree_kinds = tuple(k for k in kinds if k in RIGID_KINDS) or RIGID_KINDS
        if n_bodies < 2:
            n_bodies = 2
    loops_nonrigid = False
    if family == "stack":
        _build_stack(bld, n_bodies, tree_kinds if not inconsistent else ("rigid_stack", "rigid_side"))
    else:
        _build_tree(bld, n_bodies, tree_kinds, loops=(family == "loop" and not inconsistent))
        rigid = _rigid_now(bld)
        if any(j.kind == "loop2" and not all((p, 0) in rigid for p in j.parents) for j in bld.joints):
            loops_nonrigid = True
    if family == "mix" and not inconsistent and n_bodies >= 2:
        extra = [k for k in _EXTRA if (k in ("face_vertex", "face_edge", "face_shaft")) ==
                 False or any(x in NONCOSET_KINDS for x in kinds)]
        rigid = _rigid_now(bld)
        names = list(bld.bodies)
        for _ in range(max(1, n_bodies // 3)):
            i, j = rng.choice(len(names), size=2, replace=False)
            A, B = names[int(i)], names[int(j)]
            idx = _closing(bld, _pick(rng, extra), 0, A, B)
            bld.joints.append(_Joint("extra", 0, A, (B,), [idx], None))
            if not ((A, 0) in rigid and (B, 0) in rigid):
                loops_nonrigid = True
    conflict_idx: list[int] = []
    perturbed = None
    if inconsistent:
        names = list(bld.bodies)
        i, j = rng.choice(len(names), size=2, replace=False)
        A, B = names[int(i)], names[int(j)]
        ck = [k for k in CLOSING_KINDS if k in ("against", "fits", "coplanar", "coaxial", "parlel", "fix")
              or any(x in NONCOSET_KINDS for x in kinds)]
        perturbed = _closing(bld, _pick(rng, ck), 0, A, B)
        _perturb(bld, perturbed)
        conflict_idx = [perturbed] + _tree_path_stmts(bld, A, B)
    if nsit > 1:
        if _add_actions(bld, kinds if not inconsistent else RIGID_KINDS, nsit):
            loops_nonrigid = True
    expected, rigid = _expected(bld, loops_nonrigid)
    if family == "stack" and nsit == 1:
        expected.update(bld.stack_expected)
    if inconsistent:
        expected, rigid = {}, set()
    # print order: situation 0 statements shuffled (FIX / B0 among them), then per action
    order = _order(bld, rng)
    header = (f"generated by tests.support.generator: family={family} seed={seed} "
              f"bodies={n_bodies} situations={nsit}" + (" INCONSISTENT" if inconsistent else ""))
    source, model = bld.emit(header, order)
    poses = {i: P.copy() for i, P in bld.poses.items()}
    return GeneratedTask(
        source=source, true_poses=poses, expected_dof=expected,
        conflict_lines=sorted(bld.stmts[i].line for i in conflict_idx),
        perturbed_line=None if perturbed is None else bld.stmts[perturbed].line,
        model=model, unique=rigid, family=family, seed=seed, n_situations=nsit,
        bodies=list(bld.bodies))


def _order(bld: _Builder, rng) -> list[int]:
    by_sit: dict[int, list[int]] = {}
    acts: dict[int, int] = {}
    for i, s in enumerate(bld.stmts):
        if s.kind == "action":
            acts[s.situation] = i
        else:
            by_sit.setdefault(s.situation, []).append(i)
    order: list[int] = []
    for k in range(bld.nsit):
        rel = by_sit.get(k, [])
        perm = rng.permutation(len(rel)) if k == 0 else range(len(rel))
        order += [rel[int(p)] for p in perm]
        if k in acts:
            order.append(acts[k])
    return order


def _tree_path_stmts(bld: _Builder, A: str, B: str) -> list[int]:
    """Statements of the situation-0 joints on the tree path between A and B."""
    up: dict[str, _Joint] = {}
    for j in bld.joints:
        if j.situation == 0 and j.kind != "extra":
            up[j.child] = j

    def chain(x: str) -> list[str]:
        out = [x]
        while x in up:
            x = up[x].parents[0]
            out.append(x)
        return out
    ca, cb = chain(A), chain(B)
    common = next(x for x in ca if x in cb)
    stmts: list[int] = []
    for c in (ca, cb):
        for x in c[:c.index(common)]:
            stmts += up[x].stmts
    return stmts


# ---------------------------------------------------------------- the benchmark chain
def chain_task(n: int, spin_locked: bool = True) -> GeneratedTask:
    """n identical bodies in a column: each AGAINST and FITS the one below, its spin locked by a
    second pin (FITS) when spin_locked. B0 is FIXed; Bi sits at z = 10 i, turned by 0."""
    lines = ["$$ benchmark chain generated by tests.support.generator"
             f" (n={n}, spin_locked={spin_locked})"]
    for i in range(n):
        lines += [f"B{i} = BODY/",
                  "  BOT = FACE/ 0, 0, 0, 0, 0, -1",
                  "  TOP = FACE/ 0, 0, 10, 0, 0, 1",
                  "  PIN = SHAFT/ 0, 0, 0, 0, 0, -1, 5",
                  "  BORE = HOLE/ 0, 0, 10, 0, 0, 1, 5"]
        if spin_locked:
            lines += ["  LPIN = SHAFT/ 20, 0, 0, 0, 0, -1, 2",
                      "  LHOLE = HOLE/ 20, 0, 10, 0, 0, 1, 2"]
        lines.append("TERBOD")
    lines.append("FIX / B0")
    for i in range(1, n):
        lines += [f"AGAINST / BOT OF B{i}, TOP OF B{i - 1}",
                  f"FITS / PIN OF B{i}, BORE OF B{i - 1}"]
        if spin_locked:
            lines.append(f"FITS / LPIN OF B{i}, LHOLE OF B{i - 1}")
    lines.append("FINI")
    source = "\n".join(lines) + "\n"
    poses = {(f"B{i}", 0): _T(None, [0.0, 0.0, 10.0 * i]) for i in range(n)}
    expected = {(f"B{i}", 0): (0 if (spin_locked or i == 0) else 1) for i in range(n)}
    unique = {k for k, v in expected.items() if v == 0}
    return GeneratedTask(source=source, true_poses=poses, expected_dof=expected,
                         model=_chain_model(source),
                         unique=unique, family="chain", n_situations=1,
                         bodies=[f"B{i}" for i in range(n)])


def _chain_model(source: str) -> Model:
    """The Model of a chain_task source (its fixed vocabulary only), built without a parser."""
    model = Model()
    body = None
    feats: dict[str, Feature] = {}
    for ln, line in enumerate(source.splitlines(), start=1):
        t = line.strip()
        span = Span.at(ln, 1, len(t))
        if t.endswith("= BODY/"):
            body, feats = t.split()[0], {}
        elif t == "TERBOD":
            model.bodies[body] = Body(body, feats, span)
        elif body is not None and "/" in t and "=" in t:
            name, rest = (x.strip() for x in t.split("=", 1))
            kw, nums = rest.split("/", 1)
            v = [float(x) for x in nums.split(",")]
            kind = FK[kw.strip()]
            feats[name] = Feature(name, kind, body, feature_frame(kind, v[:3], v[3:6]),
                                  v[6] if len(v) > 6 else None, span)
        elif t.startswith("FIX / "):
            model.relations.append(Relation(RK.FIX_BODY, 0, None, None, t.split()[-1], span, t))
        elif t.startswith(("AGAINST", "FITS")):
            kw, rest = t.split(" / ")
            refs = [FeatureRef(p.split(" OF ")[1].strip(), p.split(" OF ")[0].strip())
                    for p in rest.split(",")]
            model.relations.append(Relation(RK[kw], 0, refs[0], refs[1], None, span, t))
    model.situations.append(Situation(0, "S0", None))
    return model


def chain_source(n: int, spin_locked: bool = True) -> str:
    return chain_task(n, spin_locked).source
