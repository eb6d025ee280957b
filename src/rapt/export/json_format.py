"""`rapt solve --format json`: the object LANGUAGE.md specifies, plus added keys.

Added: per body "method" (symbolic, numeric, unresolved) and "twists"; top level
"timing" (seconds), "residue", "branches" and "branch".
"""
from __future__ import annotations

import json
import json.encoder
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from rapt.pipeline import Solved


def pose_list(P: np.ndarray) -> list[list[float]]:
    """The pose's rows, each entry rounded to 12 decimals (and -0.0 written 0.0)."""
    return [[0.0 if (r := round(v, 12)) == 0 else r for v in row] for row in P.tolist()]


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


def to_json_text(solved: "Solved") -> str:
    """Indented by one space a level, every list of plain values (a pose row, say) on one
    line. Written here rather than by json.dumps(indent=...), whose indenting encoder is
    pure Python: on 100000 bodies that took longer than the solve."""
    out: list[str] = []
    _emit(to_dict(solved), 0, out)
    return "".join(out)


_encode_str = json.encoder.encode_basestring_ascii  # type: ignore[attr-defined]


def _scalar(v: object) -> str:
    if isinstance(v, str):
        return _encode_str(v)
    if v is None:
        return "null"
    if v is True:
        return "true"
    if v is False:
        return "false"
    if isinstance(v, float):
        return json.dumps(v)  # repr, or NaN / Infinity as json writes them
    return repr(v)


def _emit(v: object, level: int, out: list[str]) -> None:
    if isinstance(v, dict):
        if not v:
            out.append("{}")
            return
        pad = "\n" + " " * (level + 1)
        out.append("{")
        first = True
        for key, item in v.items():
            out.append(pad if first else "," + pad)
            first = False
            out.append(_encode_str(str(key)))
            out.append(": ")
            _emit(item, level + 1, out)
        out.append("\n" + " " * level + "}")
    elif isinstance(v, (list, tuple)):
        flat = _flat(v)
        if flat is not None:
            out.append(flat)
        else:
            pad = "\n" + " " * (level + 1)
            out.append("[")
            for i, item in enumerate(v):
                out.append(pad if i == 0 else "," + pad)
                _emit(item, level + 1, out)
            out.append("\n" + " " * level + "]")
    else:
        out.append(_scalar(v))


def _flat(v: list[object] | tuple[object, ...]) -> str | None:
    """A list of plain values on one line; None if it holds a list or a dict."""
    parts = []
    for x in v:
        t = type(x)
        if t is float:
            parts.append(float.__repr__(x) if x - x == 0 else json.dumps(x))  # type: ignore[operator]
        elif t is dict or t is list or t is tuple:
            return None
        else:
            parts.append(_scalar(x))
    return "[" + ", ".join(parts) + "]"
