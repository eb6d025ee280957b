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
from rapt.solve import options as solve_options
from rapt.solve.check import statement_terms
from rapt.solve.jacobians import linearize
from rapt.solve.numeric import System, levenberg_marquardt, null_basis, root_freedom
from rapt.solve.numeric.branches import MAX_COMBINATIONS, Branch, combinations
from rapt.solve.numeric.levenberg import Fit
from rapt.solve.numeric.tolerances import DENSE_MAX
from rapt.solve.options import IterationCaps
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


# ---------------------------------------------------------------- the system and its options
def _task_system(n: int, shared: bool = False, seed: int = 3):
    """A generated loop task's statements with every instance its own root (or, with
    `shared`, the two instances of one statement following one root), the roots (list of
    root2world) 0.02 away from the true poses."""
    task = generate(seed, n, family="loop", kinds=ALL_KINDS)
    model = check_source(task.source).model
    assert model is not None
    lins = linearize(model, statement_terms(model), task.true_poses)
    keys = sorted(task.true_poses)
    rng = np.random.default_rng(seed)
    poses = {k: tf.exp(rng.normal(0.0, 0.02, 6)) @ task.true_poses[k] for k in keys}
    follows: dict = {}
    if shared:
        a, b = next(lin.keys for lin in lins if len(set(lin.keys)) == 2)
        follows[b] = (a, tf.inverse(poses[a]) @ poses[b])     # b moves rigidly with a
    own = [k for k in keys if k not in follows]
    col = {k: i for i, k in enumerate(own)}
    inst = {k: (col[k], None) for k in own}
    for k, (a, b2a) in follows.items():
        inst[k] = (col[a], b2a)
    system = System(lins, inst, {}, len(own), oracle.length_scale(model))
    return system, [poses[k] for k in own]


@pytest.mark.parametrize("case", ["dense", "dense-shared", "sparse"])
def test_system_jacobian_is_the_derivative_of_its_scaled_residual_along_move(case):
    n = 68 if case == "sparse" else 6
    system, roots = _task_system(n, shared=case == "dense-shared")
    assert system.dense is (case != "sparse") and (system.ncols > DENSE_MAX) is (case == "sparse")
    r, J = system.evaluate(roots)
    assert r.shape == (system.nrows,) and J.shape == (system.nrows, system.ncols)
    Jd = J if isinstance(J, np.ndarray) else J.toarray()
    h = 1e-6
    for j in range(0, system.ncols, 17 if case == "sparse" else 1):
        e = np.zeros(system.ncols)
        e[j] = h
        rp, _ = system.evaluate(system.move(roots, e))
        rm, _ = system.evaluate(system.move(roots, -e))
        np.testing.assert_allclose(Jd[:, j], (rp - rm) / (2 * h), atol=1e-6 * (1 + np.max(np.abs(Jd[:, j]))))


def test_restricted_system_keeps_the_others_where_they_are():
    system, roots = _task_system(6)
    some = [1, 3]
    sub = system.restricted(some, system.lins, roots)
    r_sub, J_sub = sub.evaluate([roots[c] for c in some])
    r_all, J_all = system.evaluate(roots)
    np.testing.assert_array_equal(r_sub, r_all)
    cols = [6 * c + j for c in some for j in range(6)]
    np.testing.assert_allclose(J_sub, np.asarray(J_all)[:, cols], rtol=0, atol=1e-15)


def test_exp_fast_equals_exp():
    rng = np.random.default_rng(11)
    for scale in (0.0, 1e-9, 1e-7, 1e-3, 1.0, 3.0, 40.0):
        for _ in range(50):
            xi = rng.normal(0.0, 1.0, 6) * np.r_[np.full(3, 100.0), np.full(3, scale)]
            np.testing.assert_allclose(tf.exp_fast(xi), tf.exp(xi), rtol=0, atol=1e-13 * (1 + np.max(np.abs(xi))))
    T = tf.exp_fast(np.array([10.0, -20.0, 30.0, 0.4, 0.5, -0.6]))
    np.testing.assert_allclose(T[:3, :3].T @ T[:3, :3], np.eye(3), atol=1e-15)
    np.testing.assert_array_equal(T[3], [0.0, 0.0, 0.0, 1.0])


