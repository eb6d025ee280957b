"""The numeric back end on hand-made non-coset tasks, and its parts.

Checked against the independent oracle (tests.support.oracle): every statement holds to
1e-9 mm / rad, and each body's DOF equals the rank count of the oracle's Jacobian.
"""
from __future__ import annotations

import io
import json
import re
from pathlib import Path

import numpy as np
import pytest

from rapt.algebra import transforms as tf
from rapt.cli import main
from rapt.pipeline import SolveOptions, check_source, solve_source
from rapt.solve.check import statement_terms
from rapt.solve.jacobians import linearize
from rapt.solve.numeric import System, levenberg_marquardt, null_basis, root_freedom
from tests.support import oracle
from tests.support.generator import ALL_KINDS, generate

ROOT = Path(__file__).resolve().parents[2]
CYLINDER = ROOT / "examples" / "cylinder_on_table.rapt"
VGROOVE = ROOT / "tests" / "data" / "tasks" / "cylinder_in_vgroove.rapt"
VGROOVE_EX = ROOT / "examples" / "v_groove.rapt"
PIN = ROOT / "examples" / "pin_against_wall.rapt"


def _poses(solution):
    return {(b, s.index): p.pose for s in solution.situations for b, p in s.bodies.items()}


def _solve(path: Path, **opts):
    solved = solve_source(path.read_text(), str(path), SolveOptions(**opts))
    errors = [d.message for d in solved.diagnostics.errors]
    assert not errors, errors
    assert solved.solution is not None
    return solved


def _check_oracle(solved) -> dict:
    poses = _poses(solved.solution)
    oracle.assert_all_hold(solved.model, poses, tol=1e-9)
    jac = oracle.dof_by_jacobian(solved.model, poses)
    for key, d in jac.items():
        assert solved.solution.dof(*key) == d, (key, solved.solution.dof(*key), d)
    return poses


def run_cli(*argv: str) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    code = main(list(argv), stdout=out, stderr=err)
    return code, out.getvalue(), err.getvalue()


# ---------------------------------------------------------------- hand-made tasks
def test_cylinder_lying_on_a_table_has_four_dof():
    solved = _solve(CYLINDER)
    poses = _check_oracle(solved)
    p = solved.solution.placement("ROLLER", 0)
    assert p.dof == 4 and p.method.value == "numeric"
    assert solved.solution.placement("BENCH", 0).method.value == "symbolic"
    # the axis lies in the plane z = 25, horizontal
    axis = poses[("ROLLER", 0)][:3, 2]
    assert abs(axis[2]) < 1e-12
    assert abs(poses[("ROLLER", 0)][2, 3] - 25.0) < 1e-12
    # the motions left: twists that keep every statement (first order)
    assert p.twists is not None and p.twists.shape == (4, 6)


@pytest.mark.parametrize("path", [VGROOVE, VGROOVE_EX], ids=["tasks", "example"])
def test_cylinder_in_a_v_groove_has_two_dof(path):
    solved = _solve(path)
    _check_oracle(solved)
    body = [b for b in solved.model.bodies if solved.solution.placement(b, 0).method.value == "numeric"]
    assert len(body) == 1
    assert solved.solution.dof(body[0], 0) == 2


def test_pin_against_wall_has_two_branches_nearest_first():
    solved = _solve(PIN)
    poses = _check_oracle(solved)
    sol = solved.solution
    assert sol.branches == 2 and sol.branch == 0
    np.testing.assert_allclose(poses[("BLOCK", 0)], tf.translation([0.0, 50.0, 10.0]), atol=1e-9)
    other = _solve(PIN, branch=1)
    poses1 = _check_oracle(other)
    assert other.solution.branches == 2 and other.solution.branch == 1
    want = tf.translation([10.0, 50.0, 10.0]) @ tf.rotation([0.0, 0.0, 1.0], np.pi)
    np.testing.assert_allclose(poses1[("BLOCK", 0)], want, atol=1e-9)
    assert other.solution.dof("BLOCK", 0) == 0


