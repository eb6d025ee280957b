"""Tests OF the oracle and the generator (not of the solver)."""
from __future__ import annotations

import importlib.util

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from rapt.diagnostics import Span
from rapt.model import (
    Action, ActionKind, Body, Feature, FeatureKind, FeatureRef, Model, Relation, RelationKind,
    Situation,
)
from tests.support import generator as gen
from tests.support import oracle

FK, RK, AK = FeatureKind, RelationKind, ActionKind


# ---------------------------------------------------------------- hand-built models
def mk(bodies: dict, statements: list, nsit: int | None = None) -> Model:
    """bodies: {B: {F: (kind, point, vec, radius)}}; statements: ("FIXB", B, k) |
    (RK, (B, F), (B, F), k) | (AK, k, body, (B, F) | None, amount, other)."""
    m = Model()
    for b, feats in bodies.items():
        fd = {}
        for f, (kind, point, vec, radius) in feats.items():
            fd[f] = Feature(f, kind, b, gen.feature_frame(kind, point, vec), radius, Span.at(1, 1))
        m.bodies[b] = Body(b, fd, Span.at(1, 1))
    for line, s in enumerate(statements, start=100):
        span = Span.at(line, 1)
        if s[0] == "FIXB":
            m.relations.append(Relation(RK.FIX_BODY, s[2], None, None, s[1], span, f"FIX / {s[1]}"))
        elif isinstance(s[0], RelationKind):
            kind, a, b, k = s
            m.relations.append(Relation(kind, k, FeatureRef(*a), FeatureRef(*b), None, span,
                                        f"{kind.value} / {a[1]} OF {a[0]}, {b[1]} OF {b[0]}"))
        else:
            kind, k, body, feat, amount, other = s
            m.actions.append(Action(kind, k, body, None if feat is None else FeatureRef(*feat),
                                    amount, other, span, f"{kind.value} / {body}"))
    n = nsit or len(m.actions) + 1
    m.situations = [Situation(k, f"S{k}", None) for k in range(n)]
    return m


def T(p=(0, 0, 0), R=None) -> np.ndarray:
    out = np.eye(4)
    if R is not None:
        out[:3, :3] = R
    out[:3, 3] = p
    return out


def Rz(deg: float) -> np.ndarray:
    a = np.radians(deg)
    return np.array([[np.cos(a), -np.sin(a), 0], [np.sin(a), np.cos(a), 0], [0, 0, 1.0]])


TABLE = {"TOP": (FK.FACE, (0, 0, 0), (0, 0, 1), None),
         "BORE": (FK.HOLE, (50, 50, 0), (0, 0, 1), 10.0),
         "WALL": (FK.FACE, (0, 0, 0), (1, 0, 0), None),
         "BACK": (FK.FACE, (0, 0, 0), (0, 1, 0), None),
         "V1": (FK.FACE, (0, -5, 0), (0, 0.6, 0.8), None),
         "V2": (FK.FACE, (0, 5, 0), (0, -0.6, 0.8), None)}
PEG = {"BOT": (FK.FACE, (0, 0, 0), (0, 0, -1), None),
       "SHANK": (FK.SHAFT, (0, 0, 0), (0, 0, -1), 10.0),
       "SIDE": (FK.FACE, (0, 0, 0), (-1, 0, 0), None),
       "REAR": (FK.FACE, (0, 0, 0), (0, -1, 0), None),
       "TIP": (FK.VERTEX, (0, 0, 0), None, None),
       "RIM": (FK.EDGE, (0, 0, 0), (1, 0, 0), None),
       "ROLL": (FK.SHAFT, (0, 0, 0), (1, 0, 0), 5.0),
       "AX": (FK.SHAFT, (0, 0, 0), (1, 0, 0), 3.0)}


def two_body(stmts, peg_pose, nsit=None):
    m = mk({"TABLE": TABLE, "PEG": PEG}, [("FIXB", "TABLE", 0)] + stmts, nsit)
    poses = {("TABLE", k): np.eye(4) for k in range(len(m.situations))}
    for k in range(len(m.situations)):
        poses[("PEG", k)] = peg_pose if not isinstance(peg_pose, list) else peg_pose[k]
    return m, poses


