"""Figures in messages, with their units: lengths in mm, angles in degrees as the language
writes them, and the hint a violation of a half turn deserves.

>>> violation_text(0.5, 0.0)
'0.5 mm'
>>> violation_text(0.0, 3.141592653589793)
'180 deg, a half turn: an axis or normal may be written the wrong way round'
>>> violation_text(0.25, 0.0174533)
'0.25 mm and 1 deg'
"""
from __future__ import annotations

import math

from rapt.diagnostics import codes as msg

__all__ = ["length_text", "angle_text", "violation_text"]

_SHOWN = 1e-12          # a figure below this (mm, rad) is rounding, not a violation
_HALF_TURN = 1e-3       # rad: within this of pi, a violation is a half turn


def length_text(mm: float) -> str:
    return msg.LENGTH.format(value=f"{mm:.3g}")


def angle_text(rad: float) -> str:
    return msg.ANGLE.format(value=f"{math.degrees(rad):.3g}")


def violation_text(linear_mm: float, angular_rad: float) -> str:
    """How far a set of relations is from holding: the linear and the angular remainder,
    each with its unit (the one that is not zero, or both)."""
    parts = []
    if linear_mm > _SHOWN or angular_rad <= _SHOWN:
        parts.append(length_text(linear_mm))
    if angular_rad > _SHOWN:
        parts.append(angle_text(angular_rad))
    text = " and ".join(parts)
    if abs(angular_rad - math.pi) < _HALF_TURN:
        text += msg.HALF_TURN_HINT.format()
    return text
