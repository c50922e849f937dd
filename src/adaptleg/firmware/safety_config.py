"""The boards' safety configuration (``al_safety_config``) from a scenario's setup.

The values and why (docs/design.md D14): the heartbeat timeout of 100 ms and the stop after 20
consecutive bad readings or ticks at the current limit are the issue's anchors (moteus's command
timeout; libfranka's ≈ 20 missed 1 kHz cycles); the relayed position times out like the
heartbeat; a joint's range is the leg's ``JointRange`` (the moment arms stay away from zero inside
it); the encoder is stuck when the reference has moved 0.5° (≈ 45 of the A19's counts) and the
reading has not changed at all; damping mode's gain is the controller's own damping: K_2 for the
knee (N·m·s/rad, through the force loop), the ankle PID's pitch k_d (A·s/rad).
"""

from __future__ import annotations

import ctypes
import math
from ctypes import c_float, c_uint32

HEARTBEAT_TIMEOUT_S = 0.1
FAULT_TICKS = 20
STUCK_MOTION_RAD = math.radians(0.5)


class CSafetyConfig(ctypes.Structure):
    c_type = "al_safety_config"  # its layout is checked against C's (test_struct_layouts.py)
    _fields_ = [("heartbeat_timeout_ticks", c_uint32), ("relay_timeout_ticks", c_uint32),
                ("fault_ticks", c_uint32), ("joint_min_rad", c_float), ("joint_max_rad", c_float),
                ("stuck_motion_rad", c_float), ("damping_gain", c_float)]  # fmt: skip


def _safety(setup, joint_min_rad: float, joint_max_rad: float, damping: float) -> CSafetyConfig:
    ticks = round(HEARTBEAT_TIMEOUT_S / setup.timing.controller_period_s)
    return CSafetyConfig(ticks, ticks, FAULT_TICKS, joint_min_rad, joint_max_rad,
                         STUCK_MOTION_RAD, damping)  # fmt: skip


def knee_safety_config(setup) -> CSafetyConfig:
    """The knee board's: the knee's range, damping K_2."""
    r = setup.leg.joint_range
    return _safety(setup, r.knee_min_rad, r.knee_max_rad, setup.controllers.knee.damping)


def ankle_safety_config(setup) -> CSafetyConfig:
    """The ankle board's: the ankle's range, damping the PID's pitch k_d."""
    r = setup.leg.joint_range
    return _safety(setup, r.ankle_min_rad, r.ankle_max_rad, float(setup.controllers.ankle.kd[0]))