TEXTBOOK = [
    ("block on a table", [(RK.AGAINST, ("PEG", "BOT"), ("TABLE", "TOP"), 0)], T((3, 4, 0), Rz(30)), 3),
    ("peg in hole", [(RK.FITS, ("PEG", "SHANK"), ("TABLE", "BORE"), 0)], T((50, 50, 7), Rz(10)), 2),
    ("peg with shoulder", [(RK.FITS, ("PEG", "SHANK"), ("TABLE", "BORE"), 0),
                           (RK.AGAINST, ("PEG", "BOT"), ("TABLE", "TOP"), 0)], T((50, 50, 0), Rz(10)), 1),
    ("cylinder on table", [(RK.AGAINST, ("TABLE", "TOP"), ("PEG", "ROLL"), 0)], T((1, 2, 5), Rz(40)), 4),
    ("vertex on face", [(RK.AGAINST, ("PEG", "TIP"), ("TABLE", "TOP"), 0)], T((1, 2, 0), Rz(40)), 5),
    ("edge on face", [(RK.AGAINST, ("PEG", "RIM"), ("TABLE", "TOP"), 0)], T((1, 2, 0), Rz(40)), 4),
    ("tied to nothing", [], T((1, 2, 3)), 6),
    ("block in a corner", [(RK.AGAINST, ("PEG", "BOT"), ("TABLE", "TOP"), 0),
                           (RK.AGAINST, ("PEG", "SIDE"), ("TABLE", "WALL"), 0),
                           (RK.AGAINST, ("PEG", "REAR"), ("TABLE", "BACK"), 0)], T(), 0),
    ("block in a slot", [(RK.AGAINST, ("PEG", "BOT"), ("TABLE", "TOP"), 0),
                         (RK.AGAINST, ("PEG", "SIDE"), ("TABLE", "WALL"), 0)], T((0, 7, 0)), 1),
    ("cylinder in a V-groove", [(RK.AGAINST, ("TABLE", "V1"), ("PEG", "ROLL"), 0),
                                (RK.AGAINST, ("PEG", "ROLL"), ("TABLE", "V2"), 0)],
     T((9, 0, 2.5)), 2),
    ("coplanar faces", [(RK.COPLANAR, ("PEG", "REAR"), ("TABLE", "BACK"), 0)],
     T((1, 0, 2), np.diag([-1.0, -1.0, 1.0])), 3),
    ("coaxial", [(RK.COAXIAL, ("PEG", "AX"), ("TABLE", "BORE"), 0)],
     T((50, 50, 3), np.array([[0, 0, -1.0], [0, 1, 0], [1, 0, 0]])), 2),
    ("parlel", [(RK.PARLEL, ("PEG", "AX"), ("TABLE", "TOP"), 0)],
     T((5, 6, 7), np.array([[0, 0, -1.0], [0, 1, 0], [1, 0, 0]])), 4),
    ("fix features", [(RK.FIX, ("PEG", "TIP"), ("TABLE", "TOP"), 0)], T(), 0),
]


@pytest.mark.parametrize("name,stmts,pose,dof", TEXTBOOK, ids=[t[0] for t in TEXTBOOK])
def test_textbook_dof(name, stmts, pose, dof):
    m, poses = two_body(stmts, pose)
    oracle.assert_all_hold(m, poses)
    d = oracle.dof_by_jacobian(m, poses)
    assert d[("TABLE", 0)] == 0
    assert d[("PEG", 0)] == dof, name


def test_vgroove_geometry_is_tangent():
    # V faces through (0, -+5, 0) with normals (0, +-0.6, 0.8): the roll axis at z = 2.5
    m, poses = two_body(TEXTBOOK[9][1], TEXTBOOK[9][2])
    assert oracle.max_residual(m, poses)[0] < 1e-12


