"""`rapt solve --format text`: a readable table per situation."""
from __future__ import annotations

import math
from typing import TYPE_CHECKING

import numpy as np

from rapt.solve.result import Method

if TYPE_CHECKING:
    from rapt.results import Solved
    from rapt.solve.result import Solution


def _num(x: float) -> str:
    if abs(x) < 5e-10:
        x = 0.0
    return f"{x:.6g}"


def _rotation(R: np.ndarray) -> str:
    c = max(-1.0, min(1.0, (np.trace(R) - 1.0) / 2.0))
    angle = math.degrees(math.acos(c))
    if angle < 1e-9:
        return "0 deg"
    w = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    n = np.linalg.norm(w)
    if n < 1e-9:  # a half turn: the axis from the symmetric part
        M = (R + np.eye(3)) / 2.0
        w = M[:, int(np.argmax(np.diag(M)))]
        n = np.linalg.norm(w)
    axis = w / n
    return f"{_num(angle)} deg about ({', '.join(_num(a) for a in axis)})"


def robot_lines(sol: "Solution", index: int) -> list[str]:
    """Each robot's joints in situation `index`: a row of joint names over a row of values
    in degrees (a prismatic joint's, marked (mm), in mm), after a line with its configuration."""
    lines: list[str] = []
    for name, r in sol.robots.items():
        if index >= len(r.steps):
            continue
        st = r.steps[index]
        count = len(st.solutions)
        some = "" if st.complete else " found (the list may be incomplete)"
        lines.append(f"  robot {name} ({r.model}): {st.configuration}; {count} solution{'s' if count != 1 else ''}"
                     f"{some}; limit margin {_num(math.degrees(st.limit_margin))} deg"
                     f"{'; straight move' if st.straight else ''}")
        values = ["deg"]
        values += [_num(v) if p else _num(math.degrees(v)) for v, p in zip(st.joints, r.prismatic)]
        heads = ["joint"] + [f"{j} (mm)" if p else j for j, p in zip(r.joints, r.prismatic)]
        widths = [max(len(h), len(v)) for h, v in zip(heads, values)]
        lines.append("    " + "  ".join(f"{h:<{w}}" for h, w in zip(heads, widths)).rstrip())
        lines.append("    " + "  ".join(f"{v:<{w}}" for v, w in zip(values, widths)).rstrip())
    return lines


def _searched(sol: "Solution") -> bool:
    """Whether a numeric search placed some body (its count of solutions is then a lower
    bound unless a complete method found them)."""
    return any(p.method is Method.NUMERIC for s in sol.situations for p in s.bodies.values())


def to_text(solved: "Solved", *, explain: str | None = None) -> str:
    sol = solved.solution
    if sol is None or solved.diagnostics.has_errors:
        return ""
    lines: list[str] = []
    for s in sol.situations:
        lines.append(f"situation {s.index} ({s.name})")
        width = max([4] + [len(b) for b in s.bodies])
        lines.append(f"  {'body':<{width}}  dof  method      position                 rotation")
        for name, p in s.bodies.items():
            pos = "(" + ", ".join(_num(v) for v in p.pose[:3, 3]) + ")"
            lines.append(f"  {name:<{width}}  {p.dof:>3}  {p.method.value:<10}  {pos:<23}  {_rotation(p.pose[:3, :3])}")
            if p.method is Method.UNRESOLVED:
                lines.append(f"  {'':<{width}}       {p.freedom.describe()}")
            elif p.dof:
                lines.append(f"  {'':<{width}}       free: {p.freedom.describe()}")
        lines.extend(robot_lines(sol, s.index))
        lines.append("")
    moved = [a for a in sol.actions if a.amount is not None]
    if moved:
        lines.append("actions")
        width = max(len(a.text) for a in moved)
        for a in moved:
            assert a.amount is not None
            how = "" if a.given else "  (solved)"
            lines.append(f"  line {a.line:<4} {a.text:<{width}}  {_num(a.amount)} {a.unit}{how}")
        lines.append("")
    if sol.amounts:
        lines.append("amounts")
        width = max(len(name) for name in sol.amounts)
        for am in sol.amounts.values():
            if am.dof:
                lines.append(f"  {am.name:<{width}}  free (dof 1): nothing fixes it; shown at {_num(am.value)} {am.unit}")
            else:
                lines.append(f"  {am.name:<{width}}  {_num(am.value)} {am.unit}  (solved; fixed by lines "
                             f"{', '.join(str(x) for x in am.fixed_by) or '?'})")
        lines.append("")
    if sol.branches > 1:
        count = f"{sol.branches}" if sol.branches_complete else f"at least {sol.branches}"
        what = "branches (assembly modes of the loops that still move, or discrete solutions)" \
            if sol.assembly_modes else "discrete solutions"
        lines.append(f"{count} {what}; showing branch {sol.branch} (pick another with --branch K)")
    elif not sol.branches_complete and sol.complete and _searched(sol):
        lines.append("1 solution found by the numeric search; others are not excluded")
    if sol.residue:
        lines.append("not solved (residue):")
        lines.extend(f"  {r}" for r in sol.residue)
    amount = None if explain is None else sol.amounts.get(explain.upper())
    if amount is not None and solved.model is not None:
        statements = {r.span.line: r.text for r in solved.model.relations}
        statements.update((a.span.line, a.text) for a in solved.model.actions)
        lines.append("derivations:")
        if amount.dof:
            lines.append(f"  {amount.name}: free; no statement fixes it (shown at {_num(amount.value)} {amount.unit})")
        else:
            lines.append(f"  {amount.name} = {_num(amount.value)} {amount.unit}: the one value at which these "
                         f"statements hold together")
            lines.extend(f"    line {line}: {statements.get(line, '?')}" for line in amount.fixed_by)
        lines.append(f"  its uses: lines {', '.join(str(x) for x in amount.uses)}")
    elif explain is not None:
        lines.append("derivations:")
        for (body, sit), steps in sorted(sol.explanations.items(), key=lambda kv: (kv[0][1], kv[0][0])):
            lines.append(f"  {body} in situation {sit}:")
            lines.extend(f"    {t}" for t in steps)
    return "\n".join(lines).rstrip() + "\n"
