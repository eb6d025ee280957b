"""Shared plumbing for the peer workers: argument parsing, memory readings, one JSON line out.

A worker runs one (workload, N, mode) in its own process, so that a crash or a hang in a
peer (SolveSpace aborts the process on bad input) cannot take the harness down, and so that
its peak memory (ru_maxrss) is its own.
"""
from __future__ import annotations

import argparse
import json
import os
import resource
import statistics
import sys

BENCH = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
if BENCH not in sys.path:
    sys.path.insert(0, BENCH)


def maxrss_kib() -> int:
    """Peak resident set of this process so far, KiB (Linux reports ru_maxrss in KiB)."""
    return int(resource.getrusage(resource.RUSAGE_SELF).ru_maxrss)


def worker_args(modes: tuple[str, ...], description: str) -> argparse.Namespace:
    p = argparse.ArgumentParser(description=description)
    p.add_argument("--workload", required=True)
    p.add_argument("--n", type=int, required=True)
    p.add_argument("--mode", choices=modes, default=modes[0])
    p.add_argument("--repeat", type=int, default=3)
    p.add_argument("--budget", type=float, default=30.0,
                   help="stop repeating once this many seconds have been spent (at least one run)")
    p.add_argument("--seed", type=int, default=1, help="seed of the perturbed starting poses")
    return p.parse_args()


def emit(result: dict) -> None:
    sys.stdout.write("BENCH-RESULT " + json.dumps(result, default=float) + "\n")
    sys.stdout.flush()


def median(xs):
    return statistics.median(xs) if xs else None
