"""The boards' C code (host build) in the simulated loop of Fig. 5.9.

Every 1 ms the simulation writes what the boards' pins would read into the host HAL — the
encoders' counts (each board's own, and the other joint's as the host relays it, here without
delay), the knee load cell's ADC counts with the scenario's noise — calls each board's tick, and
turns their PWM duties and direction pins back into the drives' currents. The plant and the log
are those of ``simulation.composed_loops.simulate_hybrid_composed``, so the run is the scenario's
with the Python controllers replaced by the firmware's, and every metric and figure of a hybrid
run applies to it.
"""

from __future__ import annotations

import ctypes
import time
from typing import Any

import numpy as np

from adaptleg.control.controllers import AnklePIDController
from adaptleg.control.reference_model import reference_advance, reference_input
from adaptleg.firmware import bindings as fw
from adaptleg.firmware.board_configs import ankle_board_config, knee_board_config
from adaptleg.models.sagittal_dynamics import hip_position_entries
from adaptleg.scenarios.hybrid_setup import HybridSetup, hybrid_setup_from_config
from adaptleg.simulation.encoder import Encoder
from adaptleg.simulation.hybrid_loop import COLUMNS as HYBRID_COLUMNS
from adaptleg.simulation.hybrid_loop import THETA_NAMES
from adaptleg.simulation.hybrid_plant import actuator_forces_and_torques
from adaptleg.simulation.hybrid_signals import HybridSignals, hybrid_log
from adaptleg.simulation.linear_actuator import Drives
from adaptleg.simulation.load_cell import LoadCellADC
from adaptleg.simulation.plant import Plant
from adaptleg.simulation.run import Run, RunLayout, run_from_log
from adaptleg.simulation.trajectory import desired_at


class _CAnkle:
    """The ankle board's C code behind the interface of the Python ankle PID's use here."""

    def __init__(self, lib, setup: HybridSetup, pins) -> None:
        init, self._tick = fw.ankle_board(lib)
        self.config = ankle_board_config(setup)
        self.board = fw.CAnkleBoard()
        self.pins = pins
        init(ctypes.byref(self.board), ctypes.byref(self.config))

    def currents(self, pitch_counts: int, roll_counts: int, knee_counts: int):
        """(i1, i2, limited) of actuators 1 and 2 [A] after one tick."""
        self.pins.ankle_encoder_counts = pitch_counts
        self.pins.roll_encoder_counts = roll_counts
        self._tick(ctypes.byref(self.board), ctypes.byref(self.config), knee_counts)
        peak = self.config.peak_current_a
        i = [self.pins.ankle_duty[k] * peak * (1.0 if self.pins.ankle_forward[k] else -1.0)
             for k in range(2)]  # fmt: skip
        return i[0], i[1], bool(self.board.limited)


def run_with_c_boards(name: str, config: dict[str, Any], ankle_in_c: bool = True) -> Run:
    """The hybrid scenario ``name`` (resolved ``config``) with the boards' C code: the knee
    board's, and the ankle board's unless ``ankle_in_c`` is False (then the Python ankle PID)."""
    setup = hybrid_setup_from_config(config)
    lib = fw.library()
    init, tick, pins = fw.knee_board(lib)
    board_config = knee_board_config(setup)
    board = fw.CKneeBoard()
    encoder = Encoder(setup.controllers.encoder_bits)
    init(ctypes.byref(board), ctypes.byref(board_config),
         setup.states.ankle_rate.x0, setup.states.knee_rate.x0)  # fmt: skip
    plant = Plant(setup.plant, setup.x0, setup.timing.plant_dt_s, 3)
    c_ankle = _CAnkle(lib, setup, pins) if ankle_in_c else None
    log, layout = _simulate(setup, config, plant, lambda ankle_counts: tick(
        ctypes.byref(board), ctypes.byref(board_config), ankle_counts), board, pins, encoder,
        c_ankle)  # fmt: skip
    start = time.perf_counter()
    table = log()
    return run_from_log(name, config, table, HYBRID_COLUMNS, time.perf_counter() - start, layout)


