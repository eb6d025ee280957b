"""The RAPT benchmark harness (issue 6): rapt against SolveSpace and CadQuery on the same work.

    python bench/run.py                       # N = 10 .. 100000, every default workload, peers
    python bench/run.py --quick               # N = 10, 100, 1000; fewer repeats; small peer caps
    python bench/run.py --sizes 10,1000 --workloads stack-locked,grid --repeat 5 --no-peers

For each workload and N it generates the RAPT program (bench/workloads.py, poses known by
construction) and measures, each in a fresh process:
- rapt-cli: `rapt solve FILE --format json` as a subprocess: the whole process's wall time,
  the JSON's timing.solve_s, and the child's peak memory (ru_maxrss from wait4);
- rapt-api: rapt.pipeline.solve_source in a worker process (bench/rapt_api_worker.py):
  the call's wall time and its timing.solve_s, the growth of ru_maxrss, tracemalloc's peak;
- the peers (bench/peers/*.py), when installed: slvs-one (one SolveSpace group for all
  bodies), slvs-seq (one group per body, in order), cadquery (Assembly.solve);
and checks every answer against the known poses (max position error in mm at the
features, rotation error) and, for rapt, the dof of every body.

Medians over --repeat runs (each engine stops repeating after --budget seconds). Ratios are
peer / rapt-api, both from this run: on solve time (the peer's solve call against rapt's
solve_s, which covers the same ground: model to poses) and on total time (the peer's
build + solve against solve_source's parse + check + solve). Nothing here asserts on time.
Writes bench/out/results.json, bench/out/results.txt (the table) and bench/out/scaling.png.
"""
from __future__ import annotations

import argparse
import datetime as _dt
import importlib.util
import json
import math
import os
import platform
import shutil
import statistics
import subprocess
import sys
import tempfile
import threading
import time

BENCH = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(BENCH)
OUT = os.path.join(BENCH, "out")
sys.path.insert(0, BENCH)

import workloads as W  # noqa: E402

SIZES = (10, 100, 1000, 10000, 100000)
QUICK_SIZES = (10, 100, 1000)
PEERS = ("slvs-one", "slvs-seq", "cadquery")

# Peer sizes beyond which a run is not attempted (override with --peer-max-n ENGINE=N).
PEER_MAX_N = {"slvs-one": 1000, "slvs-seq": 100000, "cadquery": 1000}
QUICK_PEER_MAX_N = {"slvs-one": 1000, "slvs-seq": 1000, "cadquery": 100}
PEER_WHY = {
    "slvs-one": "SolveSpace refuses more than 2048 unknowns (7 per body) in one group",
    "slvs-seq": "size cap",
    "cadquery": "IPOPT on all bodies at once (DESIGN.md: 23 s, 2.75 GB at N=1000)",
}


# --------------------------------------------------------------------------- processes

class _Spawner:
    """bench/_spawn.py, started while the harness is still small (see its docstring)."""

    proc: subprocess.Popen | None = None

    @classmethod
    def get(cls) -> subprocess.Popen:
        if cls.proc is None or cls.proc.poll() is not None:
            cls.proc = subprocess.Popen([sys.executable, os.path.join(BENCH, "_spawn.py")], stdin=subprocess.PIPE,
                                        stdout=subprocess.PIPE, text=True, bufsize=1)
        return cls.proc


def compile_bytecode() -> None:
    """Write the package's .pyc files, as pip does when it installs a package, so that a
    `rapt solve` process is timed as a user's would be. An editable install has none
    until some run writes them, and a PYTHONDONTWRITEBYTECODE environment (this sandbox
    sets it) never writes them: every process then compiles the sources, ~60 ms."""
    import compileall

    import rapt

    compileall.compile_dir(list(rapt.__path__)[0], quiet=1)


def run_child(cmd: list[str], timeout: float) -> dict:
    """Run cmd (through the spawner); wall time, CPU time, exit code, the child's own peak
    memory (KiB, ru_maxrss from wait4), stdout, stderr."""
    sp = _Spawner.get()
    d = tempfile.mkdtemp(prefix="rapt-bench-")
    so, se = os.path.join(d, "out"), os.path.join(d, "err")
    assert sp.stdin is not None and sp.stdout is not None
    sp.stdin.write(json.dumps({"cmd": cmd, "cwd": ROOT, "timeout": timeout, "stdout": so, "stderr": se}) + "\n")
    sp.stdin.flush()
    rep = json.loads(sp.stdout.readline())
    with open(so, encoding="utf-8", errors="replace") as fh:
        rep["stdout"] = fh.read()
    with open(se, encoding="utf-8", errors="replace") as fh:
        rep["stderr"] = fh.read()
    shutil.rmtree(d, ignore_errors=True)
    return rep


