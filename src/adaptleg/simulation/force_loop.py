"""The force-control setups of 4.4 (``force_rig.ForceRig``) with a force controller at its rate.

The plant state x = [s, ṡ, q, q̇, i] is integrated with the rig's RK4 step (``rk4.register_plant``,
inlined). At each
controller sample the load cell is read through the sensor chain
(``sensors.adc_counts``, seeded noise), filtered (``low_pass_step``), and one of the chapter-4
force controllers (a ``control.force_laws.FORCE_CONTROLLERS`` entry, by its gains) turns the
measured and desired counts into a current command, held until the next sample.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from adaptleg.compiled import borrowed, buffer_of, buffer_pair, kernel, store_into
from adaptleg.control.force_laws import FORCE_CONTROLLERS, force_law_logged, force_law_step
from adaptleg.estimation.filters import filter_initial_state, low_pass_step
from adaptleg.simulation.force_rig import ForceRig, load_force, rig_step
from adaptleg.simulation.force_trajectory import desired_force
from adaptleg.simulation.linear_actuator import drive_current, drive_folded_back, drive_heat_a2_s
from adaptleg.simulation.run import Run, RunLayout, fused_run
from adaptleg.simulation.sensors import counts_from_force
from adaptleg.simulation.signal_conditioning import (
    conditioned_counts,
    conditioned_noise,
    conditioning_params,
    initial_state,
)
from adaptleg.simulation.timing import Timing

# What every run logs; each force law then declares its own logged values (``force_laws``).
COLUMNS = (
    ("force_n", "N"),
    ("desired_force_n", "N"),
    ("measured_counts", "counts"),
    ("desired_counts", "counts"),
    ("controller_output_a", "A"),
    ("current_a", "A"),
    ("current_limited", "-"),
    ("current_folded_back", "-"),
    ("q_knee_rad", "rad"),
)


@kernel
def force_loop(
    rig,
    chain,
    filter_params,
    filter_state,
    gains,
    buffers,
    trajectory,
    conditioning,
    reading,
    noise_v,
    x0,
    dt,
    controller_steps,
    n_steps,
    log,
):
    """Run a setup with a force controller; one row of ``COLUMNS`` per controller sample.
    ``buffers`` is the law's initial state as an ``adaptleg.compiled.buffer_pair``."""
    # Non-owning views of the arguments: the loop then does no reference counting on them.
    rig, chain, filter_params, gains = borrowed((rig, chain, filter_params, gains))
    buffers, trajectory = borrowed((buffers, trajectory))
    newest = 0  # the buffer that holds the newest state; the step writes into the other
    x = x0.copy()
    command = 0.0
    u = 0.0
    limited = False
    heat = 0.0  # the drive's I²t counter [A²·s] (``linear_actuator.drive_heat_a2_s``)
    period = dt * controller_steps
    row = 0
    # Due steps counted up, not k % steps (why: the ``adaptleg.simulation`` docstring).
    next_control = 0
    for k in range(n_steps + 1):
        t = k * dt
        if k == next_control and row < log.shape[0]:
            next_control += controller_steps
            force = load_force(x, rig)
            raw = conditioned_counts(conditioning, reading, force, noise_v[row], t, chain)
            measured, filter_state = low_pass_step(filter_params, filter_state, raw, period,
                                                   filter_state)  # fmt: skip
            target = desired_force(trajectory, t)
            desired = counts_from_force(target, chain)
            u, new = force_law_step(gains, buffer_of(buffers, newest), measured, desired, period,
                                    buffer_of(buffers, 1 - newest))  # fmt: skip
            store_into(buffers, 1 - newest, new)
            newest = 1 - newest
            logged = force_law_logged(gains, buffer_of(buffers, newest))
            folded = drive_folded_back(heat, rig.motor)
            command, limited = drive_current(u, rig.motor, heat)
            heat = drive_heat_a2_s(heat, command, rig.motor, period)
            current = x[4] if rig.motor.current_bandwidth_hz > 0.0 else command
            log[row, 0] = t
            log[row, 1] = force
            log[row, 2] = target
            log[row, 3] = measured
            log[row, 4] = desired
            log[row, 5] = u
            log[row, 6] = current
            log[row, 7] = 1.0 if limited else 0.0
            log[row, 8] = 1.0 if folded else 0.0
            log[row, 9] = x[2]
            for j in range(len(logged)):
                log[row, 10 + j] = logged[j]  # after the time and the 9 COLUMNS
            row += 1
        if k < n_steps:
            rig_step(rig, x, (command,), t, dt)
    return row


class ForceLoopSetup(NamedTuple):
    """What a chapter-4 run starts from.

    Attributes:
        rig: The stand or the inverted leg (``ForceRig``); x0: its initial state.
        load_cell: The sensor chain (``LoadCellChain``); low_pass: the software filter's gains.
        law_name: The force law's name (``FORCE_CONTROLLERS``); gains: its gains (the loop
            finds the law by their class); state: its initial state.
        trajectory: The desired force (``force_trajectory``).
    """

    rig: ForceRig
    x0: np.ndarray
    load_cell: Any
    low_pass: Any
    law_name: str
    gains: Any
    state: Any
    trajectory: Any

    @property
    def columns(self) -> tuple[tuple[str, str], ...]:
        """The log's columns: ``COLUMNS``, then the law's logged values."""
        logged = FORCE_CONTROLLERS.get(self.law_name).logged_columns
        return COLUMNS + tuple((name, unit) for name, unit, _ in logged)


def simulate_force_rig(setup: ForceLoopSetup, timing: Timing, seed: int = 0) -> Run:
    """The fused loop's run, a row per controller sample (metrics are the caller's); ``seed``
    draws the load cell's noise."""

    def arguments() -> tuple:
        chain, period = setup.load_cell, timing.controller_period_s
        noise = conditioned_noise(chain, timing.controller_rows, period, seed)
        return (setup.rig, chain, setup.low_pass, filter_initial_state(), setup.gains,
                buffer_pair(setup.state), setup.trajectory, conditioning_params(chain, period),
                initial_state(), noise, np.asarray(setup.x0, float), timing.plant_dt_s,
                timing.controller_steps, timing.n_steps)  # fmt: skip

    layout = RunLayout("force", force_controller=setup.law_name)
    return fused_run(force_loop, arguments, setup.columns, timing.controller_rows, layout)
