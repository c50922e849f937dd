"""Output saturation with anti-windup, which real drives need and the thesis left out (4.1).

A servo drive cannot deliver more than its current limit. ``saturate`` clips a command to
[low, high] and says which side it hit; ``integration_allowed`` implements conditional
integration (clamping), the anti-windup used by every force loop here: while the output is
saturated, an integrator (or an adaptive law) does not move further in the direction that drives
the output deeper into saturation. ``low = -inf, high = inf`` restores the thesis's unsaturated
form exactly.
"""

from __future__ import annotations

from adaptleg.compiled import kernel


@kernel
def saturate(command, low, high):
    """(clipped command, side): side is −1 at the low limit, +1 at the high limit, 0 inside."""
    if command > high:
        return high, 1
    if command < low:
        return low, -1
    return command, 0


@kernel
def integration_allowed(side, output_rate_of_integration):
    """False when integrating would push a saturated output further past its limit.

    Args:
        side: Result of ``saturate`` (−1, 0, +1).
        output_rate_of_integration: Sign-carrying change of the output that the integration step
            would cause (e.g. k_I·e for a PI).
    """
    return side == 0 or side * output_rate_of_integration < 0.0
