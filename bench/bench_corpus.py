"""Solve a fixed corpus of generated consistent programs; count what goes wrong.

    .venv/bin/python bench/bench_corpus.py --quick              # about 60 programs
    nice -n 10 .venv/bin/python bench/bench_corpus.py           # the full corpus (500+)
    .venv/bin/python bench/bench_corpus.py --only loop --timeout 120 --jobs 2

Every program comes from `tests.support.generator.generate` with a fixed seed, so every
relation holds at the poses it was built from (`task.true_poses`). Each program is solved in
its own child process (`solve_source`, default options) under a per-program timeout
(`--timeout`, default 60 s; the branch search below gets as much again). For each program it
records:

  status     ok / rejected (with the error codes) / timeout / crashed
  time       wall time of `solve_source` in the child (s), after an untimed warm-up solve
             of a 4-body program; the process's wall time too
  branches   `solution.branches` and `branches_complete`
  built      whether the configuration it was built from is among the reported branches:
             the solved poses of the instances in `task.unique` and of those with expected
             DOF 0 are compared with `task.true_poses` (1e-6 mm position of the body origin,
             1e-6 rad rotation); if branch 0 misses and branches > 1, branches
             k = 1 .. min(branches, 16) - 1 are solved (`SolveOptions(branch=k)`) until one
             matches. n/a when the generator knows no such instance.
  unique_b0  whether the instances in `task.unique` (the only solution) are at their true
             poses in the reported branch 0
  relations  whether every relation and action condition holds on branch 0's poses
             (`tests.support.oracle`, amounts substituted; tolerance `--rel-tol`, default
             1e-9 mm / rad, the test suites' tolerance); the worst residual is kept
  dof        whether every DOF the generator knows (`task.expected_dof`) is the reported one

It prints a summary per family / size (and per family / kinds), and writes everything to
bench/out/corpus.json and the tables to bench/out/corpus.txt. Nothing is asserted; time is
only reported.

Corpus (seeds fixed; `--quick` takes one seed per cell and a few of the rest):
  base     families tree, loop, mix x kinds ALL, NONCOSET, COSET x sizes 4, 8, 16, 30, 50,
           10 seeds each (450)
  actions  families tree, loop, mix x kinds ALL, NONCOSET, COSET x sizes 4, 8, 16,
           situations=3, with_actions=True, 3 seeds each (81)
  large    loop, ALL_KINDS: 6 programs of 50 bodies and 4 of 100 (`--no-large` leaves them out)
"""
from __future__ import annotations

import argparse
import json
import os
import queue
import statistics
import subprocess
import sys
import threading
import time
import traceback
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
OUT = ROOT / "bench" / "out"
KIND_SETS = ("ALL", "NONCOSET", "COSET")
FAMILIES = ("tree", "loop", "mix")
POS_TOL = 1e-6   # mm
ROT_TOL = 1e-6   # rad
MAX_BRANCH_TRIES = 16


# ---------------------------------------------------------------- the corpus
def corpus(quick: bool, large: bool = True) -> list[dict]:
    """The programs as generate(...) keywords plus an id and a group; seeds fixed."""
    out: list[dict] = []

    def add(part: str, family: str, kinds: str, n: int, seed: int, situations: int = 1,
            actions: bool = False) -> None:
        out.append({"id": len(out), "part": part, "family": family, "kinds": kinds, "n": n,
                    "seed": seed, "situations": situations, "with_actions": actions})

    seeds_base = range(1) if quick else range(10)
    for fi, fam in enumerate(FAMILIES):
        for ki, kinds in enumerate(KIND_SETS):
            for n in (4, 8, 16, 30, 50):
                for s in seeds_base:
                    add("base", fam, kinds, n, 1000 * (fi * 3 + ki) + 10 * n + s)
    for fi, fam in enumerate(FAMILIES):
        for ki, kinds in enumerate(KIND_SETS):
            for n in (4, 8, 16):
                seeds = range(3)
                if quick:
                    # one seed, and one kind set per family and size
                    if ki != (fi + n) % 3:
                        continue
                    seeds = range(1)
                for s in seeds:
                    add("actions", fam, kinds, n, 50000 + 1000 * (fi * 3 + ki) + 10 * n + s, 3, True)
    if large:
        for n, count in ((50, 6), (100, 4)):
            for s in range(1 if quick and n == 50 else 0 if quick else count):
                add("large", "loop", "ALL", n, 90000 + 100 * n + s)
    return out


