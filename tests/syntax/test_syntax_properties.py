"""Property tests: random valid programs (the version 2 statements among them: TOLER/,
AMOUNT/, uses of amounts, OFFSET, GRASP and RELEASE of several parts, COPY/), written in
random styles, parse and check clean; printing a parsed program and parsing it again gives the same AST;
every name's and number's span points at its text in the original source.
"""
from __future__ import annotations

import math
from dataclasses import dataclass, fields, is_dataclass

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from rapt.diagnostics import Diagnostics
from rapt.model.build import build_model
from rapt.relations import RELATIONS as RELATION_SPECS
from rapt.vocabulary import FeatureKind, RelationKind
from rapt.syntax import ast as A
from rapt.syntax import parse, print_program, strip_positions
from rapt.syntax.lexer import RESERVED

SETTINGS = settings(max_examples=100, deadline=None, suppress_health_check=[HealthCheck.too_slow])

KEYWORDISH = ["SHAFT", "HOLE", "FACE", "EDGE", "VERTEX", "POINT", "VECTOR", "BODY", "AGAINST",
              "FITS", "COPLANAR", "COAXIAL", "FIX", "MOVE", "TWIST", "GRASP", "RELEASE", "SITU", "TOLER",
              "AMOUNT", "COPY", "OFFSET"]
names = st.one_of(
    st.sampled_from(KEYWORDISH),
    st.from_regex(r"[A-Za-z][A-Za-z0-9_]{0,6}", fullmatch=True),
).filter(lambda s: s.upper() not in RESERVED and not (s.upper()[0] == "S" and s[1:].isdigit()))

coords = st.one_of(
    st.integers(-1000, 1000).map(float),
    st.floats(-1e4, 1e4, allow_nan=False, allow_infinity=False),
)
triples = st.tuples(coords, coords, coords)
directions = triples.filter(lambda v: math.hypot(*v) > 1e-3)
radii = st.sampled_from([2.5, 5.0, 10.0])
positive = st.floats(1e-6, 1e3, allow_nan=False, allow_infinity=False)


def _num(v: float) -> str:
    return A.format_number(v)


def _parallel(a: tuple[float, ...], b: tuple[float, ...]) -> bool:
    cx = a[1] * b[2] - a[2] * b[1]
    cy = a[2] * b[0] - a[0] * b[2]
    cz = a[0] * b[1] - a[1] * b[0]
    return math.hypot(cx, cy, cz) <= 1e-3 * math.hypot(*a) * math.hypot(*b)


@dataclass
class Gen:
    """A generated program: statements as token lists, plus what the model must hold."""

    statements: list[list[str]]
    bodies: int
    relations: int
    actions: int
    amounts: int = 0
    toler: bool = False


