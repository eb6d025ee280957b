"""Figures in conflict messages carry their units (mm, deg), and a half turn its hint."""
from __future__ import annotations

import math
from pathlib import Path

import pytest

from rapt import solve_source
from rapt.diagnostics.figures import violation_text

TASKS = Path(__file__).resolve().parents[1] / "data" / "tasks"


@pytest.mark.parametrize("task, figure", [
    ("inconsistent_pin_spacing", "violated by 1 mm "),
    ("inconsistent_drawer_return", "violated by 300 mm "),
    ("inconsistent_fits_wall", "violated by 90 deg "),
])
def test_a_conflict_gives_its_violation_with_its_unit(task: str, figure: str) -> None:
    path = TASKS / f"{task}.rapt"
    solved = solve_source(path.read_text(), str(path))
    (err,) = solved.diagnostics.errors
    assert err.code.value == "inconsistent" and figure in err.message, err.message
    assert "half turn" not in err.message


def test_a_half_turn_says_a_normal_may_be_written_the_wrong_way_round() -> None:
    src = ("TABLE = BODY/\n  TOP = FACE/ 0,0,0, 0,0,1\nTERBOD\nBLOCK = BODY/\n  BASE = FACE/ 0,0,0, 0,0,1\n"
           "TERBOD\nFIX / TABLE\nFIX / BLOCK\nAGAINST / BASE OF BLOCK, TOP OF TABLE\nFINI\n")
    (err,) = solve_source(src, "<half>").diagnostics.errors
    assert "violated by 180 deg, a half turn: an axis or normal may be written the wrong way round" in err.message
    assert [s.line for _, s in err.notes if s is not None] == [8, 9]


def test_violation_text_names_each_part_that_is_not_zero() -> None:
    assert violation_text(0.0, 0.0) == "0 mm"
    assert violation_text(2.0, 0.0) == "2 mm"
    assert violation_text(0.0, math.radians(30)) == "30 deg"
    assert violation_text(1.5, math.radians(45)) == "1.5 mm and 45 deg"
    assert violation_text(0.0, math.pi - 1e-6).endswith("wrong way round")
    assert not violation_text(0.0, math.radians(170)).endswith("wrong way round")


def test_a_numeric_conflict_gives_the_angle_off_in_degrees() -> None:
    # a roller fixed upright cannot lie against the bench: its axis is 90 deg off
    src = ("BENCH = BODY/\n  TOP = FACE/ 0, 0, 0,  0, 0, 1\nTERBOD\nROLLER = BODY/\n"
           "  BARREL = SHAFT/ 0, 0, 0,    0, 0, 1, 25\nTERBOD\nFIX / BENCH\nFIX / ROLLER\n"
           "AGAINST / BARREL OF ROLLER, TOP OF BENCH\nFINI\n")
    (err,) = solve_source(src, "<roller>").diagnostics.errors
    assert err.code.value == "inconsistent" and "least violation 90 deg at line 9" in err.message, err.message