def generate_spec(spec: dict):  # type: ignore[no-untyped-def]
    from tests.support import generator as g

    kinds = {"ALL": g.ALL_KINDS, "NONCOSET": g.NONCOSET_KINDS, "COSET": g.COSET_KINDS}[spec["kinds"]]
    return g.generate(spec["seed"], spec["n"], family=spec["family"], kinds=kinds,
                      situations=spec["situations"], with_actions=spec["with_actions"])


def generate_call(spec: dict) -> str:
    """The generate(...) call that rebuilds a program (for the report)."""
    call = (f"generate({spec['seed']}, {spec['n']}, family={spec['family']!r}, "
            f"kinds={spec['kinds']}_KINDS")
    if spec["situations"] > 1 or spec["with_actions"]:
        call += f", situations={spec['situations']}, with_actions={spec['with_actions']}"
    return call + ")"


# ---------------------------------------------------------------- the child
def _emit(obj: dict) -> None:
    sys.stdout.write(json.dumps(obj) + "\n")
    sys.stdout.flush()


def _pose_error(P, T) -> tuple[float, float]:  # type: ignore[no-untyped-def]
    import numpy as np

    dp = float(np.linalg.norm(P[:3, 3] - T[:3, 3]))
    c = (float(np.trace(P[:3, :3].T @ T[:3, :3])) - 1.0) / 2.0
    ang = float(np.arccos(max(-1.0, min(1.0, c))))
    if ang < 1e-4:  # arccos loses precision near 0: use the skew part
        R = P[:3, :3].T @ T[:3, :3]
        ang = float(np.linalg.norm([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]]) / 2.0)
    return dp, ang


def _match(sol, task, keys) -> tuple[bool, float, float, list]:  # type: ignore[no-untyped-def]
    worst_p = worst_r = 0.0
    bad = []
    for key in keys:
        dp, dr = _pose_error(sol.pose(*key), task.true_poses[key])
        worst_p, worst_r = max(worst_p, dp), max(worst_r, dr)
        if not (dp <= POS_TOL and dr <= ROT_TOL):
            bad.append([key[0], key[1], dp, dr])
    return not bad, worst_p, worst_r, bad


def worker(spec: dict, rel_tol: float) -> None:
    """Solve one program; print a JSON line after the solve, then one per branch tried."""
    from rapt import SolveOptions, solve_source
    from tests.support import oracle
    from tests.support.solved import solution_poses, solved_model

    from tests.support.generator import ALL_KINDS, generate

    # warm-up: the first solve of a process loads the numeric back end; not timed
    solve_source(generate(0, 4, family="loop", kinds=ALL_KINDS).source, "<warm-up>")
    task = generate_spec(spec)
    keys = sorted(set(task.unique) | {k for k, d in task.expected_dof.items() if d == 0})
    t0 = time.perf_counter()
    solved = solve_source(task.source, f"corpus{spec['id']}.rapt", SolveOptions())
    t_solve = time.perf_counter() - t0
    rec: dict = {"kind": "solve", "time": t_solve, "n_lines": task.source.count("\n"),
                 "n_compare": len(keys), "n_unique": len(task.unique), "n_expected_dof": len(task.expected_dof),
                 "n_instances": len(task.true_poses)}
    sol = solved.solution
    if solved.diagnostics.has_errors or sol is None:
        rec["status"] = "rejected"
        rec["codes"] = sorted({d.code.value for d in solved.diagnostics.errors}) or ["(no solution)"]
        rec["messages"] = [d.message[:400] for d in solved.diagnostics.errors[:3]]
        _emit(rec)
        return
    rec["status"] = "ok"
    rec["branches"] = sol.branches
    rec["branches_complete"] = sol.branches_complete
    rec["complete"] = sol.complete
    rec["warnings"] = sorted({d.code.value for d in solved.diagnostics.warnings})
    # the oracle on branch 0
    try:
        poses = solution_poses(sol)
        worst, where = oracle.max_residual(solved_model(solved), poses)
        rec["residual"] = worst
        rec["residual_at"] = where
        rec["relations_hold"] = bool(worst <= rel_tol)
    except Exception as e:  # noqa: BLE001 - reported, not raised
        rec["relations_hold"] = False
        rec["oracle_error"] = f"{type(e).__name__}: {e}"[:400]
    # dof
    dof_bad = [[b, s, sol.dof(b, s), d] for (b, s), d in sorted(task.expected_dof.items()) if sol.dof(b, s) != d]
    rec["dof_agree"] = not dof_bad
    rec["dof_bad"] = dof_bad[:10]
    rec["n_dof_bad"] = len(dof_bad)
    # unique instances must be at their true poses in any branch; branch 0 checked
    uniq = sorted(task.unique)
    rec["unique_b0"], _, _, ubad = _match(sol, task, uniq)
    rec["unique_bad"] = ubad[:10]
    if not keys:
        rec["built"] = None
        _emit(rec)
        return
    ok, wp, wr, bad = _match(sol, task, keys)
    rec["built"] = ok
    rec["built_branch"] = 0 if ok else None
    rec["built_err_b0"] = [wp, wr]
    rec["built_bad_b0"] = bad[:10]
    rec["branch_tries"] = 1
    _emit(rec)
    if ok or sol.branches <= 1:
        return
    for k in range(1, min(sol.branches, MAX_BRANCH_TRIES)):
        t0 = time.perf_counter()
        s2 = solve_source(task.source, f"corpus{spec['id']}.rapt", SolveOptions(branch=k))
        dt = time.perf_counter() - t0
        if s2.diagnostics.has_errors or s2.solution is None:
            _emit({"kind": "branch", "k": k, "time": dt, "status": "rejected",
                   "codes": sorted({d.code.value for d in s2.diagnostics.errors})})
            continue
        ok, wp, wr, _ = _match(s2.solution, task, keys)
        _emit({"kind": "branch", "k": k, "time": dt, "status": "ok", "built": ok, "err": [wp, wr]})
        if ok:
            return


