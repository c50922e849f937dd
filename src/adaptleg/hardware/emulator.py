"""The firmware emulator: the emulated leg (``emulated_leg``) served on two TCP ports, one per
board, so a host connects to it as to two serial ports (pyserial ``socket://HOST:PORT``).

Pacing: ``realtime`` ticks every millisecond of the wall clock, as the boards do; ``lockstep``
waits, before each tick, until the host has relayed every position the boards have sent (at most
``LOCKSTEP_WAIT_S``, then it ticks anyway, as a board's clock would), so a slow host does not
see its relays arrive late. Run it in its own process: in a thread of the host's, the GIL
delays the host's reads.
"""

from __future__ import annotations

import socket
import time
from typing import Any

from adaptleg.hardware.emulated_leg import NO_FAULTS, EmulatedLeg, InjectedFaults
from adaptleg.link.stream import FrameReader

LOCKSTEP_WAIT_S = 0.005


class _Port:
    """One board's TCP port: a listening socket, at most one host connection."""

    def __init__(self, board: str, host: str, port: int) -> None:
        self.board = board
        self.listener = socket.create_server((host, port))
        self.listener.setblocking(False)
        self.address = self.listener.getsockname()
        self.connection: socket.socket | None = None
        self.pending = b""  # from the host, not yet taken by the board's ring
        self.relays_in = FrameReader()
        self.positions_out = FrameReader()
        self.relays = 0
        self.positions = 0
        self.was_connected = False

    def accept(self) -> None:
        if self.connection is None:
            try:
                self.connection, _ = self.listener.accept()
            except BlockingIOError:
                return
            self.connection.setblocking(False)
            self.connection.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
            self.was_connected = True

    def receive(self) -> None:
        if self.connection is None:
            return
        try:
            data = self.connection.recv(65536)
        except BlockingIOError:
            return
        except OSError:
            data = b""
        if not data:  # the host closed the link
            self.connection.close()
            self.connection = None
            return
        self.pending += data
        self.relays += sum(m.name == "relay" for m in self.relays_in.feed(data))

    def send(self, data: bytes) -> None:
        if not data or self.connection is None:
            return  # no host: nothing is sent, nothing is waited for
        for message in self.positions_out.feed(data):
            self.positions += message.name == "position"
        if self.connection is not None:
            try:
                self.connection.sendall(data)
            except OSError:
                self.connection.close()
                self.connection = None


class Emulator:
    """The leg and its two boards, served on ``ports`` {"knee": N, "ankle": N} (0: any free)."""

    def __init__(self, config: dict[str, Any], ports: dict[str, int], pace: str = "lockstep",
                 faults: InjectedFaults = NO_FAULTS, host: str = "127.0.0.1") -> None:
        if pace not in ("lockstep", "realtime"):
            raise ValueError(f"pace {pace!r}: lockstep or realtime")
        self.leg = EmulatedLeg(config, faults)
        self.pace = pace
        self.ports = {board: _Port(board, host, port) for board, port in ports.items()}

    def addresses(self) -> dict[str, tuple[str, int]]:
        return {board: p.address for board, p in self.ports.items()}

    def _io(self) -> None:
        for port in self.ports.values():
            port.accept()
            port.receive()
            if port.pending:
                taken = self.leg.boards[port.board].receive(port.pending)
                port.pending = port.pending[taken:]

    def _relayed(self) -> bool:
        knee, ankle = self.ports["knee"], self.ports["ankle"]
        return knee.relays >= ankle.positions and ankle.relays >= knee.positions

    def serve(self, until=lambda emulator: False) -> None:
        """Tick until ``until(self)`` or both hosts have connected and closed again."""
        next_tick = time.monotonic()
        while not until(self):
            self._io()
            if self.pace == "lockstep":
                deadline = time.monotonic() + LOCKSTEP_WAIT_S
                while not self._relayed() and time.monotonic() < deadline:
                    time.sleep(0.00005)
                    self._io()
            else:
                next_tick += self.leg.period_s
                delay = next_tick - time.monotonic()
                if delay > 0:
                    time.sleep(delay)
            self.leg.tick()
            for board, port in self.ports.items():
                port.send(self.leg.boards[board].sent())
            if all(p.was_connected and p.connection is None for p in self.ports.values()):
                return

    def close(self) -> None:
        for port in self.ports.values():
            if port.connection is not None:
                port.connection.close()
            port.listener.close()
