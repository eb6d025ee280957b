"""Freedom where the reduction leaves a cycle it cannot close (a four-bar linkage), with a
tree hanging below it: linearised on the cycle, spans below; checked against the oracle."""
from __future__ import annotations

from rapt.pipeline import solve_source
from tests.support import oracle


def _hinge(a: str, b: str, x: float, y: float, n: int) -> tuple[list[str], list[str], list[str]]:
    fa = [f"  H{n} = HOLE/ {x},{y},0, 0,0,1, 2", f"  P{n} = FACE/ {x},{y},0, 0,0,1"]
    fb = [f"  S{n} = SHAFT/ {x},{y},0, 0,0,-1, 2", f"  Q{n} = FACE/ {x},{y},0, 0,0,-1"]
    rel = [f"FITS / S{n} OF {b}, H{n} OF {a}", f"AGAINST / Q{n} OF {b}, P{n} OF {a}"]
    return fa, fb, rel


def _four_bar_with_a_tail() -> str:
    # every body drawn in place (pose = identity satisfies every relation): a generic four-bar
    hinges = [("G", "A", 0, 0), ("A", "B", 10, 0), ("B", "C", 12, 9), ("G", "C", 0, 8), ("C", "D", 5, 5),
              ("D", "E", 7, 2)]
    feats: dict[str, list[str]] = {k: [] for k in "GABCDE"}
    rels: list[str] = []
    for n, (a, b, x, y) in enumerate(hinges):
        fa, fb, rel = _hinge(a, b, x, y, n)
        feats[a] += fa
        feats[b] += fb
        rels += rel
    lines = []
    for body, fs in feats.items():
        lines += [f"{body} = BODY/", *fs, "TERBOD"]
    return "\n".join(lines + ["FIX / G"] + rels) + "\n"


def test_four_bar_keeps_one_freedom_and_the_tail_adds_its_hinges():
    solved = solve_source(_four_bar_with_a_tail())
    assert not solved.diagnostics.has_errors, [d.message for d in solved.diagnostics]
    sol = solved.solution
    assert sol is not None and sol.complete
    # the cycle (at most four bodies) goes to the numeric branch search, which enumerates
    # its assemblies; the ground stays placed by the rules
    methods = {b: p.method.value for b, p in sol.situations[0].bodies.items()}
    assert methods["G"] == "symbolic" and set(methods.values()) <= {"symbolic", "numeric"}
    poses = {(b, 0): p.pose for b, p in sol.situations[0].bodies.items()}
    oracle.assert_all_hold(solved.model, poses, tol=1e-9)
    want = oracle.dof_by_jacobian(solved.model, poses)
    got = {key: sol.dof(*key) for key in want}
    assert got == want
    assert got[("A", 0)] == 1 and got[("B", 0)] == 1 and got[("C", 0)] == 1  # the linkage's one freedom
    assert got[("D", 0)] == 2 and got[("E", 0)] == 3                          # plus one per hinge below


def test_four_bar_plain_walk_gives_the_same_freedoms():
    """The linearised part and the tree below it, by the plain walk and by the streamed one."""
    from rapt.algebra.tolerance import DEFAULT_TOL
    from rapt.diagnostics import Diagnostics
    from rapt.network.build import build_network
    from rapt.pipeline import check_source
    from rapt.reduce import reduce_network
    from rapt.solve.freedom import compute_freedoms, freedoms_plain
    from rapt.solve.placement import place_nodes
    from rapt.solve.solver import model_scale

    model = check_source(_four_bar_with_a_tail()).model
    assert model is not None
    scale = model_scale(model)
    tol = DEFAULT_TOL.scaled(scale)
    net = build_network(model)
    placed = place_nodes(net, reduce_network(net, Diagnostics(), tol=tol), tol)
    fast = compute_freedoms(net, placed, tol, scale)
    plain = freedoms_plain(net, placed, tol, scale)
    assert fast.keys() == plain.keys() and sorted(fr.dof for fr in fast.values()) == [1, 1, 1, 2, 3]
    for n, fr in plain.items():
        assert (fr.dof, fr.description) == (fast[n].dof, fast[n].description)
        assert fr.twists.shape == fast[n].twists.shape and (fr.twists == fast[n].twists).all()


def test_the_four_bar_says_its_bodies_move_together_and_only_instantaneously_so():
    sol = solve_source(_four_bar_with_a_tail()).solution
    assert sol is not None
    a = sol.placement("A", 0).freedom
    assert a.instantaneous and set(a.shared_with) >= {"B", "C"}
    assert a.describe().startswith("1 dof, coupled with B, C") and "instantaneously" in a.describe()
    # the ground is not part of it
    assert sol.placement("G", 0).freedom.shared_with == ()