# ---------------------------------------------------------------- the parent
def run_one(spec: dict, timeout: float, rel_tol: float) -> dict:
    env = dict(os.environ, PYTHONPATH=f"{ROOT / 'src'}{os.pathsep}{ROOT}",
               OMP_NUM_THREADS="1", OPENBLAS_NUM_THREADS="1", MKL_NUM_THREADS="1")
    cmd = [sys.executable, __file__, "--worker", json.dumps(spec), "--rel-tol", repr(rel_tol)]
    t0 = time.perf_counter()
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, stdin=subprocess.DEVNULL,
                         cwd=ROOT, env=env, text=True)
    lines: queue.Queue = queue.Queue()
    err_chunks: list[str] = []

    def _read_out() -> None:
        assert p.stdout is not None
        for line in p.stdout:
            lines.put(line)
        lines.put(None)

    def _read_err() -> None:
        assert p.stderr is not None
        err_chunks.append(p.stderr.read())

    threads = [threading.Thread(target=_read_out, daemon=True), threading.Thread(target=_read_err, daemon=True)]
    for t in threads:
        t.start()
    rec: dict = dict(spec)
    rec["call"] = generate_call(spec)
    deadline = t0 + timeout
    first = None
    branches: list[dict] = []
    timed_out = False
    while True:
        try:
            line = lines.get(timeout=max(0.0, deadline - time.perf_counter()))
        except queue.Empty:
            timed_out = True
            p.kill()
            break
        if line is None:
            break
        try:
            obj = json.loads(line)
        except json.JSONDecodeError:
            continue
        if obj.get("kind") == "solve":
            first = obj
            deadline = time.perf_counter() + timeout   # as much again for the branch search
        elif obj.get("kind") == "branch":
            branches.append(obj)
    p.wait()
    for t in threads:
        t.join(timeout=5)
    rec["process_wall"] = time.perf_counter() - t0
    rec["rc"] = p.returncode
    if first is None:
        rec["status"] = "timeout" if timed_out else "crashed"
        if not timed_out:
            rec["stderr_tail"] = "".join(err_chunks)[-1500:]
        return rec
    first.pop("kind")
    rec.update(first)
    if branches:
        rec["branch_results"] = branches
        rec["branch_tries"] = 1 + len(branches)
        hit = next((b for b in branches if b.get("built")), None)
        if hit is not None:
            rec["built"] = True
            rec["built_branch"] = hit["k"]
    if rec.get("built") is False and timed_out:
        rec["built"] = None
        rec["built_note"] = "branch search timed out"
    if rec["status"] == "ok" and p.returncode != 0 and not timed_out:
        rec["after_solve_crash"] = "".join(err_chunks)[-1500:]
    return rec


def _size_band(n: int) -> str:
    return {4: "4", 8: "8", 16: "16", 30: "30", 50: "50", 100: "100"}.get(n, str(n))


