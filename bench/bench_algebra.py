"""Micro-benchmark of rapt.algebra's inner-loop operations; prints microseconds per call.

    python bench/bench_algebra.py [--reps N] [--runs R]

Each figure is the median over R runs of the mean over N calls (time.perf_counter).
"""
from __future__ import annotations

import argparse
import statistics
import time
from collections.abc import Callable

import numpy as np

from rapt.algebra import relations as rel
from rapt.algebra import subgroups as sg
from rapt.algebra import transforms as tf
from rapt.algebra.compose import compose_cosets
from rapt.algebra.cosets import Coset
from rapt.algebra.intersect import intersect
from rapt.algebra.tolerance import DEFAULT_TOL


def _pose(rng: np.random.Generator) -> np.ndarray:
    return tf.exp(np.concatenate([rng.normal(size=3) * 50.0, rng.normal(size=3)]))


def _time(fn: Callable[[], object], reps: int, runs: int) -> float:
    fn()
    samples = []
    for _ in range(runs):
        t0 = time.perf_counter()
        for _ in range(reps):
            fn()
        samples.append((time.perf_counter() - t0) / reps * 1e6)
    return statistics.median(samples)


def cases() -> dict[str, Callable[[], object]]:
    rng = np.random.default_rng(7)
    Fa, Fb, Fc = _pose(rng), _pose(rng), _pose(rng)
    g1 = rel.against_faces(Fa, Fb)
    g2 = rel.against_faces(Fc, Fb)                     # non-parallel planes
    g3 = rel.against_faces(Fa, Fb @ tf.rotation((0, 0, 1), 0.3))  # parallel, consistent
    c1 = rel.fits(Fa, Fb)
    c2 = rel.fits(Fa, Fb @ tf.translation((0, 0, 5.0)))  # same axis
    c3 = rel.fits(Fc, Fb)                               # skew axes
    x = rel.parlel(Fa, Fb)
    T = _pose(rng)
    member = g1.element([0.3, 1.0, -2.0])
    H = c1.group
    tol = DEFAULT_TOL
    return {
        "intersect G∩G parallel (redundant)": lambda: intersect(g1, g3, tol),
        "intersect G∩G non-parallel": lambda: intersect(g1, g2, tol),
        "intersect G∩C": lambda: intersect(g1, c1, tol),
        "intersect C∩C same axis": lambda: intersect(c1, c2, tol),
        "intersect C∩C skew": lambda: intersect(c1, c3, tol),
        "intersect X∩G": lambda: intersect(x, g2, tol),
        "compose G·G": lambda: compose_cosets(g1, g3, tol),
        "compose C·G": lambda: compose_cosets(c1, g1, tol),
        "compose free·C": lambda: compose_cosets(rel.free(), c1, tol),
        "coset contains (member)": lambda: g1.contains(member, tol),
        "coset contains (non-member)": lambda: g1.contains(T, tol),
        "coset project": lambda: g1.project(T),
        "subgroup contains": lambda: H.contains(T, tol),
        "subgroup project": lambda: H.project(T),
        "subgroup conjugate": lambda: H.conjugate(T),
        "coset inverse": lambda: c1.inverse(),
        "transforms.inverse": lambda: tf.inverse(T),
        "4x4 matmul (numpy @, reference)": lambda: T @ member,
        "relation fits (with frame checks)": lambda: rel.fits(Fa, Fb),
        "subgroup construct (checked)": lambda: sg.cylinder((1.0, 2.0, 3.0), (0.0, 0.0, 1.0)),
        "Coset construct": lambda: Coset(H, T),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--reps", type=int, default=2000)
    ap.add_argument("--runs", type=int, default=5)
    args = ap.parse_args()
    print(f"rapt.algebra micro-benchmark: median of {args.runs} runs x {args.reps} calls")
    for name, fn in cases().items():
        print(f"  {name:40s} {_time(fn, args.reps, args.runs):8.2f} µs")


if __name__ == "__main__":
    main()
