"""Every row of DESIGN.md's intersection and product tables, checked numerically with
random geometry: the kind and data computed by the algebra, against Lie-algebra spans,
numerical ranks and members, at the subgroup and at the coset level."""
from __future__ import annotations

from collections.abc import Callable
from typing import NamedTuple

import numpy as np
import pytest
from hypothesis import given

from rapt.algebra import subgroups as sg
from rapt.algebra.compose import compose_cosets, intersect_subgroups, product_subgroup
from rapt.algebra.cosets import Coset
from rapt.algebra.intersect import intersect
from rapt.algebra.subgroups import Subgroup, SubgroupKind
from rapt.algebra import transforms as tf

from tests.algebra.algebra_helpers import (
    SETTINGS, TOL, algebra_sum_closed, assert_member, common_twists, member, parallel,
    perp_unit, point, pose, product_rank, same_line, seeds, span_rank, unit,
)

K = SubgroupKind
Rng = np.random.Generator
Check = Callable[[Subgroup], None]


class Row(NamedTuple):
    name: str
    build: Callable[[Rng], tuple[Subgroup, Subgroup, Check]]
    kind: SubgroupKind | None


def _none(_: Subgroup) -> None:
    return None


def _normalized(v: np.ndarray) -> np.ndarray:
    return v / np.linalg.norm(v)


def _oblique(rng: Rng, u: np.ndarray) -> np.ndarray:
    """A direction neither parallel nor perpendicular to u."""
    return _normalized(0.6 * u + 0.8 * perp_unit(rng, u))


# -- intersections ----------------------------------------------------------------------------
def gg_nonparallel(rng: Rng):
    n1, n2 = unit(rng), unit(rng)
    return sg.planar(n1), sg.planar(n2), lambda H: _assert(parallel(H.direction, np.cross(n1, n2)))


def gg_parallel(rng: Rng):
    n = unit(rng)
    return sg.planar(n), sg.planar(-n), lambda H: _assert(parallel(H.direction, n))


def cg_perp(rng: Rng):
    n, c = unit(rng), point(rng, 5)
    return sg.cylinder(c, n), sg.planar(n), lambda H: _assert(same_line(H.point, H.direction, c, n))


def cg_parallel(rng: Rng):
    n = unit(rng)
    a = perp_unit(rng, n)
    return sg.cylinder(point(rng, 5), a), sg.planar(n), lambda H: _assert(parallel(H.direction, a))


def cg_oblique(rng: Rng):
    n = unit(rng)
    return sg.cylinder(point(rng, 5), _oblique(rng, n)), sg.planar(n), _none


def cc_same(rng: Rng):
    u, c = unit(rng), point(rng, 5)
    return sg.cylinder(c, u), sg.cylinder(c + 3.0 * u, -u), lambda H: _assert(same_line(H.point, H.direction, c, u))


def cc_parallel(rng: Rng):
    u, c = unit(rng), point(rng, 5)
    return (sg.cylinder(c, u), sg.cylinder(c + 4.0 * perp_unit(rng, u), u),
            lambda H: _assert(parallel(H.direction, u)))


def cc_intersecting(rng: Rng):
    c = point(rng, 5)
    return sg.cylinder(c, unit(rng)), sg.cylinder(c, unit(rng)), _none


def cc_skew(rng: Rng):
    u, c = unit(rng), point(rng, 5)
    w = perp_unit(rng, u)
    return sg.cylinder(c, u), sg.cylinder(c + 3.0 * w, _oblique(rng, u)), _none


def ss(rng: Rng):
    c1, c2 = point(rng, 5), point(rng, 5)
    return sg.sphere(c1), sg.sphere(c2), lambda H: _assert(same_line(H.point, H.direction, c1, _normalized(c2 - c1)))


def sg_row(rng: Rng):
    c, n = point(rng, 5), unit(rng)
    return sg.sphere(c), sg.planar(n), lambda H: _assert(same_line(H.point, H.direction, c, n))