def _table(recs: list[dict], key) -> list[str]:  # type: ignore[no-untyped-def]
    groups: dict[tuple, list[dict]] = {}
    for r in recs:
        groups.setdefault(key(r), []).append(r)
    hdr = (f"{'group':<24}{'progs':>6}{'ok':>5}{'rej':>5}{'t/o':>5}{'crash':>6}"
           f"{'built':>9}{'uniq':>9}{'rel':>9}{'dof':>9}{'br>1':>6}{'med s':>8}{'max s':>8}")
    out = [hdr, "-" * len(hdr)]

    def frac(rs: list[dict], field: str) -> str:
        known = [r for r in rs if r.get("status") == "ok" and r.get(field) is not None]
        return f"{sum(1 for r in known if r[field])}/{len(known)}"

    def row(name: str, rs: list[dict]) -> str:
        st = [r["status"] for r in rs]
        times = [r["time"] for r in rs if "time" in r]
        med = statistics.median(times) if times else float("nan")
        mx = max(times) if times else float("nan")
        br = sum(1 for r in rs if (r.get("branches") or 0) > 1)
        return (f"{name:<24}{len(rs):>6}{st.count('ok'):>5}{st.count('rejected'):>5}{st.count('timeout'):>5}"
                f"{st.count('crashed'):>6}{frac(rs, 'built'):>9}{frac(rs, 'unique_b0'):>9}"
                f"{frac(rs, 'relations_hold'):>9}{frac(rs, 'dof_agree'):>9}{br:>6}{med:>8.2f}{mx:>8.2f}")

    for k in sorted(groups, key=lambda k: tuple((0, x) if isinstance(x, int) else (1, str(x)) for x in k)):
        out.append(row(" ".join(str(x) for x in k), groups[k]))
    out.append("-" * len(hdr))
    out.append(row("all", recs))
    return out


def _fam(r: dict) -> str:
    return r["family"] + ("+act" if r["with_actions"] else "")


def _compared(recs: list[dict]) -> str:
    rs = [r for r in recs if "n_instances" in r]
    inst = sum(r["n_instances"] for r in rs)
    comp = sum(r["n_compare"] for r in rs)
    uniq = sum(r["n_unique"] for r in rs)
    dof = sum(r["n_expected_dof"] for r in rs)
    return (f"instances (body, situation) of the solved or rejected programs: {inst}; compared with the built "
            f"pose: {comp} (task.unique: {uniq}); with a known expected_dof: {dof}")


