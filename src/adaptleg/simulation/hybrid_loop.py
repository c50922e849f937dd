"""The hybrid closed loop of Fig. 5.9: knee torque control with ankle position control.

Plant: ``hybrid_plant.HybridPlant`` (the leg with its shin, ankle roll, three actuators, hip
pushes), integrated at 10 kHz with its RK4 step (``rk4.register_plant``, inlined) — or the same
leg on MuJoCo's physics (``mujoco_plant.mujoco_hybrid_step``), whose state the loop reads back
each step; the sensors, drives and log read the state through the ``HybridPlant``'s models.

Controllers, as on the hardware (5.4):
* 100 Hz: the knee's adaptive torque controller (5.22)–(5.28), φ = q1 + q2, v_K × P neglected,
  on encoder angles and AIVSDE velocities — or any registered knee law
  (``control.joint_laws.KNEE_LAWS``); its force F_A is the knee force loop's set point;
* 1 kHz: the knee's (gain-scheduled) PI force loop (5.41)–(5.42) on the filtered load-cell
  counts; the ankle PID (5.36) with the mixing (5.37), pitch to q_1,d and roll to 0; the AIVSDE
  (5.38)–(5.40) on each encoder's counts; squats set q_1,d = slope·q2 measured (5.47).

``hybrid_loop`` is a template compiled for the knee's law and the plant
(``LOOPS.of(law, plant)``, as ``knee_loop``). Its log is the boards' telemetry (``COLUMNS``, the
thesis's law's): the knee's reference between its samples is the law's ``reference_between``,
and the law's own logged values (θ of the thesis's law) stand before the fault count.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from adaptleg.compiled import ByName, borrowed, buffer_of, buffer_pair, store_into
from adaptleg.control.ankle_pid import AnklePIDParams, AnklePIDState, ankle_pid_step
from adaptleg.control.force_pi import ForcePIParams, ForcePIState, force_pi_step
from adaptleg.control.joint_laws import (
    KNEE_JOINTS,
    KNEE_LAWS,
    JointLaw,
    law_columns,
    required_columns,
    theta_names,
)
from adaptleg.estimation.aivsde import AIVSDEParams, AIVSDEState, aivsde_step
from adaptleg.estimation.filters import FilterState, LowPassParams, low_pass_step
from adaptleg.models.sagittal_dynamics import hip_position_entries
from adaptleg.simulation.actuator_parameters import LoadCellChain
from adaptleg.simulation.hybrid_plant import HybridPlant, actuator_forces_and_torques
from adaptleg.simulation.law_on_plant import LawOnPlantLoops
from adaptleg.simulation.linear_actuator import (
    drive_current,
    drive_folded_back,
    drive_heat_a2_s,
)
from adaptleg.simulation.pushes import hip_force_into
from adaptleg.simulation.run import Run, RunLayout, fused_run
from adaptleg.simulation.sensors import counts_from_force, encoder_reading
from adaptleg.simulation.signal_conditioning import (
    conditioned_counts,
    conditioned_noise,
    conditioning_params,
    initial_state,
)
from adaptleg.simulation.timing import Timing
from adaptleg.simulation.trajectory import desired_at


class HybridControllers(NamedTuple):
    """Gains of every loop and the sensor models."""

    knee: Any  # a registered knee law's gains (the thesis's: KneeAdaptiveParams)
    force: ForcePIParams
    ankle: AnklePIDParams
    estimator: AIVSDEParams  # in encoder counts
    load_cell: LoadCellChain
    force_filter: LowPassParams
    encoder_bits: int
    squat_slope: float  # q_1,d = slope·q2 measured (5.47); 0 holds the ankle at q_1,d = 0


class HybridStates(NamedTuple):
    """The states every loop of Fig. 5.9 starts from."""

    knee: Any  # the knee law's state (the thesis's: KneeAdaptiveState)
    force: ForcePIState
    ankle: AnklePIDState
    ankle_rate: AIVSDEState  # the AIVSDE of the ankle's encoder counts
    knee_rate: AIVSDEState  # and of the knee's
    force_filter: FilterState  # the load cell's software low-pass


LOOP_COLUMNS = (
    ("q_ankle_rad", "rad"), ("q_knee_rad", "rad"), ("dq_ankle_rad_per_s", "rad/s"),
    ("dq_knee_rad_per_s", "rad/s"), ("q_roll_rad", "rad"), ("qm_knee_rad", "rad"),
    ("dq_knee_estimate_rad_per_s", "rad/s"), ("qr_knee_rad", "rad"),
    ("dqr_knee_rad_per_s", "rad/s"), ("qd_knee_rad", "rad"), ("qd_ankle_rad", "rad"),
    ("force_knee_n", "N"),
    ("desired_force_knee_n", "N"), ("current_knee_a", "A"), ("current_ankle_1_a", "A"),
    ("current_ankle_2_a", "A"), ("current_limited", "-"), ("current_folded_back", "-"),
    ("hip_x_m", "m"), ("hip_force_x_n", "N"),
)  # fmt: skip
FAULT_COLUMN = ("fault_count", "-")
REQUIRED_SIZE = len(required_columns(KNEE_JOINTS))


def own_columns(law: JointLaw, state) -> tuple[tuple[str, str], ...]:
    """What ``law`` logs beyond the reference and torque (``required_columns``)."""
    return law_columns(law, KNEE_JOINTS, state)[len(required_columns(KNEE_JOINTS)):]


def columns_of(law: JointLaw, state) -> tuple[tuple[str, str], ...]:
    """The columns of a run with ``law`` at the knee: the loop's, the law's own, the faults."""
    return LOOP_COLUMNS + own_columns(law, state) + (FAULT_COLUMN,)


# The boards' telemetry: the loop with the thesis's law (θ in its units).
THETA_NAMES = ("theta_1", "theta_2", "theta_3")
COLUMNS = LOOP_COLUMNS + (("theta_1", "N·m"), ("theta_2", "N·m"), ("theta_3", "kg·m²"),
                          FAULT_COLUMN)  # fmt: skip


def hybrid_loop(
    plant,
    physics,
    ctl,
    states,
    pairs,
    x0,
    trajectory,
    dt,
    fast_steps,
    slow_steps,
    n_steps,
    conditioning,
    reading,
    noise_v,
    logged,
    log,
):
    """Run Fig. 5.9's loops; one row of ``columns_of(law)`` per 1 kHz sample; ``logged`` is
    scratch for the law's logged values. Returns the rows written. ``physics`` is what
    ``plant_step`` moves (``plant`` itself, or MuJoCo's). A template: ``law_step``,
    ``law_logged_into`` and ``law_reference_between`` are the law's, ``plant_step`` the
    plant's (``LOOPS``)."""
    # Non-owning views of the arguments: the loop then does no reference counting on them.
    plant, physics, ctl, trajectory = borrowed((plant, physics, ctl, trajectory))
    states, pairs = borrowed(states), borrowed(pairs)
    _, pi_state, _, est1, est2, filt = states  # states of scalars: each step returns a new one
    knee_pair, ankle_pair = pairs  # states with arrays: double-buffered (compiled.buffer_pair)
    knee_newest, ankle_newest = 0, 0  # which buffer of each pair holds the newest state
    x = x0.copy()
    currents = np.zeros(3)
    heat = np.zeros(3)  # each drive's I²t counter [A²·s] (``linear_actuator.drive_heat_a2_s``)
    force = np.zeros(2)
    zero2 = np.zeros(2)
    q_meas = np.zeros(2)
    q_desired_ankle = np.zeros(2)
    step_count = 2.0 * np.pi / 2.0**ctl.encoder_bits
    fast_period, slow_period = dt * fast_steps, dt * slow_steps
    desired_force = 0.0
    held = (0.0, 0.0, 0.0, 0.0)  # the knee's last sample: its q_d, q̇_d, q̈_d and time
    own = REQUIRED_SIZE  # the law's own logged values follow its required ones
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
                held = (qd, dqd, ddqd, t)
                desired_force, new_knee = law_step(  # noqa: F821  (bound by LOOPS)
                    ctl.knee, buffer_of(knee_pair, knee_newest), q1, q2, dq1, dq2, zero2, qd,
                    dqd, ddqd, slow_period, buffer_of(knee_pair, 1 - knee_newest),
                )  # fmt: skip
                store_into(knee_pair, 1 - knee_newest, new_knee)
                knee_newest = 1 - knee_newest
                law_logged_into(  # noqa: F821  (bound by LOOPS)
                    ctl.knee, buffer_of(knee_pair, 1 - knee_newest),
                    buffer_of(knee_pair, knee_newest), logged,
                )  # fmt: skip
            # The logged reference between the knee's samples: the law's, from the last one.
            reference_position, reference_velocity = law_reference_between(  # noqa: F821
                ctl.knee, buffer_of(knee_pair, 1 - knee_newest), held[0], held[1], held[2],
                t - held[3],
            )  # fmt: skip
            knee_force = actuator_forces_and_torques(x, plant)[0]
            counts = conditioned_counts(conditioning, reading, knee_force, noise_v[row], t,
                                        ctl.load_cell)  # fmt: skip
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
            currents[0], hit0 = drive_current(u_knee, plant.knee_motor, heat[0])
            # The thesis's actuator 1 is the one at −offset here (the roll sign of (5.37)).
            currents[1], hit1 = drive_current(ankle_currents[1], plant.ankle_motor, heat[1])
            currents[2], hit2 = drive_current(ankle_currents[0], plant.ankle_motor, heat[2])
            limited = hit0 or hit1 or hit2
            folded = (drive_folded_back(heat[0], plant.knee_motor)
                      or drive_folded_back(heat[1], plant.ankle_motor)
                      or drive_folded_back(heat[2], plant.ankle_motor))  # fmt: skip
            heat[0] = drive_heat_a2_s(heat[0], currents[0], plant.knee_motor, fast_period)
            heat[1] = drive_heat_a2_s(heat[1], currents[1], plant.ankle_motor, fast_period)
            heat[2] = drive_heat_a2_s(heat[2], currents[2], plant.ankle_motor, fast_period)
            faults = max(buffer_of(knee_pair, knee_newest).fault_count, pi_state.fault_count,
                         buffer_of(ankle_pair, ankle_newest).fault_count)  # fmt: skip
            hip_x, _ = hip_position_entries(x[0], x[1], plant.leg)
            hip_force_into(force, plant.pushes, t)
            values = (
                x[0], x[1], x[2], x[3], x[4], q2, dq2, reference_position, reference_velocity, qd,
                q_desired_ankle[0], knee_force, desired_force,
                currents[0], currents[1], currents[2],
                1.0 if limited else 0.0, 1.0 if folded else 0.0, hip_x, force[0],
            )  # fmt: skip
            log[row, 0] = t
            for j in range(len(values)):
                log[row, 1 + j] = values[j]
            for j in range(own, logged.size):
                log[row, 1 + len(values) + j - own] = logged[j]
            log[row, log.shape[1] - 1] = float(faults)
            row += 1
        if k < n_steps:
            plant_step(physics, x, (currents[0], currents[1], currents[2]), t, dt)  # noqa: F821
    return row


# ``hybrid_loop`` compiled for each law and plant it runs (``LOOPS.of(law, plant)``).
LOOPS = LawOnPlantLoops(hybrid_loop, HybridPlant,
                        ByName("adaptleg.simulation.hybrid_plant", "hybrid_step"),
                        ByName("adaptleg.simulation.mujoco_plant", "mujoco_hybrid_step"),
                        reference_between=True)  # fmt: skip


class HybridLoopSetup(NamedTuple):
    """What a run of Fig. 5.9's loops starts from (``scenarios.hybrid_setup.HybridSetup.loop``).

    Attributes:
        plant: The hybrid leg (``HybridPlant``); x0: its initial state (15,).
        controllers: Every loop's gains and the sensor models (``HybridControllers``; the
            knee's prepared for its period); states: every loop's initial state.
        trajectory: The knee's desired angle (``SineTrajectory``).
        knee_steps: Plant steps per knee-controller period.
        physics: What moves the leg: None for ``plant``'s own equations, or the same leg on
            MuJoCo (``mujoco_plant.hybrid_mujoco_leg(...).plant``, from x0).
    """

    plant: Any
    x0: np.ndarray
    controllers: HybridControllers
    states: HybridStates
    trajectory: Any
    knee_steps: int
    physics: Any = None


def simulate_hybrid(setup: HybridLoopSetup, timing: Timing, seed: int = 0) -> Run:
    """Fig. 5.9's loops compiled, a row per 1 kHz sample (metrics are the caller's); ``seed``
    draws the load cell's noise. ``timing``: the plant step and the 1 kHz loops' period."""
    ctl, states = setup.controllers, setup.states
    law = KNEE_LAWS.of(ctl.knee)
    columns = columns_of(law, states.knee)
    physics = setup.plant if setup.physics is None else setup.physics

    def arguments() -> tuple:
        chain, period = ctl.load_cell, timing.controller_period_s
        noise = conditioned_noise(chain, timing.controller_rows, period, seed)
        logged = np.zeros(len(law_columns(law, KNEE_JOINTS, states.knee)))
        pairs = (buffer_pair(states.knee), buffer_pair(states.ankle))
        return (setup.plant, physics, ctl, states, pairs, setup.x0, setup.trajectory,
                timing.plant_dt_s, timing.controller_steps, setup.knee_steps, timing.n_steps,
                conditioning_params(chain, period), initial_state(), noise, logged)  # fmt: skip

    layout = RunLayout("hybrid", joints=KNEE_JOINTS, theta=theta_names(columns),
                       pushes=setup.plant.pushes)  # fmt: skip
    return fused_run(LOOPS.of(law, physics), arguments, columns, timing.controller_rows, layout)
