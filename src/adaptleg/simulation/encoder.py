"""The absolute joint encoder as a sensor component: an angle in, its quantized reading out.

The thesis's encoders are 15-bit absolute (Gurley A19): a reading is the angle rounded to the step
2π/2^bits (``sensors.encoder_reading``, the kernel the fused loops call); ``counts`` gives the
same reading in encoder counts, the unit the AIVSDE's 5.4.2 values work in.
"""

from __future__ import annotations

import math

from adaptleg.simulation.sensors import encoder_reading


class Encoder:
    """An absolute encoder of ``bits`` bits."""

    def __init__(self, bits: int) -> None:
        self.bits = int(bits)
        self.step_rad = 2.0 * math.pi / 2.0**self.bits

    def read(self, q_rad: float) -> float:
        """The reading of angle ``q_rad`` [rad]: rounded to the encoder's step."""
        return encoder_reading(q_rad, self.bits)

    def counts(self, reading_rad: float) -> float:
        """A reading in encoder counts [counts]."""
        return reading_rad / self.step_rad
