"""The boards' programs (firmware host build) on the emulated leg, driven over their links by a
host written here, in-process and tick by tick: the protocol's answers and the safety layer."""

import pytest

from adaptleg.firmware.board_configs import ankle_board_config, knee_board_config
from adaptleg.firmware.safety_config import ankle_safety_config, knee_safety_config
from adaptleg.hardware.board_settings import (
    GAIN_FIELDS,
    board_settings,
    gain_value,
    set_gain_value,
)
from adaptleg.hardware.emulated_leg import EmulatedLeg, InjectedFaults
from adaptleg.hardware.host import _config_crc
from adaptleg.link import codec, frame
from adaptleg.link.messages import BY_NAME, FAULTS, GAINS, MODES, RESTARTS, STATUS
from adaptleg.link.stream import FrameReader
from adaptleg.scenarios import get_scenario
from adaptleg.scenarios.hybrid_setup import hybrid_setup_from_config


class TickHost:
    """A host that relays positions each tick and keeps what the boards said."""

    def __init__(self, leg: EmulatedLeg) -> None:
        self.leg = leg
        self.readers = {b: FrameReader() for b in leg.boards}
        self.sequence = {b: 0 for b in leg.boards}
        self.said: dict[str, list] = {b: [] for b in leg.boards}
        self.relaying = True
        self.damage_next = False

    def send(self, board: str, name: str, **fields) -> int:
        sequence = self.sequence[board]
        self.sequence[board] += 1
        wire = codec.encode(name, sequence, **fields)
        if self.damage_next:  # a bit flipped on the wire, inside a well-framed frame
            body = bytearray(frame.frame_body(BY_NAME[name].code, sequence,
                                              codec.payload(name, **fields)))  # fmt: skip
            body[1] ^= 0x10
            wire = frame.cobs_encode(bytes(body)) + b"\x00"
            self.damage_next = False
        self.leg.boards[board].receive(wire)
        return sequence

    def tick(self, n: int = 1) -> None:
        for _ in range(n):
            self.leg.tick()
            for board, program in self.leg.boards.items():
                for m in self.readers[board].feed(program.sent()):
                    self.said[board].append(m)
                    if m.name == "position" and self.relaying:
                        other = "ankle" if board == "knee" else "knee"
                        self.send(other, "relay", **m.values)

    def last(self, board: str, name: str):
        return next(m.values for m in reversed(self.said[board]) if m.name == name)

    def acks(self, board: str, sequence: int):
        return [m.values for m in self.said[board] if m.name == "ack"
                and m.values["sequence"] == sequence]  # fmt: skip


@pytest.fixture(scope="module")
def config():
    return get_scenario("squat").check([])


def started(config, faults=None) -> TickHost:
    host = TickHost(EmulatedLeg(config, faults or InjectedFaults()))
    host.tick(3)
    for board in ("ankle", "knee"):
        host.send(board, "start", fast_telemetry=1)
    host.tick(1)
    assert not host.leg.held  # the stand let go in the knee's first running tick
    return host


def test_hello_names_the_board_and_its_configurations_crc(config):
    host = TickHost(EmulatedLeg(config))
    host.tick(1)
    assert host.said["knee"][0].name == "boot"
    host.send("knee", "hello")
    host.tick(1)
    reply = host.last("knee", "hello_reply")
    setup = host.leg.setup
    assert reply["board"] == 1 and reply["mode"] == MODES["idle"]
    assert reply["config_crc"] == _config_crc(knee_board_config(setup), knee_safety_config(setup))


@pytest.mark.parametrize("board", ["knee", "ankle"])
def test_a_board_emulates_no_leg_and_acks_the_question_unknown_type(config, board):
    """``emulation`` is the emulator's to answer (``leg_identity``); a board's program knows no
    such message and acks it ``unknown_type``, which the host takes as a real board."""
    host = TickHost(EmulatedLeg(config))
    host.tick(1)
    sequence = host.send(board, "emulation")
    host.tick(1)
    assert [a["status"] for a in host.acks(board, sequence)] == [STATUS["unknown_type"]]
    assert not any(m.name == "emulation_reply" for m in host.said[board])


def test_a_gain_changes_the_crc_as_the_host_computes_it_and_only_while_idle(config):
    host = TickHost(EmulatedLeg(config))
    host.tick(2)
    sequence = host.send("knee", "set_gain", gain=1, value=500.0)
    host.send("knee", "hello")
    host.tick(1)
    assert host.acks("knee", sequence)[0]["status"] == STATUS["ok"]
    expected = knee_board_config(host.leg.setup)
    expected.knee.stiffness = 500.0
    assert host.last("knee", "hello_reply")["config_crc"] == _config_crc(
        expected, knee_safety_config(host.leg.setup))
    bad = host.send("knee", "set_gain", gain=999, value=1.0)
    host.send("knee", "start", fast_telemetry=0)
    host.tick(2)
    refused = host.send("knee", "set_gain", gain=1, value=1.0)
    host.tick(1)
    assert host.acks("knee", bad)[0]["status"] == STATUS["bad_value"]
    assert host.acks("knee", refused)[0]["status"] == STATUS["not_now"]


