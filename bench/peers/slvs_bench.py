"""SolveSpace (PyPI `slvs`, SolveSpace's own Python binding) on the bench workloads.

How a RAPT body becomes SolveSpace entities (the library has no rigid-body entity):
- a body is a workplane: an origin point in 3D (3 parameters) and a normal in 3D (a unit
  quaternion: 4 parameters and 1 equation), so 6 DOF; its x, y, z axes are the workplane's
  u, v and normal. Fixed bodies live in group 1, whose parameters are constants.
- a feature point (x, y) in the body's z = 0 plane is a 2D point on that workplane whose
  own parameters sit in group 1: it moves with the body and is never an unknown.
- a feature above the plane (a top face at height h, a hole or pin axis through (x, y),
  perpendicular to the plane) is expressed through the body's workplane: "in the top face"
  is a point-to-workplane distance of h; "on the axis" is "coincident with (x, y) when
  projected into the workplane".

Relations of a child on its parents, in the order stated, as minimal (non-redundant)
equations (SolveSpace rejects redundant ones, so the second AGAINST of a grid brick, which
RAPT checks for consistency, is left out here):
- first AGAINST (faces): the normals parallel (2) + the child's origin at distance h from
  the parent's workplane (1);
- first FITS: the child's point coincides, in the parent's workplane, with the parent's
  axis point (2);
- a second FITS (lock pin, or the second pin of a brick): the parent's point lies, in the
  child's workplane, on the child's line through its two fitted points (1);
- COPLANAR side faces (stack-side): the child's and the parent's side lines, projected
  into the child's workplane, are parallel (1).
Sign ambiguities (parallel normals, a point on a line) are resolved by the start: every
body starts at its true pose moved by a small random rigid motion (bench.workloads.perturbed).

Modes:
- one: every body in one group, one solve_sketch call. SolveSpace refuses more than 2048
  unknowns (about 290 bodies): reported as "refused".
- seq: one group per body, solved in placement order, each against its already solved
  parents (constants). The sketch is rebuilt for each body with only its parents as
  constants, so that the cost per body does not grow with N (solving group k of one big
  sketch rescans every entity each time: quadratic).

Run alone: python bench/peers/slvs_bench.py --workload stack-locked --n 100 --mode seq
"""
from __future__ import annotations

import math
import time

import numpy as np

try:  # pragma: no cover - optional peer
    from common import emit, maxrss_kib, median, worker_args  # type: ignore
except ImportError:  # imported as bench.peers.slvs_bench
    from .common import emit, maxrss_kib, median, worker_args  # type: ignore

import workloads as W  # noqa: E402  (common puts bench/ on sys.path)

MAX_UNKNOWNS = 2048
MODES = ("one", "seq")


def available() -> tuple[bool, str]:
    try:
        import slvs  # noqa: F401
    except Exception as exc:  # noqa: BLE001
        return False, f"slvs not installed ({type(exc).__name__}: {exc}); pip install -r bench/requirements-peers.txt"
    try:
        from importlib.metadata import version
        return True, f"slvs {version('slvs')}"
    except Exception:  # noqa: BLE001
        return True, "slvs"


