"""A lossy link between the host and a board, for fault injection: whole frames dropped, or one
bit flipped inside them, at random with given fractions, each way — what a noisy UART or a
loose connector does — and a cut at a given time."""

from __future__ import annotations

import random
from typing import NamedTuple

from adaptleg.errors import AdaptLegError
from adaptleg.link import frame


class LinkFaults(NamedTuple):
    """What the emulator's links lose; fractions of the frames, each direction."""

    drop_fraction: float = 0.0  # frames lost whole
    corrupt_fraction: float = 0.0  # frames with one bit flipped (their CRC fails)
    cut_at_s: float | None = None  # both links closed for good at this leg time [s]
    seed: int = 0

    def check(self) -> LinkFaults:
        for name in ("drop_fraction", "corrupt_fraction"):
            value = getattr(self, name)
            if not 0.0 <= value <= 1.0:
                raise AdaptLegError(f"{name} = {value}: allowed 0 to 1")
        if self.drop_fraction + self.corrupt_fraction > 1.0:
            raise AdaptLegError("drop_fraction + corrupt_fraction must be at most 1")
        return self


NO_LINK_FAULTS = LinkFaults()


class LossyFrames:
    """Frames through, some lost or damaged; bytes of a frame not yet ended wait for its end."""

    def __init__(self, faults: LinkFaults, stream: int) -> None:
        self.faults = faults
        self._random = random.Random(faults.seed * 2 + stream)
        self._partial = b""
        self.dropped = 0
        self.corrupted = 0

    def pass_through(self, data: bytes) -> bytes:
        f = self.faults
        if not (f.drop_fraction or f.corrupt_fraction):
            return data
        *frames, self._partial = (self._partial + data).split(b"\x00")
        out = bytearray()
        for wire in frames:
            draw = self._random.random()
            if draw < f.drop_fraction:
                self.dropped += 1
                continue
            if draw < f.drop_fraction + f.corrupt_fraction and wire:
                wire = self._flip_a_bit(wire)
                self.corrupted += 1
            out += wire + b"\x00"
        if len(self._partial) > frame.MAX_WIRE_BYTES:  # longer than any frame: junk, passed on
            out += self._partial  # (for the receiver to drop; held, a flood would grow it)
            self._partial = b""
        return bytes(out)

    def _flip_a_bit(self, wire: bytes) -> bytes:
        """One bit of the frame flipped, never into a zero (that would split the frame, which
        a bit error can do too, but then it is a drop and a damaged fragment)."""
        damaged = bytearray(wire)
        i = self._random.randrange(len(damaged))
        bits = [1 << b for b in range(8) if damaged[i] ^ (1 << b)]
        damaged[i] ^= self._random.choice(bits)
        return bytes(damaged)
