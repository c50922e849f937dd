"""The boards' whole programs (``al_*_program``: link, modes, safety, telemetry) in the host build.

A program is allocated here with the size the library reports (its struct is not mirrored: a
host sees it only through its link, as it would a real board). Both boards' programs run in one
process on the host HAL's two links (``al_hal_host_select``): link 0 the knee board's, 1 the
ankle board's.

What carries a board's bytes is its ``LinkModel``: an ideal wire (bytes pass at once), or the
TM4C123's UART as the HAL drives it (``TM4C123_UART``: 16-byte FIFOs served by the interrupt,
921,600 baud 8N1, so 92 bytes a tick each way; ``firmware/hal/al_hal_host.c``). On a modelled
link a tick is a millisecond of the line (bytes leave and arrive) and then the program's tick.
"""

from __future__ import annotations

import ctypes
from ctypes import POINTER, c_uint8, c_uint32
from typing import NamedTuple

from adaptleg.firmware import bindings as fw
from adaptleg.firmware.safety_config import CSafetyConfig
from adaptleg.link.messages import RESTARTS

LINKS = {"knee": 0, "ankle": 1}
PEER_LINK = 2  # the host HAL's links 2 and 3: each board's end of the wire between them
_CONFIGS = {"knee": fw.CKneeBoardConfig, "ankle": fw.CAnkleBoardConfig}
TICK_US = 1000  # the boards' period [us]


class LinkModel(NamedTuple):
    """The wire behind a board's links: ``baud`` 0 an ideal one, else a UART at that rate
    [bit/s], served by its interrupt or (``interrupts`` False) only when the program reads or
    writes, as a polled HAL's."""

    baud: int = 0
    interrupts: bool = True


IDEAL_LINK = LinkModel()
TM4C123_UART = LinkModel(921_600)  # firmware/hal/al_hal_tm4c123.c's UART0 and UART1


def _declare(library: ctypes.CDLL) -> ctypes.CDLL:
    for board, config in _CONFIGS.items():
        init = getattr(library, f"al_{board}_program_init")
        init.argtypes = [ctypes.c_void_p, POINTER(config), POINTER(CSafetyConfig)]
        init.restype = None
        tick = getattr(library, f"al_{board}_program_tick")
        tick.argtypes = [ctypes.c_void_p]
        tick.restype = None
        getattr(library, f"al_{board}_program_bytes").restype = c_uint32
        timing = getattr(library, f"al_{board}_program_timing")
        timing.argtypes = [ctypes.c_void_p, ctypes.c_int]
        timing.restype = None
        mode = getattr(library, f"al_{board}_program_mode")
        mode.argtypes = [ctypes.c_void_p]
        mode.restype = c_uint8
    library.al_hal_host_push.argtypes = [c_uint32, POINTER(c_uint8), c_uint32]
    library.al_hal_host_push.restype = c_uint32
    library.al_hal_host_pull.argtypes = [c_uint32, POINTER(c_uint8), c_uint32]
    library.al_hal_host_pull.restype = c_uint32
    library.al_hal_host_select.argtypes = [c_uint32]
    library.al_hal_host_select.restype = None
    library.al_hal_host_link_reset.argtypes = [c_uint32, c_uint32, ctypes.c_int]
    library.al_hal_host_link_reset.restype = None
    library.al_hal_host_elapse.argtypes = [c_uint32, c_uint32]
    library.al_hal_host_elapse.restype = None
    return library


class BoardProgram:
    """One board's program on its link of the host HAL: ``boot`` (power-up or reset), ``tick``,
    bytes in (``receive``) and out (``sent``), over the wire ``link_model``."""

    def __init__(self, library: ctypes.CDLL, board: str, config, safety: CSafetyConfig,
                 link_model: LinkModel = IDEAL_LINK) -> None:
        self._lib = _declare(library)
        self.board = board
        self.link = LINKS[board]
        self.link_model = link_model
        self._config, self._safety = config, safety
        size = getattr(self._lib, f"al_{board}_program_bytes")()
        self._memory = ctypes.create_string_buffer(size)
        self._init = getattr(self._lib, f"al_{board}_program_init")
        self._tick = getattr(self._lib, f"al_{board}_program_tick")
        self._mode = getattr(self._lib, f"al_{board}_program_mode")
        self._timing = getattr(self._lib, f"al_{board}_program_timing")
        self._out = (c_uint8 * 4096)()
        self.boot()

    def boot(self, restart: str = "power_up") -> None:
        """Power-up, or a restart (``RESTARTS``: by the watchdog, a reset): the program starts
        afresh, idle, and says boot and why; its links' UARTs too (bytes and counts gone)."""
        fw.CHostPins.in_dll(self._lib, "al_hal_host").restart_cause = RESTARTS[restart]
        for link in self._links:
            self._lib.al_hal_host_link_reset(link, self.link_model.baud,
                                             int(self.link_model.interrupts))
        ctypes.memset(self._memory, 0, len(self._memory))
        self._lib.al_hal_host_select(self.link)
        self._init(self._memory, ctypes.byref(self._config), ctypes.byref(self._safety))

    @property
    def _links(self) -> tuple[int, int]:
        return self.link, PEER_LINK + self.link

    def receive(self, data: bytes) -> int:
        """Bytes from the host into the board's receive ring: how many it took."""
        if not data:
            return 0
        buffer = (c_uint8 * len(data)).from_buffer_copy(data)
        return self._lib.al_hal_host_push(self.link, buffer, len(data))

    def tick(self, late: bool = False) -> None:
        """One 1 ms tick of the program (the pins set before, read after); ``late``: the tick
        began after its period had come, as a board's HAL reports an overrun. On a modelled
        link the millisecond of the line comes first: what the host sent since the last tick
        arrives, what the board sent in it leaves."""
        for link in self._links:
            self._lib.al_hal_host_elapse(link, TICK_US)
        self._lib.al_hal_host_select(self.link)
        self._timing(self._memory, int(late))
        self._tick(self._memory)

    @property
    def mode(self) -> int:
        """The program's mode (``link.messages.MODES``), as its telemetry reports it."""
        return int(self._mode(self._memory))

    def sent(self) -> bytes:
        """The bytes the board has sent to the host since the last call."""
        return self._pull(self.link)

    def peer_sent(self) -> bytes:
        """The bytes the board has sent on the wire to the other board since the last call."""
        return self._pull(PEER_LINK + self.link)

    def peer_receive(self, data: bytes) -> int:
        """Bytes from the other board's wire into this board's: how many it took."""
        if not data:
            return 0
        buffer = (c_uint8 * len(data)).from_buffer_copy(data)
        return self._lib.al_hal_host_push(PEER_LINK + self.link, buffer, len(data))

    def _pull(self, link: int) -> bytes:
        n = self._lib.al_hal_host_pull(link, self._out, len(self._out))
        return bytes(self._out[:n])