def sc_on_axis(rng: Rng):
    c, u = point(rng, 5), unit(rng)
    return sg.sphere(c + 2.5 * u), sg.cylinder(c, u), lambda H: _assert(same_line(H.point, H.direction, c, u))


def sc_off_axis(rng: Rng):
    c, u = point(rng, 5), unit(rng)
    return sg.sphere(c + 2.0 * perp_unit(rng, u)), sg.cylinder(c, u), _none


def xx(rng: Rng):
    return sg.schoenflies(unit(rng)), sg.schoenflies(unit(rng)), _none


def xg(rng: Rng):
    v = unit(rng)
    return sg.schoenflies(_oblique(rng, v)), sg.planar(v), lambda H: _assert(parallel(H.direction, v))


def xc(rng: Rng):
    v = unit(rng)
    return sg.schoenflies(_oblique(rng, v)), sg.cylinder(point(rng, 5), v), lambda H: _assert(parallel(H.direction, v))


def tg(rng: Rng):
    u = unit(rng)
    return sg.translation_space(), sg.planar(u), lambda H: _assert(parallel(H.direction, u))


def tc(rng: Rng):
    u = unit(rng)
    return sg.translation_space(), sg.cylinder(point(rng, 5), u), lambda H: _assert(parallel(H.direction, u))


def rr_parallel(rng: Rng):
    u, c = unit(rng), point(rng, 5)
    return sg.rotation(c, u), sg.rotation(c + 3.0 * perp_unit(rng, u), u), _none


def rr_concurrent(rng: Rng):
    c = point(rng, 5)
    return sg.rotation(c, unit(rng)), sg.rotation(c, unit(rng)), _none


def hc(rng: Rng):
    u, c, p = unit(rng), point(rng, 5), float(rng.uniform(0.5, 3.0))
    return (sg.screw(c, u, p), sg.cylinder(c - 2.0 * u, u),
            lambda H: _assert(same_line(H.point, H.direction, c, u) and abs(H.pitch - p) < 1e-9))


def yg(rng: Rng):
    u, p = unit(rng), float(rng.uniform(0.5, 3.0))
    return sg.translating_screw(u, p), sg.planar(u), lambda H: _assert(parallel(H.direction, u))


INTERSECTIONS = [
    Row("G&G non-parallel normals = T(n1 x n2)", gg_nonparallel, K.TU),
    Row("G&G parallel = G (redundant, 3 conditions)", gg_parallel, K.G),
    Row("C&G axis perpendicular to plane = R", cg_perp, K.R),
    Row("C&G axis parallel to plane = T(axis)", cg_parallel, K.TU),
    Row("C&G oblique = E", cg_oblique, K.E),
    Row("C&C same axis = C", cc_same, K.C),
    Row("C&C parallel distinct = T(u)", cc_parallel, K.TU),
    Row("C&C intersecting = E", cc_intersecting, K.E),
    Row("C&C skew = E", cc_skew, K.E),
    Row("S&S = R(line through centres)", ss, K.R),
    Row("S&G = R", sg_row, K.R),
    Row("S&C centre on axis = R", sc_on_axis, K.R),
    Row("S&C centre off axis = E", sc_off_axis, K.E),
    Row("X(u)&X(v) = T", xx, K.T),
    Row("X(u)&G(v), u not parallel v = T(plane perp v)", xg, K.TP),
    Row("X(u)&C(v) = T(v)", xc, K.TU),
    Row("T&G(u) = T(P perp u)", tg, K.TP),
    Row("T&C = T(u)", tc, K.TU),
    Row("R&R distinct, parallel = E", rr_parallel, K.E),
    Row("R&R distinct, concurrent = E", rr_concurrent, K.E),
    Row("H&C same axis = H", hc, K.H),
    Row("Y(u,p)&G(u) = T(P)", yg, K.TP),
]


def _assert(ok: bool) -> None:
    assert ok, "the result's geometric data does not match the row"


