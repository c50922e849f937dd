"""The force-control setups of 4.4 (``force_rig.ForceRig``) with a force controller at its rate.

The plant state x = [s, ṡ, q, q̇, i] is integrated with the rig's RK4 step (``rk4.register_plant``,
inlined). At each
controller sample the load cell is read through the sensor chain
(``sensors.adc_counts``, seeded noise), filtered (``low_pass_step``), and one of the chapter-4
force controllers (a ``control.force_laws.FORCE_CONTROLLERS`` entry, by its gains) turns the
measured and desired counts into a current command, held until the next sample.
"""

from __future__ import annotations

import time

import numpy as np

from adaptleg.compiled import borrowed, buffer_of, buffer_pair, kernel, store_into
from adaptleg.control.force_laws import FORCE_CONTROLLERS, force_law_logged, force_law_step
from adaptleg.estimation.filters import low_pass_step
from adaptleg.simulation.force_rig import ForceRig, load_force, rig_step
from adaptleg.simulation.force_trajectory import desired_force
from adaptleg.simulation.linear_actuator import drive_current
from adaptleg.simulation.sensors import adc_counts, counts_from_force

# What every run logs; each force law then declares its own logged values (``force_laws``).
COLUMNS = (
    ("force_n", "N"),
    ("desired_force_n", "N"),
    ("measured_counts", "counts"),
    ("desired_counts", "counts"),
    ("controller_output_a", "A"),
    ("current_a", "A"),
    ("current_limited", "-"),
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
    period = dt * controller_steps
    row = 0
    # Due steps counted up, not k % steps (why: the ``adaptleg.simulation`` docstring).
    next_control = 0
    for k in range(n_steps + 1):
        t = k * dt
        if k == next_control and row < log.shape[0]:
            next_control += controller_steps
            force = load_force(x, rig)
            raw = adc_counts(force, noise_v[row], t, chain)
            measured, filter_state = low_pass_step(filter_params, filter_state, raw, period,
                                                   filter_state)  # fmt: skip
            target = desired_force(trajectory, t)
            desired = counts_from_force(target, chain)
            u, new = force_law_step(gains, buffer_of(buffers, newest), measured, desired, period,
                                    buffer_of(buffers, 1 - newest))  # fmt: skip
            store_into(buffers, 1 - newest, new)
            newest = 1 - newest
            logged = force_law_logged(gains, buffer_of(buffers, newest))
            command, limited = drive_current(u, rig.motor)
            current = x[4] if rig.motor.current_bandwidth_hz > 0.0 else command
            log[row, 0] = t
            log[row, 1] = force
            log[row, 2] = target
            log[row, 3] = measured
            log[row, 4] = desired
            log[row, 5] = u
            log[row, 6] = current
            log[row, 7] = 1.0 if limited else 0.0
            log[row, 8] = x[2]
            for j in range(len(logged)):
                log[row, 9 + j] = logged[j]  # after the time and the 8 COLUMNS
            row += 1
        if k < n_steps:
            rig_step(rig, x, (command,), t, dt)
    return row


def simulate_force_rig(
    scenario: str,
    config: dict,
    rig: ForceRig,
    chain,
    filter_params,
    law_name: str,
    gains,
    state,
    trajectory,
    x0,
    timing,
    seed: int,
):
    """Run a setup with the force law ``law_name`` and package it as a ``Run`` (metrics are added
    by the caller); ``state`` is the law's state at the start."""
    from adaptleg.estimation.filters import filter_initial_state
    from adaptleg.simulation.run import RunLayout, empty_log, run_from_log
    from adaptleg.simulation.sensors import sensor_noise

    columns = COLUMNS + tuple((n, u) for n, u, _ in FORCE_CONTROLLERS.get(law_name).logged_columns)
    rows = timing.n_steps // timing.controller_steps + 1
    log = empty_log(rows, 1 + len(columns))  # first: the noise has as many samples
    noise = sensor_noise(rows, chain.noise_v_rms, seed)
    start = time.perf_counter()
    written = force_loop(
        rig, chain, filter_params, filter_initial_state(), gains, buffer_pair(state),
        trajectory, noise, np.asarray(x0, float), timing.plant_dt_s,
        timing.controller_steps, timing.n_steps, log,
    )  # fmt: skip
    kernel_s = time.perf_counter() - start
    log = log[:written]
    return run_from_log(
        scenario,
        config,
        log,
        columns,
        kernel_s,
        RunLayout("force", force_controller=law_name),
    )
