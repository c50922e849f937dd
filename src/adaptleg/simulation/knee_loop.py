"""Closed loop of the knee model with the shin fixed (section 5.3): knee controller, RK4.

The plant is ``knee_plant.FixedShinKnee`` ((5.7) with v_K = 0 and q1 ≡ 0, so φ = q2),
integrated with its RK4 step (``rk4.register_plant``, inlined); the knee controller
(``knee_adaptive_step``) runs every
``controller_steps`` plant steps with F_A held. Sensors are perfect and sampled when the
controller runs.
"""

from __future__ import annotations

import time

import numpy as np

from adaptleg.compiled import borrowed, buffer_of, buffer_pair, kernel, store_into
from adaptleg.control.knee_adaptive import (
    KNEE_THETA_SIZE,
    knee_adaptive_step,
    knee_initial_state,
)
from adaptleg.control.reference_model import gains_for_period
from adaptleg.simulation.knee_plant import FixedShinKnee, fixed_shin_knee_step
from adaptleg.simulation.run import Run, RunLayout, empty_log, run_from_log
from adaptleg.simulation.timing import Timing
from adaptleg.simulation.trajectory import desired_at

COLUMNS = (
    ("q_knee_rad", "rad"),
    ("dq_knee_rad_per_s", "rad/s"),
    ("qr_knee_rad", "rad"),
    ("dqr_knee_rad_per_s", "rad/s"),
    ("qd_knee_rad", "rad"),
    ("force_knee_n", "N"),
    ("torque_knee_n_m", "N·m"),
) + tuple((f"theta_{i + 1}", "") for i in range(KNEE_THETA_SIZE))


@kernel
def knee_loop(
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
    """Run the fixed-shin knee loop, writing rows of ``COLUMNS`` into ``log``; ``buffers`` is
    the law's initial state as an ``adaptleg.compiled.buffer_pair``."""
    # Non-owning views of the arguments: the loop then does no reference counting on them.
    buffers, gains = borrowed(buffers), borrowed(gains)
    newest = 0  # the buffer that holds the newest state; the step writes into the other
    x = x0.copy()
    force = 0.0
    qd = 0.0
    zero = np.zeros(2)
    period = dt * controller_steps
    position = buffer_of(buffers, newest).reference_position
    velocity = buffer_of(buffers, newest).reference_velocity
    row = 0
    # Due steps counted up, not k % steps (why: the ``adaptleg.simulation`` docstring).
    next_control = 0
    next_log = 0
    for k in range(n_steps + 1):
        t = k * dt
        if k == next_control:
            next_control += controller_steps
            qd, dqd, ddqd = desired_at(trajectory, 0, t)
            state = buffer_of(buffers, newest)
            position, velocity = state.reference_position, state.reference_velocity
            force, new = knee_adaptive_step(
                gains, state, 0.0, x[0], 0.0, x[1], zero, qd, dqd, ddqd, period,
                buffer_of(buffers, 1 - newest),
            )  # fmt: skip
            store_into(buffers, 1 - newest, new)
            newest = 1 - newest
        if k == next_log and row < log.shape[0]:
            next_log += log_steps
            log[row, 0] = t
            log[row, 1] = x[0]
            log[row, 2] = x[1]
            log[row, 3] = position
            log[row, 4] = velocity
            log[row, 5] = qd
            log[row, 6] = force
            state = buffer_of(buffers, newest)
            log[row, 7] = state.desired_torque
            log[row, 8:] = state.theta
            row += 1
        if k < n_steps:
            fixed_shin_knee_step(plant, x, (force,), t, dt)
    return row, buffer_of(buffers, newest).fault_count


def simulate_knee(
    scenario: str,
    config: dict,
    model,
    geometry,
    gravity,
    gains,
    theta0,
    q0: float,
    trajectory,
    timing: Timing,
) -> Run:
    """Run the fixed-shin knee loop and package it as a ``Run`` (metrics added by the caller).

    Args:
        model: ``KneeModelParameters`` of the true thigh; geometry: knee ``ActuatorGeometry``.
        gains: ``KneeAdaptiveParams``; theta0: θ(0).
        q0: φ(0) = q2(0) [rad]; φ̇(0) = 0 and q_r(0) = φ(0).
    """
    state = knee_initial_state(q0, theta0)
    gains = gains_for_period(gains, timing.controller_period_s)
    log = empty_log(timing.n_steps // timing.log_steps + 1, 1 + len(COLUMNS))
    start = time.perf_counter()
    written, _ = knee_loop(
        FixedShinKnee(model, geometry, gravity), gains, buffer_pair(state),
        np.array([q0, 0.0]), trajectory,
        timing.plant_dt_s, timing.controller_steps, timing.log_steps, timing.n_steps, log,
    )  # fmt: skip
    kernel_s = time.perf_counter() - start
    log = log[:written]
    return run_from_log(
        scenario,
        config,
        log,
        COLUMNS,
        kernel_s,
        RunLayout(joints=("knee",), theta=tuple(f"theta_{i + 1}" for i in range(3))),
    )
