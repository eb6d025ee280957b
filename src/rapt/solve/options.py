"""What a caller may choose about solving: the reducer's reach, the branch shown, how hard
the numeric back end searches.

Both classes are frozen values; the defaults are the ones `rapt solve` uses.

>>> SolveOptions(branch=1).branch
1
>>> SolveOptions().iterations.start
80
>>> SolveOptions(starts=0)
Traceback (most recent call last):
...
ValueError: SolveOptions.starts must be at least 1, got 0
"""
from __future__ import annotations

from dataclasses import field, fields

from rapt.records import record


@record(frozen=True)
class IterationCaps:
    """Iteration caps of the numeric back end's Levenberg-Marquardt runs, one per use.

    seed_fit: the first fit of a group, from the symbolic seeds (groups of at most
        `LARGE_GROUP` unknown roots; see `rapt.solve.numeric.branches`).
    seed_fit_large: the same for larger groups, where a far start is better served by
        the build-up than by a long first run.
    build_up: the fit of the whole group from the poses the build-up reached.
    start: each further start of the branch search.
    body: one root against the statements tying it to what is already placed (the
        build-up), and each start of its multistart.
    neighbourhood: the placed roots near a new one, moved together when a loop closes.
    conflict: each fit of the deletion filtering that finds a minimal conflict.
    """

    seed_fit: int = 200
    seed_fit_large: int = 40
    build_up: int = 200
    start: int = 80
    body: int = 60
    neighbourhood: int = 100
    conflict: int = 100

    def __post_init__(self) -> None:
        for f in fields(self):
            value = getattr(self, f.name)
            if value < 1:
                raise ValueError(f"IterationCaps.{f.name} must be at least 1, got {value}")


@record(frozen=True)
class SolveOptions:
    """Options of `solve_source` / `solve_model` (the command line sets the first four).

    max_cycle: the longest cycle of the network the reducer chains (`--max-cycle`).
    numeric: hand what the reduction leaves to the numeric back end (`--no-numeric`
        turns it off; the residue is then reported unsolved).
    branch: which discrete solution to report, 0 being the nearest to the reference
        (`--branch`); None is branch 0. Out of range it is a `bad-branch` error.
    explain: the body (or "*" for all) whose placement is explained (`--explain`).
    starts: further starts per group in the numeric branch search (twice as many when
        the symbolic seed itself fails), and per body in the build-up of a far start.
    seed: seed of the random generator behind the random starts; one generator serves
        the whole solve, the groups drawing from it in order, so a run is repeatable.
    max_branches: the most combinations of branches numbered (nearest first).
    iterations: the caps of the Levenberg-Marquardt runs (`IterationCaps`).
    tolerance: mm within which relations are accepted, solved as a best fit
        (`--tolerance`; overrides TOLER/'s length); None: TOLER/'s, or rounding error.
    """

    max_cycle: int = 4
    numeric: bool = True
    branch: int | None = None
    explain: str | None = None
    starts: int = 8
    seed: int = 12345
    max_branches: int = 64
    iterations: IterationCaps = field(default_factory=IterationCaps)
    tolerance: float | None = None

    def __post_init__(self) -> None:
        # the fields the command line never sets, checked here; the others are checked
        # where they are used, with a diagnostic (`bad-branch`)
        for name in ("starts", "max_branches"):
            value = getattr(self, name)
            if value < 1:
                raise ValueError(f"SolveOptions.{name} must be at least 1, got {value}")
