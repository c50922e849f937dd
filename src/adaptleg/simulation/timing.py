"""Rates of a simulation: plant step, controller period, logging period, duration.

Every period must be a whole number of plant steps (docs/design.md D9: "periods that are not integer
multiples of the plant step are an error, said loudly"). Ideal mode runs the controller at the
plant step with perfect sensors, the setting of the thesis's own simulations (ode45 / Simulink).
"""

from __future__ import annotations

import math
from typing import NamedTuple

from adaptleg.errors import ConfigurationError

_RATIO_TOLERANCE = 1e-9


class Timing(NamedTuple):
    """Resolved rates.

    Attributes:
        plant_dt_s: RK4 step of the plant [s].
        controller_steps: Plant steps per controller period.
        log_steps: Plant steps per logged sample.
        n_steps: Plant steps of the whole run.
    """

    plant_dt_s: float
    controller_steps: int
    log_steps: int
    n_steps: int

    @property
    def controller_period_s(self) -> float:
        """Controller period [s]."""
        return self.plant_dt_s * self.controller_steps

    @property
    def log_period_s(self) -> float:
        """Logging period [s]."""
        return self.plant_dt_s * self.log_steps

    @property
    def duration_s(self) -> float:
        """The run's duration [s]."""
        return self.plant_dt_s * self.n_steps

    @property
    def log_rows(self) -> int:
        """Rows of a log at every log period, both ends included."""
        return self.n_steps // self.log_steps + 1

    @property
    def controller_rows(self) -> int:
        """Rows of a log (or noise samples) at every controller period, both ends included."""
        return self.n_steps // self.controller_steps + 1


def whole_steps(ratio: float) -> int | None:
    """``ratio`` (a period over the plant step) as a whole number ≥ 1, or None when it is not
    one (to a relative 1e-9)."""
    steps = round(ratio)
    if steps < 1 or abs(ratio - steps) > _RATIO_TOLERANCE * ratio:
        return None
    return steps


def _checked_steps(name: str, value: float, what: str, ratio, unlike: str) -> int:
    """``ratio(value)`` as whole steps, or one line: ``value`` is not ``what`` (a positive
    finite number), or the ratio is not whole (``unlike`` says why and what is allowed)."""
    if not math.isfinite(value) or value <= 0:
        raise ConfigurationError(f"{name} = {value!r}: must be {what}")
    steps = whole_steps(ratio(value))
    if steps is None:
        raise ConfigurationError(f"{name} = {unlike}")
    return steps


def steps_per_period(name: str, period_s: float, dt_s: float) -> int:
    """Plant steps in one period [s], or a one-line error when the period does not divide."""
    return _checked_steps(
        name, period_s, "a period > 0 [s]", lambda period: period / dt_s,
        f"{period_s:g} s is not a whole number of plant steps of {dt_s:g} s "
        f"(allowed: a multiple of {dt_s:g} s)",
    )  # fmt: skip


def steps_per_rate(name: str, rate_hz: float, base_rate_hz: float,
                   base: str = "the plant rate") -> int:  # fmt: skip
    """Periods of ``base_rate_hz`` in one period of ``rate_hz``, or a one-line error naming the
    rates allowed (``base`` names the faster rate in it)."""
    return _checked_steps(
        name, rate_hz, "a rate > 0 [Hz]", lambda rate: base_rate_hz / rate,
        f"{rate_hz:g} Hz does not divide {base} {base_rate_hz:g} Hz "
        f"(allowed: {base_rate_hz:g} Hz divided by a whole number)",
    )  # fmt: skip


# The finest plant step a run takes: RK4 at 1 µs is already far below these legs' fastest
# mode (the nut on its spring, 28 Hz; a 1 kHz drive lag), and a finer step adds round-off,
# not accuracy. And the most plant steps one run takes (10⁹: a day of the leg at 10 kHz): a
# request beyond either is a typo (``plant_rate_hz = 1e12``), not a run that will end.
MAX_PLANT_RATE_HZ = 1e6
MAX_PLANT_STEPS = 10**9


def make_timing(
    duration_s: float,
    plant_rate_hz: float,
    controller_rate_hz: float | None,
    log_rate_hz: float,
) -> Timing:
    """Validated timing; ``controller_rate_hz=None`` is ideal mode (controller at the plant rate).

    The log period is a whole number of controller periods, so every logged sample is a
    controller sample (its reference and output are those the controller used).

    Raises:
        ConfigurationError: A rate is not positive, or a period is not a whole number of plant
            steps (or the log period of controller periods).
    """
    if not math.isfinite(plant_rate_hz) or plant_rate_hz <= 0:
        raise ConfigurationError(f"plant_rate_hz = {plant_rate_hz!r}: must be a rate > 0 [Hz]")
    if plant_rate_hz > MAX_PLANT_RATE_HZ:
        raise ConfigurationError(f"plant_rate_hz = {plant_rate_hz:g}: above the finest step "
                                 f"a run takes (allowed: up to {MAX_PLANT_RATE_HZ:g} Hz)")
    if not math.isfinite(duration_s) or duration_s <= 0:
        raise ConfigurationError(f"duration_s = {duration_s!r}: must be > 0 [s]")
    if duration_s * plant_rate_hz > MAX_PLANT_STEPS:
        raise ConfigurationError(
            f"duration_s = {duration_s:g} at plant_rate_hz = {plant_rate_hz:g}: "
            f"{duration_s * plant_rate_hz:.3g} plant steps (allowed: up to {MAX_PLANT_STEPS:.0e})"
        )
    controller = (
        1
        if controller_rate_hz is None
        else steps_per_rate("controller_rate_hz", controller_rate_hz, plant_rate_hz)
    )
    log = steps_per_rate("log_rate_hz", min(log_rate_hz, plant_rate_hz / controller),
                         plant_rate_hz)  # fmt: skip
    if log % controller:
        raise ConfigurationError(
            f"log_rate_hz = {log_rate_hz:g} Hz is not a whole number of controller periods "
            f"(controller at {plant_rate_hz / controller:g} Hz)"
        )
    n_steps = int(round(duration_s * plant_rate_hz))
    if n_steps < controller:
        raise ConfigurationError(
            f"duration_s = {duration_s:g}: shorter than one controller period "
            f"({controller / plant_rate_hz:g} s): the run would measure nothing"
        )
    return Timing(1.0 / plant_rate_hz, controller, log, n_steps)
