"""Rigid transforms as 4x4 float64 arrays, column-vector convention (``A2B @ x``).

Names say the direction: ``compose(A2B, B2C) -> A2C``. Twists are 6-vectors ``(v, w)``,
linear part first. Functions are pure; only :func:`check_transform` validates, once, at
the boundary.

>>> T = rotation((0, 0, 1), 0.5, point=(1, 0, 0))
>>> bool(np.allclose(exp(log(T)), T))
True
"""
from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

ArrayLike = Sequence[float] | np.ndarray

_HALF_TURN_X = np.diag([1.0, -1.0, -1.0, 1.0])


def identity() -> np.ndarray:
    """The identity transform."""
    return np.eye(4)


def make(R: np.ndarray, p: ArrayLike) -> np.ndarray:
    """The transform with rotation R (3x3) and translation p."""
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = p
    return T


def translation(v: ArrayLike) -> np.ndarray:
    """Pure translation by v."""
    T = np.eye(4)
    T[:3, 3] = v
    return T


def skew(w: ArrayLike) -> np.ndarray:
    """The 3x3 matrix [w]x with [w]x @ y = w x y."""
    x, y, z = (float(c) for c in w)
    return np.array([[0.0, -z, y], [z, 0.0, -x], [-y, x, 0.0]])


def rotation_matrix(axis: ArrayLike, angle: float) -> np.ndarray:
    """3x3 rotation by ``angle`` (rad, right-hand rule) about ``axis`` (normalised here)."""
    x, y, z = (float(c) for c in axis)
    n = math.sqrt(x * x + y * y + z * z)
    if not n > 0.0:
        raise ValueError("rotation axis must be a non-zero vector")
    x, y, z = x / n, y / n, z / n
    c, s = math.cos(angle), math.sin(angle)
    k = 1.0 - c
    return np.array([
        [c + k * x * x, k * x * y - s * z, k * x * z + s * y],
        [k * x * y + s * z, c + k * y * y, k * y * z - s * x],
        [k * x * z - s * y, k * y * z + s * x, c + k * z * z],
    ])


def rotation(axis: ArrayLike, angle: float, point: ArrayLike | None = None) -> np.ndarray:
    """Rotation by ``angle`` about the line through ``point`` (default origin) along ``axis``."""
    R = rotation_matrix(axis, angle)
    T = np.eye(4)
    T[:3, :3] = R
    if point is not None:
        c = np.asarray(point, dtype=float)
        T[:3, 3] = c - R @ c
    return T


def half_turn_x() -> np.ndarray:
    """Rotation by pi about x: the frame change that opposes two z axes."""
    return _HALF_TURN_X.copy()


_fromiter = np.fromiter
_FLOAT = np.dtype(float)


def inverse(T: np.ndarray) -> np.ndarray:
    """Inverse of a rigid transform (closed form, no general matrix inverse)."""
    Rt = T[:3, :3].T
    # the translation by numpy's own product (its rounding), the rest as plain floats
    p0, p1, p2 = (Rt @ T[:3, 3]).tolist()
    (a, b, c), (d, e, f), (g, h, i) = Rt.tolist()
    return _fromiter((a, b, c, -p0, d, e, f, -p1, g, h, i, -p2, 0.0, 0.0, 0.0, 1.0), _FLOAT, 16).reshape(4, 4)


def compose(A2B: np.ndarray, B2C: np.ndarray) -> np.ndarray:
    """A2C from A2B and B2C, i.e. ``B2C @ A2B``."""
    A2C: np.ndarray = B2C @ A2B
    return A2C


