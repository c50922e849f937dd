"""The load-cell chain as a sensor component: force in, 12-bit ADC counts out, seeded noise.

It reads ``signal_conditioning.conditioned_counts`` (amplifier, conditioning, ADC) with the next
sample of a noise sequence drawn in advance, so a run is reproducible and a composed loop reads
the counts the fused loop reads.
"""

from __future__ import annotations

import numpy as np

from adaptleg.simulation.actuator_parameters import LoadCellChain
from adaptleg.simulation.sensors import counts_from_force
from adaptleg.simulation.signal_conditioning import (
    conditioned_counts,
    conditioned_noise,
    conditioning_params,
    initial_state,
)


class LoadCellADC:
    """Counts of the load-cell chain, one noise sample per reading.

    Args:
        chain: The chain's parameters; samples: how many readings the run takes; seed: noise;
        period_s: the time between readings (what the conditioning's filter sees between them).
    """

    def __init__(self, chain: LoadCellChain, samples: int, seed: int, period_s: float) -> None:
        self.chain = chain
        self.noise_v: np.ndarray = conditioned_noise(chain, samples, period_s, seed)
        self.readings = 0
        self._params = conditioning_params(chain, period_s)
        self._state = initial_state()

    def read(self, force_n: float, t: float) -> float:
        """The ADC reading [counts] of ``force_n`` at time t (the next noise sample)."""
        counts = conditioned_counts(self._params, self._state, force_n,
                                    self.noise_v[self.readings], t, self.chain)  # fmt: skip
        self.readings += 1
        return counts

    def counts_of(self, force_n: float) -> float:
        """The calibration: the (fractional) count a force should read [counts]."""
        return counts_from_force(force_n, self.chain)
