"""Every example and hand-made task against its hand-computed answer (tests/solve/known_answers.py)."""
from __future__ import annotations

import io
from pathlib import Path

import numpy as np
import pytest

from rapt.cli import main
from rapt.solve.coupled import substituted
from rapt.pipeline import solve_source
from tests.solve.known_answers import KNOWN_ANSWERS
from tests.support import oracle

ROOT = Path(__file__).resolve().parents[2]
CASES = sorted(KNOWN_ANSWERS)


def test_every_example_and_task_has_an_answer():
    files = {str(p.relative_to(ROOT)) for p in (ROOT / "examples").glob("*.rapt")}
    files |= {str(p.relative_to(ROOT)) for p in (ROOT / "tests" / "data" / "tasks").glob("*.rapt")}
    assert files <= set(KNOWN_ANSWERS), sorted(files - set(KNOWN_ANSWERS))


@pytest.mark.parametrize("path", CASES)
def test_known_answer(path):
    want = KNOWN_ANSWERS[path]
    source = (ROOT / path).read_text()
    out, err = io.StringIO(), io.StringIO()
    assert main(["solve", str(ROOT / path)], stdout=out, stderr=err) == want["exit"], err.getvalue()
    solved = solve_source(source, path)
    codes = {d.code.value for d in solved.diagnostics}
    for code in want.get("codes", ()):
        assert code in codes, (code, codes)
    if want["exit"] == 1:
        errs = [d for d in solved.diagnostics.errors]
        assert errs
        named: set[int] = set()
        for d in errs:
            if d.span is not None:
                named.add(d.span.line)
            named.update(s.line for _, s in d.notes if s is not None)
        missing = set(want.get("conflict_lines", ())) - named
        assert not missing, (missing, [d.message for d in errs])
        # deletion filtering: nothing beyond the minimal set is named
        if want.get("conflict_lines"):
            assert named == set(want["conflict_lines"]), (named, want["conflict_lines"])
        return
    sol = solved.solution
    assert sol is not None and sol.complete, sol.residue if sol else None
    poses = {(b, s.index): p.pose for s in sol.situations for b, p in s.bodies.items()}
    model = solved.model
    if sol.amounts:   # the unknown amounts at their solved values: one more unknown each, held by the oracle
        model = substituted(model, {name: a.value for name, a in sol.amounts.items()})
    oracle.assert_all_hold(model, poses, tol=1e-9)
    for (sit, body), dof in want["dof"].items():
        assert sol.dof(body, sit) == dof, (sit, body, sol.dof(body, sit), sol.placement(body, sit).freedom)
    for (sit, body), pose in want.get("poses", {}).items():
        if "branch_poses" in want and (sit, body) in want["branch_poses"]:
            continue
        np.testing.assert_allclose(sol.pose(body, sit), np.array(pose), atol=1e-7, err_msg=f"{body} in {sit}")
    for (sit, body), origin in want.get("origins", {}).items():
        np.testing.assert_allclose(sol.pose(body, sit)[:3, 3], origin, atol=1e-7, err_msg=f"{body} in {sit}")
    for (sit, body), options in want.get("branch_poses", {}).items():
        got = sol.pose(body, sit)
        assert any(np.allclose(got, np.array(p), atol=1e-6) for p in options), (body, sit, got)
    if "branches" in want:
        assert sol.branches == want["branches"]
