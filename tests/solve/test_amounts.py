"""Unknown amounts (`W = AMOUNT/`) solved with the positions: the gripper's jaws that close
equal and opposite, a rack and its pinion, a free amount, a conflict between two uses.
Every solution is held to the oracle with the amounts at their values, and every DOF to
the Jacobian with each amount one more unknown."""
from __future__ import annotations

import io
import json
import math
from pathlib import Path

import numpy as np
import pytest

from rapt import solve_source
from rapt.cli import main
from rapt.solve.coupled import substituted
from tests.support import oracle
from tests.support.solved import solution_poses

ROOT = Path(__file__).resolve().parents[2]


def _solved(path: Path | str, source: str | None = None):  # type: ignore[no-untyped-def]
    text = source if source is not None else Path(path).read_text()
    s = solve_source(text, str(path))
    assert not s.diagnostics.has_errors, [d.message for d in s.diagnostics]
    sol = s.solution
    assert sol is not None and s.model is not None
    values = {n: a.value for n, a in sol.amounts.items()}
    poses = solution_poses(sol)
    oracle.assert_all_hold(substituted(s.model, values), poses, tol=1e-9)
    jac = oracle.dof_by_jacobian(substituted(s.model, values), poses, shifted=oracle.amount_shifts(s.model, values))
    assert {k: sol.dof(*k) for k in jac} == jac
    return s


def test_the_gripper_jaws_close_equal_and_opposite_on_the_block_and_centre_it() -> None:
    s = _solved(ROOT / "examples" / "gripper_jaws.rapt")
    sol = s.solution
    w = sol.amounts["W"]
    assert (w.value, w.dof) == (15.0, 0)                       # half the block's 30 mm
    np.testing.assert_allclose(sol.pose("JAW1", 0)[:3, 3], (15, 0, 0), atol=1e-9)
    np.testing.assert_allclose(sol.pose("JAW2", 0)[:3, 3], (-15, 0, 0), atol=1e-9)
    assert abs(sol.pose("BLOCK", 0)[0, 3]) < 1e-9                # centred
    assert (sol.dof("JAW1", 0), sol.dof("JAW2", 0), sol.dof("BLOCK", 0)) == (0, 0, 1)
    assert {p.method.value for p in sol.situations[0].bodies.values()} == {"symbolic"}
    # the contacts that fixed W are not called redundant
    assert not [d for d in s.diagnostics if d.code.value == "redundant"]


def test_the_jaws_close_on_a_rod_the_numeric_back_end_places_and_w_is_its_radius() -> None:
    s = _solved(ROOT / "examples" / "jaws_on_cylinder.rapt")
    sol = s.solution
    w = sol.amounts["W"]
    assert w.dof == 0 and math.isclose(w.value, 12.5, rel_tol=1e-9)     # the rod's radius
    assert w.fixed_by == (51, 52, 53, 54)                                 # the rod's contacts
    np.testing.assert_allclose(sol.pose("JAW1", 0)[:3, 3], (12.5, 0, 0), atol=1e-9)
    np.testing.assert_allclose(sol.pose("JAW2", 0)[:3, 3], (-12.5, 0, 0), atol=1e-9)
    rod = sol.pose("ROD", 0)
    np.testing.assert_allclose(rod[:3, 3], (0, -30, 12.5), atol=1e-7)     # centred, on the floor
    np.testing.assert_allclose(np.abs(rod[:3, 2]), (0, 1, 0), atol=1e-9)  # its axis along y
    assert (sol.dof("JAW1", 0), sol.dof("JAW2", 0), sol.dof("ROD", 0)) == (0, 0, 1)
    assert sol.placement("ROD", 0).method.value == "numeric"
    assert not [d for d in s.diagnostics if d.code.value == "redundant"]
    out = io.StringIO()
    assert main(["solve", str(ROOT / "examples" / "jaws_on_cylinder.rapt"), "--explain", "W"], stdout=out,
                stderr=io.StringIO()) == 0
    assert "W = 12.5 mm: the one value at which these statements hold together" in out.getvalue()
    assert "line 54: AGAINST / BARREL OF ROD, INNER OF JAW2" in out.getvalue()


