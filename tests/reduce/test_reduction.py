"""The reduction on small programs: rules fire, merges fold, conflicts name statements."""
from __future__ import annotations

import textwrap

import numpy as np
import pytest

from rapt.diagnostics import Code
from rapt.network.build import build_network
from rapt.pipeline import check_source, solve_source
from rapt.reduce import reduce_network

TABLE_PEG = """
TABLE = BODY/
  TOP  = FACE/ 0,0,0, 0,0,1
  BORE = HOLE/ 50,50,0, 0,0,1, 10
TERBOD
PEG = BODY/
  SHOULDER = FACE/ 0,0,0, 0,0,-1
  SHANK = SHAFT/ 0,0,0, 0,0,-1, 10
TERBOD
FIX / TABLE
"""


def _reduce(src: str, max_cycle: int = 4):
    checked = check_source(textwrap.dedent(src))
    assert checked.model is not None, [d.message for d in checked.diagnostics]
    net = build_network(checked.model)
    red = reduce_network(net, checked.diagnostics, max_cycle=max_cycle)
    return checked, net, red


def test_fix_body_merges_into_world():
    _, net, red = _reduce(TABLE_PEG)
    assert net.node_of[("TABLE", 0)] in red.absorbed
    assert red.counts["merge"] >= 1


def test_fits_and_against_solve_to_a_rotation():
    _, net, red = _reduce(TABLE_PEG + "FITS / SHANK OF PEG, BORE OF TABLE\nAGAINST / SHOULDER OF PEG, TOP OF TABLE\n")
    peg = net.node_of[("PEG", 0)]
    root, _ = red.root(peg)
    assert root == peg
    (link,) = [lk for lk in net.links.values() if peg in (lk.a, lk.b)]
    assert link.dim == 1
    assert red.counts["solution"] >= 1


def test_identity_links_fold_situations_of_a_body_that_stays_put():
    src = TABLE_PEG + "MOVE / PEG\nMOVE / PEG\n"
    _, net, red = _reduce(src)
    for s in range(3):
        assert red.root(net.node_of[("TABLE", s)])[0] == 0


def test_redundant_relation_is_a_warning_naming_it():
    src = TABLE_PEG + "FITS / SHANK OF PEG, BORE OF TABLE\nCOAXIAL / SHANK OF PEG, BORE OF TABLE\n"
    src = src.replace("COAXIAL / SHANK OF PEG, BORE OF TABLE", "FITS / SHANK OF PEG, BORE OF TABLE")
    checked, _, red = _reduce(src)
    warns = [d for d in checked.diagnostics.warnings if d.code is Code.REDUNDANT]
    assert len(warns) == 1
    assert warns[0].span is not None and warns[0].span.line == 12
    assert not checked.diagnostics.has_errors


def test_inconsistent_pair_names_both_statements():
    src = TABLE_PEG + "FITS / SHANK OF PEG, BORE OF TABLE\nCOAXIAL / SHANK OF PEG, BORE OF TABLE\n"
    checked, _, red = _reduce(src)
    errs = checked.diagnostics.errors
    assert len(errs) == 1 and errs[0].code is Code.INCONSISTENT
    assert "lines 11, 12" in errs[0].message
    assert red.conflicts


def test_chain_of_merges_is_linear_and_complete():
    n = 300
    lines = []
    for i in range(n):
        lines.append(f"B{i} = BODY/\n  BOT = FACE/ 0,0,0, 0,0,-1\n  TOP = FACE/ 0,0,10, 0,0,1\n"
                     f"  PIN = SHAFT/ 0,0,0, 0,0,-1, 5\n  BORE = HOLE/ 0,0,10, 0,0,1, 5\n"
                     f"  KEY = SHAFT/ 20,0,0, 0,0,-1, 2\n  SLOT = HOLE/ 20,0,10, 0,0,1, 2\nTERBOD")
    lines.append("FIX / B0")
    for i in range(1, n):
        lines.append(f"AGAINST / BOT OF B{i}, TOP OF B{i-1}")
        lines.append(f"FITS / PIN OF B{i}, BORE OF B{i-1}")
        lines.append(f"FITS / KEY OF B{i}, SLOT OF B{i-1}")
    solved = solve_source("\n".join(lines))
    assert not solved.diagnostics.has_errors, [d.message for d in solved.diagnostics]
    sol = solved.solution
    assert sol is not None and sol.complete
    for i in range(n):
        assert sol.dof(f"B{i}", 0) == 0
        np.testing.assert_allclose(sol.pose(f"B{i}", 0)[:3, 3], [0, 0, 10 * i], atol=1e-8)


@pytest.mark.parametrize("max_cycle", [0, 3, 4, 6])
def test_max_cycle_is_a_parameter(max_cycle):
    _, _, red = _reduce(TABLE_PEG + "FITS / SHANK OF PEG, BORE OF TABLE\n", max_cycle=max_cycle)
    assert not red.conflicts