def test_branch_flag_on_the_command_line():
    code, out, _ = run_cli("solve", str(PIN), "--branch", "1", "--format", "json")
    assert code == 0
    doc = json.loads(out)
    assert doc["branches"] == 2 and doc["branch"] == 1
    block = doc["situations"][0]["bodies"]["BLOCK"]
    assert block["method"] == "numeric"
    np.testing.assert_allclose(np.array(block["pose"])[:3, 3], [10.0, 50.0, 10.0], atol=1e-9)
    code, out, err = run_cli("solve", str(PIN), "--branch", "2")
    assert code != 0
    assert "bad-branch" in out + err and "2 branches" in out + err
    code, out, _ = run_cli("solve", str(PIN))
    assert code == 0 and "2 discrete solutions" in out


def test_json_marks_numeric_and_symbolic_bodies():
    code, out, _ = run_cli("solve", str(CYLINDER), "--format", "json")
    assert code == 0
    bodies = json.loads(out)["situations"][0]["bodies"]
    assert bodies["ROLLER"]["method"] == "numeric" and bodies["BENCH"]["method"] == "symbolic"


INCONSISTENT_ROLLER = """
BENCH = BODY/
  TOP = FACE/ 0, 0, 0,  0, 0, 1
  WALL = FACE/ 0, 0, 0, 1, 0, 0
TERBOD
ROLLER = BODY/
  BARREL = SHAFT/ 0, 0, 0,    0, 0, 1, 25
  END1   = FACE/  0, 0, 0,    0, 0, -1
TERBOD
FIX / BENCH
AGAINST / BARREL OF ROLLER, TOP OF BENCH
AGAINST / END1 OF ROLLER, TOP OF BENCH
"""


def test_inconsistent_numeric_residue_is_an_error_naming_the_statements():
    solved = solve_source(INCONSISTENT_ROLLER)
    errors = solved.diagnostics.errors
    assert solved.solution is None
    assert errors, "an inconsistent task must not succeed"
    msg = errors[0].message
    assert "least violation" in msg
    # the barrel lying on the table and its end face standing on it cannot both hold
    assert conflict_lines(msg) == [11, 12]


def conflict_lines(message: str) -> list[int]:
    m = re.search(r"statements on lines ([\d, ]+)", message)
    assert m, message
    return [int(x) for x in m.group(1).split(",")]


# ---------------------------------------------------------------- the parts
def test_analytic_jacobians_match_central_differences():
    rng = np.random.default_rng(7)
    for seed in range(8):
        task = generate(seed, 5, family=("loop", "mix")[seed % 2], kinds=ALL_KINDS,
                        situations=1 + 2 * (seed % 2), with_actions=bool(seed % 2))
        model = check_source(task.source).model
        assert model is not None
        poses = {k: tf.exp(rng.normal(0.0, 0.3, 6)) @ P for k, P in task.true_poses.items()}
        for lin in linearize(model, statement_terms(model), poses):
            assert lin.analytic, lin.term.text
            P = [poses[k] for k in lin.keys]
            r, blocks = lin.evaluate(P)
            np.testing.assert_allclose(r, lin.term.residual(poses), atol=1e-12)
            assert lin.length_rows.size == r.size
            for slot in range(len(P)):
                for j in range(6):
                    e = np.zeros(6)
                    e[j] = 1e-6
                    Pp, Pm = list(P), list(P)
                    Pp[slot] = tf.exp(e) @ P[slot]
                    Pm[slot] = tf.exp(-e) @ P[slot]
                    fd = (lin.term.fn(*Pp) - lin.term.fn(*Pm)) / 2e-6
                    np.testing.assert_allclose(blocks[slot][:, j], fd, atol=1e-6 * (1 + np.max(np.abs(fd))),
                                               err_msg=lin.term.text)


def test_levenberg_marquardt_converges_to_rounding_and_null_space_counts_dof():
    task = generate(3, 6, family="loop", kinds=ALL_KINDS)
    model = check_source(task.source).model
    assert model is not None
    terms = statement_terms(model)
    keys = sorted(task.true_poses)
    inst = {k: (i, None) for i, k in enumerate(keys)}
    system = System(linearize(model, terms, task.true_poses), inst, {}, len(keys), oracle.length_scale(model))
    rng = np.random.default_rng(0)
    start = [tf.exp(rng.normal(0.0, 0.02, 6)) @ task.true_poses[k] for k in keys]
    fit = levenberg_marquardt(system, start)
    assert fit.ok and fit.error < 1e-13
    N = null_basis(fit.J)
    dofs = {k: root_freedom(N, i, system.L).shape[0] for i, k in enumerate(keys)}
    want = oracle.dof_by_jacobian(model, dict(zip(keys, fit.roots)))
    assert dofs == want
