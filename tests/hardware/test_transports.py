"""The link's transports: CAN (python-can's virtual bus: the byte stream in frames of each
board's ids) and a pseudo-terminal (a real tty, opened by pyserial as a board's /dev/ttyACM0
is), each carrying a run that is the run over a socket, signal for signal (lock-step is
deterministic whatever the transport)."""

from __future__ import annotations

import threading
import time

import can
import numpy as np
import pytest
import serial

from adaptleg.hardware.emulator import Emulator
from adaptleg.hardware.host import Host
from adaptleg.hardware.transports import open_link
from adaptleg.link import codec
from adaptleg.link.can_stream import CanByteStream, arbitration_ids
from adaptleg.link.stream import FrameReader
from adaptleg.scenarios import get_scenario
from adaptleg.simulation.hybrid_loop import COLUMNS
from emulator_process import EmulatorProcess


@pytest.mark.parametrize("fd", [True, False])
def test_bytes_cross_the_bus_in_order_in_frames_of_the_boards_ids(fd):
    channel = f"test-bytes-{fd}"
    host_bus = can.Bus(interface="virtual", channel=channel)
    board_bus = can.Bus(interface="virtual", channel=channel)
    other_bus = can.Bus(interface="virtual", channel=channel)
    try:
        host = CanByteStream.host_end(host_bus, "knee", fd)
        board = CanByteStream.board_end(board_bus, "knee", fd)
        other = CanByteStream.board_end(other_bus, "ankle", fd)  # the other board's ids
        frames = [codec.encode("set_trajectory", n, offset_rad=0.1 * n, amplitude_rad=0.2,
                               omega_rad_per_s=3.0, phase_rad=0.0) for n in range(50)]  # fmt: skip
        for wire in frames:
            host.write(wire)
        received = board.read(1 << 20)
        assert received == b"".join(frames)
        assert [m.sequence for m in FrameReader().feed(received)] == list(range(50))
        assert other.read() == b""
        board.write(b"reply")
        assert host.read() == b"reply" and board.read() == b""  # not its own frames
    finally:
        for bus in (host_bus, board_bus, other_bus):
            bus.shutdown()


def test_the_ids_of_each_board_and_direction_differ():
    ids = [i for board in ("knee", "ankle") for i in arbitration_ids(board)]
    assert len(set(ids)) == 4 and all(i <= 0x7FF for i in ids)


def run_over_socket(overrides, relay: str = "host"):
    config = get_scenario("squat").check(overrides)
    process = EmulatorProcess(overrides, relay=relay)
    try:
        result = Host(process.streams["knee"], process.streams["ankle"], "squat", config,
                      relay=relay == "host").run(float(config["duration_s"]))  # fmt: skip
        return result, process.report()
    finally:
        process.kill()


def assert_same_run(run, reference) -> None:
    assert run.ended == reference.ended == "completed"
    assert len(run.run.time_s) == len(reference.run.time_s) > 1
    for name, _ in COLUMNS:
        np.testing.assert_array_equal(run.run.signal(name), reference.run.signal(name),
                                      err_msg=name)  # fmt: skip


@pytest.mark.slow
def test_a_run_over_can_is_the_run_over_a_socket():
    overrides = ["duration_s=1"]
    config = get_scenario("squat").check(overrides)
    bus = {"interface": "virtual", "channel": "test-run"}
    emulator = Emulator(config, can_bus=bus)
    done = threading.Event()
    thread = threading.Thread(target=emulator.serve, args=(lambda _: done.is_set(),))
    thread.start()
    links = {b: open_link("can://virtual/test-run", b) for b in ("knee", "ankle")}
    try:
        over_can = Host(links["knee"], links["ankle"], "squat", config).run(1.0)
    finally:
        for link in links.values():
            link.close()
        done.set()
        thread.join()
        emulator.close()
    assert_same_run(over_can, run_over_socket(overrides)[0])
    assert emulator.report()["drives_safe"]


