"""Random assemblies built from known poses, against the independent oracle.

Every relation holds by construction at the generator's true poses; the solver
must return poses where every statement holds, the true pose wherever it is
unique, and DOF equal to the rank count of the oracle's Jacobian.
"""
from __future__ import annotations

import numpy as np
import pytest

from rapt.pipeline import solve_source
from tests.support import oracle
from tests.support.generator import chain_task, generate
from tests.support.solved import assert_task_solved, solution_poses

SEEDS = range(12)


def _check(task, *, symbolic_only: bool):
    return assert_task_solved(task, complete=symbolic_only, symbolic_only=symbolic_only)


@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize("family", ["tree", "stack"])
def test_random_trees_and_stacks_solve_symbolically(family, seed):
    _check(generate(seed, 10, family=family), symbolic_only=True)


@pytest.mark.parametrize("seed", SEEDS)
def test_random_mixed_coset_assemblies(seed):
    _check(generate(seed, 10, family="mix"), symbolic_only=False)


@pytest.mark.parametrize("seed", range(6))
def test_random_multi_situation_tasks_with_actions(seed):
    _check(generate(seed, 6, family="tree", situations=3, with_actions=True), symbolic_only=False)


@pytest.mark.parametrize("spin_locked", [True, False])
def test_chain_of_200_is_symbolic_and_exact(spin_locked):
    task = chain_task(200, spin_locked=spin_locked)
    sol = _check(task, symbolic_only=True)
    top = f"B{199}" if ("B199", 0) in task.true_poses else None
    if top and spin_locked:
        assert sol.dof(top, 0) == 0


@pytest.mark.slow
def test_thousand_body_chain_solves_fully_symbolically():
    task = chain_task(1000, spin_locked=True)
    solved = solve_source(task.source)
    assert not solved.diagnostics.has_errors
    sol = solved.solution
    assert sol is not None and sol.complete and not sol.residue
    assert {p.method.value for p in sol.situations[0].bodies.values()} == {"symbolic"}
    for key, pose in task.true_poses.items():
        assert sol.dof(*key) == 0
        np.testing.assert_allclose(sol.pose(*key), pose, atol=1e-7)
    oracle.assert_all_hold(solved.model, solution_poses(sol), tol=1e-9)


@pytest.mark.parametrize("seed", range(10))
def test_random_inconsistent_tasks_name_the_conflict(seed):
    task = generate(seed, 8, family="tree", inconsistent=True)
    solved = solve_source(task.source)
    errors = solved.diagnostics.errors
    assert errors and all(d.code.value == "inconsistent" for d in errors)
    assert solved.solution is None
    named = set()
    for d in errors:
        named.add(d.span.line)
        named.update(s.line for _, s in d.notes if s is not None)
    assert task.perturbed_line in named
    assert named <= set(task.conflict_lines), (named, task.conflict_lines)