def bench_result(stdout: str) -> dict | None:
    for line in reversed(stdout.splitlines()):
        if line.startswith("BENCH-RESULT "):
            return json.loads(line[len("BENCH-RESULT "):])
    return None


def rapt_command() -> list[str]:
    exe = os.path.join(os.path.dirname(sys.executable), "rapt")
    if os.path.exists(exe):
        return [exe]
    found = shutil.which("rapt")
    return [found] if found else [sys.executable, "-m", "rapt"]


# --------------------------------------------------------------------------- engines

def measure_cli(w: W.Workload, path: str, repeat: int, budget: float, timeout: float) -> dict:
    cmd = rapt_command() + ["solve", path, "--format", "json"]
    res = {"engine": "rapt-cli", "workload": w.name, "n": w.n, "relations": w.n_relations,
           "times": [], "cpu_times": [], "solve_times": [], "rss_kib": [], "command": " ".join(cmd)}
    spent = 0.0
    last = None
    for _ in range(max(1, repeat)):
        r = run_child(cmd, timeout)
        if r["timed_out"]:
            res.update(status="timeout", note=f"killed after {timeout:.0f} s")
            return res
        last = r
        res["times"].append(r["wall"])
        res["cpu_times"].append(r["cpu"])
        res["rss_kib"].append(r["maxrss_kib"])
        try:
            doc = json.loads(r["stdout"])
        except ValueError:
            doc = None
        if doc is None or r["rc"] != 0:
            msg = (r["stderr"].strip().splitlines() or ["(no message)"])[-1]
            if doc is not None and doc.get("diagnostics"):
                msg = doc["diagnostics"][0].get("message", msg)
            res.update(status="error", note=f"exit {r['rc']}: {msg}"[:300])
            return res
        t = doc.get("timing") or {}
        res["solve_times"].append(t.get("solve_s", float("nan")))
        res.setdefault("timings", []).append(t)
        spent += r["wall"]
        if spent > budget:
            break
    assert last is not None
    doc = json.loads(last["stdout"])
    sits = doc.get("situations") or []
    bodies = sits[0]["bodies"] if sits else {}
    import numpy as np

    def pose_of(name):
        b = bodies.get(name)
        return None if b is None else np.array(b["pose"], dtype=float)

    def dof_of(name):
        b = bodies.get(name)
        return None if b is None else b.get("dof")

    chk = W.check(w, pose_of, dof_of)
    res.update(chk.as_dict())
    good = chk.missing == 0 and chk.dof_mismatch == 0 and chk.max_pos_err < 1e-6 and chk.max_rot_err < 1e-9
    res["status"] = "ok" if good else "wrong"
    if not good:
        res["note"] = (f"max position error {chk.max_pos_err:.3g} mm at {chk.worst}, "
                       f"{chk.dof_mismatch} dof mismatches, {chk.missing} missing")
    res["time_median"] = statistics.median(res["times"])
    res["cpu_median"] = statistics.median(res["cpu_times"])
    res["solve_median"] = _nanmedian(res["solve_times"])
    res["peak_rss_kib"] = max(res["rss_kib"])
    return res


def measure_worker(script: list[str], engine: str, timeout: float) -> dict:
    r = run_child([sys.executable] + script, timeout)
    res = bench_result(r["stdout"])
    if r["timed_out"]:
        return {"engine": engine, "status": "timeout", "note": f"killed after {timeout:.0f} s"}
    if res is None:
        tail = (r["stderr"].strip().splitlines() or [f"exit {r['rc']}"])[-1]
        return {"engine": engine, "status": "error", "note": f"worker died (exit {r['rc']}): {tail}"[:300]}
    res.setdefault("engine", engine)
    res["worker_wall"] = r["wall"]
    res["worker_maxrss_kib"] = r["maxrss_kib"]
    return res


