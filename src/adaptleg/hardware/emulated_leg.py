"""The leg the boards drive, simulated: the hybrid plant of Fig. 5.9, its encoders and load cell
on the boards' pins, and both boards' firmware programs (host build) on their links.

Each 1 ms ``tick``: the sensors' readings onto the pins, one tick of each board's program (which
reads its link, runs its mode and sends its telemetry), the drives' duties and directions back
into currents, and the plant advanced by 1 ms. Until the run starts the leg rests on its stand
at the scenario's start (``held``; a leg with its drives off would fall); the stand lets it go
in the tick the knee board's run starts, so that the board's tick k sees the leg at k ms, and the
leg's time, the pushes' and the injected faults' clock start then. Faults a lab meets
can be injected: a stuck encoder, a saturated load cell, a board reset. The boards' links are
ideal wires, or (``link_model``) the TM4C123's UARTs (``firmware.programs.LinkModel``).
"""

from __future__ import annotations

from typing import Any, NamedTuple

from adaptleg.firmware import bindings as fw
from adaptleg.firmware.board_configs import ankle_board_config, knee_board_config
from adaptleg.firmware.programs import IDEAL_LINK, BoardProgram, LinkModel
from adaptleg.firmware.safety_config import ankle_safety_config, knee_safety_config
from adaptleg.link.messages import MODES
from adaptleg.scenarios.hybrid_setup import hybrid_setup_from_config
from adaptleg.simulation.encoder import Encoder
from adaptleg.simulation.hybrid_plant import actuator_forces_and_torques
from adaptleg.simulation.linear_actuator import Drives
from adaptleg.simulation.load_cell import LoadCellADC
from adaptleg.simulation.plant import Plant


class InjectedFaults(NamedTuple):
    """When the emulated hardware fails [s of the leg's time]; None: never."""

    stuck_knee_encoder_at_s: float | None = None  # its word frozen from then on
    saturated_load_cell_at_s: float | None = None  # the ADC at its top from then on
    knee_board_reset_at_s: float | None = None  # the knee board restarts (power glitch)


NO_FAULTS = InjectedFaults()


# What the emulated leg is, beside what its boards measure (a live view's, ``truth``).
TRUTH_COLUMNS = (("q_ankle_rad", "rad"), ("q_knee_rad", "rad"), ("dq_ankle_rad_per_s", "rad/s"),
                 ("dq_knee_rad_per_s", "rad/s"), ("q_roll_rad", "rad"),
                 ("force_knee_n", "N"), ("force_ankle_1_n", "N"), ("force_ankle_2_n", "N"),
                 ("torque_knee_n_m", "N·m"))  # fmt: skip


