"""The hybrid closed loop of Fig. 5.9: knee torque control with ankle position control.

Plant: ``hybrid_plant.HybridPlant`` (the leg with its shin, ankle roll, three actuators, hip
pushes), integrated at 10 kHz with its RK4 step (``rk4.register_plant``, inlined).

Controllers, as on the hardware (5.4):
* 100 Hz: the knee's adaptive torque controller (5.22)–(5.28), φ = q1 + q2, v_K × P neglected,
  on encoder angles and AIVSDE velocities; its force F_A is the knee force loop's set point;
* 1 kHz: the knee's (gain-scheduled) PI force loop (5.41)–(5.42) on the filtered load-cell
  counts; the ankle PID (5.36) with the mixing (5.37), pitch to q_1,d and roll to 0; the AIVSDE
  (5.38)–(5.40) on each encoder's counts; squats set q_1,d = slope·q2 measured (5.47).
"""

from __future__ import annotations

import time
from typing import NamedTuple

import numpy as np

from adaptleg.compiled import borrowed, buffer_of, buffer_pair, kernel, store_into
from adaptleg.control.ankle_pid import AnklePIDParams, AnklePIDState, ankle_pid_step
from adaptleg.control.force_pi import ForcePIParams, ForcePIState, force_pi_step
from adaptleg.control.knee_adaptive import (
    KneeAdaptiveParams,
    KneeAdaptiveState,
    knee_adaptive_step,
)
from adaptleg.control.reference_model import reference_advance, reference_input
from adaptleg.estimation.aivsde import AIVSDEParams, AIVSDEState, aivsde_step
from adaptleg.estimation.filters import FilterState, LowPassParams, low_pass_step
from adaptleg.models.sagittal_dynamics import hip_position_entries
from adaptleg.simulation.actuator_parameters import LoadCellChain
from adaptleg.simulation.hybrid_plant import actuator_forces_and_torques, hybrid_step
from adaptleg.simulation.linear_actuator import drive_current
from adaptleg.simulation.pushes import hip_force_into
from adaptleg.simulation.run import Run, RunLayout, empty_log, run_from_log
from adaptleg.simulation.sensors import adc_counts, counts_from_force, encoder_reading, sensor_noise
from adaptleg.simulation.trajectory import desired_at


class HybridControllers(NamedTuple):
    """Gains of every loop and the sensor models."""

    knee: KneeAdaptiveParams
    force: ForcePIParams
    ankle: AnklePIDParams
    estimator: AIVSDEParams  # in encoder counts
    load_cell: LoadCellChain
    force_filter: LowPassParams
    encoder_bits: int
    squat_slope: float  # q_1,d = slope·q2 measured (5.47); 0 holds the ankle at q_1,d = 0


class HybridStates(NamedTuple):
    """The states every loop of Fig. 5.9 starts from."""

    knee: KneeAdaptiveState
    force: ForcePIState
    ankle: AnklePIDState
    ankle_rate: AIVSDEState  # the AIVSDE of the ankle's encoder counts
    knee_rate: AIVSDEState  # and of the knee's
    force_filter: FilterState  # the load cell's software low-pass


THETA_NAMES = ("theta_1", "theta_2", "theta_3")
COLUMNS = (
    ("q_ankle_rad", "rad"), ("q_knee_rad", "rad"), ("dq_ankle_rad_per_s", "rad/s"),
    ("dq_knee_rad_per_s", "rad/s"), ("q_roll_rad", "rad"), ("qm_knee_rad", "rad"),
    ("dq_knee_estimate_rad_per_s", "rad/s"), ("qr_knee_rad", "rad"),
    ("dqr_knee_rad_per_s", "rad/s"), ("qd_knee_rad", "rad"), ("qd_ankle_rad", "rad"),
    ("force_knee_n", "N"),
    ("desired_force_knee_n", "N"), ("current_knee_a", "A"), ("current_ankle_1_a", "A"),
    ("current_ankle_2_a", "A"), ("current_limited", "-"), ("hip_x_m", "m"), ("hip_force_x_n", "N"),
    ("theta_1", "N·m"), ("theta_2", "N·m"), ("theta_3", "kg·m²"), ("fault_count", "-"),
)  # fmt: skip