# ---------------------------------------------------------------- orientation signs
def test_against_same_normals_violates():
    m, _ = two_body([(RK.AGAINST, ("PEG", "BOT"), ("TABLE", "TOP"), 0)], T())
    flipped = {("TABLE", 0): np.eye(4), ("PEG", 0): T(R=np.diag([1.0, -1.0, -1.0]))}
    val, label = oracle.max_residual(m, flipped)
    assert val == pytest.approx(2.0) and "AGAINST" in label


def test_coplanar_opposed_normals_violates():
    m, _ = two_body([(RK.COPLANAR, ("PEG", "BOT"), ("TABLE", "TOP"), 0)], T())
    assert oracle.max_residual(m, {("TABLE", 0): np.eye(4), ("PEG", 0): T()})[0] == pytest.approx(2.0)
    oracle.assert_all_hold(m, {("TABLE", 0): np.eye(4), ("PEG", 0): T(R=np.diag([1.0, -1.0, -1.0]))})


def test_fits_same_direction_violates_coaxial_holds():
    stmts = [(RK.FITS, ("PEG", "SHANK"), ("TABLE", "BORE"), 0)]
    up = T((50, 50, 0), np.diag([1.0, -1.0, -1.0]))   # shank now points up, like the bore
    m, poses = two_body(stmts, up)
    assert oracle.max_residual(m, poses)[0] == pytest.approx(2.0)
    m2, poses2 = two_body([(RK.COAXIAL, ("PEG", "SHANK"), ("TABLE", "BORE"), 0)], up)
    oracle.assert_all_hold(m2, poses2)


def test_cylinder_below_the_face_violates():
    stmts = [(RK.AGAINST, ("TABLE", "TOP"), ("PEG", "ROLL"), 0)]
    m, poses = two_body(stmts, T((0, 0, -5)))
    val, _ = oracle.max_residual(m, poses)
    assert val == pytest.approx(10.0)
    m, poses = two_body(stmts, T((0, 0, 5)))
    oracle.assert_all_hold(m, poses)


def test_fix_body_needs_identity():
    m, poses = two_body([], T())
    poses[("TABLE", 0)] = T((0, 0, 1e-6))
    with pytest.raises(AssertionError, match="FIX / TABLE"):
        oracle.assert_all_hold(m, poses)


def test_assert_all_hold_message_names_line_and_statement():
    m, poses = two_body([(RK.AGAINST, ("PEG", "BOT"), ("TABLE", "TOP"), 0)], T((0, 0, 2)))
    with pytest.raises(AssertionError) as err:
        oracle.assert_all_hold(m, poses)
    assert "line 101" in str(err.value) and "AGAINST / BOT OF PEG, TOP OF TABLE" in str(err.value)
    assert oracle.max_residual(m, poses)[0] == pytest.approx(2.0)


def test_missing_pose_is_a_readable_error():
    m, poses = two_body([], T())
    del poses[("PEG", 0)]
    with pytest.raises(KeyError, match="PEG in situation 0"):
        oracle.residuals(m, poses)


# ---------------------------------------------------------------- actions and grasps
HOLDER = {"BOT": (FK.FACE, (0, 0, 0), (0, 0, -1), None),
          "SIDE": (FK.FACE, (-50, 0, 0), (-1, 0, 0), None),
          "SHANK": (FK.SHAFT, (0, 0, 0), (0, 0, -1), 10.0),
          "UP": (FK.FACE, (0, 0, 0), (0, 0, 1), None),
          "AXIS": (FK.SHAFT, (0, 0, 0), (0, 0, 1), 1.0),
          "X": (FK.EDGE, (0, 0, 0), (1, 0, 0), None)}


def action_task(action, pose1, nsit=2, extra=(), part=False):
    bodies = {"TABLE": TABLE, "PEG": HOLDER}
    if part:
        bodies["PART"] = {"P": (FK.VERTEX, (0, 0, 0), None, None)}
    stmts = [("FIXB", "TABLE", 0), (RK.FITS, ("PEG", "SHANK"), ("TABLE", "BORE"), 0),
             (RK.AGAINST, ("PEG", "BOT"), ("TABLE", "TOP"), 0),
             (RK.AGAINST, ("PEG", "SIDE"), ("TABLE", "WALL"), 0)]
    stmts += list(action) + list(extra)
    m = mk(bodies, stmts, nsit)
    poses = {("TABLE", k): np.eye(4) for k in range(nsit)}
    P0 = T((50, 50, 0))
    poses[("PEG", 0)] = P0
    for k in range(1, nsit):
        poses[("PEG", k)] = pose1
    return m, poses


