"""Exact zero-order-hold discretization of the small linear systems the controllers carry.

The reference models (3.29), (5.8), (4.3), (4.22) are linear with an input held constant over a
controller period dt. Their exact discrete form is x⁺ = Φ·x + Γ·u with Φ = e^{A·dt} and
Γ = ∫₀^dt e^{A·s} ds·B = A⁻¹(Φ − I)·B. For 2×2 systems e^{A·t} has the closed form
e^{s·t}·[c(t)·I + S(t)·(A − s·I)] with s = tr(A)/2 and d² = s² − det(A):
c = cosh(d·t), S = sinh(d·t)/d if d² > 0; c = cos(w·t), S = sin(w·t)/w with w² = −d² if d² < 0;
c = 1, S = t if d² = 0. Computing it inside the compiled step makes the models exact at any
controller period, so they converge for any dt (tests compare with scipy's ``expm``).
"""

from __future__ import annotations

import math

from adaptleg.compiled import kernel


@kernel
def zoh_2x2(a00, a01, a10, a11, b0, b1, dt):
    """Φ (row-major a tuple of 4) and Γ (a tuple of 2) for ẋ = A·x + B·u, u held over dt.

    Requires det(A) ≠ 0 (true for every reference model here).
    """
    s = 0.5 * (a00 + a11)
    det = a00 * a11 - a01 * a10
    d2 = s * s - det
    if d2 > 0.0:
        d = math.sqrt(d2)
        c = math.cosh(d * dt)
        sh = math.sinh(d * dt) / d
    elif d2 < 0.0:
        w = math.sqrt(-d2)
        c = math.cos(w * dt)
        sh = math.sin(w * dt) / w
    else:
        c = 1.0
        sh = dt
    e = math.exp(s * dt)
    p00 = e * (c + sh * (a00 - s))
    p01 = e * sh * a01
    p10 = e * sh * a10
    p11 = e * (c + sh * (a11 - s))
    # Γ = A⁻¹·(Φ − I)·B
    m0 = (p00 - 1.0) * b0 + p01 * b1
    m1 = p10 * b0 + (p11 - 1.0) * b1
    g0 = (a11 * m0 - a01 * m1) / det
    g1 = (-a10 * m0 + a00 * m1) / det
    return (p00, p01, p10, p11), (g0, g1)


@kernel
def zoh_1x1(a, b, dt):
    """φ = e^{a·dt} and γ = (φ − 1)/a·b for ẋ = a·x + b·u, u held over dt (a ≠ 0)."""
    phi = math.exp(a * dt)
    return phi, math.expm1(a * dt) / a * b
