"""Before and after in one sitting: two rapt installations timed pair by pair.

    python bench/compare.py --before /path/to/old/.venv/bin/python [--after .venv/bin/python] \
        --sizes 1000,100000 --workloads stack-free,stack-locked,tree,grid --repeat 5

For each workload and N it runs, in pairs (before, after, then after, before, ...: the order
alternates, as the second of two back-to-back processes runs a few per cent slower here), the API
worker (bench/rapt_api_worker.py: `solve_source` in a fresh process of that interpreter,
its timing dict) and `rapt solve FILE --format json` as a whole process. Each pair is run
back to back, so a drift of the machine's speed touches both alike; the table gives each
side's median and the median of the after/before ratios of the pairs; `cpu` is the API
call's process CPU time and `cli cpu` the whole command's (user + system), which a
shared machine's load moves far less than wall time. Both sides check
their answers against the known poses (a wrong answer is reported, not timed). Nothing
asserts on time. Writes bench/out/compare.txt and compare.json.
"""
from __future__ import annotations

import argparse
import json
import os
import statistics
import sys

BENCH = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, BENCH)

import run as H  # noqa: E402  (the harness: run_child, the spawner, formats)
import workloads as W  # noqa: E402

FIGURES = ("total_s", "parse_s", "check_s", "solve_s")


def _api(python: str, workload: str, n: int, timeout: float) -> dict:
    script = [os.path.join(BENCH, "rapt_api_worker.py"), "--workload", workload, "--n", str(n), "--repeat", "1",
              "--no-tracemalloc"]
    r = H.run_child([python] + script, timeout)
    res = H.bench_result(r["stdout"]) or {"status": "error", "note": r["stderr"][-300:]}
    if res.get("status") != "ok":
        return {"status": res.get("status", "error"), "note": res.get("note", "")}
    t = res["timings"][0]
    return {"status": "ok", **{k: t[k] for k in FIGURES}, "cpu": res["cpu_times"][0]}


def _cli(python: str, path: str, timeout: float) -> dict:
    exe = os.path.join(os.path.dirname(python), "rapt")
    r = H.run_child([exe, "solve", path, "--format", "json"], timeout)
    if r["timed_out"] or r["rc"] != 0:
        return {"status": "error", "note": f"exit {r['rc']}"}
    return {"status": "ok", "wall": r["wall"], "cpu": r["cpu"], "maxrss_kib": r["maxrss_kib"]}


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    p.add_argument("--before", required=True, help="python of the installation to compare against")
    p.add_argument("--after", default=sys.executable, help="python of the new installation (default: this one)")
    p.add_argument("--sizes", default="1000,100000")
    p.add_argument("--workloads", default=",".join(W.DEFAULT_WORKLOADS))
    p.add_argument("--repeat", type=int, default=5, help="pairs per cell")
    p.add_argument("--timeout", type=float, default=300.0)
    p.add_argument("--no-cli", action="store_true")
    a = p.parse_args(argv)
    os.makedirs(H.OUT, exist_ok=True)
    work = os.path.join(H.OUT, "work")
    os.makedirs(work, exist_ok=True)
    rows: list[dict] = []
    for name in a.workloads.split(","):
        for n in (int(x) for x in a.sizes.split(",")):
            w = W.make(name, n)
            path = os.path.join(work, f"{name}-{n}.rapt")
            with open(path, "w") as fh:
                fh.write(w.source())
            cell: dict = {"workload": name, "n": n, "before": [], "after": [], "cli_before": [], "cli_after": []}
            for i in range(a.repeat):
                # the pair's order alternates: on this machine the second of two back-to-back
                # processes runs a few per cent slower, so a fixed order would favour one side
                order = (("before", a.before), ("after", a.after))
                for side, py in (order if i % 2 == 0 else order[::-1]):
                    cell[side].append(_api(py, name, n, a.timeout))
                    if not a.no_cli:
                        cell[f"cli_{side}"].append(_cli(py, path, a.timeout))
            rows.append(cell)
            print(_line(cell), flush=True)
    text = "\n".join(_line(c) for c in rows)
    with open(os.path.join(H.OUT, "compare.txt"), "w") as fh:
        fh.write(text + "\n")
    with open(os.path.join(H.OUT, "compare.json"), "w") as fh:
        json.dump(rows, fh, indent=1)
    return 0


def _median(xs: list[float]) -> float | None:
    return statistics.median(xs) if xs else None


def _line(c: dict) -> str:
    parts = [f"{c['workload']:<13} N={c['n']:<7}"]
    ok = [(b, f) for b, f in zip(c["before"], c["after"]) if b["status"] == "ok" and f["status"] == "ok"]
    if len(ok) < len(c["before"]):
        bad = [x for x in c["before"] + c["after"] if x["status"] != "ok"]
        parts.append(f"[{len(bad)} runs not ok: {bad[0].get('note', '')[:80]}]")
    for k in FIGURES:
        mb = _median([b[k] for b, _ in ok])
        ma = _median([f[k] for _, f in ok])
        ratio = _median([f[k] / b[k] for b, f in ok if b[k] > 0])
        parts.append(f"{k[:-2]} {H.fmt_t(mb)} -> {H.fmt_t(ma)} ({ratio:.3f})" if ratio else f"{k[:-2]} -")
    if ok:
        parts.append(_pair_figure("cpu", ok, "cpu"))
    cli = [(b, f) for b, f in zip(c["cli_before"], c["cli_after"]) if b["status"] == "ok" and f["status"] == "ok"]
    if cli:
        parts.append(_pair_figure("cli", cli, "wall"))
        parts.append(_pair_figure("cli cpu", cli, "cpu"))
    return " | ".join(parts)


def _pair_figure(label: str, pairs: list[tuple[dict, dict]], key: str) -> str:
    """Both sides' medians of `key` and the median of the pairs' after/before ratios."""
    return (f"{label} {H.fmt_t(_median([b[key] for b, _ in pairs]))} -> {H.fmt_t(_median([f[key] for _, f in pairs]))} "
            f"({_median([f[key] / b[key] for b, f in pairs if b[key] > 0]):.3f})")


if __name__ == "__main__":
    raise SystemExit(main())