@pytest.mark.parametrize("amount,dof1", [(None, 1), (25.0, 0)])
def test_move_parlel(amount, dof1):
    m, poses = action_task([(AK.MOVE_PARLEL, 0, "PEG", ("PEG", "UP"), amount, None)], T((50, 50, 25)))
    oracle.assert_all_hold(m, poses)
    d = oracle.dof_by_jacobian(m, poses)
    assert d[("PEG", 0)] == 0 and d[("PEG", 1)] == dof1 and d[("TABLE", 1)] == 0
    if amount is not None:
        bad = dict(poses)
        bad[("PEG", 1)] = T((50, 50, -25))          # the wrong way along UP
        assert oracle.max_residual(m, bad)[0] == pytest.approx(50.0)
    sideways = dict(poses)
    sideways[("PEG", 1)] = T((51, 50, 25))
    assert oracle.max_residual(m, sideways)[0] >= 1.0


@pytest.mark.parametrize("amount,dof1", [(None, 1), (30.0, 0)])
def test_twist_right_hand_rule(amount, dof1):
    m, poses = action_task([(AK.TWIST, 0, "PEG", ("PEG", "AXIS"), amount, None)], T((50, 50, 0), Rz(30)))
    oracle.assert_all_hold(m, poses)
    d = oracle.dof_by_jacobian(m, poses)
    assert d[("PEG", 1)] == dof1
    if amount is not None:
        wrong = dict(poses)
        wrong[("PEG", 1)] = T((50, 50, 0), Rz(-30))
        assert oracle.max_residual(m, wrong)[0] > 0.4


def test_move_free_and_stays_put():
    m, poses = action_task([(AK.MOVE, 0, "PEG", None, None, None)], T((1, 2, 3), Rz(77)))
    oracle.assert_all_hold(m, poses)
    d = oracle.dof_by_jacobian(m, poses)
    assert d[("PEG", 1)] == 6 and d[("TABLE", 1)] == 0
    moved_table = dict(poses)
    moved_table[("TABLE", 1)] = T((0, 0, 1))
    assert "TABLE stays put" in oracle.max_residual(m, moved_table)[1]


def test_grasp_carries_and_release_frees():
    # S0: PEG seated, PART free; GRASP / PEG, PART; S1: lift PEG by 25 along UP; S2: RELEASE;
    # S3: lift PEG again, PART stays.
    part0 = T((3, 4, 5), Rz(10))
    acts = [(AK.GRASP, 0, "PEG", None, None, "PART"),
            (AK.MOVE_PARLEL, 1, "PEG", ("PEG", "UP"), 25.0, None),
            (AK.RELEASE, 2, "PEG", None, None, "PART"),
            (AK.MOVE_PARLEL, 3, "PEG", ("PEG", "UP"), 10.0, None)]
    m, poses = action_task(acts, None, nsit=5, part=True)
    peg = [T((50, 50, 0)), T((50, 50, 0)), T((50, 50, 25)), T((50, 50, 25)), T((50, 50, 35))]
    lifted = T((0, 0, 25)) @ part0
    part = [part0, part0, lifted, lifted, lifted]
    for k in range(5):
        poses[("PEG", k)], poses[("PART", k)] = peg[k], part[k]
    oracle.assert_all_hold(m, poses)
    d = oracle.dof_by_jacobian(m, poses)
    assert all(d[("PEG", k)] == 0 for k in range(5))
    assert all(d[("PART", k)] == 6 for k in range(5))   # free, but rigidly carried in step 1
    left_behind = dict(poses)
    for k in (2, 3, 4):
        left_behind[("PART", k)] = part0
    assert "carried" in oracle.max_residual(m, left_behind)[1]
    # after RELEASE it must stay put
    dragged = dict(poses)
    dragged[("PART", 4)] = T((0, 0, 10)) @ lifted
    assert "PART stays put" in oracle.max_residual(m, dragged)[1]


