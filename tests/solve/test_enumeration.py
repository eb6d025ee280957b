"""Every discrete solution, by a complete method: small loops with known solution counts,
a singular (toggle) position, the true count of combined branches, and an honest error
when the numeric search fails. Checked against the independent oracle."""
from __future__ import annotations

import numpy as np
import pytest

from rapt.diagnostics import Code
from rapt.pipeline import SolveOptions, solve_source
from rapt.solve.numeric.homotopy import start_roots, track
from tests.support import oracle


def _hinge(a: str, b: str, x: float, y: float, n: int) -> tuple[list[str], list[str], list[str]]:
    fa = [f"  H{n} = HOLE/ {x},{y},0, 0,0,1, 2", f"  P{n} = FACE/ {x},{y},0, 0,0,1"]
    fb = [f"  S{n} = SHAFT/ {x},{y},0, 0,0,-1, 2", f"  Q{n} = FACE/ {x},{y},0, 0,0,-1"]
    return fa, fb, [f"FITS / S{n} OF {b}, H{n} OF {a}", f"AGAINST / Q{n} OF {b}, P{n} OF {a}"]


def linkage(hinges: list[tuple[str, str, float, float]], copies: int = 1) -> str:
    """Revolute joints (FITS + AGAINST) drawn in place; `copies` independent copies."""
    lines: list[str] = []
    rels: list[str] = []
    for c in range(copies):
        feats: dict[str, list[str]] = {}
        for n, (a, b, x, y) in enumerate(hinges):
            a2, b2 = (a if a == "G" or copies == 1 else f"{a}{c}"), (b if b == "G" or copies == 1 else f"{b}{c}")
            fa, fb, rel = _hinge(a2, b2, x, y, 10 * c + n)
            feats.setdefault(a2, []).extend(fa)
            feats.setdefault(b2, []).extend(fb)
            rels += rel
        for body, fs in feats.items():
            if body == "G" and c:
                continue
            lines += [f"{body} = BODY/", *fs, "TERBOD"]
    if copies > 1:  # the ground's features of every copy in one body
        ground = [ln for c in range(copies) for n, (a, b, x, y) in enumerate(hinges) if a == "G"
                  for ln in _hinge("G", b, x, y, 10 * c + n)[0]]
        lines = [ln for ln in lines]
        start = lines.index("G = BODY/")
        end = lines.index("TERBOD", start)
        lines[start + 1:end] = ground
    return "\n".join(lines + ["FIX / G"] + rels + ["FINI"]) + "\n"


TRIANGLE = [("G", "A", 0, 0), ("A", "B", 10, 0), ("G", "B", 4, 7)]
TOGGLE = [("G", "A", 0, 0), ("A", "B", 10, 0), ("G", "B", 20, 0)]


def _solve(source: str, **opts: object):
    solved = solve_source(source, "<test>", SolveOptions(**opts))  # type: ignore[arg-type]
    assert not solved.diagnostics.has_errors, [d.message for d in solved.diagnostics]
    return solved


def _poses(sol) -> dict:
    return {(b, s.index): p.pose for s in sol.situations for b, p in s.bodies.items()}


def test_the_start_system_has_every_root_of_unity() -> None:
    roots = start_roots([2, 3])
    assert roots.shape == (6, 2)
    np.testing.assert_allclose(roots[:, 0] ** 2, 1.0, atol=1e-12)
    np.testing.assert_allclose(roots[:, 1] ** 3, 1.0, atol=1e-12)


