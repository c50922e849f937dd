"""The force-control setups of 4.4 as plants, with a force controller at its own rate.

* Test stand (4.4.1): the actuator's rod end is fixed to a stiff mount; the load-cell force is the
  compliance's k·s + c·ṡ (a preload is an initial nut offset).
* Inverted leg (4.4.2): shin clamped, the leg upside down, the knee actuator driving the hanging
  thigh, an open-loop stable pendulum: J·q̈ = f_m(q)·F + (gravity torque with g reversed) − d·q̇,
  the compliance stretched by the nut's travel less the actuator's length change since q0.

Plant state x = [s, ṡ, q, q̇, i] (nut position, its rate, knee angle, rate, drive current), RK4 at
the plant step. At each controller sample the load cell is read through the sensor chain
(``sensors.adc_counts``, seeded noise), filtered (``low_pass_step``), and one of the chapter-4
force controllers (PI / gain-scheduled PI, MRAC, ADP-PI: ``controller_kind`` 0, 1, 2) turns the
measured and desired counts into a current command, held until the next sample.
"""

from __future__ import annotations

import time
from typing import NamedTuple

import numpy as np

from adaptleg.borrowed_arrays import borrowed
from adaptleg.compiled import kernel
from adaptleg.control.force_adppi import adppi_step
from adaptleg.control.force_mrac import mrac_step
from adaptleg.control.force_pi import force_pi_step
from adaptleg.estimation.filters import low_pass_step
from adaptleg.models.actuator_geometry import actuator_length, moment_arm
from adaptleg.models.knee_model import knee_gravity_torque
from adaptleg.models.parameters import ActuatorGeometry, KneeModelParameters
from adaptleg.simulation.actuator_parameters import MotorDrive, Transmission
from adaptleg.simulation.force_trajectory import desired_force
from adaptleg.simulation.linear_actuator import compliance_force, drive_current, nut_acceleration
from adaptleg.simulation.sensors import adc_counts, counts_from_force

PI, MRAC, ADPPI = 0, 1, 2

COLUMNS = (
    ("force_n", "N"),
    ("desired_force_n", "N"),
    ("measured_counts", "counts"),
    ("desired_counts", "counts"),
    ("controller_output_a", "A"),
    ("current_a", "A"),
    ("current_limited", "-"),
    ("q_knee_rad", "rad"),
    ("gain_1", ""),
    ("gain_2", ""),
    ("gain_3", ""),
    ("gain_4", ""),
)


class ForceRig(NamedTuple):
    """A setup: the actuator, and what its rod end is attached to.

    Attributes:
        fixed_output: True for the test stand, False for the inverted leg.
        motor, transmission: Actuator parameters; force_per_amp [N/A], mass_kg: reflected m_r.
        thigh: ``KneeModelParameters`` of the hanging thigh (payload included).
        gravity_m_per_s2: Gravity in the leg's frame (negative: the leg is upside down).
        geometry: Knee ``ActuatorGeometry``; joint_damping_n_m_s: viscous knee damping.
        rod_length_0_m: ‖l_A(q0)‖, the length at which the compliance is relaxed.
    """

    fixed_output: bool
    motor: MotorDrive
    transmission: Transmission
    force_per_amp: float
    mass_kg: float
    thigh: KneeModelParameters
    gravity_m_per_s2: float
    geometry: ActuatorGeometry
    joint_damping_n_m_s: float
    rod_length_0_m: float


@kernel
def load_force(x, rig):
    """The load-cell force F [N] of plant state x."""
    if rig.fixed_output:
        return compliance_force(x[0], x[1], rig.transmission)
    stretch = x[0] - (actuator_length(x[2], rig.geometry) - rig.rod_length_0_m)
    rate = x[1] - moment_arm(x[2], rig.geometry) * x[3]
    return compliance_force(stretch, rate, rig.transmission)


@kernel
def rig_derivative(x, current_command, rig):
    """ẋ of the setup for a held current command [A] (already signed and limited)."""
    bandwidth = rig.motor.current_bandwidth_hz
    current = x[4] if bandwidth > 0.0 else current_command
    force = load_force(x, rig)
    out = np.zeros(5)
    out[0] = x[1]
    out[1] = nut_acceleration(
        current, x[1], force, rig.force_per_amp, rig.mass_kg, rig.transmission
    )
    if not rig.fixed_output:
        torque = moment_arm(x[2], rig.geometry) * force
        torque += knee_gravity_torque(x[2], rig.thigh, rig.gravity_m_per_s2)
        out[2] = x[3]
        out[3] = (torque - rig.joint_damping_n_m_s * x[3]) / rig.thigh.inertia_kg_m2
    if bandwidth > 0.0:
        out[4] = (current_command - x[4]) * 2.0 * np.pi * bandwidth
    return out


