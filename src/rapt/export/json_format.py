"""`rapt solve --format json`: the object LANGUAGE.md specifies, plus added keys.

Added: per body "method" (symbolic, numeric, unresolved) and "twists"; top level
"timing" (seconds), "residue", "branches" and "branch".
"""
from __future__ import annotations

import json
import re
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from rapt.pipeline import Solved


def _clean(x: float) -> float:
    r = round(float(x), 12)
    return 0.0 if r == 0 else r


def pose_list(P: np.ndarray) -> list[list[float]]:
    return [[_clean(v) for v in row] for row in P]


def to_dict(solved: "Solved") -> dict[str, Any]:
    sol = solved.solution
    situations: list[dict[str, Any]] = []
    if sol is not None and not solved.diagnostics.has_errors:
        for s in sol.situations:
            bodies = {}
            for name, p in s.bodies.items():
                bodies[name] = {
                    "dof": p.dof,
                    "pose": pose_list(p.pose),
                    "freedom": p.freedom,
                    "method": p.method.value,
                }
            situations.append({"index": s.index, "name": s.name, "bodies": bodies})
    out: dict[str, Any] = {
        "situations": situations,
        "diagnostics": [d.to_json() for d in solved.diagnostics.sorted()],
        "timing": {k: solved.timing.get(k, 0.0) for k in ("parse_s", "check_s", "solve_s", "total_s")},
    }
    if sol is not None:
        out["residue"] = list(sol.residue)
        out["branches"] = sol.branches
        out["branch"] = sol.branch
    return out


_FLAT_LIST = re.compile(r"\[\n\s*([^\[\]{}]*?)\n\s*\]")


def to_json_text(solved: "Solved") -> str:
    """Indented, with every list of plain values (a pose row, say) on one line."""
    text = json.dumps(to_dict(solved), indent=1)
    return _FLAT_LIST.sub(lambda m: "[" + re.sub(r",\n\s*", ", ", m.group(1)) + "]", text)