@pytest.mark.parametrize("board", ["knee", "ankle"])
def test_every_gain_sets_the_field_the_host_believes_it_sets(config, board):
    """The firmware's gain() and the host's GAIN_FIELDS name the same fields: each gain set to
    a value of its own, the board's configuration CRC is the host's after the same writes."""
    host = TickHost(EmulatedLeg(config))
    host.tick(2)
    setup = host.leg.setup
    structs = {"knee": (knee_board_config(setup), knee_safety_config(setup)),
               "ankle": (ankle_board_config(setup), ankle_safety_config(setup))}[board]
    gains = [g for g in GAINS if g.board == board]
    assert {g.name for g in gains} <= set(GAIN_FIELDS)
    for k, gain in enumerate(gains):
        value = 0.125 * (k + 3)  # a range about the leg's angle: an idle board checks it
        value = -value if gain.name.endswith("joint_min_rad") else value
        if gain.name == "force.kp":  # within its schedule's bound, as the board requires
            value = min(value, 0.5 * structs[0].force.kp_max)
        sequence = host.send(board, "set_gain", gain=gain.gain_id, value=value)
        set_gain_value(*structs, gain.name, value)
        assert gain_value(*structs, gain.name) == value
        host.send(board, "hello")
        host.tick(1)
        assert host.acks(board, sequence)[0]["status"] == STATUS["ok"]
        assert host.last(board, "hello_reply")["config_crc"] == _config_crc(*structs), gain.name


def test_the_settings_the_host_sends_bring_a_board_to_the_scenario(config):
    """A board built for one scenario, and the host's settings of another that differs in
    gains and trajectory: after them, the board's CRC is the other scenario's."""
    other = get_scenario("squat").check(["knee.stiffness_n_m_per_deg=30", "force.kp=0.04"])
    other_setup = hybrid_setup_from_config(other)
    target = (knee_board_config(other_setup), knee_safety_config(other_setup))
    host = TickHost(EmulatedLeg(config))
    host.tick(2)
    for message, fields in board_settings("knee", *target):
        host.send("knee", message, **fields)
    host.send("knee", "hello")
    host.tick(1)
    assert host.last("knee", "hello_reply")["config_crc"] == _config_crc(*target)


def test_a_frame_whose_crc_fails_is_never_executed(config):
    host = started(config)
    host.tick(50)
    host.damage_next = True
    host.send("knee", "stop")
    host.tick(15)  # the slow telemetry comes every 10 ticks
    assert host.last("knee", "knee_slow")["mode"] == MODES["running"]
    assert host.last("knee", "knee_slow")["crc_errors"] == 1


def test_a_lost_heartbeat_puts_the_boards_in_latched_damping(config):
    host = started(config)
    host.tick(200)
    host.relaying = False  # the host stalls: nothing reaches the boards
    host.tick(99)
    assert host.last("knee", "knee_slow")["mode"] == MODES["running"]
    host.tick(2)
    fault = host.last("knee", "fault")
    assert fault["fault"] == FAULTS["heartbeat_lost"] and fault["mode"] == MODES["damping"]
    host.relaying = True
    host.tick(20)  # the host is back: damping stays, latched
    assert host.last("knee", "knee_slow")["mode"] == MODES["damping"]
    sequence = host.send("knee", "set_mode", mode=MODES["idle"])
    host.tick(1)
    assert host.acks("knee", sequence)[0]["status"] == STATUS["not_now"]
    host.send("knee", "clear_fault")
    host.tick(11)
    assert host.last("knee", "knee_slow")["mode"] == MODES["idle"]
    assert host.leg.pins.drive_duty == 0.0


@pytest.mark.parametrize(("faults", "expected"), [
    (InjectedFaults(saturated_load_cell_at_s=0.3), "load_cell"),
    (InjectedFaults(stuck_knee_encoder_at_s=0.3), "encoder_stuck"),
])  # fmt: skip
def test_a_sensor_fault_stops_the_run_at_zero_current(config, faults, expected):
    host = started(config, faults)
    host.tick(2500)
    fault = host.last("knee", "fault")
    assert fault["fault"] == FAULTS[expected] and fault["mode"] == MODES["fault"]
    assert host.last("knee", "knee_slow")["mode"] == MODES["fault"]
    assert host.leg.pins.drive_duty == 0.0


def test_stop_leaves_the_drives_at_zero_current(config):
    host = started(config)
    host.tick(300)
    assert host.leg.pins.drive_duty > 0.0
    for board in ("knee", "ankle"):
        host.send(board, "stop")
    host.tick(1)
    assert host.leg.drives_safe


def test_a_command_sent_again_is_answered_again_and_not_counted_as_lost(config):
    """The at-most-once protocol: a host that missed an ack sends the same frame again; the
    board acks it again without running it twice, and its link counts no lost frame (it
    counted 65,535, the repeat's sequence number read as a jump back)."""
    host = TickHost(EmulatedLeg(config))
    host.tick(2)
    sequence = host.sequence["knee"]
    host.sequence["knee"] += 1
    wire = codec.encode("set_gain", sequence, gain=1, value=500.0)
    for _ in range(2):
        host.leg.boards["knee"].receive(wire)
        host.tick(1)
    host.tick(10)
    acks = host.acks("knee", sequence)
    assert len(acks) == 2 and all(a["status"] == STATUS["ok"] for a in acks)
    assert host.last("knee", "knee_slow")["lost_frames"] == 0