def test_exp_fast_batch_equals_exp_fast_bit_for_bit():
    rng = np.random.default_rng(12)
    for scale in (0.0, 1e-9, 1e-7, 1e-6, 1e-3, 1.0, 3.0, 40.0):
        X = rng.normal(0.0, 1.0, (200, 6)) * np.r_[np.full(3, 100.0), np.full(3, scale)]
        np.testing.assert_array_equal(tf.exp_fast_batch(X), np.array([tf.exp_fast(x) for x in X]))
    assert tf.exp_fast_batch(np.zeros((0, 6))).shape == (0, 4, 4)


@pytest.mark.parametrize("n", [1, 6, 68])
def test_system_move_equals_move_plain_bit_for_bit(n):
    system, roots = _task_system(n)
    rng = np.random.default_rng(n)
    for scale in (1e-8, 1e-3, 0.5):
        dx = rng.normal(0.0, scale, system.ncols)
        for a, b in zip(system.move(roots, dx), system.move_plain(roots, dx)):
            np.testing.assert_array_equal(a, b)
    # the batched path itself, whatever the size
    dx = rng.normal(0.0, 0.1, system.ncols)
    batched = tf.exp_fast_batch(dx.reshape(-1, 6) * np.r_[np.full(3, system.L), np.ones(3)]) @ np.array(roots)
    for a, b in zip(batched, system.move_plain(roots, dx)):
        np.testing.assert_array_equal(a, b)


def test_solve_options_are_frozen_and_checked():
    import dataclasses

    from rapt import pipeline

    assert pipeline.SolveOptions is solve_options.SolveOptions
    o = SolveOptions()
    assert (o.max_cycle, o.numeric, o.branch, o.explain, o.starts, o.seed, o.max_branches) == \
        (4, True, None, None, 8, 12345, 64)
    assert o.iterations == IterationCaps()
    with pytest.raises(dataclasses.FrozenInstanceError):
        o.starts = 3  # type: ignore[misc]
    for bad in ({"starts": 0}, {"max_branches": 0}):
        with pytest.raises(ValueError, match="at least 1"):
            SolveOptions(**bad)
    with pytest.raises(ValueError, match="IterationCaps.start must be at least 1"):
        IterationCaps(start=0)


def test_numeric_options_are_read():
    # the branch search numbers at most max_branches combinations; the count stays the true one
    assert _solve(PIN).solution.branches == 2
    assert _solve(PIN, max_branches=1).solution.branches == 2
    capped = solve_source(PIN.read_text(), str(PIN), SolveOptions(max_branches=1, branch=1))
    assert [d.message for d in capped.diagnostics.errors] == [
        "--branch 1: there are 2 branches, of which the nearest 1 are numbered (0..0)"]
    # one seed, one answer: the random starts repeat exactly
    a = _poses(_solve(PIN, seed=7, branch=1).solution)
    b = _poses(_solve(PIN, seed=7, branch=1).solution)
    assert a.keys() == b.keys() and all(np.array_equal(a[k], b[k]) for k in a)


def _branch(distance: float) -> Branch:
    fit = Fit([], np.zeros(0), np.zeros((0, 0)), 0)
    return Branch(fit, {}, distance)


def test_combinations_are_nearest_first_and_capped():
    lists = [[_branch(0.0), _branch(1.0)], [_branch(0.0), _branch(0.5), _branch(3.0)]]
    combos = combinations(lists, 64)
    assert len(combos) == 6 and len(set(combos)) == 6
    sums = [sum(lists[g][j].distance for g, j in enumerate(c)) for c in combos]
    assert sums == sorted(sums) and combos[0] == (0, 0)
    assert combinations(lists, 2) == combos[:2]
    assert combinations([], 64) == []
    # too many to enumerate: the farthest branches of the longest lists go first
    many = [[_branch(float(j)) for j in range(3)] for _ in range(9)]   # 3^9 > MAX_COMBINATIONS
    combos = combinations(many, 10 ** 6)
    assert 0 < len(combos) <= MAX_COMBINATIONS and combos[0] == (0,) * 9


