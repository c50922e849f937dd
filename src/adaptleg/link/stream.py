"""Frames out of a byte stream: bytes in any pieces, messages out, and counts of what failed.

A frame ends at a zero byte. Bytes after a frame longer than any frame can be are dropped up to
the next zero (the receiver then is in step again), and a frame whose CRC fails is counted and
never returned: it is never executed.
"""

from __future__ import annotations

from adaptleg.link import frame
from adaptleg.link.codec import Decoded, decode_message


class FrameReader:
    """Feed it bytes; it gives the messages that arrived whole and counts the rest."""

    def __init__(self) -> None:
        self._buffer = bytearray()
        self._overflowed = False
        self.frames = 0
        self.errors: dict[str, int] = {}

    def feed(self, data: bytes) -> list[Decoded]:
        """The messages completed by ``data``, in order (a frame of no known message, or of
        the wrong length for its type, is counted as ``unknown_type`` or ``bad_length``)."""
        out = []
        for kind, sequence, payload in self.feed_frames(data):
            message = decode_message(kind, sequence, payload)
            if isinstance(message, str):
                self._count(message)
            else:
                out.append(message)
        return out

    def feed_frames(self, data: bytes) -> list[tuple[int, int, bytes]]:
        """The frames completed by ``data`` whose CRC passed: (type, sequence, payload)."""
        out = []
        for piece in _split_keep(data):
            if piece == b"\x00":
                got = self._end_frame()
                if got is not None:
                    out.append(got)
                continue
            if self._overflowed:
                continue
            self._buffer += piece
            if len(self._buffer) > frame.MAX_WIRE_BYTES:
                self._count("long")
                self._buffer.clear()
                self._overflowed = True
        return out

    def _end_frame(self) -> tuple[int, int, bytes] | None:
        encoded = bytes(self._buffer)
        self._buffer.clear()
        if self._overflowed or not encoded:
            self._overflowed = False
            return None  # the end of an over-long frame, or an empty one (a resync zero)
        body = frame.cobs_decode(encoded)
        result = frame.check_body(body) if body is not None else "cobs"
        if isinstance(result, str):
            self._count(result)
            return None
        self.frames += 1
        return result

    def _count(self, why: str) -> None:
        self.errors[why] = self.errors.get(why, 0) + 1


def _split_keep(data: bytes) -> list[bytes]:
    """``data`` cut before and after each zero byte, the zeros kept as pieces of their own."""
    pieces = []
    for i, part in enumerate(bytes(data).split(b"\x00")):
        if i:
            pieces.append(b"\x00")
        if part:
            pieces.append(part)
    return pieces
