"""The model of the version 2 statements (docs/language.md, "Version 2"): amounts and their
uses, OFFSET, several parts in GRASP and RELEASE, COPY/ and TOLER/; and what a statement of
theirs that did not parse leaves unknown. Every case runs both front-end paths."""
from __future__ import annotations

from rapt.model import Amount, AmountUse, Model, ToleranceDecl
from rapt.model.grasps import grasp_periods, moved_together
from rapt.vocabulary import ActionKind

from tests.model.test_model_after_syntax_errors import codes
from tests.syntax.test_syntax_streaming import assert_same_check, front

BODIES = """\
TABLE = BODY/
  TOP  = FACE/ 0,0,0, 0,0,1
  BORE = HOLE/ 50,50,0, 0,0,1, 10
TERBOD
PLATE = BODY/
  BOT  = FACE/ 0,0,0, 0,0,-1
  TOP  = FACE/ 0,0,5, 0,0,1
  PIN  = SHAFT/ 0,0,0, 0,0,-1, 10
TERBOD
HAND = BODY/
  PALM = FACE/ 0,0,0, 0,0,-1
TERBOD
"""


def model(source: str) -> Model:
    assert_same_check(source)
    checked = front(source)
    assert not checked.diagnostics.has_errors, [d.message for d in checked.diagnostics]
    assert checked.model is not None
    return checked.model


def test_known_amounts_are_numbers_in_the_model_and_unknown_ones_are_kept_as_uses() -> None:
    m = model("G = AMOUNT/ 12.5\nW = AMOUNT/\n" + BODIES + """\
FIX / TABLE
AGAINST / BOT OF PLATE, TOP OF TABLE, OFFSET, 2*G - 1
COPLANAR / TOP OF PLATE, TOP OF TABLE, OFFSET, -W + 3
AGAINST / BOT OF PLATE, TOP OF TABLE
MOVE / PLATE, PARLEL, PIN OF PLATE, -0.5*G
TWIST / PLATE, PIN OF PLATE, 3*W
MOVE / PLATE, PARLEL, PIN OF PLATE, 7
""")
    assert list(m.amounts) == ["G", "W"]
    assert m.amounts["G"].value == 12.5 and m.amounts["W"] == Amount("W", None, m.amounts["W"].span)
    against, coplanar, plain = m.relations[1:]
    assert (against.offset, against.offset_use) == (24.0, None)
    assert coplanar.offset is None and coplanar.offset_use is not None
    use = coplanar.offset_use
    assert (use.amount, use.scale, use.offset) == ("W", -1.0, 3.0) and use.value(m.amounts) is None
    assert (plain.offset, plain.offset_use) == (None, None)
    move, twist, plain_move = m.actions
    assert (move.amount, move.use) == (-6.25, None)
    assert twist.amount is None and twist.use == AmountUse("W", 3.0, 0.0, twist.use.span)  # type: ignore[union-attr]
    assert (plain_move.amount, plain_move.use, plain_move.parts) == (7.0, None, ())


def test_an_amount_may_be_declared_after_its_use() -> None:
    m = model(BODIES + "MOVE / PLATE, PARLEL, PIN OF PLATE, 2*G\nGRASP / HAND, PLATE\nG = AMOUNT/ -2\n")
    assert m.actions[0].amount == -4.0
    assert [a.kind for a in m.actions] == [ActionKind.MOVE_PARLEL, ActionKind.GRASP]


def test_several_parts_in_one_grasp_are_one_action_and_one_situation() -> None:
    m = model(BODIES + "B2 = COPY/ PLATE\nGRASP / HAND, PLATE, B2\nMOVE / HAND\nRELEASE / HAND, B2, PLATE\n"
              "MOVE / HAND\n")
    grasp, move, release, _ = m.actions
    assert len(m.situations) == 5
    assert (grasp.parts, grasp.other, release.parts, release.other) == (("PLATE", "B2"), "PLATE", ("B2", "PLATE"), "B2")
    periods = grasp_periods(m)
    assert sorted((p.holder, p.part, p.first, p.last) for p in periods) == [("HAND", "B2", 1, 2),
                                                                            ("HAND", "PLATE", 1, 2)]
    assert all(p.action is grasp for p in periods)
    assert moved_together("HAND", 1, periods) == {"HAND", "PLATE", "B2"}
    assert moved_together("B2", 1, periods) == {"HAND", "PLATE", "B2"}   # through the holder
    assert moved_together("HAND", 3, periods) == {"HAND"}


