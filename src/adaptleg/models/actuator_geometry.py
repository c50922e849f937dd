"""Linear-actuator geometry of a revolute joint: vectors, length, moment arm, (3.1)–(3.8).

The actuator runs from a point on the link that rotates with the joint angle q (r_A = R(q)·[x1, y1])
to a point on the link that carries the joint frame (r_B = [x2, y2]). Its moment arm
f_m(q) = Jᵀ(q)·l_A/‖l_A‖ maps the actuator force f_A to the joint torque τ = f_A·f_m(q) (3.7).
Since d‖l_A‖/dq = Jᵀ·l_A/‖l_A‖, the moment arm is also the derivative of the actuator length:
the actuator velocity is f_m(q)·q̇.

Every kernel is compiled with numba and accepts a scalar angle; ``moment_arm`` and
``actuator_length`` also accept arrays (numba compiles one version per argument type).
"""

from __future__ import annotations

import math

import numpy as np

from adaptleg.compiled import kernel
from adaptleg.models.parameters import ActuatorGeometry


@kernel
def actuator_vectors(q_rad, geometry):
    """The vectors r_A (3.2), r_B (3.3) and l_A = r_A − r_B (3.4) at joint angle q.

    Args:
        q_rad: Joint angle q [rad] (scalar).
        geometry: ``ActuatorGeometry`` [m].

    Returns:
        (r_A, r_B, l_A), each shape (2,) [m], in the frame of the link that holds the joint.
    """
    c = math.cos(q_rad)
    s = math.sin(q_rad)
    r_a = np.array([c * geometry.x1_m - s * geometry.y1_m, s * geometry.x1_m + c * geometry.y1_m])
    r_b = np.array([geometry.x2_m, geometry.y2_m])
    return r_a, r_b, r_a - r_b


@kernel
def mechanism_jacobian(q_rad, geometry):
    """J(q) = ∂l_A/∂q = R'(q)·[x1, y1] (3.6), shape (2,) [m/rad]; r_B does not move."""
    c = math.cos(q_rad)
    s = math.sin(q_rad)
    return np.array([-s * geometry.x1_m - c * geometry.y1_m, c * geometry.x1_m - s * geometry.y1_m])


@kernel
def moment_arm_from_vectors(q_rad, geometry):
    """f_m(q) = Jᵀ(q)·l_A/‖l_A‖ from the vectors (3.2)–(3.7) [m]; the independent check of (3.8)."""
    _, _, l_a = actuator_vectors(q_rad, geometry)
    jac = mechanism_jacobian(q_rad, geometry)
    return (jac[0] * l_a[0] + jac[1] * l_a[1]) / math.sqrt(l_a[0] ** 2 + l_a[1] ** 2)


@kernel
def length_and_moment_arm(q_rad, geometry):
    """(‖l_A(q)‖ of (3.4), f_m(q) of (3.8)) [m], sharing one sqrt; scalar or array q [rad].

    f_m is the closed form of (3.8): joint torque per unit actuator force.
    """
    return length_and_moment_arm_of(np.cos(q_rad), np.sin(q_rad), geometry)


@kernel
def moment_arm_of(cos_q, sin_q, geometry):
    """f_m of (3.8) [m] from cos q and sin q: a loop that has them already (the dynamics, the
    regressor) saves the sine and cosine of a call per actuator."""
    return length_and_moment_arm_of(cos_q, sin_q, geometry)[1]


@kernel
def length_and_moment_arm_of(cos_q, sin_q, geometry):
    """(‖l_A‖ of (3.4), f_m of (3.8)) [m] from cos q and sin q (scalars or arrays)."""
    x1, y1, x2, y2 = geometry.x1_m, geometry.y1_m, geometry.x2_m, geometry.y2_m
    c, s = cos_q, sin_q
    numerator = (x2 * y1 - x1 * y2) * c + (x1 * x2 + y1 * y2) * s
    length = np.sqrt((x2 - x1 * c + y1 * s) ** 2 + (y1 * c - y2 + x1 * s) ** 2)
    return length, numerator / length


@kernel
def moment_arm(q_rad, geometry):
    """Closed-form moment arm f_m(q) of (3.8) [m]: joint torque per unit actuator force.

    Args:
        q_rad: Joint angle [rad], scalar or array.
        geometry: ``ActuatorGeometry`` [m].
    """
    return length_and_moment_arm(q_rad, geometry)[1]


@kernel
def actuator_length(q_rad, geometry):
    """Actuator length ‖l_A(q)‖ of (3.4) [m], scalar or array q [rad]."""
    return length_and_moment_arm(q_rad, geometry)[0]


@kernel
def actuator_velocity(q_rad, dq_rad_per_s, geometry):
    """Actuator extension rate d‖l_A‖/dt = f_m(q)·q̇ [m/s] (positive when extending)."""
    return moment_arm(q_rad, geometry) * dq_rad_per_s


def moment_arm_at(q, geometry: ActuatorGeometry):
    """f_m(q) of (3.8) [m] for a joint angle q [rad], scalar or array, from Python.

    Returns a float for a scalar ``q`` and an array of the same shape otherwise.
    """
    array = np.asarray(q, dtype=float)
    result = moment_arm(array.ravel(), geometry).reshape(array.shape)
    return float(result) if array.ndim == 0 else result


def moment_arm_zeros(geometry: ActuatorGeometry) -> tuple[float, float]:
    """The two joint angles in (−π, π] where f_m = 0: the mechanism's singularities [rad].

    The numerator of (3.8) is a·cos q + b·sin q = ρ·cos(q − δ) with δ = atan2(b, a), so it vanishes
    exactly at δ ± π/2 (the denominator, the actuator length, never does for a real actuator).
    """
    a = geometry.x2_m * geometry.y1_m - geometry.x1_m * geometry.y2_m
    b = geometry.x1_m * geometry.x2_m + geometry.y1_m * geometry.y2_m
    delta = math.atan2(b, a)
    zeros = [math.remainder(delta + sign * math.pi / 2, 2 * math.pi) for sign in (-1.0, 1.0)]
    return (min(zeros), max(zeros))


def angular_distance_to_singularity(q_rad: float, geometry: ActuatorGeometry) -> float:
    """Smallest |q − q_zero| over the mechanism's singular angles [rad], wrapped to [0, π]."""
    return min(abs(math.remainder(q_rad - z, 2 * math.pi)) for z in moment_arm_zeros(geometry))


def range_contains_singularity(q_min_rad: float, q_max_rad: float, geometry) -> bool:
    """True when f_m(q) = 0 for some q in [q_min, q_max] (ranges narrower than 2π)."""
    for zero in moment_arm_zeros(geometry):
        # Shift the zero by whole turns to the first copy at or above q_min.
        shifted = zero + 2 * math.pi * math.ceil((q_min_rad - zero) / (2 * math.pi))
        if shifted <= q_max_rad:
            return True
    return False
