"""The non-finite input guard every controller and estimator applies (see ``adaptleg.control``)."""

from __future__ import annotations

import math

from adaptleg.compiled import kernel


@kernel
def all_finite(values) -> bool:
    """True when every entry of a 1-D float array is finite."""
    for i in range(values.size):  # noqa: SIM110 - numba compiles loops, not generators
        if not math.isfinite(values[i]):
            return False
    return True


# A period above this is no controller's: a raw step given one counts a fault (docs/design.md D10).
MAX_PERIOD_S = 1.0


@kernel
def valid_period(dt) -> bool:
    """True for a step period that can be one: finite, > 0 and at most ``MAX_PERIOD_S`` [s]."""
    return math.isfinite(dt) and 0.0 < dt <= MAX_PERIOD_S


@kernel
def next_fault_count(fault_count, inputs_finite):
    """Consecutive faulty steps: +1 on non-finite input, 0 after a good step."""
    return fault_count + 1 if not inputs_finite else 0
