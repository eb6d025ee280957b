"""What the model builder produces from a clean program."""
from __future__ import annotations

import numpy as np

from rapt.diagnostics import Diagnostics
from rapt.model import ActionKind, FeatureKind, FeatureRef, Model, RelationKind
from rapt.model.build import build_model
from rapt.syntax import parse

SOURCE = """\
P1 = POINT/ 0, 0, 10
V1 = VECTOR/ 0, 0, 1
TABLE = BODY/
  TOP  = FACE/ 0,0,0, 0,0,1
  BORE = HOLE/ 50,50,0, 0,0,1, 10
TERBOD
PEG = BODY/
  BOT   = FACE/ P1, V1, REFDIR, 0,1,0
  SHANK = SHAFT/ 0,0,0, 0,0,-2, 10
  TIP   = VERTEX/ 0,0,-40
  RIM   = EDGE/ 0,0,0, 3,0,0
TERBOD
HAND = BODY/
TERBOD
fix / table
FITS / SHANK OF PEG, $
       BORE OF TABLE      $$ a comment
SITU / START
MOVE / PEG, PARLEL, SHANK OF PEG, -25
AGAINST / BOT OF PEG, TOP OF TABLE
TWIST / PEG, SHANK OF PEG
SITU / TURNED
GRASP / HAND, PEG
RELEASE / HAND, PEG
MOVE / HAND
"""


def build(source: str = SOURCE) -> Model:
    diags = Diagnostics(source=source)
    model = build_model(parse(source, diags), diags)
    assert list(diags) == []
    assert model is not None
    return model


def test_bodies_and_features_in_declaration_order() -> None:
    m = build()
    assert list(m.bodies) == ["TABLE", "PEG", "HAND"]
    peg = m.bodies["PEG"]
    assert list(peg.features) == ["BOT", "SHANK", "TIP", "RIM"]
    assert [f.kind for f in peg.features.values()] == [FeatureKind.FACE, FeatureKind.SHAFT,
                                                       FeatureKind.VERTEX, FeatureKind.EDGE]
    assert peg.features["SHANK"].radius == 10
    assert peg.features["BOT"].radius is None
    assert peg.features["SHANK"].body == "PEG"
    assert (peg.span.line, peg.span.column) == (7, 1)


def test_feature_frames() -> None:
    peg = build().bodies["PEG"]
    np.testing.assert_allclose(peg.features["BOT"].feature2body,
                               [[0, -1, 0, 0], [1, 0, 0, 0], [0, 0, 1, 10], [0, 0, 0, 1]], atol=1e-15)
    np.testing.assert_allclose(peg.features["SHANK"].feature2body,
                               [[1, 0, 0, 0], [0, -1, 0, 0], [0, 0, -1, 0], [0, 0, 0, 1]], atol=1e-15)
    np.testing.assert_allclose(peg.features["TIP"].feature2body[:3, :3], np.eye(3))
    np.testing.assert_allclose(peg.features["RIM"].feature2body[:3, :3],
                               [[0, 0, 1], [1, 0, 0], [0, 1, 0]], atol=1e-15)


def test_relations_and_their_situations() -> None:
    m = build()
    assert [(r.kind, r.situation) for r in m.relations] == [
        (RelationKind.FIX_BODY, 0), (RelationKind.FITS, 0), (RelationKind.AGAINST, 1)]
    fix, fits, against = m.relations
    assert fix.body == "TABLE" and fix.a is None and fix.bodies == ("TABLE",)
    assert fits.a == FeatureRef("PEG", "SHANK") and fits.b == FeatureRef("TABLE", "BORE")
    assert fits.text == "FITS / SHANK OF PEG, BORE OF TABLE"
    assert (fits.span.line, fits.span.column, fits.span.end_line) == (16, 1, 17)
    assert fix.text == "fix / table"
    assert m.feature(against.a).kind is FeatureKind.FACE  # type: ignore[arg-type]


def test_actions_and_situations() -> None:
    m = build()
    assert [(a.kind, a.situation, a.body, a.amount) for a in m.actions] == [
        (ActionKind.MOVE_PARLEL, 0, "PEG", -25.0),
        (ActionKind.TWIST, 1, "PEG", None),
        (ActionKind.GRASP, 2, "HAND", None),
        (ActionKind.RELEASE, 3, "HAND", None),
        (ActionKind.MOVE, 4, "HAND", None),
    ]
    assert m.actions[0].feature == FeatureRef("PEG", "SHANK")
    assert m.actions[2].other == "PEG"
    assert m.actions[0].text == "MOVE / PEG, PARLEL, SHANK OF PEG, -25"
    assert [(s.index, s.name) for s in m.situations] == [
        (0, "START"), (1, "S1"), (2, "TURNED"), (3, "S3"), (4, "S4"), (5, "S5")]
    assert m.situations[0].span is not None and m.situations[1].span is None


def test_declarations_may_follow_their_use() -> None:
    m = build("FIX / B\nB = BODY/\n F = FACE/ P, 0,0,1\nTERBOD\nP = POINT/ 1,2,3\n")
    np.testing.assert_allclose(m.bodies["B"].features["F"].feature2body[:3, 3], [1, 2, 3])


def test_fini_ends_the_program() -> None:
    m = build("B = BODY/\nTERBOD\nMOVE / B\nFINI\nMOVE / B\nthis is not RAPT ;;;\n")
    assert len(m.actions) == 1 and len(m.situations) == 2


def test_a_program_with_errors_gives_no_model() -> None:
    diags = Diagnostics()
    assert build_model(parse("B = BODY/\nTERBOD\nFIX / C\n", diags), diags) is None
    assert [d.code.value for d in diags] == ["unknown-body"]


def test_references_carry_the_feature_they_name() -> None:
    # the stages that read every relation's features take FeatureRef.resolved; it must be
    # the very feature the names give, and not part of the reference's value
    from pathlib import Path

    from rapt.pipeline import check_source

    root = Path(__file__).resolve().parents[2]
    programs = sorted((root / "examples").glob("*.rapt")) + sorted((root / "tests" / "data" / "tasks").glob("*.rapt"))
    seen = 0
    for path in programs:
        for keep_tree in (True, False):
            m = check_source(path.read_text(), path.name, keep_tree=keep_tree).model
            if m is None:
                continue
            refs = [r for rel in m.relations for r in (rel.a, rel.b) if r is not None]
            refs += [a.feature for a in m.actions if a.feature is not None]
            for ref in refs:
                assert ref.resolved is m.bodies[ref.body].features[ref.feature]
                assert ref == FeatureRef(ref.body, ref.feature) and hash(ref) == hash(FeatureRef(ref.body, ref.feature))
                assert m.feature(FeatureRef(ref.body, ref.feature)) is ref.resolved
                seen += 1
    assert seen > 100