class EmulatedLeg:
    """The simulated leg with its two boards' programs; ``tick`` advances 1 ms."""

    def __init__(self, config: dict[str, Any], faults: InjectedFaults = NO_FAULTS,
                 wired: bool = False, link_model: LinkModel = IDEAL_LINK) -> None:
        self.setup = setup = hybrid_setup_from_config(config)
        library = fw.library()
        _, _, self.pins = fw.knee_board(library)
        self.boards = {
            "knee": BoardProgram(library, "knee", knee_board_config(setup),
                                 knee_safety_config(setup), link_model),
            "ankle": BoardProgram(library, "ankle", ankle_board_config(setup),
                                  ankle_safety_config(setup), link_model),
        }  # fmt: skip
        self.faults = faults
        self.wired = wired  # a wire between the boards carries each one's angle to the other
        self.period_s = setup.timing.controller_period_s
        self.plant = Plant(setup.plant, setup.x0, setup.timing.plant_dt_s, 3)
        # Its integrator compiled (or loaded) now, before a host can connect: else the tick that
        # answers the host's start pays for it, and a loaded machine's compile outlasts the
        # host's reply timeout.
        self.plant.advance(0)
        self._steps = setup.timing.controller_steps
        self._drives = Drives((setup.plant.knee_motor, setup.plant.ankle_motor,
                               setup.plant.ankle_motor), self.period_s)  # fmt: skip
        self._encoder = Encoder(setup.controllers.encoder_bits)
        samples = setup.timing.n_steps // self._steps + 1
        self._load_cell = LoadCellADC(setup.controllers.load_cell, samples, config["seed"],
                                      self.period_s)  # fmt: skip
        self._adc_top = int(setup.controllers.load_cell.adc_levels) - 1
        self._stuck_counts: int | None = None
        self._was_reset = False
        self.held = True
        self.ticks = 0  # since the release
        self.ticks_total = 0  # since power-up

    @property
    def time_s(self) -> float:
        """The leg's time since its release [s]."""
        return self.ticks * self.period_s

    def truth(self) -> dict[str, float]:
        """The leg's own state now (``TRUTH_COLUMNS``): angles and rates, strut forces, the
        knee's torque, as no encoder or load cell reports them."""
        x = self.plant.state
        knee, f1, f2, _, _, knee_torque = actuator_forces_and_torques(x, self.setup.plant)
        values = (x[0], x[1], x[2], x[3], x[4], knee, f1, f2, knee_torque)
        return {name: float(v) for (name, _), v in zip(TRUTH_COLUMNS, values, strict=True)}

    def release(self) -> None:
        """The run has started: the stand lets the leg go."""
        self.held = False

    def _counts(self, q_rad: float) -> int:
        return round(self._encoder.counts(self._encoder.read(q_rad)))

    def _sense(self) -> None:
        x, t, f = self.plant.state, self.time_s, self.faults
        knee = self._counts(x[1])
        if f.stuck_knee_encoder_at_s is not None and t >= f.stuck_knee_encoder_at_s:
            self._stuck_counts = knee if self._stuck_counts is None else self._stuck_counts
            knee = self._stuck_counts
        self.pins.knee_encoder_counts = knee
        self.pins.ankle_encoder_counts = self._counts(x[0])
        self.pins.roll_encoder_counts = self._counts(x[4])
        force = float(actuator_forces_and_torques(x, self.setup.plant)[0])
        self._load_cell.readings %= len(self._load_cell.noise_v)  # a run longer: noise again
        adc = int(self._load_cell.read(force, t))
        if f.saturated_load_cell_at_s is not None and t >= f.saturated_load_cell_at_s:
            adc = self._adc_top
        self.pins.load_cell_adc = adc

    def _currents(self) -> tuple[float, float, float]:
        """What the boards' PWM duties and directions ask of the drives [A]."""
        p, pins = self.setup.plant, self.pins
        knee = pins.drive_duty * p.knee_motor.peak_current_a * (1.0 if pins.drive_forward else -1.0)
        ankle = [pins.ankle_duty[k] * p.ankle_motor.peak_current_a
                 * (1.0 if pins.ankle_forward[k] else -1.0) for k in range(2)]  # fmt: skip
        return knee, ankle[0], ankle[1]

    def tick(self) -> None:
        """One millisecond of the leg and its boards."""
        reset_at = self.faults.knee_board_reset_at_s
        if reset_at is not None and not self._was_reset and self.time_s >= reset_at:
            self._was_reset = True
            self.boards["knee"].boot("reset")
        self.ticks_total += 1
        if self.held:
            self._load_cell.readings = 0
        self._sense()
        for board in self.boards.values():
            board.tick()
        self._wire()
        if self.held and self.boards["knee"].mode == MODES["running"]:
            self.release()  # in the tick the knee's run starts: its first currents act
        if self.held:
            return
        self.plant.actuation = self._drives.currents(self._currents(), from_board=(0, 1, 2))
        self.plant.advance(self._steps)
        self.ticks += 1

    def _wire(self) -> None:
        """The wire between the boards: each one's bytes to the other (crossed), in time for
        the next tick; unwired, they go nowhere."""
        knee, ankle = self.boards["knee"], self.boards["ankle"]
        to_ankle, to_knee = knee.peer_sent(), ankle.peer_sent()
        if self.wired:
            ankle.peer_receive(to_ankle)
            knee.peer_receive(to_knee)

    @property
    def drives_safe(self) -> bool:
        """No board running, and every drive of a board idle or stopped by a fault at zero
        current (a damping board's drives damp the joint: safe too)."""
        knee, *ankle = self._currents()
        currents = {"knee": [knee], "ankle": ankle}
        for board, program in self.boards.items():
            if program.mode == MODES["running"]:
                return False
            if program.mode != MODES["damping"] and any(i != 0.0 for i in currents[board]):
                return False
        return True
