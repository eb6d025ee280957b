"""Solving the version 2 statements that need no coupled solving: known amounts, OFFSET with
a known distance, several parts in one GRASP, COPY/; and the honest stops: a use of an
unknown amounts nothing fixes (free); a consistent program within a TOLER/ as before.
Every solution is held to the independent oracle (tests/support/oracle.py)."""
from __future__ import annotations

import io
from pathlib import Path

import numpy as np

from rapt.cli import main
from rapt.pipeline import check_source, solve_source
from rapt.solve.result import Solution
from rapt.solve.coupled import substituted
from tests.support import oracle
from tests.support.solved import solution_poses


def solved(source: str) -> tuple[Solution, object]:
    """Solved, every statement holding at the solved amounts, and every DOF the Jacobian's
    with each unknown amount one more unknown."""
    s = solve_source(source, "p.rapt")
    assert not s.diagnostics.has_errors, [d.message for d in s.diagnostics]
    assert s.solution is not None and s.model is not None
    values = {name: a.value for name, a in s.solution.amounts.items()}
    model = substituted(s.model, values)
    oracle.assert_all_hold(model, solution_poses(s.solution), tol=1e-9)
    jac = oracle.dof_by_jacobian(model, solution_poses(s.solution), shifted=oracle.amount_shifts(s.model, values))
    for key, d in jac.items():
        assert s.solution.dof(*key) == d, key
    return s.solution, s


GRIPPER = """\
G = BODY/
  PALM = FACE/ 0,0,10, 0,0,-1
  PA = VERTEX/ 0,0,0
  PB = VERTEX/ 30,0,0
TERBOD
A = BODY/
  C = VERTEX/ 0,0,0
TERBOD
B = COPY/ A
FIX / G
FIX / C OF A, PA OF G
FIX / C OF B, PB OF G
"""


def test_grasp_of_several_parts_then_move_moves_each_with_the_holder() -> None:
    sol, _ = solved(GRIPPER + "GRASP / G, A, B\nMOVE / G, PARLEL, PALM OF G, -50\nRELEASE / G, A\n"
                    "MOVE / G, PARLEL, PALM OF G, 20\n")
    assert len(sol.situations) == 5
    for body, x in (("G", 0.0), ("A", 0.0), ("B", 30.0)):
        np.testing.assert_allclose(sol.pose(body, 2)[:3, 3], (x, 0.0, 50.0), atol=1e-9)
        assert sol.dof(body, 2) == 0
    # after RELEASE / G, A only B goes on with G
    np.testing.assert_allclose(sol.pose("A", 4)[:3, 3], (0.0, 0.0, 50.0), atol=1e-9)
    np.testing.assert_allclose(sol.pose("B", 4)[:3, 3], (30.0, 0.0, 30.0), atol=1e-9)
    np.testing.assert_allclose(sol.pose("G", 4)[:3, 3], (0.0, 0.0, 30.0), atol=1e-9)


def test_one_grasp_of_two_parts_is_two_grasps_in_two_statements() -> None:
    one, _ = solved(GRIPPER + "GRASP / G, A, B\nMOVE / G\nFIX / G\n")
    two, _ = solved(GRIPPER + "GRASP / G, A\nGRASP / G, B\nMOVE / G\nFIX / G\n")
    for body in ("G", "A", "B"):
        np.testing.assert_allclose(one.pose(body, 1), two.pose(body, 2), atol=1e-12)


RACK = """\
BASE = BODY/
  TOP  = FACE/ 0,0,0, 0,0,1
  BACK = FACE/ 0,0,0, 0,1,0
  LEFT = FACE/ 0,0,0, 1,0,0
TERBOD
PLATE = BODY/
  BOT   = FACE/ 0,0,0, 0,0,-1
  REAR  = FACE/ 0,0,0, 0,-1,0
  LSIDE = FACE/ 0,0,0, -1,0,0
  RSIDE = FACE/ 5,0,0, 1,0,0
TERBOD
FIX / BASE
AGAINST / BOT OF PLATE, TOP OF BASE
AGAINST / REAR OF PLATE, BACK OF BASE
AGAINST / LSIDE OF PLATE, LEFT OF BASE
"""


