"""The feature frame rule: a feature's frame in its body (feature2body, 4x4).

Origin at the feature's point; z along its normal, axis or direction
(normalised); x along REFDIR made perpendicular to z, or else the unit part of
(1,0,0) perpendicular to z when |z.x| < 0.9, otherwise of (0,1,0); y = z × x.
A VERTEX frame has the body's axes.

>>> T = feature2body((1, 2, 3), (0, 0, 2))
>>> T[:3, 3].tolist(), T[:3, 2].tolist(), T[:3, 0].tolist()
([1.0, 2.0, 3.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0])
"""
from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

# A vector this short is "zero": user input is in mm, so 1e-12 is far below any
# meaningful size while staying clear of float noise.
ZERO_NORM = 1e-12
# REFDIR counts as parallel to z when its part perpendicular to z is this small
# relative to its length (about 1e-9 rad off the axis).
PARALLEL_TOL = 1e-9


def is_zero(v: ArrayLike) -> bool:
    return float(np.linalg.norm(np.asarray(v, dtype=float))) < ZERO_NORM


def unit(v: ArrayLike) -> np.ndarray:
    a = np.asarray(v, dtype=float)
    n = float(np.linalg.norm(a))
    if n < ZERO_NORM:
        raise ValueError(f"zero vector {a.tolist()}")
    return a / n


def perpendicular_part(v: ArrayLike, z: np.ndarray) -> np.ndarray:
    a = np.asarray(v, dtype=float)
    return a - float(a @ z) * z


def refdir_parallel(refdir: ArrayLike, z: ArrayLike) -> bool:
    """True if REFDIR has (almost) no part perpendicular to z, so it fixes no x axis."""
    zu = unit(z)
    r = np.asarray(refdir, dtype=float)
    return float(np.linalg.norm(perpendicular_part(r, zu))) <= PARALLEL_TOL * float(np.linalg.norm(r))


def default_x(z: np.ndarray) -> np.ndarray:
    """The deterministic x axis for a unit z."""
    seed = np.array([1.0, 0.0, 0.0]) if abs(z[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    return unit(perpendicular_part(seed, z))


def feature2body(point: ArrayLike, direction: ArrayLike | None,
                 refdir: ArrayLike | None = None) -> np.ndarray:
    """The frame of a feature in its body; `direction` None gives the body's axes.

    Raises ValueError on a zero direction or a REFDIR parallel to it (callers
    check those first and report a diagnostic).
    """
    T = np.eye(4)
    T[:3, 3] = np.asarray(point, dtype=float)
    if direction is None:
        return T
    z = unit(direction)
    if refdir is not None:
        if refdir_parallel(refdir, z):
            raise ValueError("REFDIR is parallel to the feature's axis")
        x = unit(perpendicular_part(refdir, z))
        # A REFDIR close to z leaves a small perpendicular part whose rounding
        # error would show as x not quite perpendicular to z: project again.
        x = unit(perpendicular_part(x, z))
    else:
        x = default_x(z)
    y = np.cross(z, x)
    T[:3, 0], T[:3, 1], T[:3, 2] = x, y, z
    return T