class _Sketch:
    """Builds SolveSpace entities for bodies and their feature points."""

    def __init__(self, s, w: W.Workload):
        self.s = s
        self.w = w
        self.wp: dict[str, dict] = {}
        self.origin: dict[str, dict] = {}
        self.normal: dict[str, dict] = {}
        self.pt2: dict[tuple[str, float, float], dict] = {}
        self.lines: dict[tuple, dict] = {}
        self.group_of: dict[str, int] = {}

    def body(self, name: str, pose: np.ndarray, group: int) -> None:
        s = self.s
        t = pose[:3, 3]
        u, v = pose[:3, 0], pose[:3, 1]
        o = s.add_point_3d(group, float(t[0]), float(t[1]), float(t[2]))
        q = s.make_quaternion(float(u[0]), float(u[1]), float(u[2]), float(v[0]), float(v[1]), float(v[2]))
        nm = s.add_normal_3d(group, *q)
        self.origin[name], self.normal[name] = o, nm
        self.wp[name] = s.add_workplane(group, o, nm)
        self.group_of[name] = group

    def point(self, body: str, x: float, y: float) -> dict:
        key = (body, x, y)
        p = self.pt2.get(key)
        if p is None:
            p = self.s.add_point_2d(1, x, y, self.wp[body])  # group 1: constant u, v
            self.pt2[key] = p
        return p

    def line(self, body: str, a: tuple[float, float], b: tuple[float, float]) -> dict:
        key = (body, a, b)
        ln = self.lines.get(key)
        if ln is None:
            ln = self.s.add_line_2d(1, self.point(body, *a), self.point(body, *b), self.wp[body])
            self.lines[key] = ln
        return ln

    def pose(self, name: str) -> np.ndarray:
        s = self.s
        o = [s.get_param_value(p) for p in self.origin[name]["param"][:3]]
        q = [s.get_param_value(p) for p in self.normal[name]["param"][:4]]
        n = math.sqrt(sum(c * c for c in q)) or 1.0
        q = [c / n for c in q]
        P = np.eye(4)
        P[:3, 0] = s.quaternion_u(*q)
        P[:3, 1] = s.quaternion_v(*q)
        P[:3, 2] = s.quaternion_n(*q)
        P[:3, 3] = o
        return P

    # ---- relations of one child, minimal equations
    def constrain(self, child: str, rels: list[W.Relation], group: int) -> int:
        s, CT = self.s, self.s.ConstraintType
        F3D, NONE = s.E_FREE_IN_3D, s.E_NONE
        against_done = False
        fits: list[tuple[tuple[float, float], str, tuple[float, float]]] = []
        neq = 0
        for r in rels:
            cf = self.w.body(child).features[r.a[1]]
            p = r.b[0]
            pf = self.w.body(p).features[r.b[1]]
            if r.kind == "AGAINST":
                if against_done:
                    continue  # redundant (parallel planes already coincide): SolveSpace refuses it
                s.add_constraint(group, CT.PARALLEL, F3D, 0.0, NONE, NONE, self.normal[child], self.normal[p])
                # the child's face plane is its z = cf.z plane; the parent's face is at pf.z
                s.add_constraint(group, CT.PT_PLANE_DISTANCE, F3D, pf.origin[2] - cf.origin[2],
                                 self.origin[child], NONE, self.wp[p])
                against_done = True
                neq += 3
            elif r.kind == "FITS":
                cxy, pxy = cf.origin[:2], pf.origin[:2]
                if not fits:
                    s.coincident(group, self.point(child, *cxy), self.point(p, *pxy), self.wp[p])
                    neq += 2
                else:
                    first = fits[0][0]
                    s.add_constraint(group, CT.PT_ON_LINE, self.wp[child], 0.0, self.point(p, *pxy), NONE,
                                     self.line(child, first, cxy))
                    neq += 1
                fits.append((cxy, p, pxy))
            elif r.kind == "COPLANAR":
                # side faces with normals in the bodies' xy planes (coaxial bodies, so the
                # planes coincide once parallel): the child's side line and the parent's,
                # projected into the child's workplane, are parallel (1)
                def side_line(body, f):
                    o, a = np.array(f.origin[:2]), np.array(f.axis[:2])
                    d = np.array([-a[1], a[0]])
                    return self.line(body, tuple(map(float, o)), tuple(map(float, o + d)))
                s.add_constraint(group, CT.PARALLEL, self.wp[child], 0.0, NONE, NONE,
                                 side_line(child, cf), side_line(p, pf))
                neq += 1
            else:
                raise ValueError(f"slvs bench: relation {r.kind} not encoded")
        return neq


def _solve_one(s, w: W.Workload, start: dict[str, np.ndarray]):
    t0 = time.perf_counter()
    s.clear_sketch()
    sk = _Sketch(s, w)
    fixed = set(w.fixed)
    for b in w.bodies:
        sk.body(b.name, w.poses[b.name] if b.name in fixed else start[b.name], 1 if b.name in fixed else 2)
    rels = w.relations_of()
    for b in w.bodies:
        if b.name not in fixed:
            sk.constrain(b.name, rels[b.name], 2)
    t1 = time.perf_counter()
    res = s.solve_sketch(2, False)
    t2 = time.perf_counter()
    poses = {b.name: sk.pose(b.name) for b in w.bodies}
    flag = int(res["result"])
    return t1 - t0, t2 - t1, poses, flag, int(res.get("dof", -1))


