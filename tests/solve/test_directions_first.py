"""The loop closure's directions-first fit (rapt.solve.numeric.buildup): its premise, that a
statement's direction rows (the rows that are not lengths) read the orientations alone,
held for every relation and action kind the generator makes; the fit of a subset of rows
over a subset of columns; and programs whose closures took dozens of random turns before.
"""
from __future__ import annotations

import numpy as np
import pytest

import rapt.solve.numeric.residue as residue
from rapt.algebra import transforms as tf
from rapt.pipeline import SolveOptions, solve_source
from rapt.solve.numeric.levenberg import levenberg_marquardt
from tests.support.generator import ALL_KINDS, NONCOSET_KINDS, generate
from tests.support.solved import assert_task_solved


def _solved_groups(monkeypatch: pytest.MonkeyPatch, source: str) -> list:
    """(group, result) of every numeric group of the program's solve."""
    seen: list = []
    inner = residue.solve_group

    def spy(group, options, rng):  # type: ignore[no-untyped-def]
        result = inner(group, options, rng)
        seen.append((group, result))
        return result

    monkeypatch.setattr(residue, "solve_group", spy)
    solved = solve_source(source, "x.rapt", SolveOptions())
    assert not solved.diagnostics.errors
    return seen


def _rotation_columns(n: int) -> np.ndarray:
    return (6 * np.arange(n)[:, None] + np.arange(3, 6)).ravel()


TASKS = [(1, 16, "loop", ALL_KINDS, 1), (7, 16, "loop", NONCOSET_KINDS, 1), (3, 12, "mix", ALL_KINDS, 1),
         (205, 6, "loop", ALL_KINDS, 3)]


@pytest.mark.parametrize("seed,n,family,kinds,situations", TASKS)
def test_direction_rows_read_the_orientations_alone(monkeypatch: pytest.MonkeyPatch, seed: int, n: int,
                                                    family: str, kinds: tuple, situations: int) -> None:
    task = generate(seed, n, kinds=kinds, family=family, situations=situations, with_actions=situations > 1)
    groups = _solved_groups(monkeypatch, task.source)
    assert groups
    rng = np.random.default_rng(seed)
    for g, _ in groups:
        sysm = g.system
        rows = np.flatnonzero(~sysm.length_rows)
        moves = np.setdiff1d(np.arange(sysm.ncols), _rotation_columns(sysm.nroots))
        # at the seeds and at random poses: no direction row moves with a translation
        for roots in (list(g.seeds), [tf.translation(rng.normal(0, 50, 3)) @ tf.exp(rng.normal(0, 1, 6)) @ P
                                      for P in g.seeds]):
            _, J = sysm.evaluate(roots)
            Jd = J if isinstance(J, np.ndarray) else J.toarray()
            assert np.abs(Jd[np.ix_(rows, moves)]).max(initial=0.0) == 0.0


@pytest.mark.parametrize("seed,n,family,kinds,situations", TASKS[:3])
def test_a_fit_of_the_direction_rows_over_the_rotations_puts_them_right(
        monkeypatch: pytest.MonkeyPatch, seed: int, n: int, family: str, kinds: tuple, situations: int) -> None:
    task = generate(seed, n, kinds=kinds, family=family)
    rng = np.random.default_rng(seed)
    for g, result in _solved_groups(monkeypatch, task.source):
        sysm = g.system
        rows, cols = np.flatnonzero(~sysm.length_rows), _rotation_columns(sysm.nroots)
        if not rows.size:
            continue
        solution = result.branches[0].fit.roots
        # every root turned a little about its own origin: the directions are off
        turned = [tf.translation(P[:3, 3]) @ tf.exp(np.r_[np.zeros(3), rng.normal(0, 0.05, 3)])
                  @ tf.translation(-P[:3, 3]) @ P for P in solution]
        before = np.abs(sysm.residual(turned)[rows]).max()
        fit = levenberg_marquardt(sysm, turned, max_iter=60, rows=rows, cols=cols)
        assert fit.residual.shape == (rows.size,) and fit.J.shape == (rows.size, cols.size)
        assert before > 1e-3 and fit.error < 1e-9
        # the rows are the system's own: the directions hold at the poses returned
        assert np.abs(sysm.residual(fit.roots)[rows]).max() < 1e-9


# each took dozens of random turns of its loop closures (tens of thousands of evaluations,
# 24 to 115 s; 6509 and 4302 timed out in the corpus) before the directions-first fit
SLOW_BEFORE = [(18, 50, "loop", ALL_KINDS), (4302, 30, "loop", NONCOSET_KINDS)]


@pytest.mark.slow
@pytest.mark.parametrize("seed,n,family,kinds", SLOW_BEFORE)
def test_loops_that_took_dozens_of_turns_are_solved(seed: int, n: int, family: str, kinds: tuple) -> None:
    assert_task_solved(generate(seed, n, kinds=kinds, family=family), complete=True)