def test_jaws_at_2w_plus_3_meet_the_rod_where_the_amount_is_half_what_is_left() -> None:
    src = (ROOT / "examples" / "jaws_on_cylinder.rapt").read_text()
    src = src.replace("OFFSET, W\n", "OFFSET, 2*W + 3\n").replace("OFFSET, -W\n", "OFFSET, -2*W - 3\n")
    s = _solved("jaws2.rapt", src)
    assert math.isclose(s.solution.amounts["W"].value, (12.5 - 3) / 2, rel_tol=1e-9)


def test_the_correction_of_a_fixed_amount_is_the_step_back_to_its_root() -> None:
    """At the rod's solution with W read 1e-6 off, the least-squares step of the linearised
    statements (poses and W together) takes W back to 12.5; the amount stays fixed."""
    from rapt.solve.amount_freedom import amount_freedom
    from rapt.solve.solver import model_scale

    s = _solved(ROOT / "examples" / "jaws_on_cylinder.rapt")
    assert s.model is not None and s.solution is not None
    found = amount_freedom(s.model, {"W": 12.5 + 1e-6}, s.solution, model_scale(s.model))
    assert found is not None and found.dof == {"W": 0}
    assert math.isclose(found.correction["W"], -1e-6, rel_tol=1e-6)
    assert found.misfit > 0.0
    at_root = amount_freedom(s.model, {"W": 12.5}, s.solution, model_scale(s.model))
    assert at_root is not None and at_root.misfit < found.misfit and abs(at_root.correction["W"]) < 1e-12


def test_a_rule_that_wants_another_w_than_the_rod_is_an_amount_conflict_naming_both() -> None:
    src = (ROOT / "examples" / "jaws_on_cylinder.rapt").read_text().replace(
        "FINI", "COPLANAR / BACK OF JAW1, MID OF GRIPPER, OFFSET, 20\nFINI")
    s = solve_source(src, "jaws3.rapt")
    (err,) = s.diagnostics.errors
    assert err.code.value == "amount-conflict"
    assert "W is 20 by lines 45, 46, 47, 55 and 12.5 by lines 51, 52, 53, 54" in err.message


def test_jaws_40_apart_whatever_w_is_are_the_ordinary_conflict_not_the_amount_s() -> None:
    src = (ROOT / "examples" / "jaws_on_cylinder.rapt").read_text().replace("OFFSET, -W\n", "OFFSET, W - 40\n")
    s = solve_source(src, "jaws4.rapt")
    assert [d.code.value for d in s.diagnostics.errors] == ["inconsistent"]


def test_without_the_numeric_back_end_the_amount_is_unsupported_not_guessed() -> None:
    from rapt.solve.options import SolveOptions

    s = solve_source((ROOT / "examples" / "jaws_on_cylinder.rapt").read_text(), "j.rapt",
                     SolveOptions(numeric=False))
    (err,) = s.diagnostics.errors
    assert err.code.value == "amount-unsupported" and "turned off" in err.message


