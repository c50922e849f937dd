"""Exciting trajectories for identifying a leg: a finite Fourier series per joint
(``simulation.trajectory.FourierTrajectory``, Swevers et al. 1997, eq. (5)), periodic in T (so
a log can be averaged over periods, and it starts and ends alike). The coefficients minimize
the condition number of the base regressor stacked over the period's samples (what a
least-squares fit's error grows with), within the joints' position and velocity limits, the
torques the leg's CAD parameters ask (its effort limits) and the struts' forces those torques
ask (what the drives' peak current pushes through each screw), at every sample:
``design_excitation`` (scipy's SLSQP, the best of a few seeded starts).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import NamedTuple

import numpy as np
import scipy.optimize

from adaptleg.errors import AdaptLegError
from adaptleg.models.base_parameters import BaseParameters
from adaptleg.simulation.trajectory import FourierTrajectory

SAMPLES_PER_PERIOD = 60  # where the limits and the condition number are checked
LIMIT_MARGIN = 0.9  # of each position half-range, velocity and effort limit: the tracking's room


class LegLimits(NamedTuple):
    """What a trajectory must stay within, per joint."""

    lower_rad: np.ndarray
    upper_rad: np.ndarray
    velocity_rad_per_s: np.ndarray
    effort: np.ndarray  # [N·m] (or N)


class Excitation(NamedTuple):
    """A designed trajectory and what it achieves."""

    trajectory: FourierTrajectory
    condition_number: float
    converged: bool


def sample_times(period_s: float, samples: int = SAMPLES_PER_PERIOD) -> np.ndarray:
    """``samples`` instants evenly over one period (its end is its start)."""
    return np.arange(samples) * (period_s / samples)


def stacked_base_regressor(regressor: Callable, base: BaseParameters, q: np.ndarray,
                           dq: np.ndarray, ddq: np.ndarray) -> np.ndarray:  # fmt: skip
    """The base regressor Y_b(q, q̇, q̈) at each sample, stacked (samples·joints, base)."""
    return np.vstack([base.regressor(regressor(q[k], dq[k], ddq[k])) for k in range(len(q))])


def condition_number(stacked: np.ndarray) -> float:
    """σ_max/σ_min of the stacked regressor (∞ when it is rank deficient)."""
    singular = np.linalg.svd(stacked, compute_uv=False)
    return float(singular[0] / singular[-1]) if singular[-1] > 0.0 else math.inf


def design_excitation(regressor: Callable, base: BaseParameters, cad: np.ndarray,
                      limits: LegLimits, period_s: float, harmonics: int, seed: int = 0,
                      starts: int = 2, samples: int = SAMPLES_PER_PERIOD,
                      strut_loads: Callable | None = None) -> Excitation:  # fmt: skip
    """The Fourier trajectory of ``harmonics`` per joint and period ``period_s`` whose stacked
    base regressor is best conditioned, within ``limits`` (``LIMIT_MARGIN`` of them) at every
    sample. ``regressor(q, q̇, q̈)`` is the leg's identification regressor (its columns those
    ``base`` folds), ``cad`` its parameters as drawn (the torques the limits bound);
    ``strut_loads(q, τ)`` each strut's force as a fraction of its limit at each sample (the
    struts' forces bounded too).

    Raises:
        AdaptLegError: A period or harmonics count out of range, or no start met the limits.
    """
    if not (math.isfinite(period_s) and period_s > 0.0) or harmonics < 1:
        raise AdaptLegError(f"an excitation of period {period_s!r} s and {harmonics!r} "
                            "harmonics (allowed: a period above 0 s, at least 1 harmonic)")
    n = len(limits.lower_rad)
    t = sample_times(period_s, samples)
    centre = 0.5 * (limits.lower_rad + limits.upper_rad)
    half = 0.5 * (limits.upper_rad - limits.lower_rad) * LIMIT_MARGIN

    def unpack(x: np.ndarray) -> FourierTrajectory:
        a, b = x[: n * harmonics], x[n * harmonics:2 * n * harmonics]
        return FourierTrajectory(period_s, centre + x[2 * n * harmonics:] * half,
                                 a.reshape(n, harmonics), b.reshape(n, harmonics))  # fmt: skip

    memo: dict[bytes, tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]] = {}

    def evaluated(x: np.ndarray):
        """(q, q̇, the stacked full regressor, τ of the CAD leg) at the samples, once per x: the
        cost and the limits read the same (the regressor is most of a step's time)."""
        key = x.tobytes()
        if key not in memo:
            memo.clear()
            q, dq, ddq = unpack(x).at(t)
            full = np.stack([regressor(q[k], dq[k], ddq[k]) for k in range(len(t))])
            memo[key] = (q, dq, full, full @ cad)
        return memo[key]

    def cost(x: np.ndarray) -> float:
        full = evaluated(x)[2]
        return math.log(condition_number(base.regressor(full).reshape(-1, base.count)))

    def margins(x: np.ndarray, struts: bool = True) -> np.ndarray:
        """Each sample's room to each limit, as a fraction of it (≥ 0 where within); the
        struts' only with ``struts``."""
        q, dq, _, tau = evaluated(x)
        room = [1.0 - np.abs(q - centre) / (0.5 * (limits.upper_rad - limits.lower_rad)),
                1.0 - np.abs(dq) / limits.velocity_rad_per_s,
                1.0 - np.abs(tau) / limits.effort]  # fmt: skip
        if struts and strut_loads is not None:
            room.append(1.0 - strut_loads(q, tau))
        return np.concatenate([r.ravel() for r in room]) - (1.0 - LIMIT_MARGIN)

    def solved(x0: np.ndarray, struts: bool):
        return scipy.optimize.minimize(
            cost, x0, method="SLSQP", options={"maxiter": 200, "ftol": 1e-6},
            constraints=[{"type": "ineq", "fun": lambda x: margins(x, struts)}])

    def held(x: np.ndarray, struts: bool = True) -> bool:
        return bool(np.min(margins(x, struts)) >= -1e-6)

    # The struts' forces cost ten times the rest to evaluate (their moment arms at every
    # sample), so the starts are designed without them; they are bounded only where none of
    # those designs holds them, from the start of the best.
    rng = np.random.default_rng(seed)
    designs = []
    for _ in range(starts):
        x0 = _feasible_start(rng, n, harmonics, period_s, half, limits)
        designs.append((x0, solved(x0, struts=False)))
    kept = [result for _, result in designs if held(result.x)]
    if not kept and strut_loads is not None:
        unbounded = [(x0, r) for x0, r in designs if held(r.x, struts=False)]
        if unbounded:
            x0, _ = min(unbounded, key=lambda pair: pair[1].fun)
            kept = [r for r in [solved(x0, struts=True)] if held(r.x)]
    if not kept:
        raise AdaptLegError(f"no excitation of {harmonics} harmonics over {period_s:g} s stays "
                            "within the leg's limits (allowed: fewer harmonics, a longer "
                            "period)")  # fmt: skip
    result = min(kept, key=lambda r: r.fun)
    return Excitation(unpack(result.x), math.exp(result.fun), bool(result.success))


def _feasible_start(rng: np.random.Generator, n: int, harmonics: int, period_s: float,
                    half: np.ndarray, limits: LegLimits) -> np.ndarray:  # fmt: skip
    """Small random coefficients about the range's centre: each joint's swing a fifth of its
    room, its speed well within its limit."""
    w = 2.0 * math.pi / period_s
    ls = np.arange(1, harmonics + 1)
    swing = 0.2 * np.minimum(half[:, None] * w * ls / harmonics,
                             0.2 * limits.velocity_rad_per_s[:, None] / harmonics)  # fmt: skip
    a = rng.uniform(-1.0, 1.0, (n, harmonics)) * swing
    b = rng.uniform(-1.0, 1.0, (n, harmonics)) * swing
    return np.concatenate([a.ravel(), b.ravel(), np.zeros(n)])


def sinusoid_states(offsets_rad, amplitudes_rad, omegas_rad_per_s, phases_rad,
                    t_s: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:  # fmt: skip
    """(q, q̇, q̈) of a sine per joint, offset + amplitude·sin(ω·t + φ): the trajectories the
    thesis and the URDF scenarios track, for the comparison."""
    phase = np.outer(np.asarray(t_s, float), omegas_rad_per_s) + np.asarray(phases_rad)
    amplitude, omega = np.asarray(amplitudes_rad), np.asarray(omegas_rad_per_s)
    return (np.asarray(offsets_rad) + amplitude * np.sin(phase),
            amplitude * omega * np.cos(phase), -amplitude * omega**2 * np.sin(phase))


RANK_DEFICIENT = 1e12  # a condition number past this: some base parameter is not excited at all


def shown_condition(value: float) -> str:
    """A condition number as the docs print it: two digits, or past ``RANK_DEFICIENT`` what
    it means (its digits are rounding's: σ_min is at the machine's precision)."""
    return "rank deficient" if value > RANK_DEFICIENT else f"{float(f'{value:.2g}'):g}"
