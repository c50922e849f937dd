"""The boards' safety layer in every mode (firmware host build on the emulated leg): each sensor
failure in idle, damping (asked for, or after the host went silent) and running stops the
board's drives at zero current within the safety layer's 20 ticks, latched; damping entered
from power-up drives no burst of current."""

import pytest
from test_board_programs import TickHost

from adaptleg.firmware.safety_config import knee_safety_config
from adaptleg.hardware.emulated_leg import EmulatedLeg
from adaptleg.link.messages import FAULTS, MODES
from adaptleg.scenarios import get_scenario

OUT_OF_RANGE = 1 << 20  # no 14-bit absolute encoder gives this word


class FailingLeg(EmulatedLeg):
    """The emulated leg whose sensor ``failure`` fails from the moment ``failing`` is set."""

    def __init__(self, config, failure: str) -> None:
        super().__init__(config)
        self.failure, self.failing = failure, False

    def _sense(self) -> None:
        super()._sense()
        if not self.failing:
            return
        pins = self.pins
        if self.failure == "load cell at its top rail":
            pins.load_cell_adc = self._adc_top
        elif self.failure == "load cell at zero":
            pins.load_cell_adc = 0
        elif self.failure == "knee encoder word":
            pins.knee_encoder_counts = OUT_OF_RANGE
        elif self.failure == "ankle pitch encoder word":
            pins.ankle_encoder_counts = OUT_OF_RANGE
        elif self.failure == "ankle roll encoder word":
            pins.roll_encoder_counts = -OUT_OF_RANGE


FAILURES = {  # failure: (the board that sees it, the fault it reports)
    "load cell at its top rail": ("knee", "load_cell"),
    "load cell at zero": ("knee", "load_cell"),
    "knee encoder word": ("knee", "encoder"),
    "ankle pitch encoder word": ("ankle", "encoder"),
    "ankle roll encoder word": ("ankle", "encoder"),
}
MODE_ENTRIES = ("idle", "damping asked for", "running", "damping after the host went silent")


@pytest.fixture(scope="module")
def config():
    return get_scenario("squat").check([])


def _in_mode(config, failure: str, entry: str) -> TickHost:
    host = TickHost(FailingLeg(config, failure))
    host.tick(3)
    if entry == "damping asked for":
        for board in ("knee", "ankle"):
            host.send(board, "set_mode", mode=MODES["damping"])
        host.tick(2)
    elif entry != "idle":
        for board in ("knee", "ankle"):
            host.send(board, "start", fast_telemetry=0)
        host.tick(200)
        if entry == "damping after the host went silent":
            host.relaying = False  # nothing reaches the boards: the heartbeat watchdog acts
            host.tick(110)
    expected = {"idle": "idle", "running": "running"}.get(entry, "damping")
    assert {b: p.mode for b, p in host.leg.boards.items()} == {
        "knee": MODES[expected], "ankle": MODES[expected]}
    return host


def _currents(leg: EmulatedLeg, board: str) -> list[float]:
    knee, *ankle = leg._currents()
    return [knee] if board == "knee" else ankle


@pytest.mark.parametrize("entry", MODE_ENTRIES)
@pytest.mark.parametrize("failure", FAILURES)
def test_a_failed_sensor_in_any_mode_stops_the_drives_within_20_ticks(config, failure, entry):
    host = _in_mode(config, failure, entry)
    board, fault = FAILURES[failure]
    program = host.leg.boards[board]
    fault_ticks = knee_safety_config(host.leg.setup).fault_ticks
    assert fault_ticks == 20
    host.leg.failing = True
    ticks = 0  # since the sensor failed
    while program.mode != MODES["fault"] and ticks < fault_ticks:
        host.tick(1)
        ticks += 1
    assert program.mode == MODES["fault"], f"{failure} in {entry}: still {program.mode}"
    reported = [m.values for m in host.said[board] if m.name == "fault"]
    assert reported[-1]["fault"] == FAULTS[fault] and reported[-1]["mode"] == MODES["fault"]
    for _ in range(30):  # latched: zero current from the trip on, whatever the sensor says
        assert _currents(host.leg, board) == [0.0] * len(_currents(host.leg, board))
        host.tick(1)
    assert program.mode == MODES["fault"]


def test_damping_from_power_up_drives_no_burst_of_current(config):
    """The leg at rest, damping asked for at power-up: the estimators start at the encoders'
    words and the force loop from a zero integral, so the drive stays near zero (its PI
    integrates the held leg's load slowly: under 5 % duty in 40 ticks)."""
    host = TickHost(EmulatedLeg(config))
    host.tick(3)
    host.send("knee", "set_mode", mode=MODES["damping"])
    duties = []
    for _ in range(40):
        host.tick(1)
        duties.append(host.leg.pins.drive_duty)
    assert host.leg.boards["knee"].mode == MODES["damping"]
    assert max(duties) < 0.05, max(duties)
