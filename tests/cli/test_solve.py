"""`rapt solve` in-process: formats, exit statuses, the JSON contract."""
from __future__ import annotations

import io
import json
from pathlib import Path

import numpy as np

from rapt.cli import main

ROOT = Path(__file__).resolve().parents[2]
PEG = ROOT / "examples" / "peg_in_hole.rapt"


def run(*argv: str) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    code = main(list(argv), stdout=out, stderr=err)
    return code, out.getvalue(), err.getvalue()


def test_solve_json_keys_and_meanings():
    code, out, _ = run("solve", str(PEG), "--format", "json")
    assert code == 0
    doc = json.loads(out)
    assert set(doc) >= {"situations", "diagnostics", "timing"}
    assert set(doc["timing"]) == {"parse_s", "check_s", "solve_s", "total_s"}
    assert all(v >= 0 for v in doc["timing"].values())
    assert doc["timing"]["total_s"] >= doc["timing"]["solve_s"]
    s0 = doc["situations"][0]
    assert s0["index"] == 0 and s0["name"] == "ABOVE"
    table = s0["bodies"]["TABLE"]
    assert table["dof"] == 0
    np.testing.assert_allclose(table["pose"], np.eye(4), atol=1e-12)
    peg = doc["situations"][1]["bodies"]["PEG"]
    assert peg["dof"] == 1 and peg["method"] == "symbolic"
    assert "rotation" in peg["freedom"]
    np.testing.assert_allclose(np.array(peg["pose"])[:3, 3], [50, 50, 0], atol=1e-9)


def test_solve_text_has_a_table_per_situation():
    code, out, _ = run("solve", str(PEG))
    assert code == 0
    assert "situation 0 (ABOVE)" in out and "situation 1 (SEATED)" in out
    assert "PEG" in out and "free: rotation" in out


def test_explain_names_statements():
    code, out, _ = run("solve", str(PEG), "--explain", "PEG")
    assert code == 0
    assert "derivations:" in out
    assert "FITS / SHANK OF PEG, BORE OF TABLE" in out


def test_errors_exit_1_with_json_diagnostics(tmp_path):
    bad = tmp_path / "bad.rapt"
    bad.write_text("FIX / NOBODY\n")
    code, out, _ = run("solve", str(bad), "--format", "json")
    assert code == 1
    doc = json.loads(out)
    assert doc["situations"] == []
    assert doc["diagnostics"][0]["code"] == "unknown-body"
    assert doc["diagnostics"][0]["line"] == 1


def test_inconsistent_exits_1_and_names_lines(tmp_path):
    src = PEG.read_text().replace("FINI", "AGAINST / CAP OF PEG, TOP OF TABLE\nFINI")
    f = tmp_path / "conflict.rapt"
    f.write_text(src)
    code, _, err = run("solve", str(f))
    assert code == 1
    assert "[inconsistent]" in err


def test_usage_errors_exit_2(tmp_path):
    assert run()[0] == 2
    assert run("solve")[0] == 2
    assert run("solve", str(tmp_path / "missing.rapt"))[0] == 2
    assert run("solve", str(PEG), "--format", "xml")[0] == 2


def test_branch_picks_another_discrete_solution_and_bad_branch_is_a_usage_error():
    wall = ROOT / "examples" / "pin_against_wall.rapt"
    code0, out0, _ = run("solve", str(wall), "--format", "json")
    code1, out1, _ = run("solve", str(wall), "--format", "json", "--branch", "1")
    assert code0 == code1 == 0
    d0, d1 = json.loads(out0), json.loads(out1)
    assert d0["branches"] == d1["branches"] == 2 and (d0["branch"], d1["branch"]) == (0, 1)
    p0 = np.array(d0["situations"][0]["bodies"]["BLOCK"]["pose"])
    p1 = np.array(d1["situations"][0]["bodies"]["BLOCK"]["pose"])
    assert not np.allclose(p0, p1)
    assert run("solve", str(wall), "--branch", "5")[0] == 2