def test_single_threaded_blas_is_restored_afterwards():
    from rapt.solve import blas

    pools = blas._openblas_pools()
    if not pools:
        pytest.skip("no OpenBLAS thread pool found in this process")
    before = [getter() for _, getter in pools]
    with blas.single_threaded():
        assert [getter() for _, getter in pools] == [1] * len(pools)
        with blas.single_threaded():            # nested: still one thread
            assert [getter() for _, getter in pools] == [1] * len(pools)
        assert [getter() for _, getter in pools] == [1] * len(pools)
    assert [getter() for _, getter in pools] == before


def test_single_threaded_limits_a_pool_loaded_inside_an_outer_block(monkeypatch: pytest.MonkeyPatch) -> None:
    """The solve holds BLAS at one thread from its start (numpy's library alone is loaded
    then); the numeric back end's inner block limits scipy's, loaded since, and gives it
    back; the outer block restores numpy's."""
    from rapt.solve import blas

    monkeypatch.setattr(blas, "_threadpool_limits", lambda: None)
    threads = {"numpy": 2, "scipy": 2}
    loaded = ["numpy"]

    def pool(name: str) -> tuple[object, object]:
        return (lambda n: threads.__setitem__(name, n)), (lambda: threads[name])

    pools = {name: pool(name) for name in threads}
    monkeypatch.setattr(blas, "_openblas_pools", lambda: [pools[n] for n in loaded])
    with blas.single_threaded():
        assert threads == {"numpy": 1, "scipy": 2}
        loaded.append("scipy")
        with blas.single_threaded():
            assert threads == {"numpy": 1, "scipy": 1}
        assert threads == {"numpy": 1, "scipy": 2}
    assert threads == {"numpy": 2, "scipy": 2}


def test_explain_of_a_numeric_body_names_the_statements_that_placed_it() -> None:
    path = ROOT / "examples" / "cylinder_on_table.rapt"
    sol = _solve(path, explain="ROLLER").solution
    (steps,) = [v for k, v in sol.explanations.items() if k == ("ROLLER", 0)]
    assert "placed by the numeric back end" in steps[0]
    assert steps[1:] == ["  line 23: AGAINST / BARREL OF ROLLER, TOP OF BENCH"]
    assert not any("reference pose" in s for s in steps)


_ROLLER = ("BENCH = BODY/\n  TOP = FACE/ 0, 0, 0,  0, 0, 1\n  WALL1 = FACE/ 0, -25, 0, 0, 1, 0\n"
           "  WALL2 = FACE/ 0, 25, 0, 0, -1, 0\nTERBOD\nROLLER = BODY/\n  BARREL = SHAFT/ 0, 0, 0,  0, 0, 1, 25\n"
           "TERBOD\nFIX / BENCH\nAGAINST / BARREL OF ROLLER, TOP OF BENCH\n")


def _redundant(source: str) -> list[int]:
    s = solve_source(source, "r.rapt")
    assert not s.diagnostics.has_errors, [d.message for d in s.diagnostics]
    return [d.span.line for d in s.diagnostics.warnings if d.code.value == "redundant"]  # type: ignore[union-attr]


def test_redundancy_is_found_at_a_numeric_solution_too() -> None:
    # the same face/shaft statement twice: the later is redundant
    assert _redundant(_ROLLER + "AGAINST / BARREL OF ROLLER, TOP OF BENCH\n") == [11]
    # a roller between walls exactly its diameter apart: the second wall is implied
    walls = _ROLLER + "AGAINST / BARREL OF ROLLER, WALL1 OF BENCH\nAGAINST / BARREL OF ROLLER, WALL2 OF BENCH\n"
    assert _redundant(walls) == [12]
    assert solve_source(walls, "r.rapt").solution.dof("ROLLER", 0) == 2   # type: ignore[union-attr]
    # nothing redundant: one wall
    assert _redundant(_ROLLER + "AGAINST / BARREL OF ROLLER, WALL1 OF BENCH\n") == []
