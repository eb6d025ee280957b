"""`rapt solve --format json`: the object LANGUAGE.md specifies, plus added keys.

Added: per body "method" (symbolic, numeric, unresolved); top level "timing" (seconds),
"residue", "branches", "branch", "branches_complete", "assembly_modes", "actions", "amounts" and "robots",
each present in every output (docs/language.md says what each holds); per robot
"ros_joints", "start_deg", and per situation "motion" and "flange_pose".
"""
from __future__ import annotations

import json
import json.encoder
import math
from typing import TYPE_CHECKING, Any, Sequence

import numpy as np

if TYPE_CHECKING:
    from rapt.results import Solved
    from rapt.solve.result import Solution


def pose_row(row: list[float]) -> list[float]:
    """One row of a pose, each entry rounded to 12 decimals (and -0.0 written 0.0).

    A whole number is its own rounding: the test for one is much cheaper than round()."""
    return [(v or 0.0) if v.is_integer() else (0.0 if (r := round(v, 12)) == 0 else r) for v in row]


def pose_list(P: np.ndarray) -> list[list[float]]:
    """The pose's rows, as `pose_row` writes each."""
    return [pose_row(row) for row in P.tolist()]


def to_dict(solved: "Solved") -> dict[str, Any]:
    """The output as plain values."""
    sol = solved.solution
    situations: list[dict[str, Any]] = []
    if sol is not None and not solved.diagnostics.has_errors:
        for s in sol.situations:
            bodies = {}
            for name, p in s.bodies.items():
                bodies[name] = {
                    "dof": p.dof,
                    "pose": pose_list(p.pose),
                    "freedom": p.freedom.describe(),
                    "method": p.method.value,
                }
            situations.append({"index": s.index, "name": s.name, "bodies": bodies})
    return {"situations": situations, **_after_situations(solved)}


def _after_situations(solved: "Solved") -> dict[str, Any]:
    """The keys that follow "situations", in their order: every one present in every output,
    empty (or 0, null, false) where there is nothing to say, errors included.

    "amounts": a known amount is its value, dof 0; an unknown one used by statements as
    solved (rapt.solve.coupled: its value, dof 0 where the statements fix it, 1 where it is
    free); one no statement uses is determined by nothing: dof 1, the representative 0."""
    sol = solved.solution if not solved.diagnostics.has_errors else None
    return {
        "diagnostics": [d.to_json() for d in solved.diagnostics.sorted()],
        "timing": {k: solved.timing.get(k, 0.0) for k in ("parse_s", "check_s", "solve_s", "total_s")},
        "residue": [] if sol is None else list(sol.residue),
        "branches": 0 if sol is None else sol.branches,
        "branch": None if sol is None else sol.branch,
        "branches_complete": False if sol is None else sol.branches_complete,
        "assembly_modes": False if sol is None else sol.assembly_modes,
        "actions": [] if sol is None else [
            {"line": a.line, "kind": a.kind, "body": a.body, "amount": a.amount, "unit": a.unit}
            for a in sol.actions],
        "amounts": {} if sol is None or solved.model is None else {
            name: ({"value": sol.amounts[name].value, "dof": sol.amounts[name].dof} if name in sol.amounts else
                   {"value": 0.0 if a.value is None else a.value, "dof": 0 if a.value is not None else 1})
            for name, a in solved.model.amounts.items()},
        "robots": {} if sol is None else robots_dict(sol),
    }


def robots_dict(sol: "Solution") -> dict[str, Any]:
    """The "robots" object: per robot its model, joint names and a step per situation, angles
    in degrees (lengths of prismatic joints in mm), rounded as poses are."""
    out: dict[str, Any] = {}
    for name, r in sol.robots.items():
        def deg(q: Sequence[float]) -> list[float]:
            return pose_row([v if p else math.degrees(v) for v, p in zip(q, r.prismatic)])

        out[name] = {
            "model": r.model,
            "joints": list(r.joints),
            "ros_joints": list(r.ros_joints),
            "start_deg": deg(r.start),
            "situations": [{
                "index": st.index,
                "joints_deg": deg(st.joints),
                "configuration": st.configuration,
                "solutions": [deg(q) for q in st.solutions],
                "solutions_complete": st.complete,
                "limit_margin_deg": pose_row([math.degrees(st.limit_margin)])[0],
                "motion": "movel" if st.straight else "movej",
                "flange_pose": pose_list(st.flange2base),
            } for st in r.steps],
        }
    return out


def to_json_text(solved: "Solved") -> str:
    """Indented by one space a level, every list of plain values (a pose row, say) on one
    line. Written here rather than by json.dumps(indent=...), whose indenting encoder is
    pure Python: on 100000 bodies that took longer than the solve.

    The same text as `_emit(to_dict(solved))` (tested), but the situations, nearly all of
    the output, are written straight from the placements: no dictionary per body, and a
    pose row that occurs again (an axis row of a rotation, the last row) is formatted once."""
    out: list[str] = ['{\n "situations": ']
    _situations(solved, out)
    for key, item in _after_situations(solved).items():
        out.append(",\n " + _encode_str(key) + ": ")
        _emit(item, 1, out)
    out.append("\n}")
    return "".join(out)


_ROWS_KEPT = 4096  # formatted rows and strings remembered for reuse: a bound on each memo


def _situations(solved: "Solved", out: list[str]) -> None:
    """The "situations" list at level 1, as `_emit` writes what `to_dict` gives."""
    sol = solved.solution
    if sol is None or solved.diagnostics.has_errors or not sol.situations:
        out.append("[]")
        return
    rows: dict[tuple[float, ...], str] = {}
    texts: dict[str, str] = {}  # freedom or method -> its JSON string
    put = out.append
    for k, s in enumerate(sol.situations):
        put("[\n  {" if k == 0 else ",\n  {")
        put(f"\n   \"index\": {_scalar(s.index)},\n   \"name\": {_scalar(s.name)},\n   \"bodies\": ")
        if not s.bodies:
            put("{}\n  }")
            continue
        sep = "{\n    "
        for name, p in s.bodies.items():
            r0, r1, r2, r3 = (_row(row, rows) for row in p.pose.tolist())
            words = p.freedom.describe()
            freedom = texts.get(words)
            if freedom is None:
                freedom = _encode_str(words)
                if len(texts) < _ROWS_KEPT:
                    texts[words] = freedom
            method = texts.get(p.method.value)
            if method is None:
                method = texts[p.method.value] = _encode_str(p.method.value)
            put(f"{sep}{_encode_str(name)}: {{\n     \"dof\": {p.dof!r},\n     \"pose\": [\n      {r0},\n      {r1},"
                f"\n      {r2},\n      {r3}\n     ],\n     \"freedom\": {freedom},\n     \"method\": {method}\n    }}")
            sep = ",\n    "
        put("\n   }\n  }")
    put("\n ]")


def _row(row: list[float], memo: dict[tuple[float, ...], str]) -> str:
    """A pose row's text, remembered by value (the memo's size is bounded)."""
    key = tuple(row)
    text = memo.get(key)
    if text is None:
        text = _flat(pose_row(row))
        assert text is not None
        if len(memo) < _ROWS_KEPT:
            memo[key] = text
    return text


_encode_str = json.encoder.encode_basestring_ascii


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


def _flat(v: Sequence[object]) -> str | None:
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