def test_grasp_chains_and_acting_on_the_part_moves_the_holder():
    bodies = {"A": {"Z": (FK.FACE, (0, 0, 0), (0, 0, 1), None)}, "B": {}, "C": {}}
    acts = [(AK.GRASP, 0, "A", None, None, "B"), (AK.GRASP, 1, "C", None, None, "B"),
            (AK.MOVE, 2, "C", None, None, None)]
    m = mk(bodies, acts, 4)
    W = T((5, 0, 0), Rz(90))
    poses = {}
    for b, P in (("A", T((1, 0, 0))), ("B", T((0, 2, 0))), ("C", T((0, 0, 3)))):
        for k in range(3):
            poses[(b, k)] = P
        poses[(b, 3)] = W @ P
    oracle.assert_all_hold(m, poses)
    poses[("A", 3)] = T((1, 0, 0))
    assert "A carried by C" in oracle.max_residual(m, poses)[1]


# ---------------------------------------------------------------- Jacobian convention
def test_jacobian_matches_finite_differences_of_body_twists():
    task = gen.generate(3, 5, kinds=gen.ALL_KINDS, situations=3)
    J, insts, _ = oracle.jacobian(task.model, task.true_poses, raw=True)
    L = oracle.length_scale(task.model)
    xi = np.random.default_rng(0).normal(size=J.shape[1]) * 1e-6

    def moved(sign):
        P = {}
        for i, inst in enumerate(insts):
            x = sign * xi[6 * i:6 * i + 6].copy()
            x[:3] *= L
            P[inst] = task.true_poses[inst] @ oracle.exp_twist(x)
        return np.concatenate([v for _, v in oracle.residuals(task.model, P)])
    fd = (moved(+1) - moved(-1)) / 2
    np.testing.assert_allclose(fd, J @ xi, atol=1e-10)


# ---------------------------------------------------------------- the generator
KIND_SETS = {"coset": gen.COSET_KINDS, "noncoset": gen.NONCOSET_KINDS, "all": gen.ALL_KINDS}


def _check_task(task, check_dof=True):
    oracle.assert_all_hold(task.model, task.true_poses, tol=1e-9)
    assert set(task.true_poses) == {(b, k) for b in task.bodies for k in range(task.n_situations)}
    if check_dof:
        d = oracle.dof_by_jacobian(task.model, task.true_poses)
        wrong = {i: (e, d[i]) for i, e in task.expected_dof.items() if d[i] != e}
        assert not wrong, f"expected vs Jacobian DOF differ: {wrong}\n{task.source}"
        assert all(d[i] == 0 for i in task.unique)
        return d
    return None


@pytest.mark.parametrize("family", gen.FAMILIES)
@pytest.mark.parametrize("kinds", list(KIND_SETS), ids=list(KIND_SETS))
def test_generated_true_poses_satisfy_everything(family, kinds):
    for seed in range(4):
        task = gen.generate(seed, 9, kinds=KIND_SETS[kinds], family=family)
        _check_task(task)
        assert task.source.endswith("FINI\n") and task.conflict_lines == []


