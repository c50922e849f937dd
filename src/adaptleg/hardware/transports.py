"""Open a board's link from a URL: any pyserial URL (``/dev/ttyACM0``, ``socket://HOST:PORT``,
``loop://``, ``rfc2217://…``), or ``can://INTERFACE/CHANNEL`` for a python-can bus (the board
picked by its arbitration ids: ``link.can_stream``), e.g. ``can://socketcan/can0`` or, within
one process, ``can://virtual/NAME``."""

from __future__ import annotations

import socket

from adaptleg.errors import AdaptLegError

DEFAULT_BAUD = 921_600  # docs/protocol.md: 1 kHz telemetry needs about 65 kB/s per board


def open_link(url: str, board: str, baud: int = DEFAULT_BAUD):
    """The host's end of ``board``'s link at ``url``: a byte stream that never waits."""
    if url.startswith("can://"):
        return _open_can(url, board)
    try:
        import serial
    except ImportError:
        raise AdaptLegError("the host needs pyserial: pip install 'adaptleg[hardware]'") from None
    _check_network_url(url, board)
    try:
        stream = serial.serial_for_url(url, baudrate=baud, timeout=0)
    except (serial.SerialException, ValueError, OSError, TypeError) as exc:
        raise AdaptLegError(f"cannot open the {board} link {url!r}: {exc}") from None
    _no_delay(stream)
    return stream


NETWORK_SCHEMES = ("socket://", "rfc2217://")


def _check_network_url(url: str, board: str) -> None:
    """A ``socket://`` or ``rfc2217://`` URL is SCHEME HOST:PORT (then pyserial's options): one
    line for what pyserial reports in its internals' words (a port of 99999 came back as
    ``'debug|info|warning|error'``, a missing one as a comparison with None)."""
    scheme = next((s for s in NETWORK_SCHEMES if url.startswith(s)), None)
    if scheme is None:
        return
    address = url.removeprefix(scheme).partition("?")[0].partition("/")[0]
    host, _, port = address.rpartition(":")
    if not host or not port.isdigit() or not 1 <= int(port) <= 65535:
        raise AdaptLegError(f"the {board} link {url!r}: expected {scheme}HOST:PORT, PORT 1 to "
                            "65535")  # fmt: skip


def _no_delay(stream) -> None:
    """TCP_NODELAY on a ``socket://`` port: without it Nagle's algorithm held a relay back
    until the emulator's delayed ACK (about 40 ms) in 1 % of the ticks. pyserial keeps its
    socket in ``_socket`` (pyserial 3.x: the version bound in pyproject.toml)."""
    connection = getattr(stream, "_socket", None)
    if isinstance(connection, socket.socket) and connection.family in (socket.AF_INET,
                                                                       socket.AF_INET6):
        connection.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)


def _open_can(url: str, board: str):
    interface, _, channel = url.removeprefix("can://").partition("/")
    if not interface or not channel:
        raise AdaptLegError(f"the {board} link {url!r}: expected can://INTERFACE/CHANNEL")
    try:
        import can
    except ImportError:
        raise AdaptLegError(
            "a CAN link needs python-can: pip install 'adaptleg[hardware]'") from None
    from adaptleg.link.can_stream import CanByteStream

    try:
        bus = can.Bus(interface=interface, channel=channel, fd=True)
    except (can.CanError, ValueError, OSError, ImportError) as exc:
        raise AdaptLegError(f"cannot open the {board} link {url!r}: {exc}") from None
    return CanByteStream.host_end(bus, board)