def _so3_exp(w: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """R = exp([w]x) and V, the matrix with p = V v in the SE(3) exponential."""
    t = float(np.linalg.norm(w))
    W = skew(w)
    W2 = W @ W
    if t < 1e-6:
        a, b, c = 1.0 - t * t / 6.0, 0.5 - t * t / 24.0, 1.0 / 6.0 - t * t / 120.0
    else:
        a, b, c = math.sin(t) / t, (1.0 - math.cos(t)) / (t * t), (t - math.sin(t)) / (t ** 3)
    R = np.eye(3) + a * W + b * W2
    V = np.eye(3) + b * W + c * W2
    return R, V


def exp(xi: ArrayLike) -> np.ndarray:
    """The transform exp(xi) of a twist xi = (v, w)."""
    x = np.asarray(xi, dtype=float)
    if x.shape != (6,):
        raise ValueError(f"a twist is a 6-vector (v, w), got shape {x.shape}")
    R, V = _so3_exp(x[3:])
    return make(R, V @ x[:3])


def exp_fast(xi: np.ndarray) -> np.ndarray:
    """:func:`exp` for an inner loop (the numeric back end moves every unknown pose by it
    once per iteration): ``xi`` must already be a float 6-vector (not checked). Equal to
    :func:`exp` to rounding (tested against it), and two to three times faster.

    R = I + (a [w]x + b [w]x^2) and p = v + b [w]x v + c [w]x^2 v, with a, b, c as in
    :func:`exp`: the products by numpy, the sums on plain floats. That order of rounding is
    kept on purpose: it is the numeric back end's since its first version, and changing it
    moves solutions on a continuum (a body with freedom left) by more than rounding.

    >>> xi = np.array([1.0, 2.0, 3.0, 0.1, -0.2, 0.3])
    >>> bool(np.max(np.abs(exp_fast(xi) - exp(xi))) < 1e-14)
    True
    """
    v = xi[:3]
    w0, w1, w2 = xi[3:].tolist()
    t2 = w0 * w0 + w1 * w1 + w2 * w2
    W = np.array(((0.0, -w2, w1), (w2, 0.0, -w0), (-w1, w0, 0.0)))
    W2 = W @ W
    if t2 < 1e-12:
        a, b, c = 1.0 - t2 / 6.0, 0.5 - t2 / 24.0, 1.0 / 6.0 - t2 / 120.0
    else:
        t = math.sqrt(t2)
        a, b, c = math.sin(t) / t, (1.0 - math.cos(t)) / t2, (t - math.sin(t)) / (t2 * t)
    (s00, s01, s02), (s10, s11, s12), (s20, s21, s22) = W2.tolist()
    x0, x1, x2 = (W @ v).tolist()
    y0, y1, y2 = (W2 @ v).tolist()
    v0, v1, v2 = v.tolist()
    return _fromiter((
        1.0 + b * s00, a * -w2 + b * s01, a * w1 + b * s02, v0 + b * x0 + c * y0,
        a * w2 + b * s10, 1.0 + b * s11, a * -w0 + b * s12, v1 + b * x1 + c * y1,
        a * -w1 + b * s20, a * w0 + b * s21, 1.0 + b * s22, v2 + b * x2 + c * y2,
        0.0, 0.0, 0.0, 1.0), _FLOAT, 16).reshape(4, 4)


def exp_fast_batch(X: np.ndarray) -> np.ndarray:
    """:func:`exp_fast` of every row of ``X`` (n, 6) at once: (n, 4, 4), equal to it bit for
    bit (tested), so a solve moves its poses exactly as one call per pose would. The
    products are numpy's stacked matmuls (the same kernel as exp_fast's 3 x 3 ones), the
    coefficients a, b, c the same math-module floats.

    >>> X = np.array([[1.0, 2.0, 3.0, 0.1, -0.2, 0.3], [0.0, 0.0, 0.0, 0.0, 0.0, 0.0]])
    >>> bool(np.array_equal(exp_fast_batch(X)[0], exp_fast(X[0])))
    True
    """
    n = X.shape[0]
    v = X[:, :3]
    w0, w1, w2 = X[:, 3], X[:, 4], X[:, 5]
    W = np.zeros((n, 3, 3))
    W[:, 0, 1] = -w2
    W[:, 0, 2] = w1
    W[:, 1, 0] = w2
    W[:, 1, 2] = -w0
    W[:, 2, 0] = -w1
    W[:, 2, 1] = w0
    W2 = W @ W
    x = (W @ v[:, :, None])[:, :, 0]
    y = (W2 @ v[:, :, None])[:, :, 0]
    t2 = w0 * w0 + w1 * w1 + w2 * w2
    abc = np.empty((n, 3))
    for i, s in enumerate(t2.tolist()):
        if s < 1e-12:
            abc[i] = (1.0 - s / 6.0, 0.5 - s / 24.0, 1.0 / 6.0 - s / 120.0)
        else:
            t = math.sqrt(s)
            st = math.sin(t)
            abc[i] = (st / t, (1.0 - math.cos(t)) / s, (t - st) / (s * t))
    a, b, c = abc[:, 0, None, None], abc[:, 1, None, None], abc[:, 2, None, None]
    out = np.zeros((n, 4, 4))
    out[:, :3, :3] = a * W + b * W2
    out[:, 0, 0] += 1.0
    out[:, 1, 1] += 1.0
    out[:, 2, 2] += 1.0
    out[:, :3, 3] = v + b[:, :, 0] * x + c[:, :, 0] * y
    out[:, 3, 3] = 1.0
    return out


def rotation_log(R: np.ndarray) -> np.ndarray:
    """The rotation vector w (|w| in [0, pi]) with exp([w]x) = R."""
    vee = np.array([R[2, 1] - R[1, 2], R[0, 2] - R[2, 0], R[1, 0] - R[0, 1]])
    s2 = float(np.linalg.norm(vee))          # 2 sin t
    c = 0.5 * (float(np.trace(R)) - 1.0)     # cos t
    t = math.atan2(0.5 * s2, c)
    if t < 1e-6:
        return 0.5 * vee * (1.0 + t * t / 6.0)
    if t < math.pi - 1e-4:
        return vee * (t / s2)
    # Near a half turn sin t vanishes: read the axis from the symmetric part instead.
    S = 0.5 * (R + R.T) - c * np.eye(3)      # = (1 - cos t) u u^T
    i = int(np.argmax(np.diag(S)))
    u = S[i] / math.sqrt(max(S[i, i], 1e-300))
    u /= np.linalg.norm(u)
    if float(u @ vee) < 0.0:
        u = -u
    w: np.ndarray = u * t
    return w


def log(T: np.ndarray) -> np.ndarray:
    """The twist xi = (v, w) with exp(xi) = T, rotation angle in [0, pi]."""
    w = rotation_log(T[:3, :3])
    t = float(np.linalg.norm(w))
    W = skew(w)
    if t < 1e-6:
        k = 1.0 / 12.0 + t * t / 720.0
    else:
        # 1/t^2 - (1 + cos t) / (2 t sin t), written with cot(t/2) so it stays finite at pi
        k = 1.0 / (t * t) - math.cos(0.5 * t) / (2.0 * t * math.sin(0.5 * t))
    Vinv = np.eye(3) - 0.5 * W + k * (W @ W)
    return np.concatenate([Vinv @ T[:3, 3], w])


def adjoint(T: np.ndarray) -> np.ndarray:
    """The 6x6 adjoint acting on twists (v, w): Ad_T xi = log-twist of T exp(xi) T^-1."""
    R = T[:3, :3]
    A = np.zeros((6, 6))
    A[:3, :3] = R
    A[3:, 3:] = R
    A[:3, 3:] = skew(T[:3, 3]) @ R
    return A


def distance(T1: np.ndarray, T2: np.ndarray) -> tuple[float, float]:
    """(linear, angular): distance of the origins in mm and angle of R1^T R2 in rad."""
    lin = float(np.linalg.norm(T1[:3, 3] - T2[:3, 3]))
    Rr = T1[:3, :3].T @ T2[:3, :3]
    vee = (Rr[2, 1] - Rr[1, 2], Rr[0, 2] - Rr[2, 0], Rr[1, 0] - Rr[0, 1])
    s = 0.5 * math.sqrt(vee[0] ** 2 + vee[1] ** 2 + vee[2] ** 2)
    return lin, math.atan2(s, 0.5 * (float(np.trace(Rr)) - 1.0))


def check_transform(T: object, name: str = "transform", tol: float = 1e-6) -> np.ndarray:
    """``T`` as a float64 4x4 rigid transform, or ValueError saying what is wrong."""
    if type(T) is np.ndarray and T.shape == (4, 4) and T.dtype == np.float64:
        # The common case (a frame already an array), checked in plain floats: for 16
        # numbers that is several times cheaper than numpy's reductions. Anything it
        # would reject goes through the general path below, which names the problem.
        rows: list[list[float]] = T.tolist()
        if _rigid_rows(rows, tol):
            return T
    try:
        A = np.asarray(T, dtype=float)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name} is not numeric: {exc}") from None
    if A.shape != (4, 4):
        raise ValueError(f"{name} must be 4x4, got shape {A.shape}")
    if not np.all(np.isfinite(A)):
        raise ValueError(f"{name} has non-finite entries")
    if np.max(np.abs(A[3] - (0.0, 0.0, 0.0, 1.0))) > tol:
        raise ValueError(f"{name} bottom row must be (0, 0, 0, 1), got {A[3].tolist()}")
    R = A[:3, :3]
    if np.max(np.abs(R.T @ R - np.eye(3))) > tol:
        raise ValueError(f"{name} rotation part is not orthonormal")
    if np.linalg.det(R) < 0.0:
        raise ValueError(f"{name} rotation part is a reflection (det < 0)")
    return A