@pytest.mark.parametrize("row", INTERSECTIONS, ids=[r.name for r in INTERSECTIONS])
@SETTINGS
@given(seed=seeds)
def test_intersection_table_row(row: Row, seed: int) -> None:
    rng = np.random.default_rng(seed)
    H1, H2, check = row.build(rng)
    g = pose(rng, 10.0)  # anywhere in space: the row is about relative geometry
    H1, H2, unmove = H1.conjugate(g), H2.conjugate(g), tf.inverse(g)
    I = intersect_subgroups(H1, H2, TOL)
    assert I.kind is row.kind
    check(I.conjugate(unmove))
    # numerically: the dimension of the common Lie algebra, its motions in I, I's in both
    common = common_twists(H1, H2)
    assert span_rank(common) == I.dim
    for xi in common:
        assert_member(I, tf.exp(xi * rng.normal()), "common motion")
    for _ in range(3):
        h = member(I, rng)
        assert_member(H1, h, "I in H1")
        assert_member(H2, h, "I in H2")
    # and as cosets through a common point, with the condition count
    x = pose(rng)
    c1, c2 = Coset(H1, member(H1, rng) @ x), Coset(H2, member(H2, rng) @ x)
    r = intersect(c1, c2, TOL)
    assert r.consistent and r.coset is not None and r.coset.group.kind is row.kind
    assert_member(r.coset, x, "common point")
    I4 = np.eye(4)
    assert r.conditions == 6 - product_rank(Coset(H1, I4), Coset(H2, I4), rng)
    assert r.redundant == (I.dim in (H1.dim, H2.dim))
    if row.build is gg_parallel:
        assert r.redundant and r.conditions == 3


# -- products -----------------------------------------------------------------------------------
def p_tt(rng: Rng):
    u, v = unit(rng), unit(rng)
    return sg.translation_line(u), sg.translation_line(v), lambda H: _assert(parallel(H.direction, np.cross(u, v)))


def p_rt_axis(rng: Rng):
    u, c = unit(rng), point(rng, 5)
    return sg.rotation(c, u), sg.translation_line(u), lambda H: _assert(same_line(H.point, H.direction, c, u))


def p_r_tp(rng: Rng):
    u, c = unit(rng), point(rng, 5)
    return sg.rotation(c, u), sg.translation_plane(u), lambda H: _assert(parallel(H.direction, u))


def p_h_tp(rng: Rng):
    u, c, p = unit(rng), point(rng, 5), float(rng.uniform(0.5, 3.0))
    return (sg.screw(c, u, p), sg.translation_plane(u),
            lambda H: _assert(parallel(H.direction, u) and abs(H.pitch - p) < 1e-9))


def p_g_c(rng: Rng):
    u = unit(rng)
    return sg.planar(u), sg.cylinder(point(rng, 5), u), lambda H: _assert(parallel(H.direction, u))


def p_g_t(rng: Rng):
    u = unit(rng)
    return sg.planar(u), sg.translation_line(u), lambda H: _assert(parallel(H.direction, u))


def p_g_g(rng: Rng):
    u = unit(rng)
    return sg.planar(u), sg.planar(-u), lambda H: _assert(parallel(H.direction, u))


def p_s_t(rng: Rng):
    return sg.sphere(point(rng, 5)), sg.translation_space(), _none


def n_rt_perp(rng: Rng):
    u = unit(rng)
    return sg.rotation(point(rng, 5), u), sg.translation_line(perp_unit(rng, u)), _none


def n_rr_parallel(rng: Rng):
    u, c = unit(rng), point(rng, 5)
    return sg.rotation(c, u), sg.rotation(c + 3.0 * perp_unit(rng, u), u), _none


def n_rr_concurrent(rng: Rng):
    c = point(rng, 5)
    return sg.rotation(c, unit(rng)), sg.rotation(c, unit(rng)), _none