def _simulate(setup: HybridSetup, config, plant: Plant, tick, board, pins, encoder, c_ankle):
    """The loop: per plant step, at 1 kHz the board's tick and the ankle; the log at 1 kHz."""
    from adaptleg.simulation.scheduler import Scheduler, Task

    c = setup.controllers
    fast = setup.timing.controller_period_s
    ankle = AnklePIDController(c.ankle, fast, state=setup.ankle_state)
    load_cell = LoadCellADC(c.load_cell, setup.timing.n_steps // setup.timing.controller_steps + 1,
                            config["seed"], fast)  # fmt: skip
    p = setup.plant
    wn, zeta = c.knee.reference.omega_n_rad_per_s[0], c.knee.reference.zeta[0]
    every = setup.knee_steps // setup.timing.controller_steps
    signals = HybridSignals()
    drives = Drives((p.knee_motor, p.ankle_motor, p.ankle_motor), fast)
    held = (float(setup.x0[1]), 0.0, 0.0)  # the knee's (q_r, q̇_r, t) at its last sample
    held_r = 0.0  # and its r (5.10)

    def board_tick(t: float) -> None:
        nonlocal held, held_r
        x = plant.state
        readings = [encoder.read(x[i]) for i in (0, 1, 4)]
        pins.knee_encoder_counts = round(encoder.counts(readings[1]))
        signals.force_knee_n = float(actuator_forces_and_torques(x, p)[0])
        pins.load_cell_adc = int(load_cell.read(signals.force_knee_n, t))
        desired = desired_at(setup.trajectory, 0, t)
        signals.qd_knee_rad = desired[0]
        if board.ticks % every == 0:  # the knee law runs in this tick: its reference before it
            held = (board.knee.reference_position, board.knee.reference_velocity, t)
            held_r = reference_input(wn, zeta, *desired)
        tick(round(encoder.counts(readings[0])))  # the ankle's angle, relayed without delay
        signals.reference = reference_advance(wn, zeta, held[0], held[1], held_r, t - held[2])
        knee_current = pins.drive_duty * p.knee_motor.peak_current_a * (
            1.0 if pins.drive_forward else -1.0)
        if c_ankle is None:
            signals.qd_ankle_rad = c.squat_slope * readings[1]
            mixed = ankle.step(np.array([readings[0], readings[2]]),
                               np.array([signals.qd_ankle_rad, 0.0]))  # fmt: skip
            # the thesis's actuator 1 is mixed[1]; the knee's current is the board's
            currents = drives.currents((knee_current, mixed[1], mixed[0]), from_board=(0,))
            board_limited = board.limited
        else:
            counts = [round(encoder.counts(r)) for r in readings]
            ankle_1, ankle_2, hit_1 = c_ankle.currents(counts[0], counts[2], counts[1])
            currents = drives.currents((knee_current, ankle_1, ankle_2), from_board=(0, 1, 2))
            board_limited = board.limited or hit_1
            signals.qd_ankle_rad = c_ankle.board.desired_pitch
        signals.currents_a = currents
        signals.limited = 1.0 if (board_limited or drives.limited) else 0.0
        signals.folded_back = 1.0 if drives.folded_back else 0.0
        ankle_faults = ankle.fault_count if c_ankle is None else c_ankle.board.pid.fault_count
        signals.fault_count = float(max(board.knee.fault_count, board.force.fault_count,
                                        ankle_faults))  # fmt: skip
        signals.hip_x_m = hip_position_entries(x[0], x[1], p.leg)[0]
        signals.q_knee_measured_rad, signals.dq_knee_estimate_rad_per_s = board.q2, board.dq2
        signals.set_point_n = board.set_point_n
        signals.law_values = tuple(board.knee.theta)
        plant.actuation = signals.currents_a

    scheduler = Scheduler(plant, [Task(fast, board_tick)], hybrid_log(plant, signals, fast))
    layout = RunLayout("hybrid", joints=("knee",), theta=THETA_NAMES, pushes=p.pushes)
    return (lambda: scheduler.run(setup.timing.n_steps * setup.timing.plant_dt_s)), layout
