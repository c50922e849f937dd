"""Adaptive Integral Variable Structure Derivative Estimator (AIVSDE), (5.38)–(5.40), as printed.

Given r(t), x0 tracks r and x1 = ẋ0 estimates ṙ:

    x1 = k_r·sign(σ) + k_b·σ − (k1/k2)·x0                         (5.38)
    σ = k2·(r − x0) + k1·∫(r − x0) dτ                               (5.39)
    k̇_r = α_r if |σ| ≥ μ, else 0;  k_r(0) = k_r0                    (5.40)

On σ ≡ 0, x1 = ṙ + (k1/k2)·(r − x0) and r − x0 decays as e^{−(k1/k2)t}, so x1 → ṙ whatever the
linear term of (5.38) (docs/design.md E6). Away from it the estimator behaves like a low-pass
differentiator of bandwidth ≈ k_b·k2. The thesis's values (k1 = 10, k2 = 20, k_b = 5, α_r = 0.1,
μ = 1, k_r0 = 0.1) are in unstated units; the switching amplitude k_r is absolute, so the unit of
r matters. In encoder counts they work (≥ 10× less noise than a backward difference on the
15-bit encoder at 1 kHz); in radians the switching term k_r·sign(σ) is as large as the signal's
noise and the gain is lost (about 1.6×); in degrees the margin is ≈ 9–10×.

Discretization: forward Euler of x0, ∫(r − x0) and k_r at the estimator's period.
"""

from __future__ import annotations

import math
from typing import NamedTuple

from adaptleg.compiled import kernel
from adaptleg.control import gain_checks
from adaptleg.control.nonfinite import next_fault_count, valid_period


class AIVSDEParams(NamedTuple):
    """Tuning of (5.38)–(5.40): k1, k2, k_b > 0; α_r, μ ≥ 0."""

    k1: float
    k2: float
    kb: float
    alpha_r: float
    mu: float


class AIVSDEState(NamedTuple):
    """x0, ∫(r − x0), k_r, the last estimate x1, consecutive faults."""

    x0: float
    integral: float
    k_r: float
    estimate: float
    fault_count: int


def make_aivsde_params(k1=10.0, k2=20.0, kb=5.0, alpha_r=0.1, mu=1.0) -> AIVSDEParams:
    """Validated AIVSDE tuning; the defaults are those of 5.4.2."""
    return gain_checks.checked(AIVSDEParams(k1, k2, kb, alpha_r, mu))


gain_checks.rules_for(AIVSDEParams, {
    "k1": gain_checks.Rule(gain_checks.positive),
    "k2": gain_checks.Rule(gain_checks.positive),
    "kb": gain_checks.Rule(gain_checks.positive),
    "alpha_r": gain_checks.Rule(gain_checks.non_negative),
    "mu": gain_checks.Rule(gain_checks.non_negative),
})


def aivsde_initial_state(r0: float, k_r0: float = 0.1) -> AIVSDEState:
    """x0(0) = r(0) (5.4.2), zero integral, k_r(0) = k_r0."""
    return AIVSDEState(float(r0), 0.0, gain_checks.non_negative("k_r0", k_r0), 0.0, 0)


@kernel
def aivsde_step(params, state, r, dt, spare):
    """One sample of (5.38)–(5.40): returns (estimate of ṙ, new state); ``spare`` is not
    written (the state holds no arrays)."""
    if not (math.isfinite(r) and valid_period(dt)):
        return state.estimate, _held(state)
    error = r - state.x0
    sigma = params.k2 * error + params.k1 * state.integral  # (5.39)
    sign = 1.0 if sigma > 0.0 else (-1.0 if sigma < 0.0 else 0.0)
    x1 = state.k_r * sign + params.kb * sigma - params.k1 / params.k2 * state.x0  # (5.38)
    k_r = state.k_r + (params.alpha_r * dt if abs(sigma) >= params.mu else 0.0)  # (5.40)
    x0, integral = state.x0 + x1 * dt, state.integral + error * dt
    # A finite input can still overflow (a reading of 1e38): a fault too, everything held.
    if not math.isfinite(x1 + x0 + integral):
        return state.estimate, _held(state)
    return x1, AIVSDEState(x0, integral, k_r, x1, 0)


@kernel(inline="always")
def _held(state):
    """The state of a fault: everything held, one more fault."""
    return AIVSDEState(state.x0, state.integral, state.k_r, state.estimate,
                       next_fault_count(state.fault_count, False))  # fmt: skip
