"""Pretty-printer: a `Program` back to canonical source text.

`parse(print_program(p))` gives `p` again up to positions (spans and texts).
"""
from __future__ import annotations

from rapt.relations import ACTIONS, RELATIONS
from rapt.vocabulary import ActionKind, RelationKind
from rapt.syntax import ast as A
from rapt.syntax.ast import format_number, format_use


def _vec(v: A.Vec) -> str:
    if isinstance(v, A.Name):
        return v.text
    return ", ".join(format_number(c) for c in v.values)


def _ref(r: A.FeatureRef) -> str:
    return f"{r.feature.text} OF {r.body.text}"


def _amount(a: A.Amount) -> str:
    return format_number(a.value) if isinstance(a, A.Number) else format_use(a)


def print_feature(f: A.FeatureDecl) -> str:
    args = [_vec(f.point)]
    if f.direction is not None:
        args.append(_vec(f.direction))
    if f.radius is not None:
        args.append(format_number(f.radius.value))
    if f.refdir is not None:
        args += ["REFDIR", _vec(f.refdir)]
    return f"{f.name.text} = {f.kind.value}/ {', '.join(args)}"


def _string(s: A.Str) -> str:
    return f"'{s.value}'"


def print_robot(s: A.RobotDecl) -> str:
    """`NAME = ROBOT/ ...` with TIP before START (the tree does not keep their order)."""
    args = [s.model.text if s.model is not None else _string(s.urdf) if s.urdf is not None else "''"]
    if s.tip is not None:
        args += ["TIP", _string(s.tip)]
    if s.start is not None:
        args += ["START", *(format_number(n.value) for n in s.start)]
    return f"{s.name.text} = ROBOT/ {', '.join(args)}"


def print_statement(s: A.Statement) -> str:
    """One statement (a BODY block takes several lines)."""
    if isinstance(s, A.GeometryDef):
        return f"{s.name.text} = {s.kind.value}/ {_vec(s.value)}"
    if isinstance(s, A.BodyDecl):
        lines = [f"{s.name.text} = BODY/"]
        lines += ["  " + print_feature(f) for f in s.features]
        lines.append("TERBOD")
        return "\n".join(lines)
    if isinstance(s, A.RelationStmt):
        word = RELATIONS[s.kind].keyword
        if s.kind is RelationKind.FIX_BODY:
            assert s.body is not None
            return f"{word} / {s.body.text}"
        assert s.a is not None and s.b is not None
        offset = "" if s.offset is None else f", OFFSET, {_amount(s.offset)}"
        return f"{word} / {_ref(s.a)}, {_ref(s.b)}{offset}"
    if isinstance(s, A.ActionStmt):
        spec = ACTIONS[s.kind]
        if not spec.moves:  # GRASP, RELEASE
            assert s.other is not None
            return f"{spec.keyword} / {', '.join(n.text for n in (s.body, *s.parts))}"
        if s.feature is None:
            return f"{spec.keyword} / {s.body.text}"
        parts = [s.body.text]
        if s.kind is ActionKind.MOVE_PARLEL:
            parts.append("PARLEL")
        parts.append(_ref(s.feature))
        if s.amount is not None:
            parts.append(_amount(s.amount))
        return f"{spec.keyword} / {', '.join(parts)}"
    if isinstance(s, A.SituStmt):
        return f"SITU / {s.name.text}"
    if isinstance(s, A.RobotDecl):
        return print_robot(s)
    if isinstance(s, A.ToolStmt):
        return f"TOOL / {s.robot.text}, {_ref(s.feature)}"
    if isinstance(s, A.TolerStmt):
        angle = "" if s.angle is None else f", {format_number(s.angle.value)}"
        return f"TOLER/ {format_number(s.length.value)}{angle}"
    if isinstance(s, A.AmountDef):
        value = "" if s.value is None else f" {format_number(s.value.value)}"
        return f"{s.name.text} = AMOUNT/{value}"
    if isinstance(s, A.CopyDef):
        return f"{s.name.text} = COPY/ {s.source.text}"
    raise AssertionError(f"not a statement: {s!r}")


def print_program(program: A.Program) -> str:
    """The whole program, one statement per line, FINI last if the source had it; the
    statements that did not parse (`A.Broken`) are left out."""
    lines = [print_statement(s) for s in program.statements if not isinstance(s, A.Broken)]
    if program.fini is not None:
        lines.append("FINI")
    return "\n".join(lines) + "\n" if lines else ""
