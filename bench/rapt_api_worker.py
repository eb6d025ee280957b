"""rapt's in-process API on one bench workload, in a process of its own.

    python bench/rapt_api_worker.py --workload stack-locked --n 1000 --repeat 5

Times `rapt.pipeline.solve_source(text)` (its own timing dict: parse_s, check_s, solve_s,
total_s, and the wall time of the call), after one warm-up solve of a small program so
that imports and first-call costs are not counted. Checks the last answer against the
known poses and dofs. Memory: ru_maxrss before and after the timed runs, and, unless
--no-tracemalloc, the tracemalloc peak of one more (untimed) run. Prints one
BENCH-RESULT json line.
"""
from __future__ import annotations

import argparse
import gc
import os
import sys
import time
import traceback

BENCH = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, BENCH)
sys.path.insert(0, os.path.join(BENCH, "peers"))

from common import emit, maxrss_kib, median  # noqa: E402
import workloads as W  # noqa: E402


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("--workload", required=True)
    p.add_argument("--n", type=int, required=True)
    p.add_argument("--repeat", type=int, default=5)
    p.add_argument("--budget", type=float, default=30.0)
    p.add_argument("--no-tracemalloc", action="store_true")
    a = p.parse_args()
    out: dict = {"engine": "rapt-api", "workload": a.workload}
    try:
        from rapt.pipeline import solve_source
    except Exception as exc:  # noqa: BLE001
        out.update(status="error", note=f"cannot import rapt: {type(exc).__name__}: {exc}")
        emit(out)
        return
    try:
        warm = W.make(a.workload, 4 if a.workload != "grid" else 4)
        solve_source(warm.source(), "<warm-up>")
        w = W.make(a.workload, a.n)
        text = w.source()
        out.update(n=w.n, relations=w.n_relations, source_bytes=len(text))
        gc.collect()
        base = maxrss_kib()
        calls, timings, cpus = [], [], []
        spent = 0.0
        solved = None
        for _ in range(max(1, a.repeat)):
            solved = None
            gc.collect()
            c0 = time.process_time()
            t0 = time.perf_counter()
            solved = solve_source(text, f"{a.workload}-{a.n}.rapt")
            t1 = time.perf_counter()
            cpus.append(time.process_time() - c0)
            calls.append(t1 - t0)
            timings.append(dict(solved.timing))
            spent += t1 - t0
            if spent > a.budget:
                break
        peak = maxrss_kib()
        out.update(times=calls, timings=timings, base_rss_kib=base, peak_rss_kib=peak)
        out["time_median"] = median(calls)
        out["cpu_times"] = cpus
        out["cpu_median"] = median(cpus)
        out["solve_median"] = median([t.get("solve_s", float("nan")) for t in timings])
        out["parse_median"] = median([t.get("parse_s", float("nan")) for t in timings])
        out["check_median"] = median([t.get("check_s", float("nan")) for t in timings])
        assert solved is not None
        diags = solved.diagnostics
        errs = list(getattr(diags, "errors", []))
        sol = solved.solution
        if errs or sol is None:
            msg = "; ".join(str(getattr(e, "message", e)) for e in errs[:3]) or "no solution"
            out.update(status="error", note=f"rapt reported: {msg}")
        else:
            def pose_of(name):
                try:
                    return sol.pose(name, 0)
                except (KeyError, IndexError):
                    return None

            def dof_of(name):
                try:
                    return sol.dof(name, 0)
                except (KeyError, IndexError):
                    return None

            chk = W.check(w, pose_of, dof_of)
            out.update(chk.as_dict())
            out["complete"] = bool(getattr(sol, "complete", True))
            good = chk.missing == 0 and chk.dof_mismatch == 0 and chk.max_pos_err < 1e-6 and chk.max_rot_err < 1e-9
            out["status"] = "ok" if good else "wrong"
            if not good:
                out["note"] = (f"max position error {chk.max_pos_err:.3g} mm at {chk.worst}, "
                               f"{chk.dof_mismatch} dof mismatches, {chk.missing} missing")
        del solved, sol
        if not a.no_tracemalloc and (out["time_median"] or 0) < 20:
            import tracemalloc

            gc.collect()
            tracemalloc.start()
            s2 = solve_source(text, f"{a.workload}-{a.n}.rapt")
            _, tpeak = tracemalloc.get_traced_memory()
            tracemalloc.stop()
            del s2
            out["tracemalloc_peak_bytes"] = tpeak
    except Exception as exc:  # noqa: BLE001
        out.update(status="error", note=f"{type(exc).__name__}: {exc}",
                   traceback=traceback.format_exc(limit=8))
    emit(out)


if __name__ == "__main__":
    main()
