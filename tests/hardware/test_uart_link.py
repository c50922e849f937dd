"""The boards' links over the TM4C123's UARTs as its HAL drives them (the host build's model:
16-byte FIFOs served by the interrupt, 921,600 baud 8N1; ``firmware/hal/al_hal_host.c``): a squat
of 10,000 ticks with 1 kHz telemetry, the host relaying each board's angle to the other and the
boards sending theirs on the wire between them, loses no frame on any link; the same UART served
only in the tick, as the polled HAL did, loses frames (the model sees the loss)."""

import pytest
from test_board_programs import TickHost

from adaptleg.firmware.programs import TM4C123_UART, LinkModel
from adaptleg.hardware.emulated_leg import EmulatedLeg
from adaptleg.link.messages import LINK_COUNTS, MODES
from adaptleg.link.protocol_tables import bytes_per_tick
from adaptleg.link.stream import FrameReader
from adaptleg.scenarios import get_scenario

TICKS = 10_000
POLLED = TM4C123_UART._replace(interrupts=False)


class WatchedWire(EmulatedLeg):
    """The emulated leg whose wire between the boards is also read by the test."""

    def __init__(self, config, link_model: LinkModel) -> None:
        super().__init__(config, wired=True, link_model=link_model)
        self.wire_readers = {board: FrameReader() for board in self.boards}
        self.on_wire: dict[str, list] = {board: [] for board in self.boards}

    def _wire(self) -> None:
        knee, ankle = self.boards["knee"], self.boards["ankle"]
        for board, sender, receiver in (("knee", knee, ankle), ("ankle", ankle, knee)):
            data = sender.peer_sent()
            self.on_wire[board] += self.wire_readers[board].feed(data)
            receiver.peer_receive(data)


def _counted(program, method: str, counts: dict, key: str) -> None:
    """``program.method`` (bytes in or out) with the bytes it passes added to counts[key]."""
    passing = getattr(program, method)

    def counting(*data):
        out = passing(*data)
        counts[key] = counts.get(key, 0) + len(data[0] if data else out)
        return out

    setattr(program, method, counting)


def _squat(link_model: LinkModel, ticks: int) -> TickHost:
    host = TickHost(WatchedWire(get_scenario("squat").check([]), link_model))
    host.bytes = {}
    for board, program in host.leg.boards.items():
        _counted(program, "sent", host.bytes, f"{board} board to host")
        _counted(program, "receive", host.bytes, f"host to {board}")
        _counted(program, "peer_sent", host.bytes, f"{board} to peer")
    host.tick(3)
    for board in ("ankle", "knee"):
        host.send(board, "start", fast_telemetry=1)
    host.tick(ticks)
    return host


def _gaps(messages) -> int:
    """Frames missing from a sender's sequence numbers (which a dropped frame spends too)."""
    sequences = [m.sequence for m in messages]
    return sum((b - a - 1) % 65536 for a, b in zip(sequences, sequences[1:], strict=False))


@pytest.fixture(scope="module")
def uart_squat() -> TickHost:
    return _squat(TM4C123_UART, TICKS)


def test_no_frame_is_lost_on_any_link(uart_squat):
    host, leg = uart_squat, uart_squat.leg
    for board in leg.boards:
        assert _gaps(host.said[board]) == 0, f"{board} to host"
        assert _gaps(leg.on_wire[board]) == 0, f"{board} to the other board"
        assert len(leg.on_wire[board]) >= TICKS  # its position, every tick
        slow = host.last(board, f"{board}_slow")
        assert slow["mode"] == MODES["running"]
        # every host frame came whole, and neither UART lost or dropped a byte
        assert {f.name: slow[f.name] for f in LINK_COUNTS} == {f.name: 0 for f in LINK_COUNTS}


def test_the_knee_reports_every_tick_at_1_khz(uart_squat):
    ticks = [m.values["tick"] for m in uart_squat.said["knee"] if m.name == "knee_fast"]
    assert ticks == list(range(ticks[0], ticks[0] + len(ticks)))
    assert len(ticks) >= TICKS - 3  # the last ticks' records still on the wire


def test_the_links_carry_the_bandwidth_docs_protocol_md_prints(uart_squat):
    """Bytes a tick measured on each link over the whole run, at the table's precision."""
    ticks = uart_squat.leg.ticks_total
    measured = {link: count / ticks for link, count in uart_squat.bytes.items()}
    expected = {"knee board to host": bytes_per_tick("knee board to host"),
                "ankle board to host": bytes_per_tick("ankle board to host"),
                "host to knee": bytes_per_tick("host to each board (the relay)"),
                "host to ankle": bytes_per_tick("host to each board (the relay)"),
                "knee to peer": bytes_per_tick("board to board (peer link)"),
                "ankle to peer": bytes_per_tick("board to board (peer link)")}  # fmt: skip
    assert {k: round(v, 1) for k, v in measured.items()} == {
        k: round(v, 1) for k, v in expected.items()}


def test_a_uart_served_only_in_the_tick_loses_frames():
    """The polled HAL's rate: a FIFO of 16 bytes a tick out, 16 in, for a knee that sends
    about 65 bytes a tick and hosts that relay 17-byte frames."""
    host = _squat(POLLED, 1_000)
    lost = sum(_gaps(host.said[board]) for board in host.leg.boards)
    overruns = sum(host.last(board, f"{board}_slow")["uart_overruns"]
                   for board in host.leg.boards)  # fmt: skip
    assert lost > 100 and overruns > 0
