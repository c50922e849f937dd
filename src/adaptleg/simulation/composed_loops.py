"""Every scenario's closed loop composed of components: a plant, controllers, sensors, a
scheduler and a declared log — the same runs as the fused compiled loops, written the way a user
composes a loop of their own.

Each family's run is ``simulate(setup, timing, seed) -> Run`` in both engines:
``simulate_knee_composed``, ``simulate_sagittal_composed``, ``simulate_force_rig_composed``,
``simulate_hybrid_composed`` and ``simulate_urdf_composed`` take the setup of the fused loops'
``simulate_knee``, ``simulate_sagittal``, ``simulate_force_rig``, ``simulate_hybrid`` and
``simulate_urdf`` (``KneeLoopSetup``, ``SagittalLoopSetup``, ``ForceLoopSetup``,
``HybridLoopSetup``, ``UrdfLoopSetup``) and return a ``Run`` with the same columns;
``engine = "composed"`` in a scenario's configuration runs them. The
equivalence test (tests/simulation/test_composed_loops.py) requires their signals to equal the
fused loops' to the bit, so neither can drift from the other. Joint sensors are perfect in
chapters 3 and 5.3, as in the fused loops; the force rigs read the load cell through
``LoadCellADC`` and the software ``LowPassFilter``; the hardware loops of 5.4 add the
``Encoder`` and the AIVSDE.

Each loop logs the fused loop's columns (its ``COLUMNS``, or ``columns_of(law, state)``) through one
row function in their order (``Logger.of_rows``), from the plant and the few values its tasks
hand on, kept in a small typed structure; controller objects are read in place (``read``).
"""

from __future__ import annotations

import time

import numpy as np

from adaptleg.compiled import compiled_entry, spare_state
from adaptleg.control.controllers import (
    AnklePIDController,
    ForcePIController,
    KneeLawController,
    SagittalLawController,
)
from adaptleg.control.force_laws import force_law_sample, force_law_values
from adaptleg.control.joint_laws import KNEE_JOINTS, SAGITTAL_JOINTS, theta_names
from adaptleg.control.joint_space_controller import UrdfLawController
from adaptleg.control.strut_allocation import actuation_from_torques, strut_lengths_into
from adaptleg.estimation.estimators import AIVSDEEstimator, LowPassFilter
from adaptleg.models.sagittal_dynamics import hip_position_entries
from adaptleg.simulation.encoder import Encoder
from adaptleg.simulation.force_loop import ForceLoopSetup
from adaptleg.simulation.force_rig import load_force
from adaptleg.simulation.force_trajectory import desired_force
from adaptleg.simulation.hybrid_loop import REQUIRED_SIZE, HybridLoopSetup
from adaptleg.simulation.hybrid_loop import columns_of as hybrid_columns_of
from adaptleg.simulation.hybrid_plant import actuator_forces_and_torques
from adaptleg.simulation.hybrid_signals import HybridSignals, hybrid_log
from adaptleg.simulation.knee_loop import KneeLoopSetup
from adaptleg.simulation.knee_loop import columns_of as knee_columns_of
from adaptleg.simulation.linear_actuator import Drives
from adaptleg.simulation.load_cell import LoadCellADC
from adaptleg.simulation.logger import Logger
from adaptleg.simulation.plant import Plant
from adaptleg.simulation.pushes import hip_force_at
from adaptleg.simulation.run import Run, RunLayout, run_from_log
from adaptleg.simulation.sagittal_loop import SagittalLoopSetup
from adaptleg.simulation.sagittal_loop import columns_of as sagittal_columns_of
from adaptleg.simulation.scheduler import Scheduler, Task
from adaptleg.simulation.timing import Timing
from adaptleg.simulation.trajectory import desired_at, desired_into
from adaptleg.simulation.urdf_loop import UrdfLoopSetup, urdf_layout
from adaptleg.simulation.urdf_loop import columns_of as urdf_columns_of


