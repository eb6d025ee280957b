"""rapt.algebra: rigid transforms, displacement subgroups, cosets and their algebra.

Independent of the language: everything here is geometry on 4x4 arrays.

Semantics worth knowing (details in each module):

- ``intersect(c1, c2, tol)``: ``conditions = 6 - dim(H1 H2)``; ``violation_linear`` (mm)
  and ``violation_angular`` (rad) are what no choice of members removes, ``violation`` the
  larger; ``consistent`` = both within ``tol``; ``redundant`` = consistent and one coset
  contains the other. The representative is ``h1 @ c1.rep`` with free angles taken as 0
  and the least translation in H1, so when c1 ⊆ c2 the result keeps ``c1.rep``.
- ``compose_cosets(c1, c2, tol)``: representative ``c1.rep @ c2.rep``; ``coset`` is None
  when H1 (c1.rep H2 c1.rep^-1) is not a subgroup; ``dim`` is the product set's dimension.
- Subgroup intersections are of identity components. Screws (H, Y) can make two cosets
  meet in a discrete family of cosets of that component; the one on the principal turn
  is returned.
- ``project`` is "rotation first, then translation": the nearest allowed rotation in the
  Frobenius sense, then the nearest translation; for a coset, applied to ``T @ rep^-1``.
"""
from __future__ import annotations

from . import transforms
from .compose import Composition, compose_cosets, intersect_subgroups, product_dim, product_subgroup
from .cosets import Coset
from .intersect import Intersection, intersect
from .relations import (
    against_faces, coaxial, coplanar, fits, fix, free, identity_link, parlel, prismatic, twist,
)
from .subgroups import DIM, Subgroup, SubgroupKind
from .tolerance import DEFAULT_TOL, Tolerance

__all__ = [
    "transforms", "Coset", "Subgroup", "SubgroupKind", "DIM", "Tolerance", "DEFAULT_TOL",
    "against_faces", "coplanar", "fits", "coaxial", "parlel", "fix", "prismatic", "twist",
    "free", "identity_link", "Intersection", "intersect", "Composition", "compose_cosets",
    "product_dim", "product_subgroup", "intersect_subgroups",
]
