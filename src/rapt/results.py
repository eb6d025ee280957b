"""What the pipeline's entry points return: `Checked` (check_source) and `Solved`
(solve_source). Beneath the outputs (rapt.export, the view, the robot program) that read
them, above every stage whose results they hold; `rapt.pipeline` makes them."""
from __future__ import annotations

from dataclasses import field

from rapt.diagnostics import Diagnostics
from rapt.model import Model
from rapt.records import record
from rapt.solve.result import Solution
from rapt.syntax.ast import Program

__all__ = ["Checked", "Solved"]


@record
class Checked:
    """A checked program: its diagnostics, the tree (unless the check streamed it), the model
    (None while any error stands) and the seconds spent (parse_s, check_s)."""

    diagnostics: Diagnostics
    program: Program | None
    model: Model | None
    timing: dict[str, float] = field(default_factory=dict)


@record
class Solved:
    """A solved program: its diagnostics, the model, the solution (None when there are errors)
    and the seconds spent (parse_s, check_s, solve_s, total_s)."""

    diagnostics: Diagnostics
    model: Model | None
    solution: Solution | None
    timing: dict[str, float] = field(default_factory=dict)