@st.composite
def programs(draw: st.DrawFn) -> Gen:
    top = draw(st.lists(names, min_size=1, max_size=11, unique_by=str.upper))
    n_geom = draw(st.integers(0, min(3, len(top) - 1)))
    n_amount = draw(st.integers(0, min(2, len(top) - 1 - n_geom)))
    geom_names, amount_names = top[:n_geom], top[n_geom:n_geom + n_amount]
    body_names = top[n_geom + n_amount:]
    stmts: list[list[str]] = []
    toler = draw(st.sampled_from(["none", "first", "after the bodies"]))
    toler_stmt = ["TOLER", "/", _num(draw(positive))] + ([",", _num(draw(positive))] if draw(st.booleans()) else [])
    if toler == "first":
        stmts.append(toler_stmt)
    for a in amount_names:
        stmts.append([a, "=", "AMOUNT", "/"] + ([_num(draw(coords))] if draw(st.booleans()) else []))

    def amount() -> list[str]:
        """A plain number or a use of an amount, as tokens."""
        if not amount_names or draw(st.booleans()):
            return [_num(draw(coords))]
        w = draw(st.sampled_from(amount_names))
        c = draw(coords)
        return draw(st.sampled_from([
            [w], ["-", w], [_num(draw(coords)), "*", w], [_num(draw(coords)), "*", w, "+", _num(abs(c))],
            [_num(draw(coords)), "*", w, "-", _num(abs(c))], [w, ("-" if c < 0 else "+") + _num(abs(c))]]))
    geom: dict[str, tuple[float, float, float]] = {}
    for g in geom_names:
        kind = draw(st.sampled_from(["POINT", "VECTOR"]))
        v = draw(directions)
        geom[g.upper()] = v
        stmts.append([g, "=", kind, "/", *_triple(v)])

    def vec(direction: bool) -> tuple[list[str], tuple[float, float, float]]:
        usable = [n for n in geom_names if not direction or math.hypot(*geom[n.upper()]) > 1e-3]
        if usable and draw(st.booleans()):
            n = draw(st.sampled_from(usable))
            return [n], geom[n.upper()]
        v = draw(directions if direction else triples)
        return _triple(v), v

    feats: list[tuple[str, str, FeatureKind, float | None]] = []   # (body, feature, kind, radius)
    for i, b in enumerate(body_names):
        if i and draw(st.integers(0, 3)) == 0:   # a copy of a body declared before it
            source = draw(st.sampled_from(body_names[:i])).upper()
            stmts.append([b, "=", "COPY", "/", source])
            feats += [(b.upper(), f, kind, radius) for body, f, kind, radius in list(feats) if body == source]
            continue
        stmts.append([b, "=", "BODY", "/"])
        for f in draw(st.lists(names, max_size=4, unique_by=str.upper)):
            kind = draw(st.sampled_from(list(FeatureKind)))
            args, _ = vec(False)
            radius = None
            d: tuple[float, float, float] | None = None
            if kind is not FeatureKind.VERTEX:
                dt, d = vec(True)
                args += [","] + dt
                if kind in (FeatureKind.SHAFT, FeatureKind.HOLE):
                    radius = draw(radii)
                    args += [",", _num(radius)]
                if draw(st.booleans()):
                    r = draw(directions.filter(lambda r: not _parallel(r, d)))  # noqa: B023
                    args += [",", "REFDIR", ","] + _triple(r)
            stmts.append([f, "=", kind.value, "/"] + args)
            feats.append((b.upper(), f, kind, radius))
        stmts.append(["TERBOD"])

    if toler == "after the bodies":
        stmts.append(toler_stmt)
    n_rel = n_act = 0
    situ_names = draw(st.lists(names, max_size=3, unique_by=str.upper))
    named_current = False
    held: set[tuple[str, str]] = set()
    for _ in range(draw(st.integers(0, 8))):
        choice = draw(st.sampled_from(["relation", "fixbody", "move", "parlel", "twist", "grasp", "situ"]))
        if choice == "relation" and len({f[0] for f in feats}) >= 2:
            a = draw(st.sampled_from(feats))
            b = draw(st.sampled_from([f for f in feats if f[0] != a[0]]))
            kinds = [k for k, spec in RELATION_SPECS.items() if spec.accepts(a[2], b[2])
                     and (k is not RelationKind.FITS or a[3] == b[3])]
            if kinds:
                k = draw(st.sampled_from(kinds))
                offset: list[str] = []
                if k in (RelationKind.AGAINST, RelationKind.COPLANAR) and a[2] is b[2] is FeatureKind.FACE \
                        and draw(st.booleans()):
                    offset = [",", "OFFSET", ","] + amount()
                stmts.append([k.value, "/", a[1], "OF", a[0], ",", b[1], "OF", b[0]] + offset)
                n_rel += 1
        elif choice == "fixbody":
            stmts.append(["FIX", "/", draw(st.sampled_from(body_names))])
            n_rel += 1
        elif choice in ("move", "parlel", "twist"):
            body = draw(st.sampled_from(body_names)).upper()
            own = [f for f in feats if f[0] == body]
            if choice == "move" or not own:
                stmts.append(["MOVE", "/", body])
            else:
                f = draw(st.sampled_from(own))
                head = ["MOVE", "/", body, ",", "PARLEL"] if choice == "parlel" else ["TWIST", "/", body]
                tail = [",", *amount()] if draw(st.booleans()) else []
                stmts.append(head + [",", f[1], "OF", body] + tail)
            n_act += 1
            named_current = False
        elif choice == "grasp" and len(body_names) >= 2:
            if held and draw(st.booleans()):
                h, _ = draw(st.sampled_from(sorted(held)))
                mine = sorted(p for holder, p in held if holder == h)
                let_go = draw(st.lists(st.sampled_from(mine), min_size=1, max_size=3, unique=True))
                held.difference_update((h, p) for p in let_go)
                stmts.append(["RELEASE", "/", h] + [t for p in let_go for t in (",", p)])
            else:
                h, *others = draw(st.permutations([b.upper() for b in body_names]))
                parts: list[str] = []
                for p in others[:draw(st.integers(1, 3))]:
                    if (h, p) not in held and not _carries(held, p, h):
                        held.add((h, p))
                        parts.append(p)
                if not parts:
                    continue
                stmts.append(["GRASP", "/", h] + [t for p in parts for t in (",", p)])
            n_act += 1
            named_current = False
        elif choice == "situ" and situ_names and not named_current:
            stmts.append(["SITU", "/", situ_names.pop()])
            named_current = True
    return Gen(stmts, len(body_names), n_rel, n_act, len(amount_names), toler != "none")


