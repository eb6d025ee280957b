"""The numeric back end: what the reduction leaves, solved on SE(3).

Unknowns are the unsettled component roots: every body instance the reduction folded
into a root follows it rigidly, and instances of settled components are fixed values.
Residuals are the program's statements as written (`statement_terms`), orientation signs
kept, with the analytic derivatives of `rapt.solve.jacobians`. A solution is accepted
when every scaled residual is below `ACCEPT_TOL` (length residuals relative to
max(1, L), L the task's length scale).

One module per concept, in the order they run:

    grouping   the unknowns split into independent groups (`build_groups`), settled bodies
               with freedom left promoted into them
    system     a group's least-squares system (`System`): residual and Jacobian, dense or sparse
    levenberg  the solver loop (`levenberg_marquardt` -> `Fit`)
    starts     other starting poses (`other_starts`) and `multistart`
    biconnected the blocks of a group's graph (biconnected components), in order from the ground
    buildup    the incremental build-up for a seed far from any solution (`build_up`)
    decomposition a start solved block by block (`decomposed_start`)
    branches   the discrete solutions of a group (`solve_group`), their order and combinations
    nullspace  the freedom left: null space of the Jacobian (`null_basis`), per-root share
               (`root_freedom`)
    conflicts  deletion filtering to a minimal set of statements (`report_conflict`)
    residue    the entry point `solve_residue`
    tolerances the thresholds
"""
from __future__ import annotations

from rapt.solve.numeric.levenberg import Fit, levenberg_marquardt
from rapt.solve.numeric.nullspace import null_basis, root_freedom
from rapt.solve.numeric.residue import solve_residue
from rapt.solve.numeric.system import System
from rapt.solve.numeric.tolerances import ACCEPT_TOL

__all__ = ["ACCEPT_TOL", "Fit", "System", "levenberg_marquardt", "null_basis", "root_freedom", "solve_residue"]