def _nanmedian(xs):
    xs = [x for x in xs if x is not None and not (isinstance(x, float) and math.isnan(x))]
    return statistics.median(xs) if xs else None


def peer_available(engine: str) -> tuple[bool, str]:
    mod = "slvs" if engine.startswith("slvs") else "cadquery"
    if importlib.util.find_spec(mod) is None:
        return False, f"{mod} not installed (pip install -r bench/requirements-peers.txt)"
    return True, ""


def rapt_smoke(timeout: float) -> tuple[bool, str]:
    """Does `rapt solve --format json` solve a 4-body stack right?"""
    w = W.make("stack-locked", 4)
    d = tempfile.mkdtemp(prefix="rapt-bench-")
    path = os.path.join(d, "smoke.rapt")
    with open(path, "w") as fh:
        fh.write(w.source())
    r = measure_cli(w, path, 1, 0, timeout)
    shutil.rmtree(d, ignore_errors=True)
    if r.get("status") == "ok":
        return True, ""
    return False, r.get("note", r.get("status", "?"))


# --------------------------------------------------------------------------- reporting

def fmt_t(x) -> str:
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "-"
    if x >= 100:
        return f"{x:.0f} s"
    if x >= 1:
        return f"{x:.2f} s"
    if x >= 1e-3:
        return f"{x * 1e3:.1f} ms"
    return f"{x * 1e6:.0f} us"


def fmt_mem(kib) -> str:
    if kib is None:
        return "-"
    mib = kib / 1024
    return f"{mib:.0f} MiB" if mib >= 10 else f"{mib:.1f} MiB"


def fmt_err(x) -> str:
    if x is None:
        return "-"
    if x == 0:
        return "0"
    return f"{x:.1e}"


def fmt_ratio(a, b) -> str:
    if a is None or b is None or b <= 0:
        return "-"
    r = a / b
    return f"{r:.0f}x" if r >= 10 else f"{r:.2g}x"


COLS = ("workload", "N", "engine", "time", "cpu", "solve", "peak mem", "per body", "max err mm",
        "status", "peer/rapt solve", "peer/rapt cpu")


def table_rows(results: list[dict]) -> list[list[str]]:
    rows = []
    api = {(r["workload"], r["n"]): r for r in results if r.get("engine") == "rapt-api" and r.get("status") in ("ok", "wrong")}
    for r in results:
        eng = r.get("engine", "?")
        n = r.get("n")
        tm = r.get("time_median")
        sv = r.get("solve_median")
        if eng == "rapt-cli":
            memtxt = fmt_mem(r.get("peak_rss_kib"))
        elif eng == "rapt-api" and r.get("tracemalloc_peak_bytes"):
            memtxt = "+" + fmt_mem(r["tracemalloc_peak_bytes"] / 1024) + " tm"
        elif r.get("peak_rss_kib") is not None:
            memtxt = "+" + fmt_mem(r["peak_rss_kib"] - r.get("base_rss_kib", 0))
        else:
            memtxt = "-"
        per = fmt_t(tm / n) if (tm is not None and n) else "-"
        status = r.get("status", "?")
        if status not in ("ok",):
            note = r.get("note", "")
            status = f"{status}: {note}" if note else status
        ratio_s = ratio_t = ""
        if eng not in ("rapt-cli", "rapt-api"):
            a = api.get((r.get("workload"), n))
            if a is not None and r.get("status") in ("ok", "wrong"):
                ratio_s = fmt_ratio(sv, a.get("solve_median"))
                ratio_t = fmt_ratio(r.get("cpu_median"), a.get("cpu_median"))
        err = r.get("max_pos_err")
        rows.append([r.get("workload", "?"), str(n if n is not None else "?"), eng, fmt_t(tm),
                     fmt_t(r.get("cpu_median")), fmt_t(sv),
                     memtxt, per, fmt_err(err), status, ratio_s, ratio_t])
    return rows


