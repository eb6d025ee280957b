"""What a user reads: every documented JSON key in every output, the amount of every
action (solved where it was unknown), the rotation of the identity as 0 deg, and
`branches_complete` only where the count is proved."""
from __future__ import annotations

import io
import json
from pathlib import Path

from rapt.cli import main

ROOT = Path(__file__).resolve().parents[2]
KEYS = ["situations", "diagnostics", "timing", "residue", "branches", "branch", "branches_complete", "assembly_modes",
        "actions", "amounts", "robots"]


def run(*argv: str) -> tuple[int, str, str]:
    out, err = io.StringIO(), io.StringIO()
    code = main(list(argv), stdout=out, stderr=err)
    return code, out.getvalue(), err.getvalue()


def test_every_key_is_present_on_success_and_on_errors(tmp_path: Path) -> None:
    code, out, _ = run("solve", str(ROOT / "examples" / "peg_in_hole.rapt"), "--format", "json")
    assert code == 0 and list(json.loads(out)) == KEYS
    bad = tmp_path / "bad.rapt"
    bad.write_text("B = BODY/\n F = FACE/ 0,0,0, 0,0,1\nTERBOD\nFITS / F OF B, G OF B\n")
    code, out, _ = run("solve", str(bad), "--format", "json")
    doc = json.loads(out)
    assert code == 1 and list(doc) == KEYS
    assert doc["situations"] == [] and doc["actions"] == [] and doc["amounts"] == {} and doc["robots"] == {}
    assert doc["branches"] == 0 and doc["branch"] is None and doc["branches_complete"] is False
    conflict = ROOT / "tests" / "data" / "tasks" / "inconsistent_pin_spacing.rapt"
    code, out, _ = run("solve", str(conflict), "--format", "json")
    assert code == 1 and list(json.loads(out)) == KEYS


def test_the_amount_of_every_action_solved_where_unknown() -> None:
    code, out, _ = run("solve", str(ROOT / "examples" / "drawer_slide.rapt"), "--format", "json")
    actions = json.loads(out)["actions"]
    assert [(a["kind"], a["body"], a["unit"]) for a in actions] == [("MOVE", "DRAWER", "mm")] * 2
    assert abs(actions[0]["amount"] - 300.0) < 1e-9      # as written
    assert abs(actions[1]["amount"] + 300.0) < 1e-9      # unknown, solved: pushed home
    code, text, _ = run("solve", str(ROOT / "examples" / "drawer_slide.rapt"))
    assert "-300 mm  (solved)" in text
    code, out, _ = run("solve", str(ROOT / "examples" / "knob_twist.rapt"), "--format", "json")
    twists = json.loads(out)["actions"]
    assert [a["unit"] for a in twists] == ["deg", "deg"] and abs(twists[0]["amount"] - 90.0) < 1e-9
    assert -180.0 < twists[1]["amount"] <= 180.0
    code, out, _ = run("solve", str(ROOT / "examples" / "gripper_insert.rapt"), "--format", "json")
    kinds = [(a["kind"], a["amount"] is None) for a in json.loads(out)["actions"]]
    assert ("GRASP", True) in kinds and ("RELEASE", True) in kinds and ("MOVE", True) in kinds


def test_the_identity_rotation_reads_0_deg() -> None:
    code, text, _ = run("solve", str(ROOT / "examples" / "block_in_corner.rapt"))
    assert code == 0 and " none" not in text and "0 deg" in text


def test_branches_complete_only_where_proved(tmp_path: Path) -> None:
    # a tree of cosets from the world: one solution, by the rules
    code, out, _ = run("solve", str(ROOT / "examples" / "peg_in_hole.rapt"), "--format", "json")
    assert json.loads(out)["branches_complete"] is True
    # a small group enumerated completely (the homotopy tracked every path): a proof
    code, out, _ = run("solve", str(ROOT / "examples" / "pin_against_wall.rapt"), "--format", "json")
    doc = json.loads(out)
    assert doc["branches"] == 2 and doc["branches_complete"] is True


def test_no_numeric_that_leaves_residue_exits_1_saying_so() -> None:
    code, _, err = run("solve", str(ROOT / "examples" / "cylinder_on_table.rapt"), "--no-numeric")
    assert code == 1 and "--no-numeric turned off" in err and "[unresolved]" in err
    code, out, _ = run("solve", str(ROOT / "examples" / "peg_in_hole.rapt"), "--no-numeric")
    assert code == 0 and "situation 0" in out
