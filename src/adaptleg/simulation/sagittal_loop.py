"""Closed loop of the sagittal 2-DOF leg (chapter 3): adaptive/ideal controller, pushes, RK4.

The plant (``sagittal_plant.SagittalLegPlant``: (3.14)–(3.16) with the hip force (3.81)) is
integrated with its RK4 step (``rk4.register_plant``, inlined); the
controller (``sagittal_adaptive_step``) runs every ``controller_steps`` plant steps with its forces
held in between (zero-order hold); in ideal mode it runs every step. Sensors are perfect here
(the sensor models belong to the hardware scenarios) and sampled when the controller runs.
The whole loop is compiled; it calls the library's own step and model kernels.
"""

from __future__ import annotations

import time

import numpy as np

from adaptleg.compiled import borrowed, buffer_of, buffer_pair, kernel
from adaptleg.control.reference_model import gains_for_period
from adaptleg.control.sagittal_adaptive import (
    sagittal_adaptive_step,
    sagittal_initial_state,
    with_fault_count,
)
from adaptleg.control.sagittal_law import theta_into
from adaptleg.models.regressor import THETA_SIZE
from adaptleg.simulation.pushes import hip_force_into
from adaptleg.simulation.run import Run, RunLayout, empty_log, run_from_log
from adaptleg.simulation.sagittal_plant import SagittalLegPlant, sagittal_leg_step
from adaptleg.simulation.timing import Timing
from adaptleg.simulation.trajectory import desired_into

JOINTS = ("ankle", "knee")
_BASE = (
    ("q_{j}_rad", "rad"),
    ("dq_{j}_rad_per_s", "rad/s"),
    ("qr_{j}_rad", "rad"),
    ("dqr_{j}_rad_per_s", "rad/s"),
    ("qd_{j}_rad", "rad"),
    ("force_{j}_n", "N"),
    ("torque_{j}_n_m", "N·m"),
)
COLUMNS = (
    tuple((name.format(j=j), unit) for name, unit in _BASE for j in JOINTS)
    + (
        ("hip_force_x_n", "N"),
        ("hip_force_y_n", "N"),
    )
    + tuple((f"theta_{i + 1}", "") for i in range(THETA_SIZE))
)


@kernel
def sagittal_loop(
    plant,
    gains,
    buffers,
    x0,
    trajectory,
    dt,
    controller_steps,
    log_steps,
    n_steps,
    log,
):
    """Run the closed loop for ``n_steps`` plant steps, writing rows of ``COLUMNS`` into ``log``;
    ``buffers`` is the controller's initial state as a ``adaptleg.compiled.buffer_pair``."""
    # Non-owning views of the arguments: the loop then does no reference counting on them.
    plant, gains, trajectory, buffers = borrowed((plant, gains, trajectory, buffers))
    newest = 0  # the buffer that holds the newest state; the step writes into the other
    faults = buffers.fault_count
    x = x0.copy()
    u = np.zeros(2)
    force = np.zeros(2)
    qd, dqd, ddqd = np.empty(2), np.empty(2), np.empty(2)
    reference = buffer_of(buffers, newest).reference.copy()  # q_r at the last controller sample
    row = 0
    period = dt * controller_steps
    # Due steps counted up, not k % steps (why: the ``adaptleg.simulation`` docstring).
    next_control = 0
    next_log = 0
    for k in range(n_steps + 1):
        t = k * dt
        if k == next_control:
            next_control += controller_steps
            desired_into(trajectory, t, qd, dqd, ddqd)
            state = with_fault_count(buffer_of(buffers, newest), faults)
            for j in range(2):  # by element: numba's slice assignment took 5 % of the loop
                reference[j, 0], reference[j, 1] = state.reference[j, 0], state.reference[j, 1]
            forces, new = sagittal_adaptive_step(
                gains, state, x[:2], x[2:], qd, dqd, ddqd, period, buffer_of(buffers, 1 - newest)
            )
            u[0], u[1] = forces[0], forces[1]
            faults = new.fault_count
            newest = 1 - newest
        if k == next_log and row < log.shape[0]:
            next_log += log_steps
            state = buffer_of(buffers, newest)
            hip_force_into(force, plant.pushes, t)
            log[row, 0] = t
            for j in range(2):
                log[row, 1 + j] = x[j]
                log[row, 3 + j] = x[2 + j]
                log[row, 5 + j] = reference[j, 0]
                log[row, 7 + j] = reference[j, 1]
                log[row, 9 + j] = qd[j]
                log[row, 11 + j] = u[j]
                log[row, 13 + j] = state.torques[j]
            log[row, 15] = force[0]
            log[row, 16] = force[1]
            theta_into(gains.law, state.theta, log[row, 17:])  # in the thesis's 10 parameters
            row += 1
        if k < n_steps:
            sagittal_leg_step(plant, x, (u[0], u[1]), t, dt)
    return row, faults


def simulate_sagittal(
    scenario: str,
    config: dict,
    plant,
    gains,
    theta0,
    q0,
    trajectory,
    pushes: np.ndarray,
    timing: Timing,
) -> Run:
    """Run the sagittal closed loop and package it as a ``Run`` (metrics are added by the caller).

    Args:
        plant: ``SagittalParameters`` of the true leg (payload included).
        gains: ``SagittalAdaptiveParams``; theta0: θ(0); q0: q(0) [rad] (q̇(0) = 0, q_r(0) = q(0)).
    """
    state = sagittal_initial_state(q0, theta0, theta_size=gains.adaptation_gain.size)
    gains = gains_for_period(gains, timing.controller_period_s)
    rows = timing.n_steps // timing.log_steps + 1
    log = empty_log(rows, 1 + len(COLUMNS))
    x0 = np.concatenate([np.asarray(q0, float), np.zeros(2)])
    start = time.perf_counter()
    written, _ = sagittal_loop(
        SagittalLegPlant(plant, pushes), gains, buffer_pair(state), x0, trajectory,
        timing.plant_dt_s,
        timing.controller_steps, timing.log_steps, timing.n_steps, log,
    )  # fmt: skip
    kernel_s = time.perf_counter() - start
    log = log[:written]
    layout = RunLayout(joints=JOINTS, theta=tuple(f"theta_{i + 1}" for i in range(THETA_SIZE)))
    return run_from_log(scenario, config, log, COLUMNS, kernel_s, layout)
