"""One board as the host sees it: a byte stream (a pyserial port, a socket, a CAN bus adapter),
frames out with the host's sequence numbers, messages in."""

from __future__ import annotations

from typing import Protocol

from adaptleg.link import codec
from adaptleg.link.codec import Decoded
from adaptleg.link.stream import FrameReader

READ_CHUNK_BYTES = 4096  # more than a tick of both boards' telemetry


class ByteStream(Protocol):
    """What a transport gives: ``write`` all of the bytes, ``read`` what has arrived (never
    waits: pyserial's ports opened with ``timeout=0``)."""

    def write(self, data: bytes) -> int | None: ...
    def read(self, size: int = 1) -> bytes: ...


class BoardLink:
    """Messages to and from one board over ``stream``."""

    def __init__(self, name: str, stream: ByteStream) -> None:
        self.name = name
        self.stream = stream
        self.reader = FrameReader()
        self._sequence = 0
        self.sent = 0  # frames sent, each with a sequence number of its own (not repeats)
        self._synced = False

    def send(self, message: str, /, **fields: float | int) -> int:
        """Send a message; its sequence number."""
        sequence = self._sequence
        self._sequence = (self._sequence + 1) & 0xFFFF
        self.sent += 1
        self.repeat(message, sequence, **fields)
        return sequence

    def repeat(self, message: str, sequence: int, /, **fields: float | int) -> None:
        """Send a message again with its first sequence number: a board that executed it
        answers with the same ack and does not execute it twice (docs/protocol.md). The first
        frame on a link comes after a zero byte: a frame a host before cut short ends there,
        so the board does not read this one as its tail."""
        data = codec.encode(message, sequence, **fields)
        self.stream.write(data if self._synced else b"\x00" + data)
        self._synced = True

    def poll(self) -> list[Decoded]:
        """The messages that have arrived."""
        # Not ``in_waiting``: pyserial's socket:// answers it with 0 or 1 (readable or not), and
        # a byte per poll cannot keep up with a 1 kHz stream.
        data = self.stream.read(READ_CHUNK_BYTES)
        return self.reader.feed(data) if data else []
