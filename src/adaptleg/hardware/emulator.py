"""The firmware emulator: the emulated leg (``emulated_leg``) with its two boards served on two
TCP ports, one per board, so a host connects to it as to two serial ports (pyserial
``socket://HOST:PORT``). Both boards are in one process because they drive one leg: its
physics couples them, as the real leg does.

Pacing: ``realtime`` ticks every millisecond of the wall clock, as the boards do; ``lockstep``
waits, before each tick, until the host has relayed every position the boards have sent (at most
``LOCKSTEP_WAIT_S``, then it ticks anyway, as a board's clock would), so a slow host does not
see its relays arrive late. Run it in its own process: in a thread of the host's, the GIL
delays the host's reads. When the hosts have gone the boards run on for ``AFTER_HOSTS_S`` (a
board does not stop when its host does: its watchdog acts), then ``report`` says how they ended.
"""

from __future__ import annotations

import socket
import time
from typing import Any

from adaptleg.hardware.emulated_leg import NO_FAULTS, EmulatedLeg, InjectedFaults
from adaptleg.hardware.lossy_link import NO_LINK_FAULTS, LinkFaults, LossyFrames
from adaptleg.link.messages import MODES
from adaptleg.link.stream import FrameReader

LOCKSTEP_WAIT_S = 1.0  # a host that stopped relaying: the boards tick on (their watchdogs act)
AFTER_HOSTS_S = 0.3
MODE_NAMES = {code: name for name, code in MODES.items()}


class _Port:
    """One board's TCP port: a listening socket, at most one host connection, a lossy link."""

    def __init__(self, board: str, host: str, port: int, faults: LinkFaults, stream: int) -> None:
        self.board = board
        self.listener = socket.create_server((host, port))
        self.listener.setblocking(False)
        self.address = self.listener.getsockname()
        self.connection: socket.socket | None = None
        self.pending = b""  # from the host, not yet taken by the board's ring
        self.to_board = LossyFrames(faults, 2 * stream)
        self.to_host = LossyFrames(faults, 2 * stream + 1)
        self.relays_in = FrameReader()
        self.positions_out = FrameReader()
        self.relays = 0  # sent by the host (lost ones too: lockstep waits for none of them)
        self.positions = 0
        self.was_connected = False
        self.cut = False

    def accept(self) -> None:
        if self.connection is None and not self.cut:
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
            self.close_connection()
            return
        self.relays += sum(m.name == "relay" for m in self.relays_in.feed(data))
        self.pending += self.to_board.pass_through(data)

    def send(self, data: bytes) -> None:
        if not data or self.connection is None:
            return  # no host: nothing is sent, nothing is waited for
        data = self.to_host.pass_through(data)
        for message in self.positions_out.feed(data):  # those the host will read
            self.positions += message.name == "position"
        try:
            self.connection.sendall(data)
        except OSError:
            self.close_connection()

    def close_connection(self) -> None:
        if self.connection is not None:
            self.connection.close()
            self.connection = None

    def cut_link(self) -> None:
        """The cable pulled: the connection closed, and no other accepted."""
        self.cut = True
        self.close_connection()


class Emulator:
    """The leg and its two boards, served on ``ports`` {"knee": N, "ankle": N} (0: any free)."""

    def __init__(self, config: dict[str, Any], ports: dict[str, int], pace: str = "lockstep",
                 faults: InjectedFaults = NO_FAULTS, link_faults: LinkFaults = NO_LINK_FAULTS,
                 host: str = "127.0.0.1") -> None:  # fmt: skip
        if pace not in ("lockstep", "realtime"):
            raise ValueError(f"pace {pace!r}: lockstep or realtime")
        self.leg = EmulatedLeg(config, faults)
        self.pace = pace
        self.link_faults = link_faults.check()
        self.ports = {board: _Port(board, host, port, link_faults, i)
                      for i, (board, port) in enumerate(ports.items())}  # fmt: skip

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
        """Every position sent has been relayed (or no host is there to relay it)."""
        knee, ankle = self.ports["knee"], self.ports["ankle"]
        if knee.connection is None or ankle.connection is None:
            return True
        return knee.relays >= ankle.positions and ankle.relays >= knee.positions

    def _hosts_gone(self) -> bool:
        return all(p.was_connected and p.connection is None for p in self.ports.values())

    def serve(self, until=lambda emulator: False) -> None:
        """Tick until ``until(self)``, or ``AFTER_HOSTS_S`` after both hosts have gone."""
        next_tick = time.monotonic()
        gone_at: int | None = None
        after_ticks = round(AFTER_HOSTS_S / self.leg.period_s)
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
            cut = self.link_faults.cut_at_s
            if cut is not None and not self.leg.held and self.leg.time_s >= cut:
                for port in self.ports.values():
                    port.cut_link()
            if gone_at is None and self._hosts_gone():
                gone_at = self.leg.ticks_total
            if gone_at is not None and self.leg.ticks_total - gone_at >= after_ticks:
                return

    def report(self) -> dict[str, Any]:
        """How the boards ended: each one's mode, whether the drives are safe, what the links
        lost."""
        return {
            "modes": {b: MODE_NAMES.get(p.mode, str(p.mode)) for b, p in self.leg.boards.items()},
            "drives_safe": self.leg.drives_safe,
            "leg_time_s": self.leg.time_s,
            "frames_dropped": sum(p.to_board.dropped + p.to_host.dropped
                                  for p in self.ports.values()),
            "frames_corrupted": sum(p.to_board.corrupted + p.to_host.corrupted
                                    for p in self.ports.values()),
        }  # fmt: skip

    def close(self) -> None:
        for port in self.ports.values():
            port.close_connection()
            port.listener.close()