def test_the_pinion_turns_twice_the_rack_s_travel_in_degrees() -> None:
    s = _solved(ROOT / "examples" / "rack_and_pinion.rapt")
    sol = s.solution
    assert (sol.amounts["W"].value, sol.amounts["W"].dof) == (20.0, 0)
    np.testing.assert_allclose(sol.pose("RACK", 1)[:3, 3], (20, 0, 0), atol=1e-9)
    R = sol.pose("PINION", 2)[:3, :3]
    assert math.isclose(math.degrees(math.acos((np.trace(R) - 1) / 2)), 40.0, abs_tol=1e-9)
    assert [(a.amount, a.unit, a.given) for a in sol.actions if a.amount is not None] == [(20.0, "mm", False),
                                                                                         (40.0, "deg", False)]
    out, err = io.StringIO(), io.StringIO()
    assert main(["solve", str(ROOT / "examples" / "rack_and_pinion.rapt"), "--format", "json"], stdout=out,
                stderr=err) == 0
    assert json.loads(out.getvalue())["amounts"] == {"W": {"value": 20.0, "dof": 0}}
    out = io.StringIO()
    assert main(["solve", str(ROOT / "examples" / "rack_and_pinion.rapt"), "--explain", "w"], stdout=out,
                stderr=io.StringIO()) == 0
    assert "W = 20 mm: the one value at which these statements hold together" in out.getvalue()
    assert "line 50: AGAINST / FRONT OF RACK, STOP OF BASE" in out.getvalue()


@pytest.mark.parametrize("dense", [True, False], ids=["jacobian", "fallback-step"])
def test_jaws_with_nothing_between_them_share_one_free_motion(dense: bool, monkeypatch: pytest.MonkeyPatch) -> None:
    if not dense:
        # too many instances tied to W to count densely: the motion read from a second solve
        monkeypatch.setattr("rapt.solve.amount_freedom._DENSE_COLS", 0)
    src = (ROOT / "examples" / "gripper_jaws.rapt").read_text()
    i = src.index("BLOCK = BODY/")
    src = src[:i] + src[src.index("TERBOD", i) + 7:]
    src = "\n".join(ln for ln in src.splitlines() if "BLOCK" not in ln) + "\n"
    s = _solved("free.rapt", src)
    sol = s.solution
    assert (sol.amounts["W"].dof, sol.dof("JAW1", 0), sol.dof("JAW2", 0)) == (1, 1, 1)
    f1, f2 = sol.placement("JAW1", 0).freedom, sol.placement("JAW2", 0).freedom
    assert f1.shared_with == ("JAW2",) and f2.shared_with == ("JAW1",) and f1.amounts == ("W",)
    assert f1.describe() == "W free: JAW1 and JAW2 move together"
    # equal and opposite: the jaws' motions per unit of W
    np.testing.assert_allclose(f1.twists[-1][:3], (1, 0, 0), atol=1e-9)
    np.testing.assert_allclose(f2.twists[-1][:3], (-1, 0, 0), atol=1e-9)


def test_an_amount_in_a_program_of_many_bodies_counts_the_instances_it_ties() -> None:
    """80 more plates (a sparse Jacobian over every instance): W's freedom is read on the
    jaws and the block alone; the plates keep theirs."""
    src = (ROOT / "examples" / "gripper_jaws.rapt").read_text()
    plates = "".join(f"P{i} = BODY/\n  BOT = FACE/ 0, 0, 0, 0, 0, -1\nTERBOD\n" for i in range(80))
    rests = "".join(f"AGAINST / BOT OF P{i}, TOP OF GRIPPER\n" for i in range(80))
    src = src.replace("FIX / GRIPPER\n", plates + "FIX / GRIPPER\n" + rests)
    s = _solved("many.rapt", src)
    sol = s.solution
    assert (sol.amounts["W"].value, sol.amounts["W"].dof) == (15.0, 0)
    assert (sol.dof("BLOCK", 0), sol.dof("P0", 0), sol.dof("P79", 0)) == (1, 3, 3)


