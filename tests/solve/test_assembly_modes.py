"""Assembly modes: a closed loop that keeps freedom reports the configurations it takes at
the input found as branches (rapt.solve.numeric.modes). Checked against the oracle and
against the four-bar's two configurations written in closed form."""
from __future__ import annotations

import numpy as np

from rapt import SolveOptions, solve_source
from rapt.export.json_format import to_dict
from rapt.export.text_format import to_text
from tests.solve.test_enumeration import TRIANGLE, linkage
from tests.support import oracle

# a Grashof crank-rocker, drawn assembled: ground pins (0, 0) and (40, 0), crank 10 to
# (6, 8), coupler to (36, 28), rocker back to (40, 0)
CRANK_ROCKER = [("G", "A", 0, 0), ("A", "B", 6, 8), ("B", "C", 36, 28), ("G", "C", 40, 0)]


def _solve(source: str, **opts: object):  # type: ignore[no-untyped-def]
    solved = solve_source(source, "<test>", SolveOptions(**opts))  # type: ignore[arg-type]
    assert not solved.diagnostics.has_errors, [d.message for d in solved.diagnostics]
    return solved


def _world(pose: np.ndarray, x: float, y: float) -> np.ndarray:
    return (pose @ np.array([x, y, 0.0, 1.0]))[:2]


def test_a_crank_rocker_has_two_assembly_modes_each_moving_and_each_shown() -> None:
    src = linkage(CRANK_ROCKER)
    first = _solve(src)
    sol = first.solution
    assert (sol.branches, sol.branches_complete, sol.assembly_modes) == (2, True, True)
    shown = []
    for k in range(2):
        s = _solve(src, branch=k)
        oracle.assert_all_hold(s.model, {(b, p.index): q.pose for p in s.solution.situations
                                         for b, q in p.bodies.items()}, tol=1e-9)
        for body in "ABC":
            assert s.solution.dof(body, 0) == 1, (k, body)
            assert set(s.solution.placement(body, 0).freedom.shared_with) == set("ABC") - {body}
        shown.append(s.solution)
    a0, a1 = (x.pose("A", 0) for x in shown)
    assert np.allclose(a0, a1, atol=1e-9)            # the input (the crank) is where it was found
    # the coupler's far pin: drawn at (36, 28) in mode 0; in the other mode it is the
    # mirror image of that point in the line from the crank pin (6, 8) to the rocker's
    # ground pin (40, 0) (both circles, about the coupler's and the rocker's pins, meet there)
    p0 = _world(shown[0].pose("B", 0), 36, 28)
    p1 = _world(shown[1].pose("B", 0), 36, 28)
    assert np.allclose(p0, [36, 28], atol=1e-7)
    a, b = np.array([6.0, 8.0]), np.array([40.0, 0.0])
    u = (b - a) / np.linalg.norm(b - a)
    d = p0 - a
    mirror = a + 2 * np.dot(d, u) * u - d
    assert np.allclose(p1, mirror, atol=1e-7)


def test_the_modes_are_said_in_the_text_and_the_json() -> None:
    solved = _solve(linkage(CRANK_ROCKER))
    assert "2 branches (assembly modes of the loops that still move" in to_text(solved)
    data = to_dict(solved)
    assert data["assembly_modes"] is True and data["branches"] == 2 and data["branches_complete"] is True


def test_a_rigid_loop_s_branches_are_discrete_solutions_not_modes() -> None:
    sol = _solve(linkage(TRIANGLE)).solution
    assert sol.branches == 2 and not sol.assembly_modes
