"""Squat inverse kinematics: the ankle angle that keeps the hip above the ankle, (5.43)–(5.47).

Zero hip x-displacement is L1·cos φ1 = L2·cos φ2 (5.43) with φ1 = π/2 − q1 (5.44),
φ2 = acos((L1/L2)·cos φ1) (5.45) and q2 = φ2 − π/2 − q1 (5.46). Given q1 that is explicit in q2;
the controller needs the converse q1(q2), which the thesis solves numerically and fits with a line,
q1,d = −0.4892·q2 (5.47). (It has a closed form too, tan q1 = −L2·sin q2 / (L1 + L2·cos q2),
used by the tests as the independent check.)
"""

from __future__ import annotations

import functools
import math
from typing import NamedTuple

import numpy as np
from scipy.optimize import brentq

from adaptleg.errors import InvalidInputError

# Knee range of the squat fit [deg]: the depth of the squat trajectory of the hardware
# experiments (q2 from 0 down to -50 deg); the thesis does not state the range it fitted over.
SQUAT_FIT_KNEE_RANGE_DEG = (-50.0, 0.0)
_FIT_STEP_DEG = 0.1


def squat_knee_angle(q1_rad: float, shin_length_m: float, thigh_length_m: float) -> float:
    """q2 that puts the hip above the ankle for ankle angle q1, (5.44)–(5.46) [rad]."""
    phi1 = math.pi / 2 - q1_rad  # (5.44)
    ratio = shin_length_m / thigh_length_m * math.cos(phi1)
    if abs(ratio) > 1.0:
        raise InvalidInputError(
            f"q1 = {math.degrees(q1_rad):.2f} deg: the thigh cannot reach above the ankle "
            f"(|L1/L2·sin q1| = {abs(ratio):.3f} > 1)"
        )
    phi2 = math.acos(ratio)  # (5.45)
    return phi2 - math.pi / 2 - q1_rad  # (5.46)


def squat_ankle_angle(q2_rad: float, shin_length_m: float, thigh_length_m: float) -> float:
    """q1 with zero hip x-displacement for knee angle q2, solving (5.43)–(5.46) numerically [rad].

    Raises:
        InvalidInputError: No ankle angle in (−90°, 90°) keeps the hip above the ankle.
    """

    def residual(q1: float) -> float:
        # (5.43) written as hip x = 0: L1·sin q1 + L2·sin(q1 + q2) = 0.
        return shin_length_m * math.sin(q1) + thigh_length_m * math.sin(q1 + q2_rad)

    # The root lies between 0 and -q2 (the shin leans opposite to the knee's flexion), and for
    # |q2| < π it is inside (-π/2, π/2); bracket it there.
    low, high = sorted((0.0, -q2_rad))
    if residual(low) * residual(high) > 0.0:
        raise InvalidInputError(
            f"q2 = {math.degrees(q2_rad):.2f} deg: no ankle angle keeps the hip above the ankle"
        )
    if low == high:
        return 0.0
    root = brentq(residual, low, high, xtol=1e-14, rtol=1e-14)  # pyright: ignore[reportArgumentType]
    return float(root)  # pyright: ignore[reportArgumentType]


class SquatLine(NamedTuple):
    """The line q1 ≈ slope·q2 + intercept fitted to the exact squat kinematics (5.47).

    Attributes:
        slope: dq1/dq2 [rad/rad] (the thesis reports −0.4892).
        intercept_rad: Offset of the least-squares line [rad] (the thesis drops it).
        max_abs_error_rad: Largest |slope·q2 − q1_exact| of the law without intercept [rad].
        knee_min_rad, knee_max_rad: Knee range of the fit [rad].
    """

    slope: float
    intercept_rad: float
    max_abs_error_rad: float
    knee_min_rad: float
    knee_max_rad: float


@functools.lru_cache(maxsize=32)  # pure in its arguments; batch runs of one leg refit nothing
def fit_squat_line(
    shin_length_m: float,
    thigh_length_m: float,
    knee_range_deg: tuple[float, float] = SQUAT_FIT_KNEE_RANGE_DEG,
) -> SquatLine:
    """Least-squares line through the exact q1(q2) on a 0.1° grid of the knee range (5.47)."""
    low, high = (math.radians(v) for v in knee_range_deg)
    count = int(round((knee_range_deg[1] - knee_range_deg[0]) / _FIT_STEP_DEG)) + 1
    q2 = np.linspace(low, high, count)
    q1 = np.array([squat_ankle_angle(v, shin_length_m, thigh_length_m) for v in q2])
    slope, intercept = np.polyfit(q2, q1, 1)
    return SquatLine(
        slope=float(slope),
        intercept_rad=float(intercept),
        max_abs_error_rad=float(np.max(np.abs(slope * q2 - q1))),
        knee_min_rad=low,
        knee_max_rad=high,
    )