def test_an_amount_only_turns_use_is_given_the_whole_turns_nearest_zero() -> None:
    """A probe that holds at 200 degrees plus whole turns: the search's root (200) is given
    as -160, the same positions, checked by the probe."""
    from rapt.solve.coupled import solve_amounts

    src = (ROOT / "examples" / "knob_twist.rapt").read_text()
    src = "W = AMOUNT/\n" + src.replace("TWIST / KNOB, BORE OF KNOB    ", "TWIST / KNOB, BORE OF KNOB, W")
    model = solve_source(src, "k.rapt").model
    assert model is not None

    def probe(m):  # type: ignore[no-untyped-def]
        a = [x.amount for x in m.actions if x.amount is not None][-1]
        off = abs((a - 200.0 + 180.0) % 360.0 - 180.0)
        return (0.0, ()) if off < 1e-9 else (off, (40,))

    amounts, left, _, _ = solve_amounts(model, probe, 1.0, 0.0)
    assert left == 0.0 and math.isclose(amounts["W"].value, -160.0, abs_tol=1e-9) and amounts["W"].dof == 0


def test_two_uses_that_want_different_values_are_an_amount_conflict_naming_both() -> None:
    path = ROOT / "tests" / "data" / "tasks" / "amount_conflict.rapt"
    s = solve_source(path.read_text(), str(path))
    (err,) = s.diagnostics.errors
    assert err.code.value == "amount-conflict"
    assert "W is 15 by lines 33, 34, 35, 40, 42 and 20 by lines 36, 37, 38, 40, 44, 46" in err.message
    assert {sp.line for _, sp in err.notes if sp is not None} >= {42, 46}


def test_a_conflict_no_amount_touches_is_the_ordinary_one() -> None:
    src = (ROOT / "examples" / "rack_and_pinion.rapt").read_text().replace(
        "SITU/ MOVED\n", "SITU/ MOVED\nAGAINST / BACK OF RACK, START OF BASE\n")
    s = solve_source(src, "r.rapt")
    assert [d.code.value for d in s.diagnostics.errors] == ["inconsistent"]


def _with_unknown_amount(source: str) -> tuple[str, float] | None:
    """The generated program with its first action's number replaced by an unknown W."""
    import re

    m = re.search(r"^((?:MOVE / \w+, PARLEL, \w+ OF \w+|TWIST / \w+, \w+ OF \w+), )(-?[0-9.eE+-]+)$", source, re.M)
    if m is None:
        return None
    return "W = AMOUNT/\n" + source[:m.start(2)] + "W" + source[m.end(2):], float(m.group(2))


def _random_amount_tasks(family: str, seeds: range) -> tuple[int, int, int, int, int]:
    """(tried, fixed, other root, free, stopped) over generated tasks of `family` with their
    first action's amount made unknown; every solved one held to the oracle (`_solved`)."""
    from tests.support.generator import generate

    tried = fixed = other = free = stopped = 0
    for seed in seeds:
        task = generate(seed, 6, family=family, situations=3, with_actions=True)
        made = _with_unknown_amount(task.source)
        if made is None:
            continue
        source, built = made
        tried += 1
        first = solve_source(source, f"random-{seed}.rapt")
        codes = [d.code.value for d in first.diagnostics.errors]
        if codes == ["amount-unsupported"]:
            # the numeric search found no value: an honest stop, never a wrong W
            assert "proves no conflict" in first.diagnostics.errors[0].message
            stopped += 1
            continue
        s = _solved(f"random-{seed}.rapt", source)
        w = s.solution.amounts["W"]
        if w.dof == 1:
            free += 1
        elif math.isclose(w.value, built, rel_tol=1e-9, abs_tol=1e-7):
            fixed += 1
        else:
            # another isolated value (a turn that meets the statements twice): the solution
            # holds at it (above), and the task's own value is a solution too
            other += 1
            known = solve_source(source.replace("W = AMOUNT/\n", f"W = AMOUNT/ {built!r}\n", 1))
            assert not known.diagnostics.has_errors, (seed, [d.message for d in known.diagnostics.errors])
    return tried, fixed, other, free, stopped