def n_cc(rng: Rng):
    return sg.cylinder(point(rng, 5), unit(rng)), sg.cylinder(point(rng, 5), unit(rng)), _none


def n_ct_perp(rng: Rng):
    u = unit(rng)
    return sg.cylinder(point(rng, 5), u), sg.translation_line(perp_unit(rng, u)), _none


def n_st(rng: Rng):
    return sg.sphere(point(rng, 5)), sg.translation_line(unit(rng)), _none


def n_gz_rx(rng: Rng):
    z = unit(rng)
    return sg.planar(z), sg.rotation(point(rng, 5), perp_unit(rng, z)), _none


def n_gz_gx(rng: Rng):
    z = unit(rng)
    return sg.planar(z), sg.planar(perp_unit(rng, z)), _none


def n_xx(rng: Rng):
    return sg.schoenflies(unit(rng)), sg.schoenflies(unit(rng)), _none


def n_sg(rng: Rng):
    return sg.sphere(point(rng, 5)), sg.planar(unit(rng)), _none


def n_xr(rng: Rng):
    u = unit(rng)
    return sg.schoenflies(u), sg.rotation(point(rng, 5), _oblique(rng, u)), _none


PRODUCTS = [
    Row("T(u)T(v) = T(P)", p_tt, K.TP),
    Row("R T(axis) = C", p_rt_axis, K.C),
    Row("R(u) T(P perp u) = G(u)", p_r_tp, K.G),
    Row("H T(P perp u) = Y", p_h_tp, K.Y),
    Row("G(u) C(parallel u) = X(u)", p_g_c, K.X),
    Row("G(u) T(u) = X(u)", p_g_t, K.X),
    Row("G(u)G(u) = G(u)", p_g_g, K.G),
    Row("S T = D", p_s_t, K.D),
    Row("not: R T(perp axis)", n_rt_perp, None),
    Row("not: R R parallel", n_rr_parallel, None),
    Row("not: R R concurrent", n_rr_concurrent, None),
    Row("not: C C", n_cc, None),
    Row("not: C T(perp)", n_ct_perp, None),
    Row("not: S T(u)", n_st, None),
    Row("not: G(z) R(x)", n_gz_rx, None),
    Row("not: G(z) G(x)", n_gz_gx, None),
    Row("not: X(u) X(v)", n_xx, None),
    Row("not: S G", n_sg, None),
    Row("not: X R(not parallel)", n_xr, None),
]


@pytest.mark.parametrize("row", PRODUCTS, ids=[r.name for r in PRODUCTS])
@SETTINGS
@given(seed=seeds)
def test_product_table_row(row: Row, seed: int) -> None:
    rng = np.random.default_rng(seed)
    H1, H2, check = row.build(rng)
    g = pose(rng, 10.0)
    H1, H2, unmove = H1.conjugate(g), H2.conjugate(g), tf.inverse(g)
    P = product_subgroup(H1, H2, TOL)
    I4 = np.eye(4)
    rank = product_rank(Coset(H1, I4), Coset(H2, I4), rng)
    assert algebra_sum_closed(H1, H2) == (row.kind is not None)
    if row.kind is None:
        assert P is None
    else:
        assert P is not None and P.kind is row.kind and P.dim == rank
        check(P.conjugate(unmove))
        for _ in range(3):
            assert_member(P, member(H1, rng) @ member(H2, rng), "h1 h2")
            assert_member(P, member(H2, rng) @ member(H1, rng), "h2 h1 (the product commutes as sets)")
    # the same at coset level: c1 c2 with c2's group transported onto H2 by c1's rep
    a1, a2 = pose(rng, 5.0), pose(rng, 5.0)
    c = compose_cosets(Coset(H1, a1), Coset(H2.conjugate(tf.inverse(a1)), a2), TOL)
    assert c.dim == rank
    assert (c.coset is None) == (row.kind is None)
    if c.coset is not None:
        assert c.coset.group.kind is row.kind