def test_a_copy_has_the_features_of_its_source_on_the_same_frames() -> None:
    m = model("C2 = COPY/ C1\n" + BODIES + "C1 = COPY/ PLATE\nFITS / PIN OF C2, BORE OF TABLE\n")
    assert list(m.bodies) == ["C2", "TABLE", "PLATE", "HAND", "C1"]   # in the order of declaration
    plate, c1, c2 = m.bodies["PLATE"], m.bodies["C1"], m.bodies["C2"]
    assert (plate.copy_of, c1.copy_of, c2.copy_of) == (None, "PLATE", "C1")
    assert list(c2.features) == list(plate.features) == ["BOT", "TOP", "PIN"]
    for name, f in plate.features.items():
        for copy in (c1, c2):
            g = copy.features[name]
            assert (g.name, g.kind, g.radius, g.body) == (f.name, f.kind, f.radius, copy.name)
            assert g.feature2body is f.feature2body and not g.feature2body.flags.writeable
    assert m.relations[0].a is not None and m.relations[0].a.body == "C2"


def test_the_tolerance() -> None:
    assert model("TOLER/ 0.001, 0.01\n" + BODIES + "FIX / TABLE\n").tolerance == ToleranceDecl(
        0.001, 0.01, model("TOLER/ 0.001, 0.01\n" + BODIES).tolerance.span)  # type: ignore[union-attr]
    m = model(BODIES + "TOLER/ 1e-3\nFIX / TABLE\n")
    assert m.tolerance is not None and (m.tolerance.length, m.tolerance.angle) == (1e-3, None)
    assert model(BODIES).tolerance is None and model(BODIES).amounts == {}


def test_what_a_broken_amount_copy_or_toler_leaves_unknown() -> None:
    uses = "MOVE / PLATE, PARLEL, PIN OF PLATE, 2*W\nAGAINST / BOT OF C, TOP OF TABLE, OFFSET, W\nFIX / C\n"
    # a broken AMOUNT/ or COPY/ still names its amount or body: what uses it is not unknown
    assert codes("W = AMOUNT/ 1, 2\n" + BODIES + "C = COPY/ PLATE\n" + uses) == [(1, "syntax-error")]
    assert codes("W = AMOUNT/\n" + BODIES + "C = COPY/ PLATE,\n" + uses) == [(14, "syntax-error")]
    assert codes(BODIES + "C = COPY/ PLATE\n" + uses) == [(14, "unknown-amount"), (15, "unknown-amount")]
    # ... and a copy of a body whose statement broke is no error of its own
    assert codes("W = AMOUNT/\nB = COPY/ ;\nC = COPY/ B\n" + BODIES + uses) == [(2, "bad-character")]
    # a feature line of the source that did not parse is the copy's too
    broken = BODIES.replace("  PIN  = SHAFT/ 0,0,0, 0,0,-1, 10", "  PIN  = SHAFT/ 0,0,0, 0,0,-1,")
    assert codes(broken + "C = COPY/ PLATE\nFITS / PIN OF C, BORE OF TABLE\nFITS / PEN OF C, BORE OF TABLE\n") == [
        (8, "syntax-error"), (15, "unknown-feature")]
    assert codes("C = COPY/ PLATE\nFITS / PIN OF C, BORE OF TABLE\n" + broken.replace("PIN  =", "P;N  =")) == [
        (10, "bad-character")]
    # a TOLER/ that did not parse is a TOLER statement all the same
    assert codes("TOLER/ 1,\n" + BODIES + "TOLER/ 1\n") == [(1, "syntax-error"), (14, "duplicate-toler")]
    assert codes("TOLER/ 1,\n" + BODIES + "FIX / TABLE\n") == [(1, "syntax-error")]
    # a broken GRASP with several parts ends its situation; who holds what is unknown after it
    assert codes(BODIES + "GRASP / HAND, PLATE TABLE,\nRELEASE / HAND, PLATE\nSITU / S2\n") == [
        (13, "missing-comma"), (13, "syntax-error")]


def test_a_copy_of_a_robot_is_an_error_at_the_copy() -> None:
    robot = "ARM = ROBOT/ UR5E\n"
    assert codes(robot + "ARM2 = COPY/ ARM\n") == [(2, "copy-robot")]
    assert codes("ARM2 = COPY/ ARM\n" + robot) == [(1, "copy-robot")]   # declared after the copy
    assert codes(BODIES + "C = COPY/ PLATE\n") == []
