"""The paper's chaining rule: the product of two cosets c1 · c2 = {x @ y}.

H1 a1 H2 a2 = H1 (a1 H2 a1^-1) a1 a2 = H1 H2' a1 a2. It is a coset exactly when the
product set H1 H2' is a subgroup (then H1 H2' = H2' H1); either way its dimension is
dim H1 + dim H2' - dim(H1 ∩ H2').

>>> import numpy as np
>>> from .relations import prismatic, twist
>>> r = compose_cosets(twist(np.eye(4)), prismatic(np.eye(4)))
>>> r.coset.group.kind.name, r.dim
('C', 2)
"""
from __future__ import annotations


from . import _structure
from rapt.constructors import fast_constructor
from .cosets import Coset, _coset
from .subgroups import Subgroup
from .tolerance import DEFAULT_TOL, Tolerance

from rapt.records import record

__all__ = ["Composition", "compose_cosets", "product_dim", "product_subgroup", "intersect_subgroups"]


@record(frozen=True, eq=False, slots=True)
class Composition:
    """``coset``: the product as one coset, or None when it is not one; ``dim``: its dimension."""

    coset: Coset | None
    dim: int

    @property
    def expressible(self) -> bool:
        return self.coset is not None


def compose_cosets(c1: Coset, c2: Coset, tol: Tolerance = DEFAULT_TOL) -> Composition:
    """c1 · c2; for links a-b (b2a in c1) and b-c (c2b in c2) this is the link a-c.

    The representative is c1.rep @ c2.rep.
    """
    H2t = c2.group.conjugate(c1.rep)
    H = _structure.product_subgroup(c1.group, H2t, tol)
    if H is not None:  # the product is the subgroup H: its dimension is H's (tests hold them equal)
        return _composition(_coset(H, c1.rep @ c2.rep), H.dim)
    return _composition(None, _structure.product_dim(c1.group, H2t, tol))


# frozen: the generated constructor is cheaper than its __init__
_composition = fast_constructor(Composition)


def product_dim(H1: Subgroup, H2: Subgroup, tol: Tolerance = DEFAULT_TOL) -> int:
    """Dimension of the product set H1 H2 (a subgroup or not)."""
    return _structure.product_dim(H1, H2, tol)


def product_subgroup(H1: Subgroup, H2: Subgroup, tol: Tolerance = DEFAULT_TOL) -> Subgroup | None:
    """H1 H2 when that set is a subgroup, else None."""
    return _structure.product_subgroup(H1, H2, tol)


def intersect_subgroups(H1: Subgroup, H2: Subgroup, tol: Tolerance = DEFAULT_TOL) -> Subgroup:
    """H1 ∩ H2 (identity component)."""
    return _structure.intersect_subgroups(H1, H2, tol)
