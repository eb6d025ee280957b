"""What `rapt solve` loads for a program the symbolic rules place alone: not the numeric
back end, scipy or the robot and view packages (each costs start-up time every run:
scipy alone is more than the rest of rapt's imports). Run in a fresh interpreter."""
from __future__ import annotations

import subprocess
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]

SCRIPT = """
import io, sys
from rapt.cli import main
code = main(["solve", sys.argv[1], "--format", "json"], stdout=io.StringIO(), stderr=io.StringIO())
loaded = sorted(m for m in sys.modules if m.split(".")[0] in ("scipy", "yourdfpy", "plotly", "trimesh")
                or m.startswith(("rapt.solve.numeric", "rapt.robot", "rapt.view", "rapt.solve.amount_")))
print(code, " ".join(loaded))
"""


def _loaded(example: str) -> tuple[str, list[str]]:
    out = subprocess.run([sys.executable, "-c", SCRIPT, str(ROOT / "examples" / example)], capture_output=True,
                         text=True, check=True).stdout.split()
    return out[0], out[1:]


def test_a_symbolic_program_loads_neither_the_numeric_back_end_nor_scipy() -> None:
    assert _loaded("peg_in_hole.rapt") == ("0", [])


def test_a_program_with_an_unknown_amount_solved_by_the_rules_loads_what_it_needs() -> None:
    code, loaded = _loaded("gripper_jaws.rapt")
    assert code == "0" and not any(m.startswith(("rapt.robot", "rapt.view")) for m in loaded)