def render_table(results: list[dict]) -> str:
    rows = table_rows(results)
    widths = [len(c) for c in COLS]
    for row in rows:
        for i, c in enumerate(row[:-3]):
            widths[i] = max(widths[i], len(c))
    lines = []

    def line(cells):
        parts = []
        for i, c in enumerate(cells):
            if i in (9,):   # status: free text, padded to a moderate width
                parts.append(c[:70].ljust(max(6, min(widths[i], 24))))
            elif i >= len(cells) - 2:
                parts.append(c.rjust(len(COLS[i])))
            else:
                parts.append(c.ljust(widths[i]) if i < 3 else c.rjust(widths[i]))
        return "  ".join(parts).rstrip()

    lines.append(line(list(COLS)))
    lines.append("-" * len(lines[0]))
    last = None
    for row in rows:
        key = (row[0], row[1])
        if last is not None and key[0] != last[0]:
            lines.append("")
        last = key
        lines.append(line(row))
    return "\n".join(lines)


def api_memory_lines(results: list[dict]) -> str:
    out = []
    for r in results:
        if r.get("engine") != "rapt-api" or r.get("status") not in ("ok", "wrong"):
            continue
        rel = r.get("relations") or 1
        grow = (r.get("peak_rss_kib", 0) - r.get("base_rss_kib", 0)) * 1024
        tm = r.get("tracemalloc_peak_bytes")
        out.append(f"  {r['workload']:<13} N={r['n']:<7} relations={rel:<7} rss growth {grow / rel:8.0f} B/relation"
                   + (f", tracemalloc peak {tm / rel:8.0f} B/relation" if tm else ""))
    return "\n".join(out)


def phase_lines(results: list[dict]) -> str:
    out = []
    for r in results:
        if r.get("engine") != "rapt-api" or not r.get("timings"):
            continue
        ph = {k: _nanmedian([t.get(k) for t in r["timings"]]) for k in ("parse_s", "check_s", "solve_s", "total_s")}
        out.append(f"  {r['workload']:<13} N={r['n']:<7} parse {fmt_t(ph['parse_s']):>9}  check {fmt_t(ph['check_s']):>9}"
                   f"  solve {fmt_t(ph['solve_s']):>9}  total {fmt_t(ph['total_s']):>9}")
    return "\n".join(out)


