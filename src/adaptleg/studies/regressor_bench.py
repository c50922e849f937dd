"""Timings of the 6-joint leg's Slotine–Li regressor for ``adaptleg bench``: its generated C
called from a numba loop (what a compiled N-joint law does each step), and Pinocchio's regressor
called from Python (three joint-torque regressors per evaluation)."""

from __future__ import annotations

import time

import numpy as np

from adaptleg.compiled import kernel
from adaptleg.models.leg_codegen import GeneratedLeg
from adaptleg.models.slotine_li_regressor import slotine_li_regressor
from adaptleg.models.urdf_leg import UrdfLeg, shipped_leg

PYTHON_CALLS = 2_000


@kernel(cache=False)
def _loop(function, states, out, calls):
    total = 0.0
    for k in range(calls):
        s = states[k % states.shape[0]]
        function(s[0].ctypes.data, s[1].ctypes.data, s[2].ctypes.data, s[3].ctypes.data,
                 out.ctypes.data)  # fmt: skip
        total += out[0]
    return total


def regressor_timings(calls: int) -> list[dict]:
    leg = UrdfLeg.from_urdf(shipped_leg("thor_6dof.urdf"))
    generated = GeneratedLeg(leg)
    states = np.random.default_rng(0).normal(size=(64, 4, leg.n))
    out = np.zeros(leg.n * 10 * leg.body_count)
    _loop(generated.regressor, states, out, 10)  # compiled before the clock starts
    start = time.perf_counter()
    _loop(generated.regressor, states, out, calls)
    generated_ns = (time.perf_counter() - start) / calls * 1e9
    start = time.perf_counter()
    for k in range(PYTHON_CALLS):
        slotine_li_regressor(leg, *states[k % 64])
    pinocchio_ns = (time.perf_counter() - start) / PYTHON_CALLS * 1e9
    return [
        {"case": "regressor 6-joint: generated C in a compiled loop", "ns_per_call": generated_ns},
        {"case": "regressor 6-joint: Pinocchio from Python", "ns_per_call": pinocchio_ns},
    ]
