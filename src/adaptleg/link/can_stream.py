"""The link's byte stream carried over CAN (python-can): each board has two arbitration ids,
host → board ``0x100 + board`` and board → host ``0x180 + board`` (``messages.BOARDS``), and the
framed bytes go in order in the data fields of frames of one id — CAN keeps the order of one
sender's frames of one id, and the COBS framing above finds where each message ends.

CAN FD frames (64 data bytes) by default: a run's 1 kHz telemetry is about 65 kB/s per board
(docs/protocol.md), more than a classic 1 Mbit/s bus (8 bytes a frame, about 70 kB/s for both
boards together) carries; ``fd=False`` sends classic 8-byte frames.
"""

from __future__ import annotations

from typing import Any

from adaptleg.link.messages import BOARDS

HOST_TO_BOARD_ID = 0x100
BOARD_TO_HOST_ID = 0x180
STANDARD_ID_MASK = 0x7FF


def arbitration_ids(board: str) -> tuple[int, int]:
    """(host → board, board → host) ids of ``board``."""
    return HOST_TO_BOARD_ID + BOARDS[board], BOARD_TO_HOST_ID + BOARDS[board]


class CanByteStream:
    """One end of a board's link on a CAN bus: ``write`` sends bytes in frames of ``send_id``,
    ``read`` returns what has arrived in frames of ``receive_id`` (never waits)."""

    def __init__(self, bus: Any, send_id: int, receive_id: int, fd: bool = True) -> None:
        import can

        self._can = can
        self.bus = bus
        self.send_id = send_id
        self.receive_id = receive_id
        self.fd = fd
        self._chunk = 64 if fd else 8
        bus.set_filters([{"can_id": receive_id, "can_mask": STANDARD_ID_MASK}])

    @classmethod
    def host_end(cls, bus: Any, board: str, fd: bool = True) -> CanByteStream:
        to_board, to_host = arbitration_ids(board)
        return cls(bus, to_board, to_host, fd)

    @classmethod
    def board_end(cls, bus: Any, board: str, fd: bool = True) -> CanByteStream:
        to_board, to_host = arbitration_ids(board)
        return cls(bus, to_host, to_board, fd)

    def write(self, data: bytes) -> int:
        for start in range(0, len(data), self._chunk):
            self.bus.send(self._can.Message(
                arbitration_id=self.send_id, data=data[start:start + self._chunk],
                is_extended_id=False, is_fd=self.fd, bitrate_switch=self.fd))  # fmt: skip
        return len(data)

    def read(self, size: int = 4096) -> bytes:
        received = bytearray()
        while len(received) < size:
            message = self.bus.recv(timeout=0)
            if message is None:
                break
            if message.arbitration_id == self.receive_id:  # (a bus without filters)
                received += message.data
        return bytes(received)

    def close(self) -> None:
        self.bus.shutdown()