def test_ticks_that_outrun_their_period_three_times_in_a_row_stop_the_run(config):
    """A late tick now and then is absorbed; three in a row: fault tick_overrun, zero current
    (a tick that overran its period used to pass unnoticed)."""
    host = started(config)
    host.tick(100)
    knee = host.leg.boards["knee"]

    def tick(late: bool) -> None:  # the knee board alone, its bytes read as the host's are
        host.leg._sense()
        knee.tick(late=late)
        host.said["knee"] += host.readers["knee"].feed(knee.sent())

    for late in (True, True, False, True, True, False):  # never three in a row
        tick(late)
    assert knee.mode == MODES["running"]
    for _ in range(3):
        tick(True)
    assert knee.mode == MODES["fault"] and host.leg.pins.drive_duty == 0.0
    assert host.last("knee", "fault")["fault"] == FAULTS["tick_overrun"]


@pytest.mark.parametrize(("board", "gain", "value"), [
    ("knee", "knee.stiffness", -1.0),  # a negative gain inverts its loop
    ("knee", "knee.adaptation_gain_2", -0.5),
    ("knee", "force.kp", 1e6),  # above the schedule's bound k_p,max of the squat's PI
    ("knee", "knee_safety.joint_min_rad", 1.5),  # at or above the joint's maximum
    ("knee", "knee_safety.joint_max_rad", 4.0),  # beyond a turn
    ("ankle", "ankle.squat_slope", 2.0),
    ("ankle", "ankle_safety.joint_max_rad", -3.0),  # below the minimum
])  # fmt: skip
def test_a_gain_outside_what_the_board_accepts_is_refused_and_not_written(config, board, gain,
                                                                          value):
    host = TickHost(EmulatedLeg(config))
    host.tick(2)
    host.send(board, "hello")
    host.tick(1)
    crc = host.last(board, "hello_reply")["config_crc"]
    spec = next(g for g in GAINS if g.name == gain)
    sequence = host.send(board, "set_gain", gain=spec.gain_id, value=value)
    host.send(board, "hello")
    host.tick(1)
    assert host.acks(board, sequence)[0]["status"] == STATUS["bad_value"]
    assert host.last(board, "hello_reply")["config_crc"] == crc  # nothing written


def test_the_host_refuses_a_setting_the_boards_would_refuse(config):
    from adaptleg.errors import ConfigurationError

    setup = hybrid_setup_from_config(config)
    knee, safety = knee_board_config(setup), knee_safety_config(setup)
    knee.knee.stiffness = -5.0
    with pytest.raises(ConfigurationError, match=r"knee.stiffness = -5: outside what the knee "
                                                 r"board accepts \(allowed: 0 to inf"):
        board_settings("knee", knee, safety)


def test_a_board_says_why_it_started(config):
    """boot and hello_reply carry the cause of the board's last start: power-up, then its
    watchdog after the knee board is restarted by it."""
    host = TickHost(EmulatedLeg(config))
    host.tick(1)
    host.send("knee", "hello")
    host.tick(1)
    assert host.last("knee", "boot")["restart"] == RESTARTS["power_up"]
    assert host.last("knee", "hello_reply")["restart"] == RESTARTS["power_up"]
    host.leg.boards["knee"].boot("watchdog")
    host.send("knee", "hello")
    host.tick(2)
    assert host.last("knee", "boot")["restart"] == RESTARTS["watchdog"]
    assert host.last("knee", "hello_reply")["restart"] == RESTARTS["watchdog"]
    assert host.last("ankle", "boot")["restart"] == RESTARTS["power_up"]


class _ProgramStream:
    """A board's link as a host's byte stream, in-process: each read is a tick of the leg."""

    def __init__(self, leg: EmulatedLeg, board: str) -> None:
        self.leg, self.board, self.pending = leg, board, b""

    def write(self, data: bytes) -> int:
        return self.leg.boards[self.board].receive(data)

    def read(self, size: int = 1) -> bytes:
        if self.board == "knee":
            self.leg.tick()
        self.pending += self.leg.boards[self.board].sent()
        data, self.pending = self.pending[:size], self.pending[size:]
        return data


def test_the_host_tells_of_a_board_its_watchdog_restarted(config):
    """Hello says the knee board last started after its watchdog reset it: the host's connect
    gives the user a line that says so (and none for a board that powered up)."""
    from adaptleg.hardware.host import Host

    leg = EmulatedLeg(config)
    leg.boards["knee"].boot("watchdog")
    host = Host(_ProgramStream(leg, "knee"), _ProgramStream(leg, "ankle"), "squat", config)
    host.connect()
    assert len(host.notices) == 1 and "knee board" in host.notices[0]
    assert "watchdog" in host.notices[0]