def simulate_knee_composed(setup: KneeLoopSetup, timing: Timing, seed: int = 0) -> Run:
    """knee-sim (5.3) from components: ``FixedShinKnee`` and a ``KneeLawController`` of the law
    whose gains these are (the thesis's or a registered one)."""
    plant = Plant(setup.plant, [setup.q0_rad, 0.0], timing.plant_dt_s, 1)
    knee = KneeLawController(setup.gains, setup.state, timing.controller_period_s)
    trajectory = setup.trajectory
    desired_of = compiled_entry(desired_at, trajectory, 0, 0.0)  # (without numba's dispatch)
    qd_rad = 0.0  # q_d of the last sample (the log's)

    def control(t: float) -> None:
        nonlocal qd_rad
        q, dq = plant.state.tolist()  # Python floats (an array unpacks into numpy scalars)
        qd_rad, dqd, ddqd = desired_of(trajectory, 0, t)
        plant.actuation = (knee.step(0.0, q, 0.0, dq, qd_rad, dqd, ddqd),)

    def row() -> list[float]:  # knee_loop.columns_of: the loop's, then the law's
        q, dq = plant.state.tolist()
        return [q, dq, qd_rad, plant.actuation[0], *knee.logged()]

    columns = knee_columns_of(knee.law, setup.state)
    log = Logger.of_rows(columns, timing.log_period_s, row)
    layout = RunLayout(joints=KNEE_JOINTS, theta=theta_names(columns))
    return _run(Scheduler(plant, [Task(knee.period_s, control)], log), timing, layout)


def simulate_sagittal_composed(setup: SagittalLoopSetup, timing: Timing, seed: int = 0) -> Run:
    """A chapter-3 run from components: ``SagittalLegPlant`` and a ``SagittalLawController`` of
    the law whose gains these are (the thesis's or a registered one)."""
    x0 = np.concatenate([np.asarray(setup.q0_rad, float), np.zeros(2)])
    plant = Plant(setup.plant, x0, timing.plant_dt_s, 2)
    controller = SagittalLawController(setup.gains, setup.state, timing.controller_period_s)
    trajectory, pushes = setup.trajectory, setup.plant.pushes
    desired = np.zeros(2)  # q_d of the last sample (the log's)

    def control(t: float) -> None:
        nonlocal desired
        x = plant.state
        qd, dqd, ddqd = (np.empty(2) for _ in range(3))
        desired_into(trajectory, t, qd, dqd, ddqd)
        plant.actuation = controller.step(x[:2], x[2:], qd, dqd, ddqd)
        desired = qd

    def row() -> np.ndarray:  # the fused loop's order (sagittal_loop.columns_of)
        x = plant.state
        return np.concatenate([x, desired, plant.actuation, hip_force_at(pushes, plant.time_s),
                               controller.logged()])  # fmt: skip

    columns = sagittal_columns_of(controller.law, setup.state)
    log = Logger.of_rows(columns, timing.log_period_s, row)
    layout = RunLayout(joints=SAGITTAL_JOINTS, theta=theta_names(columns))
    return _run(Scheduler(plant, [Task(controller.period_s, control)], log), timing, layout)


def simulate_force_rig_composed(setup: ForceLoopSetup, timing: Timing, seed: int = 0) -> Run:
    """A chapter-4 run from components: ``ForceRig``, ``LoadCellADC``, ``LowPassFilter`` and the
    force law's compiled step (``force_laws``), a row per controller sample; ``seed`` draws the
    load cell's noise."""
    period = timing.controller_period_s
    rig, gains, trajectory, state = setup.rig, setup.gains, setup.trajectory, setup.state
    plant = Plant(rig, setup.x0, timing.plant_dt_s, 1)
    load_cell = LoadCellADC(setup.load_cell, timing.controller_rows, seed, period)
    low_pass = LowPassFilter(setup.low_pass, period)
    spare = spare_state(state)
    drive = Drives((rig.motor,), period)
    row: list[float] = []  # force_loop.COLUMNS, then the law's logged values

    def control(t: float) -> None:
        nonlocal state, spare
        x = plant.state
        force = load_force(x, rig)
        measured = low_pass.step(load_cell.read(force, t))
        target = desired_force(trajectory, t)
        desired = load_cell.counts_of(target)
        u, new = force_law_sample(gains, state, measured, desired, period, spare)
        state, spare = new, state
        (command,) = drive.currents((u,))
        current = x[4] if rig.motor.current_bandwidth_hz > 0.0 else command
        row[:] = [force, target, measured, desired, u, current, 1.0 if drive.limited else 0.0,
                  1.0 if drive.folded_back else 0.0, x[2],
                  *force_law_values(gains, state)]  # fmt: skip
        plant.actuation = (command,)

    log = Logger.of_rows(setup.columns, period, lambda: row)
    layout = RunLayout("force", force_controller=setup.law_name)
    return _run(Scheduler(plant, [Task(period, control)], log), timing, layout)


