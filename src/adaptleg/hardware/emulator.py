"""The firmware emulator: the emulated leg (``emulated_leg``) with its two boards served on two
TCP ports, one per board, so a host connects to it as to two serial ports (pyserial
``socket://HOST:PORT``). Both boards are in one process because they drive one leg: its
physics couples them, as the real leg does.

Pacing: ``realtime`` ticks every millisecond of the wall clock, as the boards do; ``lockstep``
waits, before each tick, until the host has relayed every position the boards have sent (at most
``LOCKSTEP_WAIT_S``, then it ticks anyway, as a board's clock would), so a slow host does not
see its relays arrive late; when the boards relay to each other (``relay="boards"``, their peer
links wired), it waits instead for the host's heartbeat of every 10th knee position, so the
boards' watchdog, counting their ticks, sees a host that keeps up. Run it in its own process:
in a thread of the host's, the GIL delays the host's reads. When the hosts have gone the boards
run on for ``AFTER_HOSTS_S`` (a board does not stop when its host does: its watchdog acts), then
``report`` says how they ended.
"""

from __future__ import annotations

import os
import resource
import socket
import time
import tty
from typing import Any

import numpy as np

from adaptleg.hardware.emulated_leg import NO_FAULTS, EmulatedLeg, InjectedFaults
from adaptleg.hardware.leg_identity import leg_identity
from adaptleg.hardware.lossy_link import NO_LINK_FAULTS, LinkFaults, LossyFrames
from adaptleg.link import codec, frame
from adaptleg.link.can_stream import CanByteStream
from adaptleg.link.messages import BY_NAME, MODE_NAMES, MODES
from adaptleg.link.stream import FrameReader

RELAYS = ("host", "boards")  # who relays each board's angle to the other
HEARTBEAT_EVERY_POSITIONS = 10  # = host.HEARTBEAT_EVERY_POSITIONS
LOCKSTEP_WAIT_S = 1.0  # a host that stopped relaying: the boards tick on (their watchdogs act)
AFTER_HOSTS_S = 0.3
# What one tick reads of a host (64 KB: the few MB a flood leaves in the kernel's socket buffers
# drain in a hundred ticks; 4 KB took seconds on a loaded machine, past a host's hello timeout)
# and holds for a board whose ring is full (4 KB: 44 ticks of the wire at 921,600 baud, 92 bytes
# a tick, and 8 of the board's 512-byte ring). What the board cannot take beyond that is lost as
# a full UART ring loses it (counted: ``overrun_bytes``), before it is parsed: a tick's work is
# bounded whatever a host sends, and a flood neither grows the emulator nor leaves it deaf after
# it has passed (its relays are lost with it: lock-step may wait for them, as for any lost one).
RECEIVE_BYTES_PER_TICK = 65536
PENDING_BYTES = 4096
EMULATION = BY_NAME["emulation"].code
RELAY = BY_NAME["relay"].code


class _TcpEndpoint:
    """A board's TCP port: a listening socket, at most one host connection at a time."""

    def __init__(self, host: str, port: int) -> None:
        self.listener = socket.create_server((host, port))
        self.listener.setblocking(False)
        self.address = self.listener.getsockname()
        self.connection: socket.socket | None = None

    @property
    def connected(self) -> bool:
        return self.connection is not None

    def accept(self) -> bool:
        """True when a host has just connected. A new host takes the board over from one still
        connected (as a serial port is the last opener's): the old one is gone or going, and
        what it left in the socket (a flood) must not keep the new one waiting."""
        try:
            connection, _ = self.listener.accept()
        except BlockingIOError:
            return False
        self.disconnect()
        self.connection = connection
        self.connection.setblocking(False)
        self.connection.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        return True

    def receive(self) -> bytes | None:
        """What the host sent (b"": nothing yet); None when it closed the link."""
        if self.connection is None:
            return b""
        try:
            data = self.connection.recv(RECEIVE_BYTES_PER_TICK)
        except BlockingIOError:
            return b""
        except OSError:
            return None
        return data or None

    def send(self, data: bytes) -> bool:
        if self.connection is None:
            return False
        try:
            self.connection.sendall(data)
        except OSError:
            return False
        return True

    def disconnect(self) -> None:
        if self.connection is not None:
            self.connection.close()
            self.connection = None

    def close(self) -> None:
        self.disconnect()
        self.listener.close()