@pytest.mark.slow
def test_a_run_over_a_pseudo_terminal_is_the_run_over_a_socket():
    overrides = ["duration_s=1"]
    config = get_scenario("squat").check(overrides)
    process = EmulatorProcess(overrides, link="pty")
    try:
        assert all(url.startswith("/dev/") for url in process.urls.values())
        links = {b: open_link(url, b) for b, url in process.urls.items()}
        over_tty = Host(links["knee"], links["ankle"], "squat", config).run(1.0)
        for link in links.values():
            link.close()
        report = process.report()
    finally:
        process.kill()
    assert_same_run(over_tty, run_over_socket(overrides)[0])
    assert report["drives_safe"] and report["modes"] == {"knee": "idle", "ankle": "idle"}


@pytest.mark.slow
def test_a_host_that_opens_its_links_moments_apart_runs_the_same_run():
    """Lock-step counts a link's relays from its host's connection, not from the session's:
    the knee's positions sent before the ankle's link opened (the emulator ticks on) are
    relayed to the ankle as well, the boards' starts still reach them in one tick, and the run
    is the one of a host that opened both links at once."""
    overrides = ["duration_s=1"]
    config = get_scenario("squat").check(overrides)
    process = EmulatorProcess(overrides)
    try:
        knee = serial.serial_for_url(process.urls["knee"], timeout=0)
        time.sleep(0.1)  # any delay: the knee board sends its host positions
        ankle = serial.serial_for_url(process.urls["ankle"], timeout=0)
        late = Host(knee, ankle, "squat", config).run(1.0)
        knee.close()
        ankle.close()
        report = process.report()
    finally:
        process.kill()
    assert report["ticks_without_relays"] == 0
    assert_same_run(late, run_over_socket(overrides)[0])


@pytest.mark.slow
def test_the_boards_relaying_to_each_other_over_their_wire_is_the_host_relaying():
    """Board to board (each program's peer link, wired by the emulator) the other joint's angle
    arrives a tick late, as through the host: the same run, with the host relaying nothing."""
    wired, report = run_over_socket(["duration_s=1"], relay="boards")
    assert_same_run(wired, run_over_socket(["duration_s=1"])[0])
    assert report["relay_round_trip_us"] == {}  # lock-step waited for no host relay
    assert report["modes"] == {"knee": "idle", "ankle": "idle"}


def test_a_can_url_without_a_channel_is_refused_in_one_line():
    from adaptleg.errors import AdaptLegError

    with pytest.raises(AdaptLegError, match="expected can://INTERFACE/CHANNEL"):
        open_link("can://virtual", "knee")


class _SilentEndpoint:
    """A connected host that has sent nothing yet (the bytes are given to ``receive``)."""

    connected = True

    def __init__(self) -> None:
        self.data = b""

    def receive(self) -> bytes:
        data, self.data = self.data, b""
        return data


def test_lock_step_hands_a_board_the_hosts_bytes_up_to_the_relay_that_is_due():
    """What a host sent after the relay of the other board's last position waits for the next
    tick; a relay not yet here leaves all before it due; a lost one, all before the next."""
    from adaptleg.hardware.emulator import _Port
    from adaptleg.hardware.lossy_link import NO_LINK_FAULTS

    endpoint = _SilentEndpoint()
    port = _Port("knee", endpoint, NO_LINK_FAULTS, 0)
    relay = [codec.encode("relay", n, joint=0, counts=n, tick=n) for n in range(3)]
    start = codec.encode("start", 9, fast_telemetry=1)
    endpoint.data = relay[0] + start + relay[1]
    port.receive()
    assert port.pending == relay[0] + start + relay[1] and port.relays == 2
    assert port.due_bytes(None) == len(port.pending)  # no cut
    assert port.due_bytes(1) == len(relay[0])  # the start waits for the next tick
    assert port.due_bytes(2) == len(port.pending)
    assert port.due_bytes(3) == len(port.pending)  # relay 3 not here: all before it
    port.taken(len(relay[0]))
    assert port.due_bytes(2) == len(start + relay[1])
    port.relay_ends = port.relay_ends[1:]  # relay 2 lost (a ring overrun): before relay 3
    endpoint.data = start + relay[2]
    port.receive()
    assert port.due_bytes(2) == len(start + relay[1] + start)