@kernel
def _rk4(x, command, rig, dt):
    k1 = rig_derivative(x, command, rig)
    k2 = rig_derivative(x + 0.5 * dt * k1, command, rig)
    k3 = rig_derivative(x + 0.5 * dt * k2, command, rig)
    k4 = rig_derivative(x + dt * k3, command, rig)
    return x + dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)


@kernel
def _controller_step(kind, gains, states, spare_adppi, measured, desired, dt):
    """Dispatch to the chosen force controller; returns (output, new states, four logged gains)."""
    pi_state, mrac_state, adppi_state = states
    if kind == PI:
        u, pi_state = force_pi_step(gains[0], pi_state, measured, desired, dt)
        logged = (pi_state.integral, 0.0, 0.0, 0.0)
    elif kind == MRAC:
        u, mrac_state = mrac_step(gains[1], mrac_state, measured, desired, dt)
        logged = (mrac_state.theta_x, mrac_state.theta_r, mrac_state.reference, 0.0)
    else:
        u, new = adppi_step(gains[2], adppi_state, measured, desired, dt, spare_adppi)
        spare_adppi, adppi_state = adppi_state, new
        w2 = new.w_hat[1] if new.w_hat.size > 1 else 0.0
        logged = (new.k_hat[0], new.k_hat[1], new.w_hat[0], w2)
    return u, (pi_state, mrac_state, adppi_state), spare_adppi, logged


@kernel
def force_loop(
    rig,
    chain,
    filter_params,
    filter_state,
    kind,
    gains,
    states,
    spare_adppi,
    trajectory,
    noise_v,
    x0,
    dt,
    controller_steps,
    n_steps,
    log,
):
    """Run a setup with a force controller; one row of ``COLUMNS`` per controller sample."""
    # Non-owning views of the arguments: the loop then does no reference counting on them.
    rig, chain, filter_params, gains = borrowed((rig, chain, filter_params, gains))
    states, spare_adppi, trajectory = borrowed((states, spare_adppi, trajectory))
    x = x0.copy()
    command = 0.0
    u = 0.0
    limited = False
    logged = (0.0, 0.0, 0.0, 0.0)
    period = dt * controller_steps
    row = 0
    for k in range(n_steps + 1):
        t = k * dt
        if k % controller_steps == 0 and row < log.shape[0]:
            force = load_force(x, rig)
            raw = adc_counts(force, noise_v[row], t, chain)
            measured, filter_state = low_pass_step(filter_params, filter_state, raw, period)
            target = desired_force(trajectory, t)
            desired = counts_from_force(target, chain)
            u, states, spare_adppi, logged = _controller_step(
                kind, gains, states, spare_adppi, measured, desired, period
            )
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
            for j in range(4):
                log[row, 9 + j] = logged[j]
            row += 1
        if k < n_steps:
            x = _rk4(x, command, rig, dt)
    return row


def simulate_force_rig(
    scenario: str,
    config: dict,
    rig: ForceRig,
    chain,
    filter_params,
    kind: int,
    gains: tuple,
    states: tuple,
    trajectory,
    x0,
    timing,
    seed: int,
):
    """Run a setup and package it as a ``Run`` (metrics are added by the caller)."""
    from adaptleg.control.state_buffers import spare_state
    from adaptleg.estimation.filters import filter_initial_state
    from adaptleg.simulation.run import RunLayout, empty_log, run_from_log
    from adaptleg.simulation.sensors import sensor_noise

    rows = timing.n_steps // timing.controller_steps + 1
    log = empty_log(rows, 1 + len(COLUMNS))  # first: the noise has as many samples
    noise = sensor_noise(rows, chain.noise_v_rms, seed)
    start = time.perf_counter()
    written = force_loop(
        rig, chain, filter_params, filter_initial_state(), kind, gains, states,
        spare_state(states[2]), trajectory, noise, np.asarray(x0, float), timing.plant_dt_s,
        timing.controller_steps, timing.n_steps, log,
    )  # fmt: skip
    kernel_s = time.perf_counter() - start
    log = log[:written]
    return run_from_log(
        scenario,
        config,
        log,
        COLUMNS,
        kernel_s,
        RunLayout("force", force_controller=("PI", "MRAC", "ADP-PI")[kind]),
    )