def plot(results: list[dict], path: str) -> bool:
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except Exception as exc:  # noqa: BLE001
        print(f"bench: no plot ({type(exc).__name__}: {exc})", file=sys.stderr)
        return False
    wls = []
    for r in results:
        if r.get("workload") and r["workload"] not in wls:
            wls.append(r["workload"])
    if not wls:
        return False
    ncol = 2 if len(wls) > 1 else 1
    nrow = (len(wls) + ncol - 1) // ncol
    fig, axes = plt.subplots(nrow, ncol, figsize=(6.2 * ncol, 4.4 * nrow), squeeze=False)
    style = {"rapt-api": ("tab:blue", "o"), "rapt-cli": ("tab:cyan", "s"), "slvs-one": ("tab:orange", "^"),
             "slvs-seq": ("tab:red", "v"), "cadquery": ("tab:green", "D")}
    for k, wl in enumerate(wls):
        ax = axes[k // ncol][k % ncol]
        for eng, (color, marker) in style.items():
            pts = sorted((r["n"], r.get("solve_median"), r.get("time_median")) for r in results
                         if r.get("workload") == wl and r.get("engine") == eng
                         and r.get("status") in ("ok", "wrong") and r.get("time_median"))
            if not pts:
                continue
            ns = [p[0] for p in pts]
            if eng == "rapt-cli":
                ax.plot(ns, [p[2] for p in pts], color=color, marker=marker, ls="--", label="rapt solve (whole process)")
                continue
            sv = [(p[0], p[1]) for p in pts if p[1]]
            if sv:
                ax.plot([p[0] for p in sv], [p[1] for p in sv], color=color, marker=marker, ls="-",
                        label=f"{eng} solve")
            if eng != "rapt-api":
                ax.plot(ns, [p[2] for p in pts], color=color, marker=marker, ls=":", alpha=0.6,
                        label=f"{eng} build + solve")
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_title(wl)
        ax.set_xlabel("N bodies")
        ax.set_ylabel("seconds (median)")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7, loc="upper left")
    for k in range(len(wls), nrow * ncol):
        axes[k // ncol][k % ncol].axis("off")
    fig.suptitle("RAPT vs peers: time against N (log-log)", fontsize=11)
    fig.tight_layout()
    fig.savefig(path, dpi=80)
    plt.close(fig)
    return True


def machine() -> dict:
    cpu = "?"
    try:
        with open("/proc/cpuinfo") as fh:
            for line in fh:
                if line.startswith("model name"):
                    cpu = line.split(":", 1)[1].strip()
                    break
    except OSError:
        pass
    rev = "?"
    try:
        rev = subprocess.run(["git", "-C", ROOT, "rev-parse", "--short", "HEAD"], capture_output=True,
                             text=True, timeout=10).stdout.strip() or "?"
    except (OSError, subprocess.SubprocessError):
        pass
    vers = {}
    from importlib.metadata import PackageNotFoundError, version
    for pkg in ("rapt-assembly", "numpy", "scipy", "slvs", "cadquery", "casadi"):
        try:
            vers[pkg] = version(pkg)
        except PackageNotFoundError:
            pass
    return {"uname": " ".join(platform.uname()), "cpu": cpu, "cores": os.cpu_count(),
            "python": sys.version.split()[0], "git": rev, "packages": vers,
            "date": _dt.datetime.now().isoformat(timespec="seconds")}


# --------------------------------------------------------------------------- main

def parse_args(argv=None) -> argparse.Namespace:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--sizes", help="comma-separated N (default 10,100,1000,10000,100000)")
    p.add_argument("--workloads", help=f"comma-separated, of {','.join(W.WORKLOADS)} "
                                       f"(default {','.join(W.DEFAULT_WORKLOADS)})")
    p.add_argument("--repeat", type=int, help="runs per measurement, median reported (default 5; --quick 3)")
    p.add_argument("--budget", type=float, help="seconds per engine and size after which repeats stop "
                                                "(default 30; --quick 10)")
    p.add_argument("--quick", action="store_true", help="a short run: N = 10, 100, 1000, small peer caps")
    p.add_argument("--no-peers", action="store_true", help="rapt only")
    p.add_argument("--peers", help=f"comma-separated, of {','.join(PEERS)} (default all installed)")
    p.add_argument("--no-cli", action="store_true", help="skip the `rapt solve` subprocess runs")
    p.add_argument("--no-api", action="store_true", help="skip the in-process API runs")
    p.add_argument("--no-tracemalloc", action="store_true", help="skip the extra tracemalloc run of the API")
    p.add_argument("--timeout", type=float, default=300.0, help="seconds per rapt run before it is killed")
    p.add_argument("--peer-timeout", type=float, default=180.0, help="seconds per peer run before it is killed")
    p.add_argument("--peer-max-n", action="append", default=[], metavar="ENGINE=N",
                   help="largest N to try for a peer (defaults: " +
                        ", ".join(f"{k}={v}" for k, v in PEER_MAX_N.items()) + ")")
    p.add_argument("--out", default=OUT, help="output folder (default bench/out)")
    p.add_argument("--merge", action="store_true",
                   help="keep the results of an earlier run in OUT/results.json, replacing those measured again")
    return p.parse_args(argv)


def main(argv=None) -> int:
    a = parse_args(argv)
    sizes = [int(s) for s in a.sizes.split(",")] if a.sizes else list(QUICK_SIZES if a.quick else SIZES)
    wls = a.workloads.split(",") if a.workloads else list(W.DEFAULT_WORKLOADS)
    for wl in wls:
        if wl not in W.WORKLOADS:
            print(f"bench: unknown workload {wl!r}; one of {', '.join(W.WORKLOADS)}", file=sys.stderr)
            return 2
    repeat = a.repeat or (3 if a.quick else 5)
    budget = a.budget if a.budget is not None else (10.0 if a.quick else 30.0)
    caps = dict(QUICK_PEER_MAX_N if a.quick else PEER_MAX_N)
    for spec in a.peer_max_n:
        k, _, v = spec.partition("=")
        caps[k] = int(v)
    peers = [] if a.no_peers else (a.peers.split(",") if a.peers else list(PEERS))
    os.makedirs(a.out, exist_ok=True)
    work = os.path.join(a.out, "work")
    os.makedirs(work, exist_ok=True)

    _Spawner.get()   # before anything big is held
    compile_bytecode()
    info = machine()
    print(f"bench: {info['uname']}")
    print(f"bench: cpu {info['cpu']} x {info['cores']}, python {info['python']}, rapt at {info['git']}")
    print(f"bench: sizes {sizes}, workloads {wls}, repeat {repeat}, budget {budget:.0f} s per measurement")

    rapt_ok, why = (True, "")
    if not (a.no_cli and a.no_api):
        rapt_ok, why = rapt_smoke(min(a.timeout, 120))
        print("bench: rapt solves the smoke test" if rapt_ok else f"bench: rapt does not solve yet: {why}")
    avail = {}
    for e in peers:
        ok, msg = peer_available(e)
        avail[e] = (ok, msg)
        print(f"bench: peer {e}: " + ("available" if ok else msg))

    results: list[dict] = []
    last_time: dict[tuple[str, str], list[tuple[int, float]]] = {}   # (workload, engine) -> [(n, s per run)]

    def predicted_skip(wl: str, eng: str, n: int, limit: float) -> str | None:
        """Extrapolate from the last sizes measured: the observed growth exponent between
        the last two (at least N log N), or N log N from one."""
        hist = last_time.get((wl, eng))
        if not hist:
            return None
        pn, pt = hist[-1]
        if math.isinf(pt):
            return f"N={pn} already timed out"
        if pt < 1.0 or n > 100 * pn:
            return None   # too small (or too far) to extrapolate from: fixed costs dominate
        k = 1.0
        if len(hist) >= 2:
            (qn, qt), _ = hist[-2], hist[-1]
            if qt > 0 and pn > qn:
                k = max(1.0, math.log(pt / qt) / math.log(pn / qn))
        est = pt * (n / pn) ** k * (math.log2(max(n, 2)) / math.log2(max(pn, 2)) if k == 1.0 else 1.0)
        if est > limit:
            return f"predicted {fmt_t(est)} per run (from N={pn}, growth N^{k:.2g}) > {limit:.0f} s timeout"
        return None

    def record(res: dict, wl: str, n: int) -> None:
        res.setdefault("workload", wl)
        res.setdefault("n", n)
        results.append(res)
        t = res.get("time_median")
        if t and res.get("status") in ("ok", "wrong"):
            last_time.setdefault((wl, res["engine"]), []).append((res["n"], t))
        elif res.get("status") == "timeout":
            last_time.setdefault((wl, res["engine"]), []).append((res.get("n", n), float("inf")))
        eng = res.get("engine")
        print(f"  {wl:<13} N={res.get('n', n):<7} {eng:<9} {res.get('status', '?'):<8} "
              f"time {fmt_t(res.get('time_median')):>9}  solve {fmt_t(res.get('solve_median')):>9}  "
              f"err {fmt_err(res.get('max_pos_err'))}" + (f"  ({res['note']})" if res.get("note") else ""),
              flush=True)

    for wl in wls:
        for n in sizes:
            try:
                w = W.make(wl, n)
            except ValueError as exc:
                print(f"  {wl} N={n}: {exc}")
                continue
            path = os.path.join(work, f"{wl}-{n}.rapt")
            with open(path, "w") as fh:
                fh.write(w.source())
            if not a.no_cli:
                if not rapt_ok:
                    record({"engine": "rapt-cli", "status": "n/a", "note": "rapt does not solve yet"}, wl, w.n)
                else:
                    why_skip = predicted_skip(wl, "rapt-cli", w.n, a.timeout)
                    record({"engine": "rapt-cli", "status": "skipped", "note": why_skip} if why_skip
                           else measure_cli(w, path, repeat, budget, a.timeout), wl, w.n)
            if not a.no_api:
                if not rapt_ok:
                    record({"engine": "rapt-api", "status": "n/a", "note": "rapt does not solve yet"}, wl, w.n)
                else:
                    why_skip = predicted_skip(wl, "rapt-api", w.n, a.timeout)
                    cli = results[-1] if (results and results[-1].get("engine") == "rapt-cli"
                                          and results[-1].get("n") == w.n) else None
                    if cli is not None and cli.get("status") == "timeout":
                        why_skip = f"rapt solve timed out at this N ({a.timeout:.0f} s)"
                    if why_skip:
                        record({"engine": "rapt-api", "status": "skipped", "note": why_skip}, wl, w.n)
                    else:
                        script = [os.path.join(BENCH, "rapt_api_worker.py"), "--workload", wl, "--n", str(n),
                                  "--repeat", str(repeat), "--budget", str(budget)]
                        if a.no_tracemalloc or w.n > 10000:
                            script.append("--no-tracemalloc")
                        record(measure_worker(script, "rapt-api", 2 * a.timeout + budget), wl, w.n)
            for eng in peers:
                ok, msg = avail[eng]
                if not ok:
                    if n == sizes[0]:
                        record({"engine": eng, "status": "skipped", "note": msg}, wl, w.n)
                    continue
                if w.n > caps.get(eng, 10 ** 9):
                    record({"engine": eng, "status": "skipped",
                            "note": f"N > {caps[eng]}: {PEER_WHY.get(eng, 'size cap')}"}, wl, w.n)
                    continue
                why_skip = predicted_skip(wl, eng, w.n, a.peer_timeout)
                if why_skip:
                    record({"engine": eng, "status": "skipped", "note": why_skip}, wl, w.n)
                    continue
                if eng.startswith("slvs"):
                    script = [os.path.join(BENCH, "peers", "slvs_bench.py"), "--mode", eng.split("-")[1]]
                else:
                    script = [os.path.join(BENCH, "peers", "cadquery_bench.py")]
                script += ["--workload", wl, "--n", str(n), "--repeat", str(repeat), "--budget", str(budget)]
                record(measure_worker(script, eng, 1.5 * a.peer_timeout + budget), wl, w.n)
            # keep the big generated files out of the way once measured
            if w.n >= 10000:
                try:
                    os.remove(path)
                except OSError:
                    pass

    if a.merge:
        try:
            with open(os.path.join(a.out, "results.json")) as fh:
                old_doc = json.load(fh)
        except (OSError, ValueError):
            old_doc = {}
        fresh = {(r.get("workload"), r.get("n"), r.get("engine")) for r in results}
        kept = [r for r in old_doc.get("results", []) if (r.get("workload"), r.get("n"), r.get("engine")) not in fresh]
        order = {e: i for i, e in enumerate(("rapt-cli", "rapt-api") + PEERS)}
        wl_order = {w: i for i, w in enumerate(dict.fromkeys(list(old_doc.get("workloads", [])) + wls))}
        results = sorted(kept + results, key=lambda r: (wl_order.get(r.get("workload"), 99), r.get("n") or 0,
                                                        order.get(r.get("engine"), 99)))
        wls = list(dict.fromkeys(list(old_doc.get("workloads", [])) + wls))
        sizes = sorted(set(old_doc.get("sizes", [])) | set(sizes))

    table = render_table(results)
    mem = api_memory_lines(results)
    phases = phase_lines(results)
    text = [table]
    if phases:
        text += ["", "rapt-api phases (median):", phases]
    if mem:
        text += ["", "rapt-api memory per relation (peak minus the interpreter with rapt imported):", mem]
    text += ["", "time: median wall time per run (rapt-cli: the whole process; rapt-api: solve_source; "
                 "peers: build + solve); cpu: the same runs' CPU time (user + system).",
             "solve: rapt's timing.solve_s (wall); the peers' solve call (wall). "
             "peer/rapt solve: the two solve columns; peer/rapt cpu: peer cpu against rapt-api cpu.",
             "peak mem: rapt-cli the child's ru_maxrss; rapt-api the tracemalloc peak of solve_source (tm) or the growth "
             "of ru_maxrss; peers the growth of ru_maxrss over the worker's baseline.",
             "max err: largest distance (mm) between a feature origin as solved and as built, over all bodies."]
    report = "\n".join(text)
    print()
    print(report)
    with open(os.path.join(a.out, "results.txt"), "w") as fh:
        fh.write(f"{info['date']}  {info['uname']}\ncpu {info['cpu']} x {info['cores']}, python {info['python']}, "
                 f"rapt {info['git']}, packages {info['packages']}\n\n" + report + "\n")
    with open(os.path.join(a.out, "results.json"), "w") as fh:
        json.dump({"machine": info, "args": vars(a), "sizes": sizes, "workloads": wls, "results": results},
                  fh, indent=1, default=float)
    png = os.path.join(a.out, "scaling.png")
    if plot(results, png):
        print(f"\nbench: wrote {os.path.relpath(png, ROOT)}, results.json, results.txt in {os.path.relpath(a.out, ROOT)}/")
    return 0


if __name__ == "__main__":
    sys.exit(main())
