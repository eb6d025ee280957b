"""Pure-python 3-vectors and 3x3 rotations (tuples of floats).

For arrays this small, plain floats beat numpy by an order of magnitude, and these run in
the reducer's inner loop. Matrices are row tuples; rotations are proper orthogonal.
"""
from __future__ import annotations

import math

Vec = tuple[float, float, float]
Mat = tuple[Vec, Vec, Vec]

ZERO: Vec = (0.0, 0.0, 0.0)
EX: Vec = (1.0, 0.0, 0.0)
EY: Vec = (0.0, 1.0, 0.0)
EZ: Vec = (0.0, 0.0, 1.0)
IDENTITY: Mat = (EX, EY, EZ)
TWO_PI = 2.0 * math.pi


def dot(a: Vec, b: Vec) -> float:
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def cross(a: Vec, b: Vec) -> Vec:
    return (a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0])


def add(a: Vec, b: Vec) -> Vec:
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


def sub(a: Vec, b: Vec) -> Vec:
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def scale(s: float, a: Vec) -> Vec:
    return (s * a[0], s * a[1], s * a[2])


def axpy(s: float, a: Vec, b: Vec) -> Vec:
    """s * a + b."""
    return (s * a[0] + b[0], s * a[1] + b[1], s * a[2] + b[2])


def norm(a: Vec) -> float:
    return math.sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2])


def unit(a: Vec) -> Vec:
    n = norm(a)
    if n == 0.0:
        raise ValueError("zero vector has no direction")
    return (a[0] / n, a[1] / n, a[2] / n)


def perp(a: Vec, u: Vec) -> Vec:
    """The part of a perpendicular to the unit vector u."""
    s = dot(a, u)
    return (a[0] - s * u[0], a[1] - s * u[1], a[2] - s * u[2])


def any_perp(u: Vec) -> Vec:
    """A unit vector perpendicular to the unit vector u (deterministic)."""
    return unit(cross(u, EX) if abs(u[0]) < 0.9 else cross(u, EY))


def matvec(m: Mat, v: Vec) -> Vec:
    x, y, z = v
    a, b, c = m
    return (a[0] * x + a[1] * y + a[2] * z, b[0] * x + b[1] * y + b[2] * z, c[0] * x + c[1] * y + c[2] * z)


def tmatvec(m: Mat, v: Vec) -> Vec:
    """m^T v."""
    return (
        m[0][0] * v[0] + m[1][0] * v[1] + m[2][0] * v[2],
        m[0][1] * v[0] + m[1][1] * v[1] + m[2][1] * v[2],
        m[0][2] * v[0] + m[1][2] * v[1] + m[2][2] * v[2],
    )


def transpose(m: Mat) -> Mat:
    return ((m[0][0], m[1][0], m[2][0]), (m[0][1], m[1][1], m[2][1]), (m[0][2], m[1][2], m[2][2]))


def matmul(a: Mat, b: Mat) -> Mat:
    (b00, b01, b02), (b10, b11, b12), (b20, b21, b22) = b
    (x0, y0, z0), (x1, y1, z1), (x2, y2, z2) = a
    return ((x0 * b00 + y0 * b10 + z0 * b20, x0 * b01 + y0 * b11 + z0 * b21, x0 * b02 + y0 * b12 + z0 * b22),
            (x1 * b00 + y1 * b10 + z1 * b20, x1 * b01 + y1 * b11 + z1 * b21, x1 * b02 + y1 * b12 + z1 * b22),
            (x2 * b00 + y2 * b10 + z2 * b20, x2 * b01 + y2 * b11 + z2 * b21, x2 * b02 + y2 * b12 + z2 * b22))


def matmul_t(a: Mat, b: Mat) -> Mat:
    """a @ b^T."""
    (b00, b01, b02), (b10, b11, b12), (b20, b21, b22) = b
    (x0, y0, z0), (x1, y1, z1), (x2, y2, z2) = a
    return ((x0 * b00 + y0 * b01 + z0 * b02, x0 * b10 + y0 * b11 + z0 * b12, x0 * b20 + y0 * b21 + z0 * b22),
            (x1 * b00 + y1 * b01 + z1 * b02, x1 * b10 + y1 * b11 + z1 * b12, x1 * b20 + y1 * b21 + z1 * b22),
            (x2 * b00 + y2 * b01 + z2 * b02, x2 * b10 + y2 * b11 + z2 * b12, x2 * b20 + y2 * b21 + z2 * b22))


def rot(u: Vec, theta: float) -> Mat:
    """Rotation by theta about the unit axis u (Rodrigues)."""
    c, s = math.cos(theta), math.sin(theta)
    k = 1.0 - c
    x, y, z = u
    return (
        (c + k * x * x, k * x * y - s * z, k * x * z + s * y),
        (k * x * y + s * z, c + k * y * y, k * y * z - s * x),
        (k * x * z - s * y, k * y * z + s * x, c + k * z * z),
    )


def vee_skew(m: Mat) -> Vec:
    """vee(m - m^T): for a rotation by t about u this is 2 sin(t) u."""
    return (m[2][1] - m[1][2], m[0][2] - m[2][0], m[1][0] - m[0][1])


def angle(m: Mat) -> float:
    """Rotation angle of m in [0, pi]; atan2 keeps precision near 0 and pi."""
    tr = m[0][0] + m[1][1] + m[2][2]
    return math.atan2(0.5 * norm(vee_skew(m)), 0.5 * (tr - 1.0))


def angle_between(a: Mat, b: Mat) -> float:
    """Angle of the rotation a^T b (= angle of b a^T, which needs no transpose)."""
    return angle(matmul_t(b, a))


def angle_about(m: Mat, u: Vec) -> float:
    """The angle t maximising trace(rot(u, t)^T m): the nearest rotation about u to m."""
    tr = m[0][0] + m[1][1] + m[2][2]
    a = tr - dot(u, matvec(m, u))
    b = dot(u, vee_skew(m))
    return math.atan2(b, a)


def signed_angle(a: Vec, b: Vec, u: Vec) -> float:
    """Angle turning a to b about the unit u (a, b taken perpendicular to u)."""
    return math.atan2(dot(u, cross(a, b)), dot(a, b) - dot(a, u) * dot(b, u))


def min_rotation(a: Vec, b: Vec) -> Mat:
    """The smallest rotation turning the direction of a to that of b."""
    a, b = unit(a), unit(b)
    axis = cross(a, b)
    s = norm(axis)
    c = dot(a, b)
    if s < 1e-15:
        if c > 0.0:
            return IDENTITY
        return rot(any_perp(a), math.pi)
    return rot(scale(1.0 / s, axis), math.atan2(s, c))


def parallel(a: Vec, b: Vec, tol: float) -> bool:
    """Unit vectors a, b on one line (either sense) within angle tol."""
    return norm(cross(a, b)) <= tol
