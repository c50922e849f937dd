"""ADP-PI force loop: PI with adaptive gains and matched-uncertainty compensation, (4.19)–(4.38).

Model: ẋ = a·x + b·λ*·(u + W*ᵀ·φ(x))  (4.19), augmented with x_I = ∫(x − x_d) (4.20)–(4.21).
Reference (4.22)–(4.23): ẋ_L = A_r·x_L + [b·k_p, −1]ᵀ·x_d with A_r = [[a − b·k_p, −b·k_I], [1, 0]].
With ξ = x_a − [x_d, 0] = [x − x_d, x_I] and e_a = x_a − x_L (4.24):

    u = −K*ᵀ·ξ − K̂ᵀ·ξ − Ŵᵀ·φ(x)                               (4.26)–(4.30)
    dK̂/dt = sign(λ*)·Γ_K·ξ·(e_aᵀ·P·[b, 0]ᵀ)                   (4.34)
    dŴ/dt = sign(λ*)·Γ_W·φ·(e_aᵀ·P·[b, 0]ᵀ)                   (4.33)
    A_rᵀ·P + P·A_r + Q = 0   (P from scipy at construction)

Thesis typo (docs/design.md E12): (4.27) prints u_L = −K*ᵀ(x_L − [x_d, 0]),
but the step from (4.25) to (4.29) only holds with x_a in place of x_L; we use x_a.

φ(x, t) = [c_1·x, c_2·x², …, sin(ω_1·t), …] with the coefficients ``phi_poly`` and frequencies
``phi_sine_rad_per_s``; the thesis used φ = 0.012·x (4.4.1) and [0.012·x, sin(13.74·2π·t)]
(4.4.2). Gain bounds (4.4.2: |K̂1| ≤ 0.8, |K̂2| ≤ 1.6) go through the projection operator
component by component, with θ_max = bound/√(1 + ε) so that Ω_1 is exactly |K̂_j| ≤ bound.

Discretization: x_I includes the current sample; output with K̂_k, Ŵ_k; forward-Euler adaptation;
exact reference model. Saturation (default ±12 A) with anti-windup: while saturated, x_I and the
adaptive gains hold when their step would push the output further past the limit.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from scipy.linalg import solve_continuous_lyapunov

from adaptleg.compiled import kernel
from adaptleg.control import gain_checks
from adaptleg.control.force_pi import DRIVE_PEAK_CURRENT_A
from adaptleg.control.gain_checks import Rule
from adaptleg.control.linear_discretization import zoh_2x2
from adaptleg.control.nonfinite import next_fault_count, valid_period
from adaptleg.control.projection import projected_euler_step_into
from adaptleg.control.saturation import integration_allowed, saturate


class ADPPIParams(NamedTuple):
    """Gains, model and regressor of ADP-PI (see the module docstring for the symbols)."""

    a: float
    b: float
    kp: float
    ki: float
    sign_lambda: float
    gamma_k: np.ndarray  # (2,) diagonal of Γ_K
    gamma_w: np.ndarray  # (p,) diagonal of Γ_W
    lyapunov_p: np.ndarray  # (2, 2) P
    reference_a: np.ndarray  # (2, 2) A_r of (4.23)
    phi_poly: np.ndarray  # (m,) c_k of c_k·x^k, k = 1..m
    phi_sine_rad_per_s: np.ndarray  # (s,) ω_j of sin(ω_j·t)
    k_theta_max: np.ndarray  # (2,) projection radius per gain (inf: unbounded)
    w_theta_max: np.ndarray  # (p,)
    bound_epsilon: float
    output_min: float
    output_max: float


class ADPPIState(NamedTuple):
    """ADP-PI state; arrays are double-buffered (see ``adaptleg.control``)."""

    integral: float  # x_I
    reference: np.ndarray  # x_L, (2,)
    k_hat: np.ndarray  # K̂, (2,)
    w_hat: np.ndarray  # Ŵ, (p,)
    regressor: np.ndarray  # φ of the last step, (p,)
    k_rate: np.ndarray  # dK̂/dt before projection, (2,)
    w_rate: np.ndarray  # dŴ/dt before projection, (p,)
    time: float
    output: float
    fault_count: int


def _bounds_to_radius(name: str, bounds, size: int, epsilon: float) -> np.ndarray:
    values = gain_checks.vector(name, np.inf if bounds is None else bounds, size, gain_checks.bound)
    return values / math.sqrt(1.0 + epsilon)


def make_adppi_params(
    kp: float,
    ki: float,
    a: float,
    b: float,
    gamma_k=(0.001, 0.01),
    gamma_w=(1e-6,),
    phi_poly=(0.012,),
    phi_sine_rad_per_s=(),
    k_bounds=None,
    w_bounds=None,
    bound_epsilon: float = 0.1,
    sign_lambda: float = 1.0,
    q_matrix=None,
    output_limits=(-DRIVE_PEAK_CURRENT_A, DRIVE_PEAK_CURRENT_A),
) -> ADPPIParams:
    """Validated ADP-PI parameters; P solves A_rᵀP + PA_r + Q = 0 (Q = I by default).

    Raises:
        InvalidInputError: A gain is invalid, or A_r is not Hurwitz (no P exists).
    """
    kp, ki = gain_checks.finite("kp", kp), gain_checks.finite("ki", ki)
    a, b = gain_checks.finite("a", a), gain_checks.finite("b", b)
    reference_a = _hurwitz_reference(a, b, kp, ki)
    q = np.eye(2) if q_matrix is None else np.asarray(q_matrix, dtype=float)
    if q.shape != (2, 2) or not np.allclose(q, q.T) or np.any(np.linalg.eigvalsh(q) <= 0):
        raise gain_checks.InvalidInputError("q_matrix: must be a symmetric positive definite 2x2")
    epsilon = gain_checks.positive("bound_epsilon", bound_epsilon)
    poly = gain_checks.vector("phi_poly", phi_poly, gain_checks.ANY_SIZE, gain_checks.finite)
    sines = gain_checks.vector("phi_sine_rad_per_s", phi_sine_rad_per_s, gain_checks.ANY_SIZE,
                               gain_checks.finite)  # fmt: skip
    size = poly.size + sines.size
    low, high = gain_checks.output_limits("output_limits", output_limits)
    return gain_checks.checked(ADPPIParams(
        a=a, b=b, kp=kp, ki=ki, sign_lambda=sign_lambda, gamma_k=gamma_k, gamma_w=gamma_w,
        lyapunov_p=solve_continuous_lyapunov(reference_a.T, -q), reference_a=reference_a,
        phi_poly=poly, phi_sine_rad_per_s=sines,
        k_theta_max=_bounds_to_radius("k_bounds", k_bounds, 2, epsilon),
        w_theta_max=_bounds_to_radius("w_bounds", w_bounds, max(size, 1), epsilon),
        bound_epsilon=epsilon, output_min=low, output_max=high,
    ))  # fmt: skip


def _hurwitz_reference(a: float, b: float, kp: float, ki: float, where: str = "") -> np.ndarray:
    """A_r of (4.23), or one line when it is not Hurwitz (no P exists)."""
    reference_a = np.array([[a - b * kp, -b * ki], [1.0, 0.0]])
    if np.any(np.linalg.eigvals(reference_a).real >= 0.0):
        raise gain_checks.InvalidInputError(
            f"{where}A_r = [[a - b·kp, -b·ki], [1, 0]] = {reference_a.tolist()} is not Hurwitz "
            "(needs a - b·kp < 0 and b·ki > 0)"
        )
    return reference_a


def _adppi_relation(gains: ADPPIParams, where: str) -> None:
    """φ has a term; A_r is (4.23) of these a, b, k_p, k_I and Hurwitz; P solves its Lyapunov
    equation for some Q > 0 (gains whose a, b, k_p or k_I changed after they were made don't)."""
    if gains.phi_poly.size + gains.phi_sine_rad_per_s.size == 0:
        raise gain_checks.InvalidInputError(
            f"{where}phi: needs at least one term (phi_poly or phi_sine_rad_per_s)")
    expected = _hurwitz_reference(gains.a, gains.b, gains.kp, gains.ki, where)
    made = "make ADP-PI gains with make_adppi_params"
    if np.shape(gains.reference_a) != (2, 2) or not np.array_equal(gains.reference_a, expected):
        raise gain_checks.InvalidInputError(
            f"{where}reference_a: not A_r of (4.23) for these a, b, kp, ki ({made})")
    p = np.asarray(gains.lyapunov_p, dtype=float)
    if p.shape != (2, 2) or not np.allclose(p, p.T) or np.any(np.linalg.eigvalsh(p) <= 0.0):
        raise gain_checks.InvalidInputError(
            f"{where}lyapunov_p: must be a symmetric positive definite 2x2 ({made})")
    q = -(expected.T @ p + p @ expected)
    if np.any(np.linalg.eigvalsh(0.5 * (q + q.T)) <= 0.0):
        raise gain_checks.InvalidInputError(
            f"{where}lyapunov_p: A_rᵀ·P + P·A_r is not negative definite ({made})")


gain_checks.rules_for(ADPPIParams, {
    "a": Rule(gain_checks.finite),
    "b": Rule(gain_checks.finite),
    "kp": Rule(gain_checks.finite),
    "ki": Rule(gain_checks.finite),
    "sign_lambda": Rule(gain_checks.sign),
    "gamma_k": Rule(gain_checks.non_negative, 2),
    "gamma_w": Rule(gain_checks.non_negative, lambda g: _regressor_size(g)),
    "phi_poly": Rule(gain_checks.finite, gain_checks.ANY_SIZE),
    "phi_sine_rad_per_s": Rule(gain_checks.finite, gain_checks.ANY_SIZE),
    "k_theta_max": Rule(gain_checks.bound, 2),
    "w_theta_max": Rule(gain_checks.bound, lambda g: _regressor_size(g)),
    "bound_epsilon": Rule(gain_checks.positive),
    "output_min": Rule(gain_checks.limit),
    "output_max": Rule(gain_checks.limit),
}, _adppi_relation)  # fmt: skip


def _regressor_size(gains: ADPPIParams) -> int:
    """p: the terms of φ (at least one, as the relation has checked)."""
    return gains.phi_poly.size + gains.phi_sine_rad_per_s.size


def adppi_initial_state(params: ADPPIParams, x0: float = 0.0) -> ADPPIState:
    """All gains and integrals zero (4.4.1), x_L(0) = [x(0), 0]."""
    size = np.size(params.gamma_w)
    return ADPPIState(
        0.0, np.array([float(x0), 0.0]), np.zeros(2), np.zeros(size), np.zeros(size),
        np.zeros(2), np.zeros(size), 0.0, 0.0, 0,
    )  # fmt: skip


@kernel
def adppi_regressor_into(out, params, x, t):
    """φ(x, t) = [c_1·x, c_2·x², …, sin(ω_1·t), …] into ``out``."""
    power = 1.0
    for k in range(params.phi_poly.size):
        power *= x
        out[k] = params.phi_poly[k] * power
    offset = params.phi_poly.size
    for j in range(params.phi_sine_rad_per_s.size):
        out[offset + j] = math.sin(params.phi_sine_rad_per_s[j] * t)


@kernel
def _bounded_step(out, theta, rate, dt, radius, epsilon):
    """Per-component projected Euler step (each gain has its own bound)."""
    for j in range(theta.size):
        projected_euler_step_into(
            out[j : j + 1], theta[j : j + 1], rate[j : j + 1], dt, radius[j], epsilon
        )


@kernel
def _output(params, k_hat, w_hat, phi, xi0, xi1):
    u = -(params.kp + k_hat[0]) * xi0 - (params.ki + k_hat[1]) * xi1  # (4.26)-(4.30)
    for j in range(phi.size):
        u -= w_hat[j] * phi[j]
    return saturate(u, params.output_min, params.output_max)


@kernel
def adppi_step(params, state, measured, desired, dt, spare):
    """One sample of (4.19)–(4.38): returns (output, new state). Allocation-free."""
    if not (math.isfinite(measured - desired) and valid_period(dt)):
        spare.reference[:] = state.reference
        spare.k_hat[:] = state.k_hat
        spare.w_hat[:] = state.w_hat
        spare.regressor[:] = state.regressor
        spare.k_rate[:] = state.k_rate
        spare.w_rate[:] = state.w_rate
        return state.output, ADPPIState(
            state.integral, spare.reference, spare.k_hat, spare.w_hat, spare.regressor,
            spare.k_rate, spare.w_rate, state.time, state.output,
            next_fault_count(state.fault_count, False),
        )  # fmt: skip
    x, xd = measured, desired
    adppi_regressor_into(spare.regressor, params, x, state.time)
    phi = spare.regressor
    xi0 = x - xd
    integral = state.integral + xi0 * dt
    output, side = _output(params, state.k_hat, state.w_hat, phi, xi0, integral)
    if not integration_allowed(side, -(params.ki + state.k_hat[1]) * xi0):
        integral = state.integral
        output, side = _output(params, state.k_hat, state.w_hat, phi, xi0, integral)
    p, b = params.lyapunov_p, params.b
    ea0 = x - state.reference[0]
    ea1 = integral - state.reference[1]
    s = params.sign_lambda * b * (ea0 * p[0, 0] + ea1 * p[1, 0])  # e_aᵀ·P·[b, 0]ᵀ
    spare.k_rate[0] = params.gamma_k[0] * xi0 * s  # (4.34)
    spare.k_rate[1] = params.gamma_k[1] * integral * s
    output_change = -(spare.k_rate[0] * xi0 + spare.k_rate[1] * integral)
    for j in range(phi.size):
        spare.w_rate[j] = params.gamma_w[j] * phi[j] * s  # (4.33)
        output_change -= spare.w_rate[j] * phi[j]
    if integration_allowed(side, output_change):
        _bounded_step(
            spare.k_hat, state.k_hat, spare.k_rate, dt, params.k_theta_max, params.bound_epsilon
        )
        _bounded_step(
            spare.w_hat, state.w_hat, spare.w_rate, dt, params.w_theta_max, params.bound_epsilon
        )
    else:
        spare.k_hat[:] = state.k_hat
        spare.w_hat[:] = state.w_hat
    ar = params.reference_a
    phi_r, gamma_r = zoh_2x2(ar[0, 0], ar[0, 1], ar[1, 0], ar[1, 1], b * params.kp, -1.0, dt)
    r0, r1 = state.reference[0], state.reference[1]
    spare.reference[0] = phi_r[0] * r0 + phi_r[1] * r1 + gamma_r[0] * xd  # (4.22)
    spare.reference[1] = phi_r[2] * r0 + phi_r[3] * r1 + gamma_r[1] * xd
    new = ADPPIState(
        integral, spare.reference, spare.k_hat, spare.w_hat, spare.regressor, spare.k_rate,
        spare.w_rate, state.time + dt, output, 0,
    )  # fmt: skip
    return output, new
