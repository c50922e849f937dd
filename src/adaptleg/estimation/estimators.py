"""The thesis's estimators as objects (see ``adaptleg.control.controllers`` for the pattern).

    estimator = AIVSDEEstimator(make_aivsde_params(), r0=counts0, period_s=1e-3)
    velocity_counts_per_s = estimator.step(counts)                       # (5.38)–(5.40)
"""

from __future__ import annotations

from adaptleg.control import gain_checks
from adaptleg.control.stepped import SteppedAlgorithm
from adaptleg.estimation.aivsde import AIVSDEParams, aivsde_initial_state, aivsde_step
from adaptleg.estimation.filters import LowPassParams, filter_initial_state, low_pass_step


class AIVSDEEstimator(SteppedAlgorithm):
    """The sliding-mode velocity estimator AIVSDE (5.38)–(5.40) of one signal r.

    Args:
        gains: ``make_aivsde_params(...)`` (5.4.2's values work in encoder counts).
        r0: r(0), the signal's first value (x0(0) = r(0)); k_r0: k_r(0).
        period_s: The sampling period [s].
    """

    STEP = staticmethod(aivsde_step)
    GAINS = AIVSDEParams
    INPUTS = ("r",)

    def __init__(self, gains, r0: float, period_s: float, k_r0: float = 0.1) -> None:
        r0, k_r0 = gain_checks.finite("r0", r0), gain_checks.finite("k_r0", k_r0)
        super().__init__(gains, lambda: aivsde_initial_state(r0, k_r0), period_s, (0.0,))

    def step(self, r) -> float:
        """One sample of r → the estimate of ṙ [r's unit per second]."""
        return self._advance((r,))


class LowPassFilter(SteppedAlgorithm):
    """The single-pole low-pass filter of 5.4.4 (the load cell's software filter)."""

    STEP = staticmethod(low_pass_step)
    GAINS = LowPassParams
    INPUTS = ("x",)

    def __init__(self, gains, period_s: float) -> None:
        super().__init__(gains, filter_initial_state, period_s, (0.0,))

    def step(self, x) -> float:
        """One sample of x → the filtered value (the first sample passes unchanged)."""
        return self._advance((x,))