@kernel
def hybrid_loop(
    plant,
    ctl,
    states,
    pairs,
    x0,
    trajectory,
    dt,
    fast_steps,
    slow_steps,
    n_steps,
    noise_v,
    log,
):
    """Run Fig. 5.9's loops; one row of ``COLUMNS`` per 1 kHz sample. Returns the rows written."""
    # Non-owning views of the arguments: the loop then does no reference counting on them.
    plant, ctl, trajectory = borrowed((plant, ctl, trajectory))
    states, pairs = borrowed(states), borrowed(pairs)
    _, pi_state, _, est1, est2, filt = states  # states of scalars: each step returns a new one
    knee_pair, ankle_pair = pairs  # states with arrays: double-buffered (compiled.buffer_pair)
    knee_newest, ankle_newest = 0, 0  # which buffer of each pair holds the newest state
    x = x0.copy()
    currents = np.zeros(3)
    force = np.zeros(2)
    zero2 = np.zeros(2)
    q_meas = np.zeros(2)
    q_desired_ankle = np.zeros(2)
    step_count = 2.0 * np.pi / 2.0**ctl.encoder_bits
    fast_period, slow_period = dt * fast_steps, dt * slow_steps
    desired_force = 0.0
    wn, zeta = ctl.knee.reference.omega_n_rad_per_s[0], ctl.knee.reference.zeta[0]
    knee_state = buffer_of(knee_pair, knee_newest)
    held = (knee_state.reference_position, knee_state.reference_velocity, 0.0)
    held_r = 0.0
    limited = False
    faults = 0
    row = 0
    # Due steps counted up, not k % steps (why: the ``adaptleg.simulation`` docstring).
    next_fast = 0
    next_slow = 0
    for k in range(n_steps + 1):
        t = k * dt
        if k == next_fast and row < log.shape[0]:
            next_fast += fast_steps
            q1 = encoder_reading(x[0], ctl.encoder_bits)
            q2 = encoder_reading(x[1], ctl.encoder_bits)
            roll = encoder_reading(x[4], ctl.encoder_bits)
            d1, est1 = aivsde_step(ctl.estimator, est1, q1 / step_count, fast_period, est1)
            d2, est2 = aivsde_step(ctl.estimator, est2, q2 / step_count, fast_period, est2)
            dq1, dq2 = d1 * step_count, d2 * step_count
            qd, dqd, ddqd = desired_at(trajectory, 0, t)
            if k == next_slow:
                next_slow += slow_steps
                # Logged reference between the knee's samples: its model run on from this one.
                knee_state = buffer_of(knee_pair, knee_newest)
                held = (knee_state.reference_position, knee_state.reference_velocity, t)
                held_r = reference_input(wn, zeta, qd, dqd, ddqd)
                desired_force, new_knee = knee_adaptive_step(
                    ctl.knee,
                    knee_state,
                    q1,
                    q2,
                    dq1,
                    dq2,
                    zero2,
                    qd,
                    dqd,
                    ddqd,
                    slow_period,
                    buffer_of(knee_pair, 1 - knee_newest),
                )
                store_into(knee_pair, 1 - knee_newest, new_knee)
                knee_newest = 1 - knee_newest
            reference_position, reference_velocity = reference_advance(
                wn, zeta, held[0], held[1], held_r, t - held[2]
            )
            knee_force = actuator_forces_and_torques(x, plant)[0]
            counts = adc_counts(knee_force, noise_v[row], t, ctl.load_cell)
            measured, filt = low_pass_step(ctl.force_filter, filt, counts, fast_period, filt)
            u_knee, pi_state = force_pi_step(
                ctl.force,
                pi_state,
                measured,
                counts_from_force(desired_force, ctl.load_cell),
                fast_period,
                pi_state,
            )
            q_meas[0], q_meas[1] = q1, roll
            q_desired_ankle[0] = ctl.squat_slope * q2
            ankle_currents, new_ankle = ankle_pid_step(
                ctl.ankle, buffer_of(ankle_pair, ankle_newest), q_meas, q_desired_ankle,
                fast_period, buffer_of(ankle_pair, 1 - ankle_newest),
            )  # fmt: skip
            store_into(ankle_pair, 1 - ankle_newest, new_ankle)
            ankle_newest = 1 - ankle_newest
            currents[0], hit0 = drive_current(u_knee, plant.knee_motor)
            # The thesis's actuator 1 is the one at −offset here (the roll sign of (5.37)).
            currents[1], hit1 = drive_current(ankle_currents[1], plant.ankle_motor)
            currents[2], hit2 = drive_current(ankle_currents[0], plant.ankle_motor)
            limited = hit0 or hit1 or hit2
            knee_state = buffer_of(knee_pair, knee_newest)
            faults = max(knee_state.fault_count, pi_state.fault_count,
                         buffer_of(ankle_pair, ankle_newest).fault_count)  # fmt: skip
            hip_x, _ = hip_position_entries(x[0], x[1], plant.leg)
            hip_force_into(force, plant.pushes, t)
            values = (
                x[0], x[1], x[2], x[3], x[4], q2, dq2, reference_position, reference_velocity, qd,
                q_desired_ankle[0], knee_force, desired_force,
                currents[0], currents[1], currents[2],
                1.0 if limited else 0.0, hip_x, force[0], knee_state.theta[0], knee_state.theta[1],
                knee_state.theta[2], float(faults),
            )  # fmt: skip
            log[row, 0] = t
            for j in range(len(values)):
                log[row, 1 + j] = values[j]
            row += 1
        if k < n_steps:
            hybrid_step(plant, x, (currents[0], currents[1], currents[2]), t, dt)
    return row


def simulate_hybrid(
    scenario, config, plant, ctl, states, x0, trajectory, timing, knee_steps: int, seed: int
) -> Run:
    """Run Fig. 5.9's loops compiled and package them as a ``Run`` (metrics added by the caller).

    Args:
        states: The loops' initial ``HybridStates``.
        timing: Plant step and the 1 kHz loops' period; knee_steps: plant steps per knee sample.
    """
    rows = timing.n_steps // timing.controller_steps + 1
    log = empty_log(rows, 1 + len(COLUMNS))
    noise = sensor_noise(rows, ctl.load_cell.noise_v_rms, seed)
    pairs = (buffer_pair(states.knee), buffer_pair(states.ankle))
    start = time.perf_counter()
    written = hybrid_loop(
        plant, ctl, states, pairs, x0, trajectory, timing.plant_dt_s,
        timing.controller_steps, knee_steps, timing.n_steps, noise, log,
    )  # fmt: skip
    kernel_s = time.perf_counter() - start
    layout = RunLayout("hybrid", joints=("knee",), theta=THETA_NAMES, pushes=plant.pushes)
    return run_from_log(scenario, config, log[:written], COLUMNS, kernel_s, layout)
