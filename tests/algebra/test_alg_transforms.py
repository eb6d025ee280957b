"""Rigid transforms: exp/log, inverse, composition order, adjoint, distance, validation."""
from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given

from rapt.algebra import transforms as tf

from tests.algebra.algebra_helpers import SETTINGS, pose, seeds, unit


@SETTINGS
@given(seeds)
def test_exp_log_round_trip(seed: int) -> None:
    rng = np.random.default_rng(seed)
    w = unit(rng) * rng.uniform(0.0, math.pi * 0.999)
    xi = np.concatenate([rng.normal(size=3) * 30.0, w])
    T = tf.exp(xi)
    assert np.allclose(tf.log(T), xi, atol=1e-8)
    assert np.allclose(tf.exp(tf.log(T)), T, atol=1e-10)


@pytest.mark.parametrize("angle", [0.0, 1e-9, 1e-5, math.pi - 1e-7, math.pi])
def test_exp_log_near_zero_and_half_turn(angle: float) -> None:
    T = tf.rotation((1.0, 2.0, -0.5), angle, point=(3.0, -4.0, 5.0))
    assert np.allclose(tf.exp(tf.log(T)), T, atol=1e-9)


@SETTINGS
@given(seeds)
def test_inverse_and_compose_order(seed: int) -> None:
    rng = np.random.default_rng(seed)
    A2B, B2C, C2D = pose(rng), pose(rng), pose(rng)
    assert np.allclose(tf.inverse(A2B) @ A2B, np.eye(4), atol=1e-12)
    assert np.allclose(tf.compose(A2B, B2C), B2C @ A2B)
    assert np.allclose(tf.compose(tf.compose(A2B, B2C), C2D), tf.compose(A2B, tf.compose(B2C, C2D)))
    x = np.append(rng.normal(size=3), 1.0)
    assert np.allclose(tf.compose(A2B, B2C) @ x, B2C @ (A2B @ x))


@SETTINGS
@given(seeds)
def test_adjoint_transports_twists(seed: int) -> None:
    rng = np.random.default_rng(seed)
    T = pose(rng)
    xi = rng.normal(size=6) * 0.5
    assert np.allclose(tf.exp(tf.adjoint(T) @ xi), T @ tf.exp(xi) @ tf.inverse(T), atol=1e-9)


def test_rotation_about_a_line_fixes_the_line() -> None:
    c = np.array([50.0, 50.0, 0.0])
    T = tf.rotation((0, 0, 1), 0.7, point=c)
    assert np.allclose(T @ np.append(c + (0, 0, 3), 1), np.append(c + (0, 0, 3), 1))
    assert np.allclose(tf.half_turn_x(), tf.rotation((1, 0, 0), math.pi), atol=1e-15)


def test_distance_reports_mm_and_rad() -> None:
    lin, ang = tf.distance(tf.translation((3, 4, 0)), tf.rotation((0, 0, 1), 0.25))
    assert lin == pytest.approx(5.0) and ang == pytest.approx(0.25)


@pytest.mark.parametrize(
    "bad, message",
    [
        (np.eye(3), "4x4"),
        (np.diag([1.0, 1.0, -1.0, 1.0]), "reflection"),
        (np.diag([2.0, 1.0, 1.0, 1.0]), "orthonormal"),
        (np.full((4, 4), np.nan), "non-finite"),
        (np.vstack([np.eye(4)[:3], [1.0, 0.0, 0.0, 1.0]]), "bottom row"),
        ("abc", "numeric"),
    ],
)
def test_check_transform_rejects(bad: object, message: str) -> None:
    with pytest.raises(ValueError, match=message):
        tf.check_transform(bad)


def test_check_transform_accepts_a_pose() -> None:
    T = tf.rotation((1, 1, 1), 2.0, point=(1, 2, 3))
    assert tf.check_transform(T.tolist()).dtype == np.float64


@pytest.mark.parametrize(
    "bad, message",
    [
        (np.diag([1.0, 1.0, -1.0, 1.0]), "reflection"),
        (np.diag([1.0, 1.0, 1.0 + 2e-6, 1.0]), "orthonormal"),
        (tf.rotation((0, 0, 1), 0.1) @ np.diag([1.0, 1.0, 1.0, 1.0 + 2e-6]), "bottom row"),
        (np.where(np.eye(4) > 0, np.inf, 0.0), "non-finite"),
        (np.array([[1.0, 0.0, 0.0, np.nan], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]]), "non-finite"),
    ],
)
def test_check_transform_float_arrays_checked_the_same_way(bad: np.ndarray, message: str) -> None:
    """The float64 fast path rejects what the general path rejects, with its message."""
    with pytest.raises(ValueError, match=message):
        tf.check_transform(bad)
    with pytest.raises(ValueError, match=message):
        tf.check_transform(bad.tolist())


def test_check_transform_returns_a_float_array_itself_and_tolerates_rounding() -> None:
    T = tf.rotation((1, 1, 1), 2.0, point=(1, 2, 3))
    assert tf.check_transform(T) is T
    T2 = T.copy()
    T2[0, 0] += 5e-7   # within tol
    assert tf.check_transform(T2) is T2
