"""Front-end benchmark: parse and build of the coaxial chain; prints µs per statement.

    python bench/bench_frontend.py [--sizes 1000,10000] [--runs 5]

For each N, times rapt.syntax.parse and rapt.model.build.build_model on
tests.support.generator.chain_source(N) (a stack, spin locked: 7 statements per
body plus 3 relations). The machine this runs on is shared and noisy, so beside
the absolute figures every phase is also given as a ratio to a baseline measured
in the same run on the same text: a plain tokenisation, ``[l.split() for l in
text.splitlines()]``. Figures are the minimum over the runs (the least disturbed).
"""
from __future__ import annotations

import argparse
import gc
import sys
import time
from collections.abc import Callable
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
for p in (ROOT, ROOT / "src"):
    if str(p) not in sys.path:
        sys.path.insert(0, str(p))

from rapt.diagnostics import Diagnostics  # noqa: E402
from rapt.model.build import build_model  # noqa: E402
from rapt.syntax import parse  # noqa: E402
from tests.support.generator import chain_source  # noqa: E402


def _best(fn: Callable[[], object], runs: int) -> float:
    """Least wall time of `runs` calls, GC off while timing (seconds)."""
    best = float("inf")
    for _ in range(runs):
        gc.collect()
        gc.disable()
        try:
            t0 = time.perf_counter()
            fn()
            best = min(best, time.perf_counter() - t0)
        finally:
            gc.enable()
    return best


def measure(n: int, runs: int) -> dict[str, float]:
    src = chain_source(n, spin_locked=True)
    n_stmt = sum(1 for line in src.splitlines() if line.strip() and not line.lstrip().startswith("$$"))
    d = Diagnostics()
    program = parse(src, d)
    assert not d.errors, d.errors
    model = build_model(program, d)
    assert model is not None and len(model.relations) == 3 * (n - 1) + 1

    base = _best(lambda: [line.split() for line in src.splitlines()], runs)
    t_parse = _best(lambda: parse(src, Diagnostics()), runs)
    t_build = _best(lambda: build_model(program, Diagnostics()), runs)
    return {"n": n, "statements": n_stmt, "base": base, "parse": t_parse, "build": t_build}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", default="1000,10000")
    ap.add_argument("--runs", type=int, default=5)
    args = ap.parse_args()
    print("front end on chain_source(N): µs per statement (min of %d runs); x = ratio to str.split"
          % args.runs)
    print(f"{'N':>7} {'stmts':>7} {'split µs':>9} {'parse µs':>9} {'x':>6} {'build µs':>9} {'x':>6}"
          f" {'total ms':>9}")
    for n in (int(s) for s in args.sizes.split(",")):
        r = measure(n, args.runs)
        k = r["statements"]
        us = {p: r[p] / k * 1e6 for p in ("base", "parse", "build")}
        print(f"{n:7d} {k:7d} {us['base']:9.2f} {us['parse']:9.2f} {r['parse'] / r['base']:6.1f}"
              f" {us['build']:9.2f} {r['build'] / r['base']:6.1f} {(r['parse'] + r['build']) * 1e3:9.1f}")


if __name__ == "__main__":
    main()
