"""A contact that is no coset, between bodies the coset relations already fix: it is
checked at their positions and, holding there, is redundant, not left unsolved (found
by bench/bench_corpus.py: a generated task reported "not solved" with every body placed)."""
from __future__ import annotations

from rapt.diagnostics import Code
from rapt.pipeline import solve_source
from tests.support import oracle
from tests.support.generator import ALL_KINDS, generate


def test_contacts_between_rigidly_placed_bodies_are_checked_and_redundant() -> None:
    task = generate(56042, 4, family="mix", kinds=ALL_KINDS, situations=3, with_actions=True)
    solved = solve_source(task.source, "<corpus 506>")
    sol = solved.solution
    assert not solved.diagnostics.has_errors and sol is not None
    assert sol.complete and sol.residue == []
    assert Code.UNRESOLVED not in {d.code for d in solved.diagnostics}
    poses = {(b, s.index): p.pose for s in sol.situations for b, p in s.bodies.items()}
    oracle.assert_all_hold(solved.model, poses, tol=1e-9)
    redundant = sorted(d.span.line for d in solved.diagnostics if d.code is Code.REDUNDANT and d.span)
    lines = task.source.splitlines()
    assert redundant and all("SH" in lines[n - 1] for n in redundant)   # the face/shaft contacts
    for (body, s), pose in task.true_poses.items():
        if (body, s) in task.unique:
            assert abs(sol.pose(body, s) - pose).max() < 1e-7


def test_a_contact_violated_between_rigid_bodies_is_still_a_conflict() -> None:
    """The same program with B0's face FC3 moved 1 mm along its normal: the shaft no longer
    touches it where the coset relations put the bodies, an error naming that contact."""
    task = generate(56042, 4, family="mix", kinds=ALL_KINDS, situations=3, with_actions=True)
    lines = task.source.splitlines()
    start = lines.index("B0 = BODY/")
    i = next(n for n in range(start, len(lines)) if lines[n].strip().startswith("FC3 = FACE/"))
    head, numbers = lines[i].split("/", 1)
    x, y, z, nx, ny, nz = (float(v) for v in numbers.split(","))
    lines[i] = f"{head}/ {x + nx}, {y + ny}, {z + nz}, {nx}, {ny}, {nz}"
    solved = solve_source("\n".join(lines) + "\n", "<corpus 506, moved>")
    errors = solved.diagnostics.errors
    assert errors and errors[0].code in (Code.INCONSISTENT, Code.NO_SOLUTION_FOUND), [d.message for d in errors]
    contact = next(n + 1 for n, ln in enumerate(lines) if ln.startswith("AGAINST / SH1 OF B2, FC3 OF B0"))
    named = {errors[0].span.line if errors[0].span else 0} | {sp.line for _, sp in errors[0].notes if sp}
    assert contact in named, (contact, named, errors[0].message)