class _PtyEndpoint:
    """A board's serial port as a pseudo-terminal: the host opens ``path`` (``/dev/pts/N``)
    as it opens a board's ``/dev/ttyACM0``, through the kernel's tty layer, in raw mode. A host
    is there while the terminal's other end is open (reading this end fails with EIO without)."""

    def __init__(self) -> None:
        self.master, slave = os.openpty()
        self.path = os.ttyname(slave)
        tty.setraw(slave)  # no echo, no line editing, no CR/LF translation: bytes as they are
        os.close(slave)
        os.set_blocking(self.master, False)
        self.connected = False

    @property
    def address(self) -> str:
        return self.path

    def accept(self) -> bool:
        return False

    def receive(self) -> bytes | None:
        try:
            data = os.read(self.master, RECEIVE_BYTES_PER_TICK)
        except BlockingIOError:
            self.connected = True  # the other end is open, with nothing to say yet
            return b""
        except OSError:  # EIO: no one has the other end open (yet, or any more)
            was = self.connected
            self.connected = False
            return None if was else b""
        self.connected = True
        return data

    def send(self, data: bytes) -> bool:
        try:
            view = memoryview(data)
            while view:
                written = os.write(self.master, view)
                view = view[written:]
        except BlockingIOError:
            return True  # the host reads too slowly: the rest is lost, as on a UART
        except OSError:
            return False
        return True

    def disconnect(self) -> None:
        self.connected = False

    def close(self) -> None:
        os.close(self.master)


class _CanEndpoint:
    """A board's ids on a CAN bus (``link.can_stream``): a host is there once it has sent."""

    def __init__(self, bus_settings: dict[str, Any], board: str) -> None:
        import can

        # A bus of its own: a python-can bus has one set of filters and one receive queue.
        self.stream = CanByteStream.board_end(can.Bus(**bus_settings), board)
        self.address = "can://{}/{}".format(bus_settings.get("interface"),
                                            bus_settings.get("channel"))
        self.connected = False
        self._heard = False

    def accept(self) -> bool:
        return False

    def receive(self) -> bytes | None:
        data = self.stream.read()
        if data and not self._heard:
            self._heard = self.connected = True
        return data if self.connected else b""

    def send(self, data: bytes) -> bool:
        if self.connected:
            self.stream.write(data)
        return self.connected

    def disconnect(self) -> None:
        self.connected = False

    def close(self) -> None:
        self.disconnect()
        self.stream.close()


class _Queries:
    """The host's frames the emulator answers itself (``emulation``), taken out of the bytes to
    the board (which would ack them ``unknown_type``, as a real board does), and where the
    relays among the rest end (lock-step's cuts); a frame's bytes wait for its end."""

    def __init__(self) -> None:
        self._partial = b""

    def take(self, data: bytes) -> tuple[bytes, int, list[tuple[int, int]]]:
        """(the bytes for the board, how many queries were among them, where each relay
        begins and ends in those bytes)."""
        *frames, self._partial = (self._partial + data).split(b"\x00")
        kept, asked, relay_ends = bytearray(), 0, []
        for wire in frames:
            body = frame.cobs_decode(wire) if wire else None
            checked = frame.check_body(body) if body is not None else "cobs"
            kind = None if isinstance(checked, str) else checked[0]
            if kind == EMULATION:
                asked += 1
                continue
            if kind == RELAY:
                relay_ends.append((len(kept), len(kept) + len(wire) + 1))
            kept += wire + b"\x00"
        if len(self._partial) > frame.MAX_WIRE_BYTES:  # no frame: junk, for the board to drop
            kept += self._partial
            self._partial = b""
        return bytes(kept), asked, relay_ends