def _solve_seq(s, w: W.Workload, start: dict[str, np.ndarray]):
    fixed = set(w.fixed)
    rels = w.relations_of()
    solved: dict[str, np.ndarray] = {n: w.poses[n] for n in fixed}
    build = solve = 0.0
    worst_flag = 0
    dof = 0
    for b in w.bodies:
        if b.name in fixed:
            continue
        t0 = time.perf_counter()
        s.clear_sketch()
        sk = _Sketch(s, w)
        parents = []
        for r in rels[b.name]:
            if r.b[0] not in parents:
                parents.append(r.b[0])
        for p in parents:
            sk.body(p, solved[p], 1)
        sk.body(b.name, start[b.name], 2)
        sk.constrain(b.name, rels[b.name], 2)
        t1 = time.perf_counter()
        res = s.solve_sketch(2, False)
        t2 = time.perf_counter()
        solved[b.name] = sk.pose(b.name)
        build += t1 - t0
        solve += t2 - t1
        f = int(res["result"])
        if f not in (0,):
            worst_flag = f if worst_flag in (0, 4) else worst_flag
        dof += int(res.get("dof", 0))
    return build, solve, solved, worst_flag, dof


FLAGS = {0: "okay", 1: "inconsistent", 2: "didn't converge", 3: "too many unknowns", 4: "redundant okay"}


def run(workload: str, n: int, mode: str = "seq", repeat: int = 3, budget: float = 30.0, seed: int = 1) -> dict:
    ok, ver = available()
    if not ok:
        return {"engine": f"slvs-{mode}", "status": "skipped", "note": ver}
    import slvs as s

    wu = W.make(workload, 4)  # warm-up
    (_solve_one if mode == "one" else _solve_seq)(s, wu, W.perturbed(wu, seed=seed))
    w = W.make(workload, n)
    start = W.perturbed(w, seed=seed)
    base = maxrss_kib()
    out = {"engine": f"slvs-{mode}", "version": ver, "workload": workload, "n": w.n,
           "relations": w.n_relations, "times": [], "solve_times": [], "build_times": []}
    unknowns = 7 * (w.n - len(w.fixed))
    if mode == "one" and unknowns > MAX_UNKNOWNS:
        # SolveSpace checks this before solving; measure the refusal once all the same
        b, sv, poses, flag, dof = _solve_one(s, w, start)
        out.update(status="refused", note=f"{unknowns} unknowns > {MAX_UNKNOWNS}: {FLAGS.get(flag, flag)}",
                   times=[b + sv], solve_times=[sv], build_times=[b])
        return out
    spent = 0.0
    poses = {}
    flag = 0
    dof = -1
    out["cpu_times"] = []
    out["solve_cpu_times"] = []
    for k in range(max(1, repeat)):
        fn = _solve_one if mode == "one" else _solve_seq
        c0 = time.process_time()
        b, sv, poses, flag, dof = fn(s, w, start)
        out["cpu_times"].append(time.process_time() - c0)
        out["build_times"].append(b)
        out["solve_times"].append(sv)
        out["times"].append(b + sv)
        spent += b + sv
        if spent > budget:
            break
    chk = W.check(w, poses.get)
    expect_dof = sum(w.dof.values())
    out.update(chk.as_dict())
    out["peak_rss_kib"] = maxrss_kib()
    out["base_rss_kib"] = base
    out["solver_flag"] = FLAGS.get(flag, str(flag))
    out["dof_reported"] = dof
    out["dof_expected"] = expect_dof
    good = flag in (0, 4) and chk.missing == 0 and chk.max_pos_err < 1e-3 and chk.max_rot_err < 1e-3
    out["status"] = "ok" if good else "wrong"
    if not good:
        out["note"] = f"solver: {FLAGS.get(flag, flag)}; max position error {chk.max_pos_err:.3g} mm at {chk.worst}"
    out["time_median"] = median(out["times"])
    out["solve_median"] = median(out["solve_times"])
    out["cpu_median"] = median(out["cpu_times"])
    return out


if __name__ == "__main__":
    a = worker_args(MODES, "SolveSpace (slvs) on one bench workload; prints one BENCH-RESULT json line")
    emit(run(a.workload, a.n, a.mode, a.repeat, a.budget, a.seed))
