"""Solve a generated task and hold the answer against the oracle: the check the random
symbolic and numeric suites share. (The oracle itself never calls the solver.)"""
from __future__ import annotations

import numpy as np

from rapt.pipeline import solve_source
from tests.support import oracle


def solution_poses(solution):  # type: ignore[no-untyped-def]
    return {(b, s.index): p.pose for s in solution.situations for b, p in s.bodies.items()}


def solved_model(solved):  # type: ignore[no-untyped-def]
    """The checked model with the unknown amounts at their solved values (the statements
    the oracle holds the poses to)."""
    from rapt.solve.coupled import substituted

    sol = solved.solution
    if sol is None or not sol.amounts:
        return solved.model
    return substituted(solved.model, {name: a.value for name, a in sol.amounts.items()})


def assert_task_solved(task, *, complete: bool, symbolic_only: bool = False,  # type: ignore[no-untyped-def]
                       residual_tol: float | None = None):
    """No error; complete (if asked), every body placed symbolically (if asked); every
    statement holds (1e-9), and within `residual_tol` times the task's length scale if
    given; every DOF is the oracle's Jacobian count and the generator's expectation; every
    unique body at its true pose. Returns the solution."""
    solved = solve_source(task.source)
    errors = [d.message for d in solved.diagnostics.errors]
    assert not errors, errors
    sol = solved.solution
    assert sol is not None
    if complete:
        assert sol.complete, sol.residue
    if symbolic_only:
        assert {p.method.value for s in sol.situations for p in s.bodies.values()} == {"symbolic"}
    poses = solution_poses(sol)
    oracle.assert_all_hold(solved.model, poses, tol=1e-9)
    if residual_tol is not None:
        L = max(1.0, oracle.length_scale(solved.model))
        worst, where = oracle.max_residual(solved.model, poses)
        assert worst <= residual_tol * L, (worst, where)
    jac = oracle.dof_by_jacobian(solved.model, poses)
    for key, d in jac.items():
        assert sol.dof(*key) == d, (key, sol.dof(*key), d, sol.placement(*key).freedom)
    for key, d in task.expected_dof.items():
        assert sol.dof(*key) == d, (key, sol.dof(*key), d)
    for key in task.unique:
        np.testing.assert_allclose(poses[key], task.true_poses[key], atol=1e-7, err_msg=str(key))
    return sol
