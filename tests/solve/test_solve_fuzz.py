"""Mutated examples through the whole pipeline: never an exception, and whatever is
reported as solved satisfies every statement (checked by the independent oracle)."""
from __future__ import annotations

import random
import re
from pathlib import Path

import pytest

from rapt.pipeline import solve_source
from rapt.solve.result import Method
from tests.support import oracle
from tests.support.solved import solved_model

ROOT = Path(__file__).resolve().parents[2]
FILES = sorted((ROOT / "examples").glob("*.rapt")) + sorted((ROOT / "tests" / "data" / "tasks").glob("*.rapt"))
NUMBER = re.compile(r"-?\d+(\.\d+)?")


def _mutate(src: str, rng: random.Random) -> str:
    lines = src.splitlines()
    for _ in range(rng.randint(1, 3)):
        k = rng.randrange(len(lines))
        op = rng.random()
        if op < 0.8:  # change numbers: geometry that may be degenerate, inconsistent or fine
            lines[k] = NUMBER.sub(
                lambda m: rng.choice(["0", "1", "-1", "10", "0.5", m.group(0), repr(rng.uniform(-100, 100))]),
                lines[k])
        elif op < 0.9:
            j = rng.randrange(len(lines))
            lines[k], lines[j] = lines[j], lines[k]
        else:
            lines.insert(k, lines[rng.randrange(len(lines))])
    return "\n".join(lines)


@pytest.mark.parametrize("seed", range(6))
def test_mutated_programs_solve_or_diagnose(seed):
    rng = random.Random(seed)
    for _ in range(40):
        src = _mutate(rng.choice(FILES).read_text(), rng)
        solved = solve_source(src)
        if solved.diagnostics.has_errors:
            assert solved.solution is None  # errors never come with positions
            assert all(d.span is not None for d in solved.diagnostics.errors)  # each at its line
            continue
        sol = solved.solution
        assert sol is not None
        settled = all(p.method is not Method.UNRESOLVED for s in sol.situations for p in s.bodies.values())
        if sol.complete and settled:
            poses = {(b, s.index): p.pose for s in sol.situations for b, p in s.bodies.items()}
            oracle.assert_all_hold(solved_model(solved), poses, tol=1e-8)
