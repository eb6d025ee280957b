"""Random assemblies with non-coset relations and loops, solved through the numeric back end.

The generator builds every task from known poses; the independent oracle checks that every
statement holds (1e-9 mm / rad), that each body's DOF is the rank count of its Jacobian at the
returned poses, and that bodies the generator marks unique are at their true poses. Inconsistent
tasks must fail with an error naming statements of the conflict, the perturbed one among them.
"""
from __future__ import annotations

import re

import numpy as np
import pytest

from rapt.model import FeatureKind, RelationKind
from rapt.pipeline import solve_source
from rapt.solve.numeric import ACCEPT_TOL
from tests.support import oracle
from tests.support.generator import ALL_KINDS, NONCOSET_KINDS, generate
from tests.support.solved import assert_task_solved, solution_poses


def _check(task):
    return assert_task_solved(task, complete=True, residual_tol=ACCEPT_TOL)


def _uses_numeric(sol) -> bool:
    return any(p.method.value == "numeric" for s in sol.situations for p in s.bodies.values())


@pytest.mark.parametrize("seed", range(14))
@pytest.mark.parametrize("family", ["loop", "mix"])
def test_random_loops_and_mixes_with_non_coset_relations(family, seed):
    _check(generate(seed, 8, family=family, kinds=ALL_KINDS))


@pytest.mark.parametrize("seed", range(8))
@pytest.mark.parametrize("family", ["tree", "loop"])
def test_random_non_coset_only_assemblies(family, seed):
    sol = _check(generate(100 + seed, 8, family=family, kinds=NONCOSET_KINDS))
    assert _uses_numeric(sol)


@pytest.mark.parametrize("seed", range(8))
def test_random_tasks_with_actions_and_non_coset_relations(seed):
    _check(generate(200 + seed, 6, family=("loop", "mix")[seed % 2], kinds=ALL_KINDS, situations=3,
                    with_actions=True))


def _noncoset_relation_at(model, line: int) -> bool:
    for r in model.relations:
        if r.span.line == line and r.kind is RelationKind.AGAINST and r.a is not None and r.b is not None:
            kinds = {model.feature(r.a).kind, model.feature(r.b).kind}
            if kinds & {FeatureKind.SHAFT, FeatureKind.EDGE, FeatureKind.VERTEX}:
                return True
    return False


def _inconsistent_tasks(count: int):
    """Inconsistent tasks whose perturbed relation is no coset (the numeric back end's case)."""
    out = []
    seed = 0
    while len(out) < count and seed < 400:
        t = generate(seed, 6, family="tree", kinds=ALL_KINDS, inconsistent=True)
        seed += 1
        if _noncoset_relation_at(t.model, t.perturbed_line):
            out.append(t)
    return out


@pytest.mark.parametrize("task", _inconsistent_tasks(6), ids=lambda t: f"seed{t.seed}")
def test_inconsistent_non_coset_tasks_name_the_conflict(task):
    solved = solve_source(task.source)
    errors = solved.diagnostics.errors
    assert errors and solved.solution is None, "an inconsistent task must not succeed"
    m = re.search(r"statements on lines ([\d, ]+)", errors[0].message)
    assert m, errors[0].message
    lines = [int(x) for x in m.group(1).split(",")]
    assert task.perturbed_line in lines, (lines, task.perturbed_line)
    assert set(lines) <= set(task.conflict_lines), (lines, task.conflict_lines)
    assert "least violation" in errors[0].message


@pytest.mark.parametrize("seed", range(10))
def test_every_inconsistent_task_is_an_error(seed):
    """Whoever finds it (the reduction or the numeric side), never success with a residual."""
    task = generate(seed, 6, family="tree", kinds=ALL_KINDS, inconsistent=True)
    solved = solve_source(task.source)
    assert solved.diagnostics.errors and solved.solution is None


@pytest.mark.slow
def test_two_hundred_body_assembly_with_non_coset_relations():
    task = generate(0, 200, family="tree", kinds=ALL_KINDS)
    solved = solve_source(task.source)
    assert not solved.diagnostics.errors
    sol = solved.solution
    assert sol is not None and _uses_numeric(sol)
    poses = solution_poses(sol)
    oracle.assert_all_hold(solved.model, poses, tol=1e-9)
    for key in task.unique:
        np.testing.assert_allclose(poses[key], task.true_poses[key], atol=1e-7)
    for key, d in task.expected_dof.items():
        assert sol.dof(*key) == d, (key, sol.dof(*key), d)
