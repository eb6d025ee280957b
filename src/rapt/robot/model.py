"""A serial robot arm: its joints, limits and forward kinematics.

Lengths are mm and angles radians everywhere in :mod:`rapt.robot`; poses are 4x4
float64 arrays in the column-vector convention, named ``A2B`` (A's coordinates to B's).

The chain is written the way URDF writes it, which also covers a standard-DH table: joint
i has a fixed ``origin`` (its frame in the previous joint's moved frame, or in the base
frame for the first joint) and moves about (revolute) or along (prismatic) its ``axis``,
a unit vector in its own frame. The flange is fixed to the last joint's moved frame by
``flange2last``::

    flange2base(q) = origin_1 M_1(q_1) origin_2 M_2(q_2) ... origin_n M_n(q_n) flange2last

>>> from rapt.robot.builtin import builtin_model
>>> arm = builtin_model("UR5E")
>>> flange2base = arm.forward(arm.start)
>>> [round(float(c), 1) for c in flange2base[:3, 3]]
[-0.0, -232.9, 1079.4]
"""
from __future__ import annotations

import math
import weakref
from dataclasses import field
from enum import Enum
from functools import cached_property
from typing import Any

import numpy as np
from numpy.typing import NDArray

from rapt.records import record

Array = NDArray[np.float64]

#: a reported solution reproduces its pose to within these (mm, rad)
POSITION_TOL_MM = 1e-9
ANGLE_TOL_RAD = 1e-9
#: a point lower than this (mm) is below the base's z = 0 plane
FLOOR_TOL_MM = 1e-6


class JointKind(Enum):
    """How a joint moves: about its axis (angle, rad) or along it (length, mm)."""

    REVOLUTE = "revolute"
    PRISMATIC = "prismatic"


@record(frozen=True)
class Joint:
    """One joint of a serial chain.

    ``lower``/``upper`` are the limits (rad or mm; ``-inf``/``inf`` for a continuous
    joint). ``origin`` is joint2parent (4x4) at zero motion, ``axis`` a unit 3-vector in
    the joint's own frame.
    """

    name: str
    ros_name: str
    kind: JointKind
    lower: float
    upper: float
    origin: Array = field(repr=False)
    axis: Array = field(repr=False)

    @property
    def continuous(self) -> bool:
        """A revolute joint whose limits allow more than a whole turn either way."""
        return self.kind is JointKind.REVOLUTE and self.upper - self.lower >= 4.0 * math.pi

    @property
    def periodic(self) -> bool:
        """Its value is an angle: values differing by whole turns give the same pose."""
        return self.kind is JointKind.REVOLUTE


@record(frozen=True)
class DHTable:
    """Standard Denavit-Hartenberg parameters, one entry per joint (mm and rad).

    Link i transforms frame i-1 to frame i by Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i);
    the joint value is theta_i (no offsets).
    """

    a: tuple[float, ...]
    d: tuple[float, ...]
    alpha: tuple[float, ...]


@record(frozen=True, eq=False)
class RobotModel:
    """A serial arm. ``family`` names a closed-form solver that knows its geometry
    (``"UR"`` with ``dh`` set); otherwise the IK is EAIK's or numeric."""

    name: str
    source: str
    joints: tuple[Joint, ...]
    flange2last: Array = field(repr=False)
    start: Array = field(repr=False)
    family: str | None = None
    dh: DHTable | None = None

    @property
    def dof(self) -> int:
        return len(self.joints)

    @property
    def joint_names(self) -> tuple[str, ...]:
        return tuple(j.name for j in self.joints)

    @property
    def ros_names(self) -> tuple[str, ...]:
        return tuple(j.ros_name for j in self.joints)

    # The joints' limits and kinds as arrays, made once per model (read-only): the choosing
    # and tracking loops read them for every candidate.
    @cached_property
    def lower(self) -> Array:
        return _frozen(np.array([j.lower for j in self.joints]))

    @cached_property
    def upper(self) -> Array:
        return _frozen(np.array([j.upper for j in self.joints]))

    @cached_property
    def periodic(self) -> NDArray[np.bool_]:
        return _frozen(np.array([j.periodic for j in self.joints]))

    def forward(self, q: NDArray[np.float64]) -> Array:
        """flange2base at joints ``q``: shape (n,) gives (4, 4), (m, n) gives (m, 4, 4)."""
        qs = np.asarray(q, dtype=np.float64)
        _, flange = chain_frames(self, qs.reshape(-1, self.dof))
        return flange[0] if qs.ndim == 1 else flange

    def joint_frames(self, q: NDArray[np.float64]) -> list[Array]:
        """joint2base (4x4) of every joint at ``q`` (shape (n,)): the joint's frame, which
        its motion turns about (or slides along) ``axis``; origins are where the view
        draws joints and the floor check looks."""
        frames, _ = chain_frames(self, np.asarray(q, dtype=np.float64).reshape(1, self.dof))
        _, A = _z_form(self)
        return [frames[0, i] @ A[i].T for i in range(self.dof)]


def _frozen(a: NDArray[Any]) -> NDArray[Any]:
    a.flags.writeable = False
    return a


def _z_to(axis: Array) -> Array:
    """A rotation (3x3) taking the z axis to the unit vector ``axis``."""
    z = np.array([0.0, 0.0, 1.0])
    v = np.cross(z, axis)
    s, c = float(np.linalg.norm(v)), float(axis @ z)
    if s < 1e-15:
        return np.eye(3) if c > 0.0 else np.diag([1.0, -1.0, -1.0])
    K = np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]]) / s
    return np.asarray(np.eye(3) + s * K + (1.0 - c) * (K @ K))


