"""The load cell's conditioning as a scenario's options (``conditioning.*``): an analog
anti-aliasing filter and oversampling with decimation before the board reads its count
(``simulation.signal_conditioning``, docs/design.md D29). The defaults are the thesis's bench:
no filter, one conversion a sample, so every figure without these options is unchanged.
"""

from __future__ import annotations

import math

from adaptleg.errors import ConfigurationError
from adaptleg.simulation.signal_conditioning import ANALOG_ORDERS, MAX_OVERSAMPLING

CONDITIONING_DEFAULTS = {
    "conditioning.analog_order": 0,  # 0: none (the thesis's bench), 1: RC, 2: Butterworth
    "conditioning.analog_cutoff_hz": 200.0,  # its −3 dB frequency
    "conditioning.oversampling": 1,  # conversions averaged per control sample
    # The band of the amplifier's broadband output noise. Assumed: a strain-gauge amplifier of
    # the CSG110's class is flat to a few kHz, and the lab profile's noise, sampled at 1 kHz
    # without a filter, must be white (a band well above 500 Hz); 5 kHz, a first-order band.
    # Only conditioned runs read it: their filter or oversampling sees how the noise is spread.
    "conditioning.noise_bandwidth_hz": 5000.0,
}


def conditioned_chain(config: dict, chain):
    """``chain`` (a ``LoadCellChain``) with the configuration's conditioning.

    Raises:
        ConfigurationError: An order, cutoff, oversampling or band outside what is allowed.
    """
    order = config.get("conditioning.analog_order", 0)
    cutoff = config.get("conditioning.analog_cutoff_hz", 200.0)
    oversampling = config.get("conditioning.oversampling", 1)
    band = config.get("conditioning.noise_bandwidth_hz", 5000.0)
    if order not in ANALOG_ORDERS or isinstance(order, bool):
        raise ConfigurationError(f"conditioning.analog_order = {order!r} (allowed: 0 none, 1 "
                                 "RC, 2 Butterworth)")  # fmt: skip
    for key, value in (("analog_cutoff_hz", cutoff), ("noise_bandwidth_hz", band)):
        if not (math.isfinite(value) and value > 0.0):
            raise ConfigurationError(f"conditioning.{key} = {value!r} (allowed: a frequency "
                                     "above 0 Hz)")  # fmt: skip
    if isinstance(oversampling, bool) or oversampling not in range(1, MAX_OVERSAMPLING + 1):
        raise ConfigurationError(f"conditioning.oversampling = {oversampling!r} (allowed: a "
                                 f"whole number of conversions from 1 to {MAX_OVERSAMPLING})")
    return chain._replace(analog_order=int(order), analog_cutoff_hz=float(cutoff),
                          oversampling=int(oversampling), noise_bandwidth_hz=float(band))
