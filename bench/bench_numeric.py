"""Time the numeric back end's workloads, optionally against another revision, interleaved.

    .venv/bin/python bench/bench_numeric.py                         # this tree only
    .venv/bin/python bench/bench_numeric.py --baseline d8c694f      # and that commit, A B A B ...
    .venv/bin/python bench/bench_numeric.py --workloads tree200,loop50 --repeat 5

Each measurement is one worker process that imports rapt from the tree under test and
times `solve_source` on every program of one workload (the sum; parsing, model building
and the symbolic stage included, process start and imports not), in process CPU time by
default (`--clock wall` for wall time): on a machine shared with other work, CPU time
varies far less, and the back end runs its BLAS single-threaded. With --baseline, the
commit's `src` is exported with `git archive` into a temporary directory and the two
trees are measured alternately, so a change of the machine's load hits both alike. It
prints the median per tree and the ratio this/baseline. Nothing is asserted.

Workloads (programs from tests.support.generator, built from known poses):
  tree200       generate(0, 200, "tree", ALL_KINDS): the slow test of test_random_numeric
  loop50        generate(s, 50, "loop", ALL_KINDS), s = 0, 1: loop-heavy, 49 numeric bodies
  loop20        generate(s, 20, "loop", ALL_KINDS), s = 0..3
  random-tests  the programs of tests/solve/test_random_numeric.py (consistent and not)
  examples      the examples of tests/solve/test_numeric.py (the pin's second branch too)
  triangle      the complete branch search (homotopy) of tests/solve/test_enumeration.py: the
                rigid triangle of three revolute joints, the toggle, four independent triangles
"""
from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
WORKLOADS = ("tree200", "loop50", "loop20", "random-tests", "examples", "triangle")


def programs(name: str) -> list[tuple[str, dict[str, object]]]:
    """The (source, SolveOptions keywords) of a workload."""
    from tests.support.generator import ALL_KINDS, NONCOSET_KINDS, generate

    if name == "tree200":
        return [(generate(0, 200, family="tree", kinds=ALL_KINDS).source, {})]
    if name == "loop50":
        return [(generate(s, 50, family="loop", kinds=ALL_KINDS).source, {}) for s in (0, 1)]
    if name == "loop20":
        return [(generate(s, 20, family="loop", kinds=ALL_KINDS).source, {}) for s in range(4)]
    if name == "random-tests":
        out = [(generate(s, 8, family=f, kinds=ALL_KINDS).source, {}) for f in ("loop", "mix") for s in range(14)]
        out += [(generate(100 + s, 8, family=f, kinds=NONCOSET_KINDS).source, {})
                for f in ("tree", "loop") for s in range(8)]
        out += [(generate(200 + s, 6, family=("loop", "mix")[s % 2], kinds=ALL_KINDS, situations=3,
                          with_actions=True).source, {}) for s in range(8)]
        out += [(generate(s, 6, family="tree", kinds=ALL_KINDS, inconsistent=True).source, {}) for s in range(40)]
        return out
    if name == "examples":
        paths = [ROOT / "examples" / n for n in ("cylinder_on_table.rapt", "v_groove.rapt", "pin_against_wall.rapt")]
        paths.append(ROOT / "tests" / "data" / "tasks" / "cylinder_in_vgroove.rapt")
        out = [(p.read_text(), {}) for p in paths]
        out.append((paths[2].read_text(), {"branch": 1}))
        return out
    if name == "triangle":
        from tests.solve.test_enumeration import TOGGLE, TRIANGLE, linkage

        return [(linkage(TRIANGLE), {}), (linkage(TOGGLE), {}), (linkage(TRIANGLE, copies=4), {})]
    raise SystemExit(f"unknown workload {name!r} (known: {', '.join(WORKLOADS)})")


def worker(name: str) -> None:
    """Time one workload in this process; print the seconds as JSON."""
    from rapt.pipeline import SolveOptions, solve_source

    progs = programs(name)
    wall = cpu = 0.0
    for source, opts in progs:
        t, c = time.perf_counter(), time.process_time()
        solve_source(source, "<bench>", SolveOptions(**opts))  # type: ignore[arg-type]
        wall += time.perf_counter() - t
        cpu += time.process_time() - c
    print(json.dumps({"workload": name, "wall": wall, "cpu": cpu, "programs": len(progs)}))


def _measure(src: Path, name: str, clock: str) -> float:
    env = dict(os.environ, PYTHONPATH=f"{src}{os.pathsep}{ROOT}")
    out = subprocess.run([sys.executable, __file__, "--worker", name], env=env, cwd=ROOT,
                         check=True, capture_output=True, text=True).stdout
    return float(json.loads(out.strip().splitlines()[-1])[clock])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--workloads", default=",".join(WORKLOADS))
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--baseline", metavar="REV", help="a git revision to measure alternately with this tree")
    ap.add_argument("--clock", choices=("cpu", "wall"), default="cpu",
                    help="process CPU time (default: steadier on a shared machine; BLAS runs single-threaded) "
                         "or wall time")
    ap.add_argument("--worker", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.worker:
        worker(args.worker)
        return
    names = [w for w in args.workloads.split(",") if w]
    with tempfile.TemporaryDirectory() as tmp:
        trees = {"this": ROOT / "src"}
        if args.baseline:
            archive = subprocess.run(["git", "archive", args.baseline, "src"], cwd=ROOT, check=True,
                                     capture_output=True).stdout
            subprocess.run(["tar", "-x", "-C", tmp], input=archive, check=True)
            trees = {"baseline": Path(tmp) / "src", "this": ROOT / "src"}
        print(f"{args.clock} time of solve_source, median of {args.repeat}")
        print(f"{'workload':<14}" + "".join(f"{t + ' median s':>18}" for t in trees)
              + ("   ratio this/baseline" if args.baseline else "") + "   (runs)")
        for name in names:
            times: dict[str, list[float]] = {t: [] for t in trees}
            for _ in range(args.repeat):
                for tree, src in trees.items():
                    times[tree].append(_measure(src, name, args.clock))
            med = {t: statistics.median(v) for t, v in times.items()}
            line = f"{name:<14}" + "".join(f"{med[t]:>18.3f}" for t in trees)
            if args.baseline:
                line += f"   {med['this'] / med['baseline']:>21.3f}"
            line += "   " + "; ".join(f"{t}: " + " ".join(f"{x:.2f}" for x in v) for t, v in times.items())
            print(line, flush=True)


if __name__ == "__main__":
    main()
