"""The projection operator (3.74)–(3.76) that keeps adaptive parameters bounded.

f(θ) = (θᵀθ − θ_max²) / (ε_θ·θ_max²)  (3.75) is convex; Ω_c = {θ | f(θ) ≤ c} (3.74).

    Proj(θ, y) = y                                     if f(θ) < 0 or ∇fᵀy ≤ 0,
               = y − (∇f/‖∇f‖)·⟨∇f/‖∇f‖, y⟩·f(θ)       otherwise                      (3.76)

Inside Ω_0 the law is untouched; between Ω_0 and Ω_1 the outward component of y is removed
progressively, all of it on ∂Ω_1, so the continuous law keeps θ in Ω_1 = {f ≤ 1} (docs/design.md
E5), i.e. ‖θ‖ ≤ θ_max·√(1 + ε_θ). ∇f = 2θ/(ε_θ·θ_max²) is parallel to θ, so ∇f/‖∇f‖ = θ/‖θ‖.

Discretization (our decision): θ⁺ = θ + dt·Proj(θ, y) (forward Euler). A finite step can overshoot
∂Ω_1, so the result is then scaled back radially onto ∂Ω_1 if it left Ω_1; that keeps θ ∈ Ω_1 for
every step size, which the continuous proof alone does not.
"""

from __future__ import annotations

import math

from adaptleg.compiled import kernel


@kernel(inline="always")
def _dot(a, b):
    """aᵀb as a plain loop: for 3 to 10 parameters, far cheaper than a BLAS call."""
    total = 0.0
    for i in range(a.size):
        total += a[i] * b[i]
    return total


@kernel(inline="always")
def projection_function(theta, theta_max, epsilon):
    """f(θ) of (3.75) (≤ 0 in Ω_0, ≤ 1 in Ω_1)."""
    return (_dot(theta, theta) - theta_max**2) / (epsilon * theta_max**2)


@kernel(inline="always")
def _projection_scale(theta_sq, outward, theta_max, epsilon):
    """s with Proj(θ, y) = y − s·θ (3.76), from θᵀθ and θᵀy (∇f ∥ θ): 0 where Proj is y."""
    f = (theta_sq - theta_max**2) / (epsilon * theta_max**2)  # (3.75)
    if f < 0.0 or outward <= 0.0:  # inside Ω_0, or y points inward (∇fᵀy has θᵀy's sign)
        return 0.0
    return outward / theta_sq * f


@kernel(inline="always")
def project_into(out, theta, y, theta_max, epsilon):
    """Write Proj(θ, y) of (3.76) into ``out``; ``theta_max = inf`` disables it (out = y).

    Like every ``*_into`` kernel it returns nothing: handing the array back costs a
    reference-count round trip at each call, which in the 10 kHz loops was most of the step.
    """
    scale = 0.0
    if math.isfinite(theta_max):
        scale = _projection_scale(_dot(theta, theta), _dot(theta, y), theta_max, epsilon)
    for i in range(y.size):
        out[i] = y[i] - scale * theta[i]


@kernel(inline="always")
def projected_euler_step_into(out, theta, y, dt, theta_max, epsilon):
    """θ⁺ = θ + dt·Proj(θ, y), scaled back onto ∂Ω_1 if the finite step left Ω_1; into ``out``.

    One pass for the step and one for its norm, rather than ``project_into`` and then a separate
    Euler loop: the third pass was a measurable part of the sagittal step (benchmarks/README.md).
    """
    if not math.isfinite(theta_max):
        # No bound: plain Euler, in one straight loop (the common case of the knee law).
        for i in range(theta.size):
            out[i] = theta[i] + dt * y[i]
        return
    scale = _projection_scale(_dot(theta, theta), _dot(theta, y), theta_max, epsilon)
    norm_sq = 0.0
    for i in range(theta.size):
        value = theta[i] + dt * (y[i] - scale * theta[i])
        out[i] = value
        norm_sq += value * value
    limit_sq = theta_max**2 * (1.0 + epsilon)
    if norm_sq > limit_sq:
        shrink = math.sqrt(limit_sq / norm_sq)
        for i in range(out.size):
            out[i] *= shrink