@settings(max_examples=30, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(seed=st.integers(0, 2**31), n=st.integers(1, 10), family=st.sampled_from(gen.FAMILIES + ("random",)),
       kinds=st.sampled_from(sorted(KIND_SETS)), nsit=st.integers(1, 4))
def test_generated_tasks_hold_and_dof_agree(seed, n, family, kinds, nsit):
    task = gen.generate(seed, n, kinds=KIND_SETS[kinds], family=family, situations=nsit)
    _check_task(task)


def test_expected_dof_is_informative():
    """Across families the generator states many DOFs, and not only zeros."""
    values = []
    for seed in range(6):
        for family in ("stack", "tree"):
            t = gen.generate(seed, 8, kinds=gen.ALL_KINDS, family=family)
            values += [v for (b, _), v in t.expected_dof.items() if b != "B0"]
    assert len(values) > 30 and len(set(values)) >= 4


def test_stack_unlocked_is_one_dof_each():
    t = gen.generate(1, 6, kinds=("revolute",), family="stack")
    assert all(t.expected_dof[(f"B{i}", 0)] == 1 for i in range(1, 6))
    _check_task(t)


def test_perturbed_pose_violates():
    rng = np.random.default_rng(7)
    for seed in range(6):
        task = gen.generate(seed, 6, kinds=gen.ALL_KINDS, family=gen.FAMILIES[seed % 4])
        d = oracle.dof_by_jacobian(task.model, task.true_poses)
        for inst in [i for i, v in d.items() if v < 6]:
            poses = dict(task.true_poses)
            xi = rng.normal(size=6) * 1e-2
            poses[inst] = poses[inst] @ oracle.exp_twist(xi)
            if d[inst] == 0:
                assert oracle.max_residual(task.model, poses)[0] > 1e-6, inst
        # a generic large perturbation of every non-ground body breaks something
        poses = {i: (P if i[0] == "B0" else P @ oracle.exp_twist(rng.normal(size=6) * 0.1))
                 for i, P in task.true_poses.items()}
        if len(task.model.relations) > 1:
            assert oracle.max_residual(task.model, poses)[0] > 1e-4


def test_multi_situation_tasks_have_actions_and_hold():
    kinds_seen = set()
    for seed in range(12):
        task = gen.generate(seed, 5, kinds=gen.ALL_KINDS, with_actions=True, situations=5)
        assert len(task.model.actions) == 4 and task.n_situations == 5
        kinds_seen |= {a.kind for a in task.model.actions}
        kinds_seen |= {("given", a.kind) for a in task.model.actions if a.amount is not None}
        _check_task(task)
    assert {AK.MOVE, AK.MOVE_PARLEL, AK.TWIST, AK.GRASP, AK.RELEASE} <= kinds_seen
    assert ("given", AK.TWIST) in kinds_seen and ("given", AK.MOVE_PARLEL) in kinds_seen


def test_source_lines_match_model_spans():
    task = gen.generate(11, 7, kinds=gen.ALL_KINDS, situations=3)
    lines = task.source.splitlines()
    for r in task.model.relations:
        assert lines[r.span.line - 1] == r.text
    for a in task.model.actions:
        assert lines[a.span.line - 1] == a.text
    for b in task.model.bodies.values():
        assert lines[b.span.line - 1].startswith(f"{b.name} = BODY/")
        for f in b.features.values():
            assert lines[f.span.line - 1].strip().startswith(f"{f.name} = {f.kind.value}/")
    assert "e+" not in task.source and "nan" not in task.source.lower()


def test_generation_is_deterministic():
    a = gen.generate(42, 8, kinds=gen.ALL_KINDS, family="random", situations=3)
    b = gen.generate(42, 8, kinds=gen.ALL_KINDS, family="random", situations=3)
    assert a.source == b.source and a.expected_dof == b.expected_dof


# ---------------------------------------------------------------- inconsistent tasks
def _least_residual(model, poses0, iters=60):
    """Local least squares over every instance from poses0 (the test's own tiny solver)."""
    from scipy.optimize import least_squares
    insts = sorted(poses0)
    L = oracle.length_scale(model)

    def unpack(x):
        out = {}
        for i, inst in enumerate(insts):
            xi = x[6 * i:6 * i + 6].copy()
            xi[:3] *= L
            out[inst] = poses0[inst] @ oracle.exp_twist(xi)
        return out

    def f(x):
        return np.concatenate([v for _, v in oracle.residuals(model, unpack(x))])
    sol = least_squares(f, np.zeros(6 * len(insts)), max_nfev=iters * 6 * len(insts), xtol=1e-14,
                        ftol=1e-14, gtol=1e-14)
    return float(np.max(np.abs(sol.fun)))


def _without(model: Model, line: int) -> Model:
    m = Model(model.bodies, model.situations,
              [r for r in model.relations if r.span.line != line], model.actions)
    return m


@pytest.mark.parametrize("seed", range(6))
def test_inconsistent_tasks(seed):
    kinds = gen.ALL_KINDS if seed % 2 else gen.COSET_KINDS
    task = gen.generate(seed, 4, kinds=kinds, family=("tree", "stack")[seed % 2], inconsistent=True)
    assert task.perturbed_line in task.conflict_lines and len(task.conflict_lines) >= 2
    lines = task.source.splitlines()
    assert all(lines[i - 1].split("/")[0].strip() in ("AGAINST", "FITS", "COPLANAR", "COAXIAL",
                                                      "PARLEL", "FIX") for i in task.conflict_lines)
    # without the perturbed statement, the true poses satisfy all the rest
    oracle.assert_all_hold(_without(task.model, task.perturbed_line), task.true_poses)
    assert oracle.max_residual(task.model, task.true_poses)[0] > 0.01
    # and no nearby placement satisfies the full set
    assert _least_residual(task.model, task.true_poses) > 1e-3
    # the conflict lines alone already conflict: keep only them (and FIX / B0)
    keep = set(task.conflict_lines)
    core = Model(task.model.bodies, task.model.situations,
                 [r for r in task.model.relations if r.span.line in keep], [])
    assert _least_residual(core, task.true_poses) > 1e-3


# ---------------------------------------------------------------- the benchmark chain
@pytest.mark.parametrize("locked", [True, False])
def test_chain_task(locked):
    t = gen.chain_task(25, spin_locked=locked)
    oracle.assert_all_hold(t.model, t.true_poses)
    d = oracle.dof_by_jacobian(t.model, t.true_poses)
    assert d == t.expected_dof
    assert t.source == gen.chain_source(25, spin_locked=locked)


def test_chain_source_1000_is_cheap():
    src = gen.chain_source(1000)
    assert src.count("BODY/") == 1000 and src.count("FITS /") == 2 * 999


# ---------------------------------------------------------------- against the real parser
def _parser_ready() -> bool:
    return all(importlib.util.find_spec(m) is not None for m in ("rapt.syntax", "rapt.model.build"))


def _check_parses(task):
    from rapt.pipeline import check_source
    checked = check_source(task.source, "<generated>")
    errors = [d for d in checked.diagnostics.items if d.severity.value == "error"]
    assert not errors, f"{[d.message for d in errors]}\n{task.source}"
    model = checked.model
    assert model is not None
    # the parsed program satisfies every relation at the true poses
    oracle.assert_all_hold(model, task.true_poses, tol=1e-9)
    # and it is the program the generator meant
    if task.model is not None:
        assert list(model.bodies) == list(task.model.bodies)
        for b, body in task.model.bodies.items():
            for f, feat in body.features.items():
                got = model.bodies[b].features[f]
                assert got.kind is feat.kind
                np.testing.assert_allclose(got.feature2body, feat.feature2body, atol=1e-12)
        assert [(r.kind, r.situation, r.span.line) for r in model.relations] == \
            [(r.kind, r.situation, r.span.line) for r in task.model.relations]
        assert [(a.kind, a.situation, a.body, a.amount, a.other) for a in model.actions] == \
            [(a.kind, a.situation, a.body, a.amount, a.other) for a in task.model.actions]
        assert len(model.situations) == task.n_situations


@pytest.mark.skipif(not _parser_ready(), reason="rapt.syntax / rapt.model.build not written yet")
@pytest.mark.parametrize("seed", range(8))
def test_generated_sources_are_valid_programs(seed):
    kinds = list(KIND_SETS.values())[seed % 3]
    _check_parses(gen.generate(seed, 7, kinds=kinds, family=gen.FAMILIES[seed % 4],
                               situations=1 + seed % 4))
    if seed == 0:
        _check_parses(gen.chain_task(10))
        _check_parses(gen.generate(5, 5, inconsistent=False, with_actions=True))


@pytest.mark.skipif(not _parser_ready(), reason="rapt.syntax / rapt.model.build not written yet")
def test_inconsistent_sources_still_parse():
    from rapt.pipeline import check_source
    t = gen.generate(1, 4, inconsistent=True)
    checked = check_source(t.source)
    assert checked.model is not None, [d.message for d in checked.diagnostics.items]
