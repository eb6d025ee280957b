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

import math

import numpy as np
from numpy.typing import ArrayLike

# A vector this short is "zero": user input is in mm, so 1e-12 is far below any
# meaningful size while staying clear of float noise.
ZERO_NORM = 1e-12
# REFDIR counts as parallel to z when its part perpendicular to z is this small
# relative to its length (about 1e-9 rad off the axis).
PARALLEL_TOL = 1e-9


Vec3 = tuple[float, float, float]


def _f3(v: ArrayLike) -> Vec3:
    """The three numbers of v as floats (tuples and float arrays skip numpy)."""
    if type(v) is tuple and len(v) == 3:
        x, y, z = v
        if type(x) is float and type(y) is float and type(z) is float:
            return (x, y, z)
    elif type(v) is np.ndarray and v.shape == (3,) and v.dtype == np.float64:
        x, y, z = v.tolist()
        return (x, y, z)
    a = np.asarray(v, dtype=float)
    if a.shape != (3,):
        raise ValueError(f"expected 3 numbers, got shape {a.shape}")
    x, y, z = a.tolist()
    return (x, y, z)


def _norm(a: Vec3) -> float:
    return math.sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2])


def _unit(a: Vec3) -> Vec3:
    n = _norm(a)
    if n < ZERO_NORM:
        raise ValueError(f"zero vector {list(a)}")
    return (a[0] / n, a[1] / n, a[2] / n)


def _perp(a: Vec3, z: Vec3) -> Vec3:
    s = a[0] * z[0] + a[1] * z[1] + a[2] * z[2]
    return (a[0] - s * z[0], a[1] - s * z[1], a[2] - s * z[2])


def _parallel(r: Vec3, z: Vec3) -> bool:
    return _norm(_perp(r, _unit(z))) <= PARALLEL_TOL * _norm(r)


def _default_x(z: Vec3) -> Vec3:
    return _unit(_perp((1.0, 0.0, 0.0) if abs(z[0]) < 0.9 else (0.0, 1.0, 0.0), z))


def is_zero(v: ArrayLike) -> bool:
    return _norm(_f3(v)) < ZERO_NORM


def unit(v: ArrayLike) -> np.ndarray:
    return np.array(_unit(_f3(v)))


def perpendicular_part(v: ArrayLike, z: np.ndarray) -> np.ndarray:
    return np.array(_perp(_f3(v), _f3(z)))


def refdir_parallel(refdir: ArrayLike, z: ArrayLike) -> bool:
    """True if REFDIR has (almost) no part perpendicular to z, so it fixes no x axis."""
    return _parallel(_f3(refdir), _f3(z))


def default_x(z: np.ndarray) -> np.ndarray:
    """The deterministic x axis for a unit z."""
    return np.array(_default_x(_f3(z)))


def feature2body(point: ArrayLike, direction: ArrayLike | None,
                 refdir: ArrayLike | None = None) -> np.ndarray:
    """The frame of a feature in its body; `direction` None gives the body's axes.

    Raises ValueError on a zero direction or a REFDIR parallel to it (callers
    check those first and report a diagnostic). Worked in plain floats: for
    3-vectors that is an order of magnitude cheaper than numpy calls.
    """
    px, py, pz = _f3(point)
    if direction is None:
        return np.array([[1.0, 0.0, 0.0, px], [0.0, 1.0, 0.0, py], [0.0, 0.0, 1.0, pz],
                         [0.0, 0.0, 0.0, 1.0]])
    z = _unit(_f3(direction))
    if refdir is not None:
        r = _f3(refdir)
        if _parallel(r, z):
            raise ValueError("REFDIR is parallel to the feature's axis")
        x = _unit(_perp(r, z))
        # A REFDIR close to z leaves a small perpendicular part whose rounding
        # error would show as x not quite perpendicular to z: project again.
        x = _unit(_perp(x, z))
    else:
        x = _default_x(z)
    (x0, x1, x2), (z0, z1, z2) = x, z
    y0, y1, y2 = z1 * x2 - z2 * x1, z2 * x0 - z0 * x2, z0 * x1 - z1 * x0
    return np.array([[x0, y0, z0, px], [x1, y1, z1, py], [x2, y2, z2, pz], [0.0, 0.0, 0.0, 1.0]])
