"""The knee controller's hardware gains of 5.4.3–5.4.4, read with the errors in degrees.

The thesis states the experiments' gains (K1 = 17, K2 = 1, γ = (1.25, 20, 0.03) for squats;
K1 = 2, K2 = 0.1, γ = (1, 10, 0.03) for regulation) without units. We read them as acting on the
position and velocity errors in the encoder's unit, degrees — e [deg] (5.13), e_v [deg/s] (5.15)
— with everything else in SI: q̇_rv [rad/s²], τ [N·m], θ1, θ2 [N·m], θ3 [kg·m²]. The law
(5.22)–(5.28) read so is the SI law of ``knee_adaptive`` with every gain times c = 180/π:

    K1 = c·K1°,  K2 = c·K2°,  γ_i = c·γ_i°   (i = 1, 2, 3),

and λ_p [1/s], ω_n [rad/s], ζ unchanged. Positive gains stay positive, so the proof (5.31)–(5.35)
holds as it stands. Our decision (docs/design.md E11), for these reasons:

* the encoders deliver degrees (or counts), and the AIVSDE's 5.4.2 values only work in such units
  (``estimation.aivsde``);
* in radians K1 = 17 N·m/rad is below the toppling gradient of the thigh with 45 or 70 lb at the
  hip (θ2* ≈ −77 / −107 N·m): started from the 20 lb θ(0) (the thesis does not give its
  experiments' θ(0)), the knee folds before γ2 = 20 can move θ2; read in degrees,
  K1 = 974 N·m/rad holds it, and with K2 = 57 N·m·s/rad it is a sensible tuning of the
  J ≈ 1.7 kg·m² thigh (ω ≈ 24 rad/s, ζ ≈ 0.5);
* in radians the regulation gains (K1 + K2·λ_p = 0.2 N·m/rad) would meet the 0.2° of Fig. 5.12
  with 0.008 N·m: no real screw, seal or sensor offset is that small;
* θ3 is an inertia in kg·m² in 5.3 (θ3(0) = 1.9 kg·m²), and γ·c keeps the experiments' gains in
  the proportions of 5.3's. Reading q̇_rv in deg/s² as well (γ3 = c³·γ3° = 5640) lets the
  estimator's velocity noise pump θ3 — θ̇3 ≈ γ3·λ_p·q̇² > 0 while standing — from 1.95 to 4.4
  kg·m² in 5 s of regulation and to divergence at the first push; this reading does not.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import NamedTuple

import numpy as np

DEG_PER_RAD = 180.0 / math.pi


class KneeGainsSI(NamedTuple):
    """K1 [N·m/rad], K2 [N·m·s/rad] and (γ1, γ2, γ3) of (5.23), (5.26)–(5.28) in SI."""

    stiffness: float
    damping: float
    adaptation_gain: tuple[float, float, float]


THETA3_READINGS = ("rad", "deg")  # q̇_rv of θ3's regressor in rad/s² (ours) or deg/s² too


def knee_gains_from_degree_units(
    stiffness_n_m_per_deg: float,
    damping_n_m_s_per_deg: float,
    adaptation_gain_per_deg: Sequence[float] | np.ndarray,
    theta3_reading: str = "rad",
) -> KneeGainsSI:
    """SI gains equal to the law (5.22)–(5.28) with e, e_v in degrees (see the module docstring).

    Args:
        stiffness_n_m_per_deg: K1° [N·m/deg].
        damping_n_m_s_per_deg: K2° [N·m·s/deg].
        adaptation_gain_per_deg: (γ1°, γ2°, γ3°), acting on e_v in deg/s.
        theta3_reading: ``"rad"``: γ3° multiplies q̇_rv in rad/s² (γ3 = c·γ3°, our reading);
            ``"deg"``: in deg/s² as well, the all-degree reading (γ3 = c³·γ3°: θ3 then adapts
            c² = 3283× faster; docs/design.md E11 has both measured).

    Returns:
        The gains that ``make_knee_adaptive_params`` takes, acting on radians.
    """
    if theta3_reading not in THETA3_READINGS:
        raise ValueError(f"theta3_reading = {theta3_reading!r} (allowed: rad, deg)")
    c = DEG_PER_RAD
    gamma1, gamma2, gamma3 = (c * float(g) for g in adaptation_gain_per_deg)
    if theta3_reading == "deg":
        gamma3 *= c * c
    return KneeGainsSI(
        stiffness=c * float(stiffness_n_m_per_deg),
        damping=c * float(damping_n_m_s_per_deg),
        adaptation_gain=(gamma1, gamma2, gamma3),
    )
