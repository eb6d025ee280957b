"""CadQuery's assembly solver (`Assembly.constrain` + `Assembly.solve`, casadi/IPOPT) on the
bench workloads.

Each body is one child of an Assembly (a small box, shared, so that CadQuery can compute
its scale), starting at its true pose moved by a small random rigid motion
(bench.workloads.perturbed). Every RAPT relation becomes CadQuery constraints on explicit
shapes given in the body's own coordinates, all of them (CadQuery minimises a sum of
squares, so redundant constraints are harmless):
- AGAINST faces:  "Axis" between the two faces (anti-parallel normals, the default) and
  "PointInPlane" (the child face's point in the parent face's plane);
- FITS:           "Axis" between the two axis lines (anti-parallel) and "PointOnLine"
  (the child's axis point on the parent's axis line);
- COPLANAR faces: "Axis" with angle 0 and "PointInPlane";
- FIX / B:        "Fixed".
The timed solve is `Assembly.solve()` alone; the build (shapes, constraints) is timed apart.

Run alone: python bench/peers/cadquery_bench.py --workload stack-locked --n 100
"""
from __future__ import annotations

import time

import numpy as np

try:  # pragma: no cover - optional peer
    from common import emit, maxrss_kib, median, worker_args  # type: ignore
except ImportError:
    from .common import emit, maxrss_kib, median, worker_args  # type: ignore

import workloads as W  # noqa: E402

MODES = ("solve",)


def available() -> tuple[bool, str]:
    try:
        import cadquery  # noqa: F401
    except Exception as exc:  # noqa: BLE001
        return False, f"cadquery not installed ({type(exc).__name__}: {exc}); pip install -r bench/requirements-peers.txt"
    try:
        from importlib.metadata import version
        return True, f"cadquery {version('cadquery')}"
    except Exception:  # noqa: BLE001
        return True, "cadquery"


def _location(cq, P: np.ndarray):
    from OCP.gp import gp_Trsf

    t = gp_Trsf()
    t.SetValues(*[float(P[i, j]) for i in range(3) for j in range(4)])
    return cq.Location(t)


def _matrix(loc) -> np.ndarray:
    t = loc.wrapped.Transformation()
    P = np.eye(4)
    for i in range(3):
        for j in range(4):
            P[i, j] = t.Value(i + 1, j + 1)
    return P


class _Shapes:
    """Constraint shapes in body coordinates, cached per feature."""

    def __init__(self, cq):
        self.cq = cq
        self.cache: dict = {}

    def vertex(self, f: W.Feature):
        key = ("v", f.origin)
        v = self.cache.get(key)
        if v is None:
            v = self.cache[key] = self.cq.Vertex.makeVertex(*f.origin)
        return v

    def face(self, f: W.Feature):
        key = ("f", f.origin, f.axis)
        v = self.cache.get(key)
        if v is None:
            V = self.cq.Vector
            v = self.cache[key] = self.cq.Face.makePlane(10, 10, basePnt=V(*f.origin), dir=V(*f.axis))
        return v

    def line(self, f: W.Feature):
        key = ("l", f.origin, f.axis)
        v = self.cache.get(key)
        if v is None:
            V = self.cq.Vector
            o = np.array(f.origin)
            v = self.cache[key] = self.cq.Edge.makeLine(V(*o), V(*(o + np.array(f.axis))))
        return v


def _build(cq, w: W.Workload, start: dict[str, np.ndarray]):
    assy = cq.Assembly(name="bench")
    solid = cq.Workplane("XY").box(20, 20, 10, centered=(True, True, False))
    sh = _Shapes(cq)
    for b in w.bodies:
        assy.add(solid, name=b.name, loc=_location(cq, start[b.name]))
    for name in w.fixed:
        assy.constrain(name, "Fixed")
    for r in w.relations:
        (c, cfn), (p, pfn) = r.a, r.b
        cf, pf = w.body(c).features[cfn], w.body(p).features[pfn]
        if r.kind == "AGAINST":
            assy.constrain(c, sh.face(cf), p, sh.face(pf), "Axis")
            assy.constrain(c, sh.vertex(cf), p, sh.face(pf), "PointInPlane")
        elif r.kind == "COPLANAR":
            assy.constrain(c, sh.face(cf), p, sh.face(pf), "Axis", 0)
            assy.constrain(c, sh.vertex(cf), p, sh.face(pf), "PointInPlane")
        elif r.kind == "FITS":
            assy.constrain(c, sh.line(cf), p, sh.line(pf), "Axis")
            assy.constrain(c, sh.vertex(cf), p, sh.line(pf), "PointOnLine")
        else:
            raise ValueError(f"cadquery bench: relation {r.kind} not encoded")
    return assy


def run(workload: str, n: int, mode: str = "solve", repeat: int = 1, budget: float = 60.0, seed: int = 1) -> dict:
    ok, ver = available()
    if not ok:
        return {"engine": "cadquery", "status": "skipped", "note": ver}
    import cadquery as cq

    w = W.make(workload, n)
    start = W.perturbed(w, seed=seed)
    base = maxrss_kib()
    out = {"engine": "cadquery", "version": ver, "workload": workload, "n": w.n,
           "relations": w.n_relations, "times": [], "solve_times": [], "build_times": []}
    # warm-up: the first solve of a process loads IPOPT and compiles casadi functions
    wu = W.make(workload, 4)
    _build(cq, wu, W.perturbed(wu, seed=seed)).solve()
    spent = 0.0
    assy = None
    out["cpu_times"] = []
    for k in range(max(1, repeat)):
        c0 = time.process_time()
        t0 = time.perf_counter()
        assy = _build(cq, w, start)
        t1 = time.perf_counter()
        assy.solve()
        t2 = time.perf_counter()
        out["cpu_times"].append(time.process_time() - c0)
        out["build_times"].append(t1 - t0)
        out["solve_times"].append(t2 - t1)
        out["times"].append(t2 - t0)
        spent += t2 - t0
        if spent > budget:
            break
    assert assy is not None
    poses = {b.name: _matrix(assy.objects[b.name].loc) for b in w.bodies}
    chk = W.check(w, poses.get)
    out.update(chk.as_dict())
    stats = getattr(assy, "_solve_result", {}) or {}
    out["solver_flag"] = str(stats.get("return_status", "?"))
    out["solver_success"] = bool(stats.get("success", False))
    out["peak_rss_kib"] = maxrss_kib()
    out["base_rss_kib"] = base
    good = chk.missing == 0 and chk.max_pos_err < 1e-3 and chk.max_rot_err < 1e-3
    out["status"] = "ok" if good else "wrong"
    if not good:
        out["note"] = f"IPOPT: {out['solver_flag']}; max position error {chk.max_pos_err:.3g} mm at {chk.worst}"
    out["time_median"] = median(out["times"])
    out["solve_median"] = median(out["solve_times"])
    out["cpu_median"] = median(out["cpu_times"])
    return out


if __name__ == "__main__":
    a = worker_args(MODES, "CadQuery Assembly.solve on one bench workload; prints one BENCH-RESULT json line")
    emit(run(a.workload, a.n, a.mode, a.repeat, a.budget, a.seed))