def simulate_hybrid_composed(setup: HybridLoopSetup, timing: Timing, seed: int = 0) -> Run:
    """5.4's loops of Fig. 5.9 from components: ``HybridPlant``; encoders and ``AIVSDEEstimator``
    at 1 kHz; the ``KneeLawController`` at the knee's rate, its force the set point of the
    ``ForcePIController`` on ``LoadCellADC`` counts through the ``LowPassFilter``; the
    ``AnklePIDController`` with the (5.37) mixing; the squat law (5.47) on the measured knee;
    ``seed`` draws the load cell's noise."""
    fast, slow = timing.controller_period_s, timing.plant_dt_s * setup.knee_steps
    ctl, states = setup.controllers, setup.states
    plant = Plant(setup.plant, setup.x0, timing.plant_dt_s, 3)
    loops = _Fig59Loops(plant, ctl, states, setup.trajectory, fast, slow,
                        LoadCellADC(ctl.load_cell, timing.controller_rows, seed, fast))  # fmt: skip
    tasks = [Task(fast, loops.sense), Task(slow, loops.knee_sample), Task(fast, loops.act)]
    columns = hybrid_columns_of(loops.knee.law, states.knee)
    layout = RunLayout("hybrid", joints=KNEE_JOINTS, theta=theta_names(columns),
                       pushes=setup.plant.pushes)  # fmt: skip
    log = hybrid_log(plant, loops.signals, fast, columns)
    return _run(Scheduler(plant, tasks, log), timing, layout)


def simulate_urdf_composed(setup: UrdfLoopSetup, timing: Timing, seed: int = 0) -> Run:
    """A URDF leg's run from components: ``UrdfLegPlant`` and a ``UrdfLawController`` of the
    law whose gains these are (the thesis's n-joint law or a registered one)."""
    leg, trajectory = setup.leg, setup.trajectory
    n, m = len(leg.joints), len(leg.struts)
    plant = Plant(leg.plant, np.concatenate([np.asarray(setup.q0_rad, float), np.zeros(n)]),
                  timing.plant_dt_s, n)  # fmt: skip
    controller = UrdfLawController(setup.gains, setup.state, timing.controller_period_s,
                                   leg.joints)  # fmt: skip
    desired = np.zeros(n)  # q_d of the last sample (the log's)

    def control(t: float) -> None:
        nonlocal desired
        x = plant.state
        values = np.array([desired_at(trajectory, j, t) for j in range(n)])
        desired = values[:, 0]
        torques = controller.step(x[:n], x[n:], *values.T)
        plant.actuation = actuation_from_torques(leg.actuation, x[:n], torques)

    def row() -> np.ndarray:  # columns_of's order, the fused loop's
        x = plant.state
        lengths = np.zeros(m)
        strut_lengths_into(leg.actuation, x[:n], lengths)
        return np.concatenate([x[:n], x[n:], desired, plant.actuation, lengths,
                               controller.logged()])  # fmt: skip

    columns = urdf_columns_of(leg, controller.law, setup.state)
    log = Logger.of_rows(columns, timing.log_period_s, row)
    return _run(Scheduler(plant, [Task(controller.period_s, control)], log), timing,
                urdf_layout(leg, columns))  # fmt: skip