class _Port:
    """One board's link to the host (a TCP or CAN endpoint) with the injected losses, and the
    counts lock-step pacing needs."""

    def __init__(self, board: str, endpoint, faults: LinkFaults, stream: int) -> None:
        self.board = board
        self.endpoint = endpoint
        self.to_board = LossyFrames(faults, 2 * stream)
        self.to_host = LossyFrames(faults, 2 * stream + 1)
        self.was_connected = False
        self.cut = False
        self.overrun_bytes = 0
        self.new_host = False  # a host connected since the session began
        self._count_from_now()
        self._forget_host()  # pending, queries, asked: none yet; counts again from a host

    def _count_from_now(self) -> None:
        """Lock-step's counts from zero, when a host connects to this link: a host before
        says nothing of this one's (one that relayed none of it would hold lock-step back a
        second a tick). From its connection, not from the session's (both links): a host
        relays the other board's positions from the moment it connected there, and this
        link's relay number n must answer that board's position number n."""
        self.counting = True
        self.relays_in, self.positions_out = FrameReader(), FrameReader()
        self.relays = 0  # sent by the host (lost ones too: lockstep waits for none of them)
        self.heartbeats = 0
        self.positions = 0
        # The relays among ``pending``: (which of this host's relays, where it begins, ends).
        self.relays_queued = 0
        self.relay_ends: list[tuple[int, int, int]] = []

    def _forget_host(self) -> None:
        """What a host that has gone (closed, or taken over by a new one) left half-sent:
        ``pending`` (its bytes not yet taken by the board's ring), its query bytes, and the
        emulation queries not yet answered."""
        self.pending, self.queries, self.asked = b"", _Queries(), 0
        self.counting = False  # (from the next host's connection: ``_count_from_now``)

    @property
    def connected(self) -> bool:
        return self.endpoint.connected

    def accept(self) -> None:
        if not self.cut and self.endpoint.accept():
            self._forget_host()
            self.was_connected = self.new_host = True

    def receive(self) -> None:
        data = self.endpoint.receive()
        if data is None:  # the host closed the link
            self.endpoint.disconnect()
            self._forget_host()
            return
        if self.connected and not self.counting:  # a host has just connected
            self._count_from_now()
        if not data:
            return
        self.was_connected = True
        room = PENDING_BYTES + frame.MAX_WIRE_BYTES - len(self.pending)
        if len(data) > room:  # a flood: what cannot reach the board is lost before any parsing
            self.overrun_bytes += len(data) - room
            data = data[:room]
        for message in self.relays_in.feed(data):
            self.relays += message.name == "relay"
            self.heartbeats += message.name == "heartbeat"
        to_board, asked, relay_ends = self.queries.take(self.to_board.pass_through(data))
        self.asked += asked
        for begin, end in relay_ends:
            self.relays_queued += 1
            self.relay_ends.append((self.relays_queued, len(self.pending) + begin,
                                    len(self.pending) + end))  # fmt: skip
        self.pending += to_board
        if len(self.pending) > PENDING_BYTES:  # a UART's ring full: the rest is lost
            self.overrun_bytes += len(self.pending) - PENDING_BYTES
            self.pending = self.pending[:PENDING_BYTES]
            self.relay_ends = [r for r in self.relay_ends if r[2] <= PENDING_BYTES]

    def due_bytes(self, relays_due: int | None) -> int:
        """How many of ``pending``'s bytes the board may take before the next tick: all of
        them (``relays_due`` None), or, in lock-step, those up to the end of the session's
        relay number ``relays_due`` (the one of the other board's last position) — what the
        host sent after it answers a later tick's positions, and waits for that tick."""
        if relays_due is None:
            return len(self.pending)
        for number, begin, end in self.relay_ends:
            if number >= relays_due:  # (beyond it: that relay lost, all before the next due)
                return end if number == relays_due else begin
        return len(self.pending)  # (that relay not yet here: all before it is due)

    def taken(self, count: int) -> None:
        """The board took ``count`` bytes of ``pending``."""
        self.pending = self.pending[count:]
        self.relay_ends = [(n, max(0, begin - count), end - count)
                           for n, begin, end in self.relay_ends if end > count]  # fmt: skip

    def send(self, data: bytes) -> None:
        if not data or not self.connected:
            return  # no host: nothing is sent, nothing is waited for
        data = self.to_host.pass_through(data)
        for message in self.positions_out.feed(data):  # those the host will read
            self.positions += message.name == "position"
        if not self.endpoint.send(data):
            self.endpoint.disconnect()

    def cut_link(self) -> None:
        """The cable pulled: the connection closed, and no other accepted."""
        self.cut = True
        self.endpoint.disconnect()