def test_a_turn_the_search_finds_at_one_value_but_free_within_a_range_is_free_with_its_shared_dof() -> None:
    """Random tree seed 0: the numeric back end places the bodies; TWIST / B2 by W is met at
    some values and not at 0, so the search stops at one it finds consistent; W's column
    lies in the span of the bodies' motions there: W free, and B2 and B4 gain the DOF the
    Jacobian with W a column counts (a DOF at fixed W was the wrong count)."""
    from tests.support.generator import generate

    made = _with_unknown_amount(generate(0, 6, family="tree", situations=3, with_actions=True).source)
    assert made is not None
    s = _solved("random-0.rapt", made[0])
    sol = s.solution
    w = sol.amounts["W"]
    assert w.dof == 1 and w.fixed_by == ()
    assert (sol.dof("B2", 0), sol.dof("B4", 0)) == (3, 3)
    assert sol.placement("B2", 0).freedom.amounts == ("W",)
    assert "W free: B2 and B4 move together" in sol.placement("B2", 0).freedom.describe()


def test_random_tasks_with_an_action_s_amount_unknown_solve_to_the_amount_they_were_built_with() -> None:
    """Built from known positions with a known move or turn; the amount made unknown: the
    solution holds (oracle at the solved W), its DOF are the Jacobian's with W one more
    unknown, and where the statements fix W it is the amount the task was built with, or
    another value at which they hold too (the task's own value then solves as well).
    Positions the numeric back end places are solved with W (the search over the numeric
    back end's best fits)."""
    tried, fixed, other, free, stopped = _random_amount_tasks("tree", range(40))
    assert tried >= 15 and fixed >= 5 and free >= 5 and stopped <= 1 and other <= 2, (
        tried, fixed, other, free, stopped)


def test_random_mixed_tasks_with_an_offset_made_an_amount_solve_with_the_numeric_back_end() -> None:
    """Generated with non-coset contacts (face against shaft, edge, vertex, V-grooves), so
    the numeric back end places most of them; a face-to-face AGAINST or COPLANAR gets
    `OFFSET, 2*W - 15` (it held at offset 0: W = 7.5 where the statements fix it). Every
    answer is held to the oracle at the solved W, its DOF to the Jacobian with W a column."""
    import re

    from tests.support.generator import ALL_KINDS, generate

    tried = fixed = free = numeric = 0
    for seed in range(20):
        task = generate(seed, 5, kinds=ALL_KINDS, family="mix")
        m = re.search(r"^((?:AGAINST|COPLANAR) / FC\d+ OF \w+, FC\d+ OF \w+)$", task.source, re.M)
        if m is None:
            continue
        tried += 1
        source = "W = AMOUNT/\n" + task.source[:m.end(1)] + ", OFFSET, 2*W - 15" + task.source[m.end(1):]
        s = _solved(f"offset-{seed}.rapt", source)
        sol = s.solution
        numeric += any(p.method.value == "numeric" for sit in sol.situations for p in sit.bodies.values())
        w = sol.amounts["W"]
        if w.dof == 0:
            fixed += 1
            assert math.isclose(w.value, 7.5, rel_tol=1e-9), (seed, w.value)
        else:
            free += 1
    assert tried >= 15 and numeric >= tried - 3 and fixed >= 1 and fixed + free == tried, (tried, numeric, fixed,
                                                                                             free)


def test_an_amount_that_would_need_an_offset_out_of_range_is_an_error_not_a_crash() -> None:
    src = (ROOT / "examples" / "gripper_jaws.rapt").read_text().replace("OFFSET, W\n", "OFFSET, W + 1e300\n")
    s = solve_source(src, "g.rapt")
    assert [d.code.value for d in s.diagnostics.errors] == ["amount-conflict"]
    # a tiny coefficient is still solved: the jaw at -W alone meets the 30 mm block
    src = (ROOT / "examples" / "gripper_jaws.rapt").read_text().replace("OFFSET, W\n", "OFFSET, 1e-300*W\n")
    s = solve_source(src, "g.rapt")
    assert not s.diagnostics.has_errors and s.solution is not None
    assert math.isclose(s.solution.amounts["W"].value, 30.0, rel_tol=1e-12)
