"""The load-cell chain as a sensor component: force in, 12-bit ADC counts out, seeded noise.

It reads ``sensors.adc_counts`` (amplifier, conditioning, ADC) with the next sample of a noise
sequence drawn in advance, so a run is reproducible and a composed loop reads the counts the fused
loop reads.
"""

from __future__ import annotations

import numpy as np

from adaptleg.simulation.actuator_parameters import LoadCellChain
from adaptleg.simulation.sensors import adc_counts, counts_from_force, sensor_noise


class LoadCellADC:
    """Counts of the load-cell chain, one noise sample per reading.

    Args:
        chain: The chain's parameters; samples: how many readings the run takes; seed: noise.
    """

    def __init__(self, chain: LoadCellChain, samples: int, seed: int) -> None:
        self.chain = chain
        self.noise_v: np.ndarray = sensor_noise(samples, chain.noise_v_rms, seed)
        self.readings = 0

    def read(self, force_n: float, t: float) -> float:
        """The ADC reading [counts] of ``force_n`` at time t (the next noise sample)."""
        counts = adc_counts(force_n, self.noise_v[self.readings], t, self.chain)
        self.readings += 1
        return counts

    def counts_of(self, force_n: float) -> float:
        """The calibration: the (fractional) count a force should read [counts]."""
        return counts_from_force(force_n, self.chain)
