"""The minimal conflicting set: the plain deletion filter (the reference) and the filter by
halving chunks (for large sets) give minimal sets of any monotone conflict; on a large
loop the error names a minimal set, not the whole loop."""
from __future__ import annotations

import random

from hypothesis import given, settings, strategies as st

from rapt import SolveOptions, solve_source
from rapt.reduce.conflicts import chunked_filter, deletion_filter
from tests.support.generator import generate


def _minimal(found: list[int], conflicts) -> bool:  # type: ignore[no-untyped-def]
    return conflicts(found) and all(not conflicts([j for j in found if j != i]) for i in found)


@settings(max_examples=200, deadline=None)
@given(n=st.integers(1, 60), seed=st.integers(0, 10**6), families=st.integers(1, 4))
def test_both_filters_give_a_minimal_set_of_a_monotone_conflict(n: int, seed: int, families: int) -> None:
    rng = random.Random(seed)
    minimal_sets = [set(rng.sample(range(n), rng.randint(1, min(n, 6)))) for _ in range(families)]

    def conflicts(keep: list[int]) -> bool:
        have = set(keep)
        return any(m <= have for m in minimal_sets)

    items = list(range(n))
    for f in (deletion_filter, chunked_filter):
        found = f(items, conflicts)
        assert _minimal(found, conflicts), (f.__name__, found, minimal_sets)
        assert any(m == set(found) for m in minimal_sets)


def test_a_conflict_around_a_large_loop_names_a_minimal_set() -> None:
    task = generate(3, 40, family="loop", inconsistent=True)
    solved = solve_source(task.source, "loop.rapt")
    errs = [d for d in solved.diagnostics.errors if d.code.value == "inconsistent"]
    assert errs, [d.message for d in solved.diagnostics]
    named = {errs[0].span.line} | {s.line for _, s in errs[0].notes if s is not None}
    assert task.perturbed_line in named
    assert named <= set(task.conflict_lines), (sorted(named), task.conflict_lines)


def _ring(n: int, off: float) -> str:
    """A base and n plates in a row, each pinned rigidly to the next by two pins (FITS) and
    a face (AGAINST); the last plate pinned back to the base, whose holes there are `off`
    mm out: a loop of 3n + 4 statements that cannot close when off != 0."""
    lines = ["BASE = BODY/", "  TOP = FACE/ 0, 0, 0, 0, 0, 1",
             "  HA0 = HOLE/ 10, -5, 0, 0, 0, 1, 2", "  HB0 = HOLE/ 10, 5, 0, 0, 0, 1, 2",
             f"  HAE = HOLE/ {10 * (n + 1) + off}, -5, 0, 0, 0, 1, 2", f"  HBE = HOLE/ {10 * (n + 1) + off}, 5, 0, 0, 0, 1, 2",
             "TERBOD"]
    rels = ["FIX / BASE"]
    for i in range(1, n + 1):
        x0, x1 = 10 * i, 10 * (i + 1)
        lines += [f"P{i} = BODY/", f"  BOT = FACE/ {x0}, 0, 0, 0, 0, -1", f"  UP = FACE/ {x0}, 0, 0, 0, 0, 1",
                  f"  PA = SHAFT/ {x0}, -5, 0, 0, 0, -1, 2", f"  PB = SHAFT/ {x0}, 5, 0, 0, 0, -1, 2",
                  f"  HA = HOLE/ {x1}, -5, 0, 0, 0, 1, 2", f"  HB = HOLE/ {x1}, 5, 0, 0, 0, 1, 2", "TERBOD"]
        below, ha, hb, face = ("BASE", "HA0", "HB0", "TOP") if i == 1 else (f"P{i - 1}", "HA", "HB", "UP")
        rels += [f"FITS / PA OF P{i}, {ha} OF {below}", f"FITS / PB OF P{i}, {hb} OF {below}",
                 f"AGAINST / BOT OF P{i}, {face} OF {below}"]
    lines += ["LAST = BODY/", f"  BOT = FACE/ {10 * (n + 1)}, 0, 0, 0, 0, -1",
              f"  PA = SHAFT/ {10 * (n + 1)}, -5, 0, 0, 0, -1, 2", f"  PB = SHAFT/ {10 * (n + 1)}, 5, 0, 0, 0, -1, 2",
              "TERBOD"]
    rels += [f"FITS / PA OF LAST, HA OF P{n}", f"FITS / PB OF LAST, HB OF P{n}", f"AGAINST / BOT OF LAST, UP OF P{n}",
             "FITS / PA OF LAST, HAE OF BASE", "FITS / PB OF LAST, HBE OF BASE"]
    return "\n".join(lines + rels + ["FINI"]) + "\n"


def test_a_conflict_around_a_36_plate_ring_names_a_minimal_set() -> None:
    assert not solve_source(_ring(36, 0.0), "ring.rapt").diagnostics.has_errors
    solved = solve_source(_ring(36, 0.5), "ring.rapt")
    (err,) = solved.diagnostics.errors
    assert err.code.value == "inconsistent"
    named = {err.span.line} | {s.line for _, s in err.notes if s is not None}
    every = {i + 1 for i, ln in enumerate(_ring(36, 0.5).splitlines()) if ln.startswith(("FITS", "AGAINST", "FIX"))}
    assert len(named) < len(every)
    # minimal: without any one of the named relations the rules find no conflict in the
    # rest of them (the numeric back end is left out: what it makes of the open ring is
    # another matter, and slow)
    lines = _ring(36, 0.5).splitlines()
    body_end = max(i for i, ln in enumerate(lines) if ln == "TERBOD") + 1
    for drop in sorted(named):
        kept = [ln for i, ln in enumerate(lines[body_end:], body_end + 1) if i in named and i != drop]
        src = "\n".join(lines[:body_end] + kept + ["FINI"]) + "\n"
        codes = {d.code.value for d in solve_source(src, "part.rapt", SolveOptions(numeric=False)).diagnostics.errors}
        assert "inconsistent" not in codes, drop