def test_a_rack_of_twenty_copies_each_at_its_offset() -> None:
    # PLATE_k stands on the base, against the back, GAP mm to the right of PLATE_(k-1)
    lines = ["GAP = AMOUNT/ 2.5"]
    prev = "PLATE"
    for k in range(1, 21):
        lines += [f"PLATE{k} = COPY/ PLATE", f"AGAINST / BOT OF PLATE{k}, TOP OF BASE",
                  f"AGAINST / REAR OF PLATE{k}, BACK OF BASE",
                  f"AGAINST / LSIDE OF PLATE{k}, RSIDE OF {prev}, OFFSET, GAP"]
        prev = f"PLATE{k}"
    sol, s = solved(RACK + "\n".join(lines) + "\n")
    model = s.model  # type: ignore[attr-defined]
    assert len(model.bodies) == 22
    frames = {id(b.features["BOT"].feature2body) for name, b in model.bodies.items() if name.startswith("PLATE")}
    assert len(frames) == 1                        # the copies share their source's frames
    for k in range(21):
        name = "PLATE" if k == 0 else f"PLATE{k}"
        assert sol.dof(name, 0) == 0
        np.testing.assert_allclose(sol.pose(name, 0), np.eye(4) + np.pad([[0, 0, 0, 7.5 * k]], ((0, 3), (0, 0))),
                                   atol=1e-9, err_msg=name)


def test_offsets_between_faces_with_known_amounts() -> None:
    sol, _ = solved("G = AMOUNT/ 5\n" + RACK.replace("AGAINST / BOT OF PLATE, TOP OF BASE",
                                                    "AGAINST / BOT OF PLATE, TOP OF BASE, OFFSET, 2*G")
                    + "P2 = COPY/ PLATE\nCOPLANAR / LSIDE OF P2, LSIDE OF PLATE, OFFSET, 3\n"
                      "AGAINST / BOT OF P2, TOP OF BASE\nAGAINST / REAR OF P2, BACK OF BASE, OFFSET, -G\n"
                      "MOVE / P2, PARLEL, BOT OF P2, -0.5*G + 1\nTWIST / P2, BOT OF P2, 45*G - 135\n")
    np.testing.assert_allclose(sol.pose("PLATE", 0)[:3, 3], (0, 0, 10), atol=1e-12)   # 10 above the top
    np.testing.assert_allclose(sol.pose("P2", 0)[:3, 3], (-3, -5, 0), atol=1e-12)     # 3 out along -x, 5 into the back
    np.testing.assert_allclose(sol.pose("P2", 1)[:3, 3], (-3, -5, 1.5), atol=1e-12)   # -1.5 along BOT's normal (-z)
    # 90 degrees about BOT's normal (down): seen from above, clockwise
    np.testing.assert_allclose(sol.pose("P2", 2)[:3, :3], [[0, 1, 0], [-1, 0, 0], [0, 0, 1]], atol=1e-12)


def test_unknown_amounts_nothing_fixes_are_free_and_counted_once() -> None:
    # (tests/solve/test_amounts.py: amounts the statements fix, and their conflicts)
    source = ("W = AMOUNT/\nV = AMOUNT/\n" + RACK + "P2 = COPY/ PLATE\n"
              "MOVE / P2, PARLEL, BOT OF P2, 3\nAGAINST / BOT OF P2, TOP OF BASE, OFFSET, 2*V - 1\n"
              "MOVE / P2, PARLEL, BOT OF P2, W\n")
    sol, _ = solved(source)
    assert {n: (a.dof, a.uses) for n, a in sol.amounts.items()} == {"W": (1, (21,)), "V": (1, (20,))}
    # P2 in S1: on the plane 2V - 1 above the top (3 dof), and V moves it off: one more
    f = sol.placement("P2", 1).freedom
    assert f.dof == 4 and "V" in f.amounts
    # an unknown amount declared but not used is no obstacle
    solved("W = AMOUNT/\n" + RACK)


def test_a_consistent_program_within_a_toler_solves_as_without_it() -> None:
    # (tests/solve/test_tolerance.py: what the tolerance accepts)
    plain, _ = solved(RACK)
    s = solve_source("TOLER/ 0.01, 0.1\n" + RACK, "p.rapt")
    assert list(s.diagnostics) == []
    assert s.solution is not None and s.model is not None and s.model.tolerance is not None
    for body in ("BASE", "PLATE"):
        np.testing.assert_array_equal(s.solution.pose(body, 0), plain.pose(body, 0))
        assert s.solution.dof(body, 0) == plain.dof(body, 0)