def checked_rows(T: object, name: str = "transform", tol: float = 1e-6) -> list[list[float]]:
    """``check_transform(T).tolist()``, reading a float array only once."""
    if type(T) is np.ndarray and T.shape == (4, 4) and T.dtype == np.float64:
        rows: list[list[float]] = T.tolist()
        if _rigid_rows(rows, tol):
            return rows
    checked: list[list[float]] = check_transform(T, name, tol).tolist()
    return checked


def _rigid_rows(rows: list[list[float]], tol: float) -> bool:
    """True if the 4x4 rows are finite, bottom row (0, 0, 0, 1), rotation proper orthonormal."""
    (a0, a1, a2, a3), (b0, b1, b2, b3), (c0, c1, c2, c3), (d0, d1, d2, d3) = rows
    isf = math.isfinite
    if not (isf(a0) and isf(a1) and isf(a2) and isf(a3) and isf(b0) and isf(b1) and isf(b2)
            and isf(b3) and isf(c0) and isf(c1) and isf(c2) and isf(c3) and isf(d0) and isf(d1)
            and isf(d2) and isf(d3)):
        return False
    if abs(d0) > tol or abs(d1) > tol or abs(d2) > tol or abs(d3 - 1.0) > tol:
        return False
    # R^T R - I, entry by entry (columns of R are (a0, b0, c0), (a1, b1, c1), (a2, b2, c2))
    if (abs(a0 * a0 + b0 * b0 + c0 * c0 - 1.0) > tol or abs(a1 * a1 + b1 * b1 + c1 * c1 - 1.0) > tol
            or abs(a2 * a2 + b2 * b2 + c2 * c2 - 1.0) > tol or abs(a0 * a1 + b0 * b1 + c0 * c1) > tol
            or abs(a0 * a2 + b0 * b2 + c0 * c2) > tol or abs(a1 * a2 + b1 * b2 + c1 * c2) > tol):
        return False
    det = a0 * (b1 * c2 - b2 * c1) - a1 * (b0 * c2 - b2 * c0) + a2 * (b0 * c1 - b1 * c0)
    return det >= 0.0