def _z_form(model: RobotModel) -> tuple[Array, Array]:
    """The chain as L0 Z1(q1) L1 Z2(q2) ... Zn(qn) Ln with fixed links L (n+1, 4, 4) and
    Z a turn about or slide along z; also each joint's axis-to-z rotation A (n, 4, 4).

    With A_i taking z to joint i's axis, origin_i M_i(q) = origin_i A_i Z(q) A_i^T, so
    L0 = origin_1 A_1, L_i = A_i^T origin_(i+1) A_(i+1), Ln = A_n^T flange2last. Fixed
    4x4 products then run as one matrix product over the whole batch."""
    cached = _Z_FORMS.get(model)
    if cached is not None:
        return cached
    A = np.array([np.eye(4) for _ in model.joints])
    for i, joint in enumerate(model.joints):
        A[i, :3, :3] = _z_to(np.asarray(joint.axis, dtype=np.float64))
    origins = [j.origin for j in model.joints] + [model.flange2last]
    L = [origins[0] @ A[0]]
    L += [A[i].T @ origins[i + 1] @ (A[i + 1] if i + 1 < model.dof else np.eye(4))
          for i in range(model.dof)]
    links = np.array(L)
    _Z_FORMS[model] = (links, A)
    return links, A


_Z_FORMS: "weakref.WeakKeyDictionary[RobotModel, tuple[Array, Array]]" = weakref.WeakKeyDictionary()


def _times(T: Array, L: Array) -> Array:
    """T (m, 4, 4) times one fixed L (4, 4), as a single (4m, 4) matrix product."""
    product: Array = np.ascontiguousarray(T).reshape(-1, 4) @ L
    return product.reshape(T.shape)


def chain_frames(model: RobotModel, q: Array) -> tuple[Array, Array]:
    """Axis frames (m, n, 4, 4) and flange2base (m, 4, 4) for a batch of joints q (m, n).

    Axis frame i has joint i's origin and its z along joint i's axis (``joint_frames``
    turns it back into the joint's own frame)."""
    links, _ = _z_form(model)
    m = q.shape[0]
    frames = np.empty((m, model.dof, 4, 4))
    T = np.broadcast_to(links[0], (m, 4, 4)).copy()
    for i, joint in enumerate(model.joints):
        frames[:, i] = T
        if joint.kind is JointKind.PRISMATIC:
            T[:, :, 3] += q[:, i, None] * T[:, :, 2]
        else:
            c, s = np.cos(q[:, i])[:, None], np.sin(q[:, i])[:, None]
            x, y = T[:, :, 0].copy(), T[:, :, 1]
            T[:, :, 0] = c * x + s * y
            T[:, :, 1] = c * y - s * x
        T = _times(T, links[i + 1])
    return frames, T


def jacobian(model: RobotModel, q: Array) -> tuple[Array, Array]:
    """The geometric Jacobian at a batch of joints q (m, n) and flange2base (m, 4, 4).

    Rows 0-2 are the flange origin's velocity (mm per rad or per mm), rows 3-5 its angular
    velocity, both in base coordinates: shape (m, 6, n).
    """
    frames, flange = chain_frames(model, q)
    J = np.zeros((q.shape[0], 6, model.dof))
    p = flange[:, :3, 3]
    for i, joint in enumerate(model.joints):
        axis = frames[:, i, :3, 2]
        if joint.kind is JointKind.PRISMATIC:
            J[:, :3, i] = axis
        else:
            r = p - frames[:, i, :3, 3]
            J[:, 0, i] = axis[:, 1] * r[:, 2] - axis[:, 2] * r[:, 1]
            J[:, 1, i] = axis[:, 2] * r[:, 0] - axis[:, 0] * r[:, 2]
            J[:, 2, i] = axis[:, 0] * r[:, 1] - axis[:, 1] * r[:, 0]
            J[:, 3:, i] = axis
    return J, flange


def wrap_angles(q: Array, periodic: NDArray[np.bool_]) -> Array:
    """Angles wrapped to (-pi, pi]; lengths (non-periodic entries) unchanged."""
    wrapped = math.pi - np.mod(math.pi - q, 2.0 * math.pi)
    return np.where(periodic, wrapped, q)


def pose_errors(flange2base: Array, target2base: Array) -> tuple[Array, Array]:
    """Position (mm) and rotation-angle (rad) errors between poses; both may be batched."""
    dp = np.linalg.norm(flange2base[..., :3, 3] - target2base[..., :3, 3], axis=-1)
    E = np.swapaxes(target2base[..., :3, :3], -1, -2) @ flange2base[..., :3, :3]
    v = np.stack([E[..., 2, 1] - E[..., 1, 2], E[..., 0, 2] - E[..., 2, 0],
                  E[..., 1, 0] - E[..., 0, 1]], axis=-1)
    trace = E[..., 0, 0] + E[..., 1, 1] + E[..., 2, 2]
    return dp, np.arctan2(0.5 * np.linalg.norm(v, axis=-1), 0.5 * (trace - 1.0))


def floor_clearance(model: RobotModel, q: Array) -> Array:
    """The lowest z (mm, base frame) of the arm's moving points, for a batch q (m, n).

    The points are the origins of the joint frames of joints 2..n and of the flange frame:
    the first joint's frame is fixed to the base and cannot go through the floor.
    """
    frames, flange = chain_frames(model, q)
    return lowest_point(frames, flange)


def lowest_point(frames: Array, flange: Array) -> Array:
    """:func:`floor_clearance` from :func:`chain_frames`' output."""
    z = np.concatenate([frames[:, 1:, 2, 3], flange[:, None, 2, 3]], axis=1)
    return np.asarray(z.min(axis=1), dtype=np.float64)
