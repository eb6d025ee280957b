"""TOLER/ and --tolerance: an over-determined set within the tolerance is solved as a
least-squares best fit with a `misfit` warning; beyond it, the error as before, saying
which tolerance (tried) would accept it."""
from __future__ import annotations

import io
import re
from pathlib import Path

import numpy as np
import pytest

from rapt import SolveOptions, solve_source
from rapt.cli import main
from rapt.solve.check import statement_terms

FLANGE = Path(__file__).resolve().parents[1] / "data" / "tolerance" / "flange_rounded.rapt"


def _errors(solved) -> list[str]:  # type: ignore[no-untyped-def]
    return [d.message for d in solved.diagnostics.errors]


def _sum_of_squares(solved, poses) -> float:  # type: ignore[no-untyped-def]
    total = 0.0
    for t in statement_terms(solved.model):
        r = t.residual(poses)
        total += float(r @ r)
    return total


def test_the_rounded_flange_is_inconsistent_without_a_tolerance_and_says_which_one_accepts_it() -> None:
    src = FLANGE.read_text()
    plain = solve_source(src, str(FLANGE))
    (err,) = _errors(plain)
    assert "cannot all hold" in err and " mm " in err
    m = re.search(r"TOLER/ ([0-9.e-]+) \(or --tolerance \1\) would accept it", err)
    assert m, err
    # the tolerance it names does accept it
    accepted = solve_source(f"TOLER/ {m.group(1)}\n" + src, "f.rapt")
    assert _errors(accepted) == []
    assert "misfit" in [d.code.value for d in accepted.diagnostics.warnings]


def test_within_toler_the_flange_is_a_best_fit_with_a_misfit_warning() -> None:
    src = "TOLER/ 0.001\n" + FLANGE.read_text()
    solved = solve_source(src, "f.rapt")
    assert _errors(solved) == []
    misfit = [d for d in solved.diagnostics.warnings if d.code.value == "misfit"]
    assert len(misfit) == 1
    size = float(re.search(r"the largest misfit is ([0-9.e-]+) mm", misfit[0].message).group(1))  # type: ignore[union-attr]
    assert 0.0 < size <= 0.001
    sol = solved.solution
    assert sol is not None and sol.placement("FLANGE", 0).method.value == "numeric"
    assert sol.dof("FLANGE", 0) == 0
    # a least-squares minimum: no small motion of the flange lowers the sum of squares
    poses = {(b, s.index): p.pose for s in sol.situations for b, p in s.bodies.items()}
    best = _sum_of_squares(solved, poses)
    rng = np.random.default_rng(3)
    from rapt.algebra import transforms as tf
    for _ in range(20):
        xi = rng.normal(size=6) * np.r_[1e-5, 1e-5, 1e-5, 1e-7, 1e-7, 1e-7]
        moved = dict(poses)
        moved[("FLANGE", 0)] = tf.exp(xi) @ poses[("FLANGE", 0)]
        assert _sum_of_squares(solved, moved) >= best * (1 - 1e-9)


def test_the_command_line_tolerance_overrides_and_is_checked() -> None:
    out, err = io.StringIO(), io.StringIO()
    assert main(["solve", str(FLANGE), "--tolerance", "0.001"], stdout=out, stderr=err) == 0
    assert "[misfit]" in err.getvalue() and "FLANGE" in out.getvalue()
    for bad in ("0", "-1", "inf", "nan"):
        out, err = io.StringIO(), io.StringIO()
        assert main(["solve", str(FLANGE), "--tolerance", bad], stdout=out, stderr=err) == 2
        assert "--tolerance must be a length in mm greater than 0" in err.getvalue()
    # the option overrides TOLER/'s length: too tight to accept it
    solved = solve_source("TOLER/ 0.001\n" + FLANGE.read_text(), "f.rapt", SolveOptions(tolerance=1e-6))
    assert _errors(solved)


def test_beyond_the_tolerance_it_is_an_error_as_before() -> None:
    src = FLANGE.read_text().replace("HOLE2 = HOLE/ 0.000, 50.000", "HOLE2 = HOLE/ 0.000, 50.500")
    assert src != FLANGE.read_text()
    solved = solve_source("TOLER/ 0.001\n" + src, "f.rapt")
    (err,) = _errors(solved)
    assert "cannot all hold" in err


@pytest.mark.parametrize("radius, ok", [("4.0004", True), ("4.01", False)])
def test_fits_radii_within_toler_are_equal(radius: str, ok: bool) -> None:
    src = FLANGE.read_text().replace("0, 0, -1, 4\n  HOLE2", f"0, 0, -1, {radius}\n  HOLE2", 1)
    assert src != FLANGE.read_text()
    solved = solve_source("TOLER/ 0.001\n" + src, "f.rapt")
    codes = [d.code.value for d in solved.diagnostics.errors]
    assert ("radius-mismatch" not in codes) == ok
    assert "radius-mismatch" in [d.code.value for d in solve_source(src, "f.rapt").diagnostics.errors]


@pytest.mark.parametrize("toler", ["TOLER/ 1e300\n", "TOLER/ 1e300, 1e300\n", ""])
def test_a_tolerance_beyond_the_task_s_size_is_held_there(toler: str) -> None:
    options = SolveOptions(tolerance=1e300) if not toler else SolveOptions()
    solved = solve_source(toler + FLANGE.read_text(), "f.rapt", options)
    assert _errors(solved) == []
    assert "misfit" in [d.code.value for d in solved.diagnostics.warnings]