def test_the_homotopy_finds_every_root_of_a_small_system() -> None:
    # x^2 = 2 and x y = 1: two real roots (+-sqrt 2, +-1/sqrt 2); total degree 4, the
    # other two at infinity (w = 0); homogeneous in (w, x, y)
    def F(X: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        w, x, y = X[:, 0], X[:, 1], X[:, 2]
        f = np.stack([x * x - 2.0 * w * w, x * y - w * w], axis=1)
        J = np.zeros((X.shape[0], 2, 3), dtype=complex)
        J[:, 0, 0] = -4 * w
        J[:, 0, 1] = 2 * x
        J[:, 1, 0] = -2 * w
        J[:, 1, 1] = y
        J[:, 1, 2] = x
        return f, J

    ends = track(F, [2, 2], np.random.default_rng(1))
    assert ends.failed == 0 and ends.paths == 4 and len(ends.points) == 2
    real = sorted(float(p[0].real) for p in ends.points if np.max(np.abs(p.imag)) < 1e-8)
    np.testing.assert_allclose(real, [-np.sqrt(2), np.sqrt(2)], atol=1e-9)


def test_a_rigid_triangle_declared_assembled_has_its_mirror_too() -> None:
    solved = _solve(linkage(TRIANGLE))
    sol = solved.solution
    assert sol.branches == 2 and sol.branches_complete
    for k in range(2):
        s = _solve(linkage(TRIANGLE), branch=k).solution
        oracle.assert_all_hold(solved.model, _poses(s), tol=1e-9)
        assert s.dof("A", 0) == 0 and s.dof("B", 0) == 0
    a = _solve(linkage(TRIANGLE), branch=0).solution.pose("B", 0)
    b = _solve(linkage(TRIANGLE), branch=1).solution.pose("B", 0)
    assert np.max(np.abs(a - b)) > 1.0   # the mirror assembly is another place


def test_a_branch_past_the_count_is_a_usage_error() -> None:
    solved = solve_source(linkage(TRIANGLE), "<test>", SolveOptions(branch=2))
    assert [d.code for d in solved.diagnostics.errors] == [Code.BAD_BRANCH]
    assert "2 branches" in solved.diagnostics.errors[0].message


def test_the_block_on_a_fence_and_a_stop_has_two_solutions_and_says_so_completely() -> None:
    from pathlib import Path

    src = (Path(__file__).resolve().parents[2] / "examples" / "pin_against_wall.rapt").read_text()
    sol = _solve(src).solution
    assert sol.branches == 2 and sol.branches_complete


def test_the_toggle_triangle_is_rigid_singular_and_one_branch() -> None:
    solved = _solve(linkage(TOGGLE))
    sol = solved.solution
    assert sol.branches == 1 and sol.branches_complete
    assert sol.dof("A", 0) == 0 and sol.dof("B", 0) == 0
    warnings = [d for d in solved.diagnostics if d.code is Code.SINGULAR]
    assert warnings and "A" in warnings[0].message and "B" in warnings[0].message
    # located near the flat position (the double root), every relation holding
    oracle.assert_all_hold(solved.model, _poses(sol), tol=1e-9)
    assert np.max(np.abs(sol.pose("B", 0)[:3, 3])) < 1e-4


@pytest.mark.slow
def test_independent_triangles_multiply_their_counts() -> None:
    sol = _solve(linkage(TRIANGLE, copies=4)).solution
    assert sol.branches == 16 and sol.branches_complete


def _plain_square(form, coef, live, Lam, D):  # type: ignore[no-untyped-def]
    """`enumerate.square_plain` homogenized as written, for the projective homotopy (away
    from infinity, where it blows up: the diverging paths are stopped before, at |x| =
    LATE_LARGE), each equation of the bound's degree D: the paths tracked on the plain rows."""
    from rapt.solve.numeric import enumerate as E

    plain = E.square_plain(form, coef, live, Lam)
    dg = np.array([D] * Lam.shape[0] + [2] * len(form.units), dtype=float)

    def F(Z):  # type: ignore[no-untyped-def]
        z = Z[:, :1]
        f0, J0 = plain(Z[:, 1:] / z)
        fh = z ** dg * f0
        Jy = (z ** (dg - 1.0))[:, :, None] * J0
        Jz0 = (dg * fh - np.einsum("pij,pj->pi", Jy, Z[:, 1:])) / z
        return fh, np.concatenate([Jz0[:, :, None], Jy], axis=2)

    F.degrees = [int(v) for v in dg]  # type: ignore[attr-defined]
    return F


def test_the_fast_rows_are_the_plain_ones(monkeypatch: pytest.MonkeyPatch) -> None:
    """The rows by matrix products against their reference (einsum, as written): every
    row and derivative equal to rounding along the triangle's paths (tracked on the rows,
    not on their expansion), and the same branches."""
    from rapt.solve.numeric import enumerate as E

    seen: list[float] = []
    fast_rows = E.rows
    monkeypatch.setattr(E, "square", _plain_square)

    def both(form, x, coef):  # type: ignore[no-untyped-def]
        r, J = fast_rows(form, x, coef)
        r0, J0 = E.rows_plain(form, x, coef)
        scale = (1.0 + float(np.max(np.abs(x)))) ** 2   # the triangle's rows: degree 2
        seen.append(max(float(np.max(np.abs(r - r0), initial=0.0)), float(np.max(np.abs(J - J0), initial=0.0)))
                    / scale)
        return r, J

    monkeypatch.setattr(E, "rows", both)
    fast = _solve(linkage(TRIANGLE)).solution
    assert seen and max(seen) < 1e-9
    monkeypatch.setattr(E, "rows", E.rows_plain)
    monkeypatch.setattr(E, "_poses_and_derivatives", E.poses_and_derivatives_plain)
    plain = _solve(linkage(TRIANGLE)).solution
    assert fast.branches == plain.branches == 2
    for b in ("A", "B"):
        np.testing.assert_allclose(fast.pose(b, 0), plain.pose(b, 0), atol=1e-9)


@pytest.mark.parametrize("hinges", [TRIANGLE, TOGGLE], ids=["triangle", "toggle"])
def test_the_expanded_system_is_the_plain_one(monkeypatch: pytest.MonkeyPatch, hinges: list) -> None:
    """The square system multiplied out into monomials (the homotopy's hot loop) against
    its reference (the poses rebuilt at every call): values and Jacobians equal to
    rounding at every point of every path, and the same branches when tracked plainly."""
    from rapt.solve.numeric import enumerate as E

    seen: list[float] = []
    fast_square = E.square

    def both(form, coef, live, Lam, D):  # type: ignore[no-untyped-def]
        fast = fast_square(form, coef, live, Lam, D)
        plain = E.square_plain(form, coef, live, Lam)
        assert all(d <= D for d in fast.degrees[:Lam.shape[0]])

        def F(Z):  # type: ignore[no-untyped-def]
            # z_0^d_i f_i(x) and its derivatives (in x: z_0^(d_i - 1) J; in z_0 by Euler's
            # relation), at every point not at infinity (where the affine reference is not)
            f, J = fast(Z)
            z0 = Z[:, 0]
            far = np.abs(z0) < 1e-3 * np.max(np.abs(Z), axis=1)
            Zi = Z[~far]
            if Zi.shape[0]:
                f0, J0 = plain(Zi[:, 1:] / Zi[:, :1])
                dg = np.array(fast.degrees, dtype=float)
                z = Zi[:, :1]
                fh = z ** dg * f0
                Jy = (z ** (dg - 1.0))[:, :, None] * J0
                Jz0 = (dg * fh - np.einsum("pij,pj->pi", Jy, Zi[:, 1:])) / z
                scale = (float(np.max(np.abs(Zi))) + 1.0) ** D
                seen.append(max(float(np.max(np.abs(f[~far] - fh))), float(np.max(np.abs(J[~far, :, 1:] - Jy))),
                                float(np.max(np.abs(J[~far, :, 0] - Jz0)))) / scale)
            return f, J

        F.degrees = fast.degrees  # type: ignore[attr-defined]
        return F

    monkeypatch.setattr(E, "square", both)
    fast = _solve(linkage(hinges)).solution
    assert seen and max(seen) < 1e-9

    monkeypatch.setattr(E, "square", _plain_square)
    plain = _solve(linkage(hinges)).solution
    assert fast.branches == plain.branches
    tol = 1e-6 if hinges is TRIANGLE else 1e-4   # the toggle's double root: to about sqrt(rounding)
    for b in ("A", "B"):
        np.testing.assert_allclose(fast.pose(b, 0), plain.pose(b, 0), atol=tol)


def test_the_expanded_system_is_the_plain_one_with_quaternions(monkeypatch: pytest.MonkeyPatch) -> None:
    """The same at random complex points, for every small group of random assemblies,
    spheres' and free bodies' unit quaternions (pose degree two) included."""
    from rapt.solve.numeric import enumerate as E
    from tests.support.generator import ALL_KINDS, generate

    forms: list = []
    formulate = E.formulate

    def keep(*args):  # type: ignore[no-untyped-def]
        form = formulate(*args)
        if form is not None and form.forms and form.nvars <= 8:
            forms.append(form)
        return form

    monkeypatch.setattr(E, "formulate", keep)
    for seed in range(6):
        solve_source(generate(seed, 8, family="loop", kinds=ALL_KINDS).source, "<test>")
    assert any(len(u) == 4 for f in forms for u in f.units)
    rng = np.random.default_rng(5)
    for form in forms:
        coef = E._member_coefficients(form)
        n = form.nvars
        m = E.rows_plain(form, np.zeros((1, n), dtype=complex), coef)[0].shape[1]
        need = n - len(form.units)
        Lam = rng.normal(size=(need, m)) + 1j * rng.normal(size=(need, m))
        live = np.arange(m)
        D = E._degree(form)
        fast = E.square(form, coef, live, Lam, D)
        plain = E.square_plain(form, coef, live, Lam)
        X = rng.normal(size=(5, n)) + 1j * rng.normal(size=(5, n))
        f, J = fast(np.concatenate([np.ones((5, 1)), X], axis=1))
        f0, J0 = plain(X)
        scale = (1.0 + float(np.max(np.abs(X)))) ** D * (1.0 + float(np.max(np.abs(Lam))))
        assert np.max(np.abs(f - f0)) < 1e-9 * scale and np.max(np.abs(J[:, :, 1:] - J0)) < 1e-9 * scale
        assert all(d <= D for d in fast.degrees)


FIXTURE_321 = """FIXTURE = BODY/
  BASE = FACE/ 0,0,0, 0,0,1
  SIDE = FACE/ 0,0,0, 0,1,0
  END  = FACE/ 0,0,0, 1,0,0
TERBOD
BLOCK = BODY/
  B1 = VERTEX/ 10,10,0
  B2 = VERTEX/ 90,10,0
  B3 = VERTEX/ 50,50,0
  S1 = VERTEX/ 20,0,10
  S2 = VERTEX/ 80,0,10
  E1 = VERTEX/ 0,30,20
TERBOD
FIX / FIXTURE
AGAINST / BASE OF FIXTURE, B1 OF BLOCK
AGAINST / BASE OF FIXTURE, B2 OF BLOCK
AGAINST / BASE OF FIXTURE, B3 OF BLOCK
AGAINST / SIDE OF FIXTURE, S1 OF BLOCK
AGAINST / SIDE OF FIXTURE, S2 OF BLOCK
AGAINST / END OF FIXTURE, E1 OF BLOCK
FINI
"""


def test_a_3_2_1_fixture_of_six_vertex_contacts_has_four_solutions_completely() -> None:
    """Three points on the base plane, two on the side, one on the end: the base plane
    maps to it face up or face down, the side line runs +x or -x along the side plane:
    four placements, each a rigid motion, found by the complete enumeration (a single free
    body: a quaternion and a translation, 128 paths by the true degrees)."""
    solved = _solve(FIXTURE_321)
    sol = solved.solution
    assert sol.branches == 4 and sol.branches_complete
    rotations = []
    for k in range(4):
        s = _solve(FIXTURE_321, branch=k).solution
        oracle.assert_all_hold(solved.model, _poses(s), tol=1e-9)
        assert s.dof("BLOCK", 0) == 0
        rotations.append(np.round(s.pose("BLOCK", 0)[:3, :3]).astype(int))
    # the four are the identity and the half turns about x, y and z (z up or down, x along
    # +x or -x), each once
    expected = [np.diag(d) for d in ((1, 1, 1), (1, -1, -1), (-1, 1, -1), (-1, -1, 1))]
    assert sorted(r.tobytes() for r in rotations) == sorted(e.tobytes() for e in expected)
