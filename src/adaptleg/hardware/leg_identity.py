"""What leg an emulator emulates, in the two numbers its ``emulation_reply`` carries: the
payload [kg] and a CRC-16 of the plant's parameters (every number of the hybrid plant: the leg
and payload, the actuators and drives, the lab effects, the pushes) and of its load cell's
chain (its noise and pickup, its conditioning: what the boards' ADC reads). Where the leg
starts is the boards' configuration's (its CRC in ``hello_reply``), which the host checks as
well.

A host computes the same two from the run's own configuration (``Host.connect``): a host run
with ``--set payload_lb=45`` against an emulator of 20 lb would otherwise log 45 lb beside the
motion of 20 (a real board cannot tell its payload, and emulates none: it acks ``emulation``
with ``unknown_type``).
"""

from __future__ import annotations

import struct

import numpy as np

from adaptleg.link.frame import crc16
from adaptleg.models.payload import KG_PER_LB


def _numbers(value) -> bytes:
    """Every number in ``value`` (nested tuples, arrays, scalars) as float64 bytes, in order."""
    if isinstance(value, tuple):
        return b"".join(_numbers(item) for item in value)
    if isinstance(value, np.ndarray):
        return np.asarray(value, dtype="<f8").tobytes()
    if isinstance(value, (bool, int, float, np.number)):
        return struct.pack("<d", float(value))
    raise TypeError(f"a plant parameter of type {type(value).__name__}")


def leg_identity(setup, config: dict) -> tuple[float, int]:
    """(payload [kg] as the message's float32 carries it, CRC-16 of the plant's and the load
    cell chain's numbers)."""
    payload_kg = float(np.float32(config["payload_lb"] * KG_PER_LB))
    return payload_kg, crc16(_numbers(setup.plant) + _numbers(setup.controllers.load_cell))