def summary(recs: list[dict], args, total_wall: float) -> str:  # type: ignore[no-untyped-def]
    lines = [f"bench_corpus: {len(recs)} programs, timeout {args.timeout:g} s per program "
             f"(and as much again for the branch search), jobs {args.jobs}, total wall {total_wall:.0f} s",
             "columns: built = built configuration among the branches (of programs with instances to compare); "
             "uniq = task.unique at true pose in branch 0; rel = every relation holds on branch 0 "
             f"(tol {args.rel_tol:g}); dof = every known expected_dof agrees; br>1 = programs with more than "
             "one branch; times are solve_source wall time in the child",
             _compared(recs), "", "per family / size:"]
    lines += _table(recs, lambda r: (_fam(r), r["n"]))
    lines += ["", "per family / kinds:"]
    lines += _table(recs, lambda r: (_fam(r), r["kinds"]))
    lines += ["", "problems (each with the generate(...) call that rebuilds it):"]
    n_prob = 0
    for r in recs:
        why = []
        if r["status"] == "rejected":
            why.append("rejected " + ",".join(r.get("codes", [])))
        elif r["status"] in ("timeout", "crashed"):
            why.append(r["status"])
        else:
            if r.get("built") is False:
                why.append(f"built config missed (branches {r.get('branches')}, tried {r.get('branch_tries')}, "
                           f"branch 0 err {r['built_err_b0'][0]:.2e} mm {r['built_err_b0'][1]:.2e} rad)")
            if r.get("built_note"):
                why.append(r["built_note"])
            if r.get("unique_b0") is False:
                why.append(f"unique instance off its true pose in branch 0 ({len(r.get('unique_bad', []))})")
            if r.get("relations_hold") is False:
                why.append(f"relations violated (worst {r.get('residual', float('nan')):.2e} at "
                           f"{r.get('residual_at', r.get('oracle_error', ''))})")
            if r.get("dof_agree") is False:
                why.append(f"dof disagrees on {r.get('n_dof_bad')} instance(s) e.g. {r.get('dof_bad', [])[:3]} "
                           "[body, situation, reported, expected]")
            if r.get("complete") is False:
                why.append("solution incomplete (residue)")
            if r.get("after_solve_crash"):
                why.append("crashed after the solve (branch search)")
        if why:
            n_prob += 1
            lines.append(f"  #{r['id']} {r['call']}  [{r.get('time', r.get('process_wall', 0)):.1f} s]: " + "; ".join(why))
            for m in r.get("messages", [])[:1]:
                lines.append(f"      {m.splitlines()[0][:200]}")
            if r.get("stderr_tail"):
                lines.append("      " + r["stderr_tail"].strip().splitlines()[-1][:200])
    if not n_prob:
        lines.append("  none")
    return "\n".join(lines) + "\n"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="about 60 programs")
    ap.add_argument("--timeout", type=float, default=60.0, help="seconds per program (default 60)")
    ap.add_argument("--jobs", type=int, default=1, help="child processes at a time (default 1)")
    ap.add_argument("--only", choices=FAMILIES, help="only this family")
    ap.add_argument("--no-large", action="store_true", help="leave out the 50/100-body loop programs")
    ap.add_argument("--rel-tol", type=float, default=1e-9, help="oracle tolerance, mm / rad (default 1e-9)")
    ap.add_argument("--out", default=str(OUT / "corpus"), help="output stem (default bench/out/corpus)")
    ap.add_argument("--ids", help="only these programs of the corpus (comma-separated ids, as --list prints)")
    ap.add_argument("--list", action="store_true", help="print the corpus and stop")
    ap.add_argument("--report", metavar="JSON", help="print the tables of a corpus.json again and stop")
    ap.add_argument("--worker", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.worker:
        try:
            worker(json.loads(args.worker), args.rel_tol)
        except Exception:  # noqa: BLE001 - the parent reports it as a crash
            traceback.print_exc()
            sys.exit(3)
        return
    if args.report:
        data = json.loads(Path(args.report).read_text())
        for k in ("timeout", "jobs", "rel_tol"):
            setattr(args, k, data[k])
        print(summary(data["programs"], args, data["total_wall"]), end="")
        return
    specs = corpus(args.quick, large=not args.no_large)
    if args.ids:
        want = {int(x) for x in args.ids.split(",") if x}
        specs = [s for s in specs if s["id"] in want]
    if args.only:
        specs = [s for s in specs if s["family"] == args.only]
    if args.list:
        for s in specs:
            print(s["id"], s["part"], generate_call(s))
        print(len(specs), "programs")
        return
    print(f"{len(specs)} programs, timeout {args.timeout:g} s, jobs {args.jobs}", flush=True)
    t0 = time.perf_counter()
    recs: list[dict] = []
    lock = threading.Lock()

    def one(spec: dict) -> dict:
        r = run_one(spec, args.timeout, args.rel_tol)
        with lock:
            recs.append(r)
            flag = r["status"]
            if flag == "ok":
                flag += "" if r.get("built") is not False else " MISSED"
                flag += "" if r.get("relations_hold") else " REL"
                flag += "" if r.get("dof_agree") else " DOF"
            elif flag == "rejected":
                flag += " " + ",".join(r.get("codes", []))
            print(f"[{len(recs)}/{len(specs)}] #{spec['id']} {r['call']}: {flag} "
                  f"{r.get('time', r['process_wall']):.2f} s br={r.get('branches')}", flush=True)
        return r

    with ThreadPoolExecutor(max_workers=max(1, args.jobs)) as ex:
        list(ex.map(one, specs))
    total = time.perf_counter() - t0
    recs.sort(key=lambda r: r["id"])
    text = summary(recs, args, total)
    print()
    print(text, end="")
    stem = Path(args.out)
    stem.parent.mkdir(parents=True, exist_ok=True)
    stem.with_suffix(".txt").write_text(text)
    stem.with_suffix(".json").write_text(json.dumps(
        {"timeout": args.timeout, "jobs": args.jobs, "rel_tol": args.rel_tol, "quick": args.quick,
         "only": args.only, "total_wall": total, "programs": recs}, indent=1, default=str))
    print(f"wrote {stem.with_suffix('.txt')} and {stem.with_suffix('.json')}")


if __name__ == "__main__":
    main()