class Emulator:
    """The leg and its two boards, served on TCP ``ports`` {"knee": N, "ankle": N} (0: any
    free) at ``host``, on two pseudo-terminals (``pty``), or on a python-can bus (``can_bus``:
    ``can.Bus``'s arguments, e.g. {"interface": "virtual", "channel": "leg"}; each board at
    its ids). ``relay``: "host" relays each board's angle to the other, or "boards" wires them
    to each other (their peer links)."""

    def __init__(self, config: dict[str, Any], ports: dict[str, int] | None = None,
                 pace: str = "lockstep", faults: InjectedFaults = NO_FAULTS,
                 link_faults: LinkFaults = NO_LINK_FAULTS, host: str = "127.0.0.1",
                 can_bus: dict[str, Any] | None = None, pty: bool = False,
                 relay: str = "host") -> None:  # fmt: skip
        if pace not in ("lockstep", "realtime"):
            raise ValueError(f"pace {pace!r}: lockstep or realtime")
        if relay not in RELAYS:
            raise ValueError(f"relay {relay!r}: one of {', '.join(RELAYS)}")
        self.relay = relay
        self._leg_of = lambda: EmulatedLeg(config, faults, wired=relay == "boards")
        self.leg = self._leg_of()
        self._identity = leg_identity(self.leg.setup, config)
        self._in_session = False  # a host on both links
        self._leg_heard = False  # a host's bytes have reached this leg's boards
        self.sessions = 0
        self.pace = pace
        self.link_faults = link_faults.check()
        self._lossy = link_faults.drop_fraction > 0.0 or link_faults.corrupt_fraction > 0.0
        ports = ports if ports is not None else {"knee": 0, "ankle": 0}
        self.ports = {}
        for i, board in enumerate(("knee", "ankle")):
            endpoint: _TcpEndpoint | _PtyEndpoint | _CanEndpoint
            if can_bus is not None:
                endpoint = _CanEndpoint(can_bus, board)
            elif pty:
                endpoint = _PtyEndpoint()
            else:
                endpoint = _TcpEndpoint(host, ports[board])
            self.ports[board] = _Port(board, endpoint, link_faults, i)
        self.relay_waits_s: list[float] = []  # lock-step: a tick's positions out → relays in
        self.ticks_without_relays = 0  # lock-step: a run's ticks that went on after the wait

    def urls(self) -> dict[str, str]:
        """Where a host finds each board: ``socket://HOST:PORT`` or a terminal's path."""
        urls = {}
        for board, port in self.ports.items():
            address = port.endpoint.address
            urls[board] = address if isinstance(address, str) else "socket://{}:{}".format(
                *address[:2])
        return urls

    def _io(self) -> None:
        for port in self.ports.values():
            port.accept()
            port.receive()
        self._sessions()
        for port in self.ports.values():
            if port.asked:  # what leg this is (``leg_identity``), answered at once
                payload_kg, crc = self._identity
                port.send(codec.encode("emulation_reply", 0, payload_kg=payload_kg,
                                       leg_crc=crc) * port.asked)  # fmt: skip
                port.asked = 0
            due = port.due_bytes(self._relays_due(port))
            if due:
                port.taken(self.leg.boards[port.board].receive(port.pending[:due]))
                self._leg_heard = True

    def _relays_due(self, port: _Port) -> int | None:
        """Lock-step's cut in ``port``'s bytes from the host (``_Port.due_bytes``): the number
        of the relay that answers the other board's last position, or None (no cut) in real
        time, when the boards relay, with a host on one link only, or on a lossy link (its
        losses, not the host, decide which relays arrive).

        What a host sends between two relays reaches both boards in the same tick however the
        two links' bytes interleave in time: the two starts of a run (``Host.start``) arrive
        in one tick, and a run in lock-step repeats exactly."""
        other = self.ports["ankle" if port.board == "knee" else "knee"]
        if (self.pace != "lockstep" or self.relay != "host" or not other.connected
                or not port.connected or self._lossy):
            return None
        return other.positions

    def _sessions(self) -> None:
        """Every session from a clean state: a session is a host on both links (a new host on
        either, taking a board over, begins another), and each begins, when a host before (a
        failed one too, on one link) spoke to the leg's boards, with a new leg, on its stand
        with its boards just powered up (lock-step's counts start again at each host's
        connection: ``_Port._count_from_now``). Called between reading the hosts and handing
        their bytes on: this session's first bytes go to the new leg."""
        both = all(p.connected for p in self.ports.values())
        taken_over = self._in_session and any(p.new_host for p in self.ports.values())
        if both and (taken_over or not self._in_session):
            if self._leg_heard:
                self.leg, self._leg_heard = self._leg_of(), False
            self.sessions += 1
        if both:
            for port in self.ports.values():
                port.new_host = False
        self._in_session = both

    def _relayed(self) -> bool:
        """Every position sent has been relayed (or no host is there to relay it, or the boards
        relay to each other)."""
        knee, ankle = self.ports["knee"], self.ports["ankle"]
        if not (knee.connected and ankle.connected):
            return True
        if self.relay == "boards":  # the host's heartbeat for every 10th knee position
            behind = knee.positions // HEARTBEAT_EVERY_POSITIONS - 1
            return knee.heartbeats >= behind and ankle.heartbeats >= behind
        return knee.relays >= ankle.positions and ankle.relays >= knee.positions

    def _one_host(self) -> bool:
        """A host on one link only: lock-step ticks by the wall clock then, as a board does,
        for no host relays to pace it, and faster the board would send that host more
        positions than its other link, once open, could be relayed (they would be lost)."""
        return sum(p.connected for p in self.ports.values()) == 1

    def _hosts_gone(self) -> bool:
        return all(p.was_connected and not p.connected for p in self.ports.values())

    def serve(self, until=lambda emulator: False, on_tick=None) -> None:
        """Tick until ``until(self)``, or ``AFTER_HOSTS_S`` after both hosts have gone;
        ``on_tick(leg)`` after each tick of the released leg (a live view's; it must not
        wait)."""
        next_tick = time.monotonic()
        gone_at: int | None = None
        self._sent_at = time.perf_counter()
        after_ticks = round(AFTER_HOSTS_S / self.leg.period_s)
        while not until(self):
            self._io()
            if self.pace == "lockstep" and not self._one_host():
                self._wait_for_relays()
                next_tick = time.monotonic()
            else:
                next_tick += self.leg.period_s
                delay = next_tick - time.monotonic()
                if delay > 0:
                    time.sleep(delay)
            self.leg.tick()
            if on_tick is not None and not self.leg.held:
                on_tick(self.leg)
            for board, port in self.ports.items():
                port.send(self.leg.boards[board].sent())
            self._sent_at = time.perf_counter()
            cut = self.link_faults.cut_at_s
            if cut is not None and not self.leg.held and self.leg.time_s >= cut:
                for port in self.ports.values():
                    port.cut_link()
            if gone_at is None and self._hosts_gone():
                gone_at = self.leg.ticks_total
            if gone_at is not None and self.leg.ticks_total - gone_at >= after_ticks:
                return

    def _wait_for_relays(self) -> None:
        """Until the host has relayed every position sent, or at most ``LOCKSTEP_WAIT_S``; the
        round trip of each running tick is kept, from the send to the relays seen.

        Also when they were seen before the wait began: a loaded machine that delays this
        process after its send lets the host's relays arrive first, and leaving those ticks out
        would count only the slower round trips."""
        deadline = time.monotonic() + LOCKSTEP_WAIT_S
        while not self._relayed() and time.monotonic() < deadline:
            time.sleep(0.00002)
            self._io()
        host_relays = self.relay == "host" and all(p.connected for p in self.ports.values())
        running = self.leg.boards["knee"].mode == MODES["running"]
        if host_relays and running:  # a run's ticks
            if self._relayed():
                self.relay_waits_s.append(time.perf_counter() - self._sent_at)
            else:
                self.ticks_without_relays += 1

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
            "relay_round_trip_us": _percentiles(self.relay_waits_s),
            "ticks_without_relays": self.ticks_without_relays,
            "overrun_bytes": sum(p.overrun_bytes for p in self.ports.values()),
            "max_resident_kb": _peak_resident_kb(),
            "sessions": self.sessions,
        }  # fmt: skip

    def close(self) -> None:
        for port in self.ports.values():
            port.endpoint.close()


def _peak_resident_kb() -> int:
    """This process's peak resident memory [kB]: Linux's VmHWM, which starts again at an exec
    (``ru_maxrss`` does not: it kept the forking parent's peak, a test runner's 200 MB)."""
    try:
        with open("/proc/self/status", encoding="ascii") as status:
            return int(next(line.split()[1] for line in status if line.startswith("VmHWM")))
    except (OSError, StopIteration, ValueError):
        return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss


def _percentiles(seconds: list[float]) -> dict[str, float]:
    """p50 and p99 [µs] of the round trips, and how many (empty: none measured)."""
    if not seconds:
        return {}
    p50, p99 = np.percentile(np.asarray(seconds) * 1e6, [50.0, 99.0])
    return {"p50": float(p50), "p99": float(p99), "count": float(len(seconds))}