def _carries(held: set[tuple[str, str]], carrier: str, target: str) -> bool:
    stack, seen = [carrier], {carrier}
    while stack:
        b = stack.pop()
        for h, p in held:
            if h == b and p not in seen:
                if p == target:
                    return True
                seen.add(p)
                stack.append(p)
    return False


def _triple(v: tuple[float, float, float]) -> list[str]:
    return [_num(v[0]), ",", _num(v[1]), ",", _num(v[2])]


@st.composite
def styled(draw: st.DrawFn, gen: Gen) -> str:
    """Write the program with random case, spacing, continuations and comments."""
    lines: list[str] = []
    for stmt in gen.statements:
        out = " " * draw(st.integers(0, 3))
        for i, tok in enumerate(stmt):
            if tok[0].isalpha():
                tok = draw(st.sampled_from([tok.upper(), tok.lower(), tok.title(), tok]))
            if i:
                prev = stmt[i - 1]
                word_pair = (prev[0].isalnum() or prev[0] in "+-.") and (tok[0].isalnum() or tok[0] in "+-.")
                if prev == "," and draw(st.integers(0, 5)) == 0:
                    comment = " $$ note" if draw(st.booleans()) else ""
                    out += " $" + comment + "\n" + " " * draw(st.integers(0, 4))
                else:
                    out += draw(st.sampled_from([" ", "  ", "\t"] if word_pair else ["", " ", "  "]))
            out += tok
        if draw(st.integers(0, 4)) == 0:
            out += "   $$ a comment"
        lines.append(out)
        if draw(st.integers(0, 6)) == 0:
            lines.append(draw(st.sampled_from(["", "$$ comment line", "   "])))
    if draw(st.booleans()):
        lines.append(draw(st.sampled_from(["FINI", "fini", "Fini  $$ end"])))
        lines.append(draw(st.sampled_from(["", "garbage ;;; @", "MOVE / NOTHING"])))
    return "\n".join(lines) + "\n"


@st.composite
def sources(draw: st.DrawFn) -> tuple[Gen, str]:
    gen = draw(programs())
    return gen, draw(styled(gen))


@SETTINGS
@given(sources())
def test_random_valid_programs_parse_and_check_clean(case: tuple[Gen, str]) -> None:
    gen, source = case
    diags = Diagnostics(source=source)
    program = parse(source, diags)
    assert [d.message for d in diags] == [], source
    model = build_model(program, diags)
    assert [d.message for d in diags] == [], source
    assert model is not None
    assert len(model.bodies) == gen.bodies
    assert len(model.relations) == gen.relations
    assert len(model.actions) == gen.actions
    assert len(model.situations) == gen.actions + 1
    assert len(model.amounts) == gen.amounts and (model.tolerance is not None) == gen.toler
    assert [a.situation for a in model.actions] == list(range(gen.actions))
    for r in model.relations:
        assert "$" not in r.text and r.text == r.text.strip()


@SETTINGS
@given(sources())
def test_print_then_parse_gives_the_same_ast(case: tuple[Gen, str]) -> None:
    _, source = case
    first = parse(source, Diagnostics())
    printed = print_program(first)
    diags = Diagnostics()
    second = parse(printed, diags)
    assert list(diags) == []
    assert strip_positions(second) == strip_positions(first)
    assert print_program(second) == printed


def _walk(node: object):  # type: ignore[no-untyped-def]
    yield node
    if isinstance(node, tuple):
        for n in node:
            yield from _walk(n)
    elif is_dataclass(node) and not isinstance(node, type):
        for f in fields(node):
            yield from _walk(getattr(node, f.name))


@SETTINGS
@given(sources())
def test_spans_point_at_the_original_text(case: tuple[Gen, str]) -> None:
    _, source = case
    lines = source.splitlines()
    program = parse(source, Diagnostics())
    for node in _walk(program):
        if isinstance(node, (A.Name, A.Number)):
            sp = node.span
            assert sp.line == sp.end_line
            text = lines[sp.line - 1][sp.column - 1:sp.end_column - 1]
            if isinstance(node, A.Name):
                assert text.upper() == node.text
            else:
                assert float(text) == node.value
        if isinstance(node, A.Use):   # on one line, from its first token to its last
            sp, name = node.span, node.amount.span
            assert sp.line == sp.end_line == name.line and sp.column <= name.column and name.end_column <= sp.end_column
            text = lines[sp.line - 1][sp.column - 1:sp.end_column - 1]
            assert text[0] in "+-.0123456789" or text.upper().startswith(node.amount.text)
            assert text[-1].isalnum() or text[-1] in "_."
        if isinstance(node, (A.RelationStmt, A.ActionStmt, A.FeatureDecl, A.GeometryDef, A.TolerStmt,
                             A.AmountDef, A.CopyDef)):
            head = lines[node.span.line - 1][node.span.column - 1:]
            assert head.upper().startswith(node.text.upper().split()[0])