class _Fig59Loops:
    """Fig. 5.9's controllers and sensors, and what passes between their tasks."""

    def __init__(self, plant, ctl, states, trajectory, fast: float, slow: float,
                 load_cell: LoadCellADC) -> None:  # fmt: skip
        self.plant, self.ctl, self.trajectory, self.load_cell = plant, ctl, trajectory, load_cell
        self.desired_of = compiled_entry(desired_at, trajectory, 0, 0.0)  # without dispatch
        self.knee = KneeLawController(ctl.knee, states.knee, slow)
        self.force = ForcePIController(ctl.force, fast, state=states.force)
        self.ankle = AnklePIDController(ctl.ankle, fast, state=states.ankle)
        self.estimators = [AIVSDEEstimator(ctl.estimator, s.x0, fast, s.k_r)
                           for s in (states.ankle_rate, states.knee_rate)]  # fmt: skip
        self.low_pass = LowPassFilter(ctl.force_filter, fast)
        motors = plant.dynamics.knee_motor, plant.dynamics.ankle_motor, plant.dynamics.ankle_motor
        self.drives = Drives(motors, fast)
        self.encoder = Encoder(ctl.encoder_bits)  # one model for the three joints' encoders
        # the knee's last sample: its desired q_d, q̇_d, q̈_d and time
        self.held: tuple[float, float, float, float] = (0.0, 0.0, 0.0, 0.0)
        self.angles: tuple[float, float, float] = (0.0, 0.0, 0.0)  # ankle, knee, roll [rad]
        self.rates: tuple[float, float] = (0.0, 0.0)  # the AIVSDE's ankle, knee rates [rad/s]
        self.desired: tuple[float, float, float] = (0.0, 0.0, 0.0)  # the knee's q_d, q̇_d, q̈_d
        self.signals = HybridSignals()

    def sense(self, t: float) -> None:
        """1 kHz: the encoders, the AIVSDE (in counts), the knee's desired angle."""
        x, encoder, count = self.plant.state, self.encoder, self.encoder.step_rad
        self.angles = (encoder.read(x[0]), encoder.read(x[1]), encoder.read(x[4]))
        ankle, knee = self.estimators
        self.rates = (ankle.step(encoder.counts(self.angles[0])) * count,
                      knee.step(encoder.counts(self.angles[1])) * count)  # fmt: skip
        self.desired = self.desired_of(self.trajectory, 0, t)
        self.signals.q_knee_measured_rad = self.angles[1]
        self.signals.dq_knee_estimate_rad_per_s = self.rates[1]
        self.signals.qd_knee_rad = self.desired[0]

    def knee_sample(self, t: float) -> None:
        """The knee's rate: (5.22)-(5.28) (or the knee's law), its reference run on from here."""
        (q1, q2, _), (dq1, dq2), (qd, dqd, ddqd) = self.angles, self.rates, self.desired
        self.held = (qd, dqd, ddqd, t)
        self.signals.set_point_n = self.knee.step(q1, q2, dq1, dq2, qd, dqd, ddqd)
        self.signals.law_values = tuple(self.knee.logged()[REQUIRED_SIZE:])

    def act(self, t: float) -> None:
        """1 kHz: the knee's force loop, the ankle PID, the drives."""
        x, p, s, held = self.plant.state, self.plant.dynamics, self.signals, self.held
        s.reference = self.knee.reference_between(held[0], held[1], held[2], t - held[3])
        s.force_knee_n = actuator_forces_and_torques(x, p)[0]
        measured = self.low_pass.step(self.load_cell.read(s.force_knee_n, t))
        u_knee = self.force.step(measured, self.load_cell.counts_of(s.set_point_n))
        s.qd_ankle_rad = self.ctl.squat_slope * self.angles[1]
        mixed = self.ankle.step(np.array([self.angles[0], self.angles[2]]),
                                np.array([s.qd_ankle_rad, 0.0]))  # fmt: skip
        # the thesis's actuator 1 is the one at −offset: mixed[1]
        s.currents_a = self.drives.currents((u_knee, mixed[1], mixed[0]))
        s.limited = 1.0 if self.drives.limited else 0.0
        s.folded_back = 1.0 if self.drives.folded_back else 0.0
        s.fault_count = float(max(self.knee.fault_count, self.force.fault_count,
                                  self.ankle.fault_count))  # fmt: skip
        s.hip_x_m = hip_position_entries(x[0], x[1], p.leg)[0]
        self.plant.actuation = s.currents_a


def _run(scheduler: Scheduler, timing: Timing, layout: RunLayout) -> Run:
    """The scheduler's run over the timing's duration, timed, as a ``Run`` (no scenario yet:
    ``scenarios.engines`` labels it)."""
    start = time.perf_counter()
    table = scheduler.run(timing.duration_s)
    elapsed = time.perf_counter() - start
    assert scheduler.logger is not None
    return run_from_log("", {}, table, scheduler.logger.units, elapsed, layout)
