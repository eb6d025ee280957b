"""EAIK's closed-form inverse kinematics for a chain of revolute joints.

The chain is handed to EAIK as joint axes H and offsets P in the base frame at joint zero
(the product-of-exponentials form EAIK solves: flange2base(q) = exp(h1 q1) ... exp(hn qn)
times the flange at zero), in metres, with the flange's orientation at zero as EAIK's
R6T. EAIK decides whether the axes decompose into its subproblems; where they do not, or
where EAIK is not installed (it is in the ``robot`` extra), :func:`eaik_solver` returns
None and the caller searches numerically.

EAIK's answers are candidates only: the caller polishes and verifies each by its own
forward kinematics (EAIK's least-squares answers, flagged ``is_LS``, included).
"""
from __future__ import annotations

import weakref

import numpy as np

from rapt.records import record
from rapt.robot.model import Array, JointKind, RobotModel, chain_frames

_MM_PER_M = 1000.0


@record(frozen=True, eq=False)
class EaikSolver:
    """A 6R model's chain as EAIK sees it, and EAIK's kinematic family for it."""

    robot: object
    family: str

    def candidates(self, flange2base: Array) -> list[Array]:
        """EAIK's joint vectors for each pose (m, 4, 4) in mm: one (k_i, n) array each."""
        poses = [np.array(T, dtype=np.float64) for T in flange2base]
        for T in poses:
            T[:3, 3] /= _MM_PER_M
        answers = self.robot.calculate_IK_batched(poses, 1)  # type: ignore[attr-defined]
        return [np.asarray(a.Q, dtype=np.float64).reshape(-1, 6) for a in answers]


_SOLVERS: "weakref.WeakKeyDictionary[RobotModel, EaikSolver | None]" = weakref.WeakKeyDictionary()


def axes_and_offsets(model: RobotModel) -> tuple[Array, Array, Array]:
    """H (n, 3) unit axes, P (n+1, 3) offsets (m), R6T (3, 3), all at joint zero."""
    frames, flange = chain_frames(model, np.zeros((1, model.dof)))
    H = frames[0, :, :3, 2].copy()          # the axis frames' z axes are the joint axes
    origins = np.concatenate([frames[0, :, :3, 3], flange[:, :3, 3]], axis=0)
    P = np.diff(np.concatenate([np.zeros((1, 3)), origins], axis=0), axis=0) / _MM_PER_M
    return H, P, flange[0, :3, :3].copy()


def eaik_solver(model: RobotModel) -> EaikSolver | None:
    """EAIK's solver for an all-revolute 6-joint model it can decompose, else None."""
    if model in _SOLVERS:
        return _SOLVERS[model]
    solver: EaikSolver | None = None
    try:
        # EAIK ships no type information (no py.typed); its binding is wrapped here, typed
        import eaik.pybindings.EAIK as binding  # type: ignore[import-untyped]
    except ImportError:
        binding = None
    if binding is not None and model.dof == 6 and all(j.kind is JointKind.REVOLUTE for j in model.joints):
        H, P, R6T = axes_and_offsets(model)
        robot = binding.Robot(H.T.copy(), P.T.copy(), R6T, [], True)
        if robot.has_known_decomposition():
            solver = EaikSolver(robot=robot, family=str(robot.get_kinematic_family()))
    _SOLVERS[model] = solver
    return solver
