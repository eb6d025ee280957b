"""rapt.algebra: rigid transforms, displacement subgroups, cosets and their algebra.

Independent of the language: everything here is geometry on 4x4 arrays.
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
